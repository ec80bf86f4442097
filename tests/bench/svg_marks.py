"""Reading back our SVG plots in tests: well-formed XML, and the marks drawn per instance."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

__all__ = ["instance_marks"]


def instance_marks(path: Path) -> list[str]:
    """The ``<title>`` of every instance mark; raises ``ParseError`` unless well-formed."""
    root = ET.parse(path).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    marks = [e for e in root.iter() if e.get("class") == "instance"]
    titles = [e.findtext("{http://www.w3.org/2000/svg}title") or "" for e in marks]
    assert all(titles), "every instance mark names its instance"
    return titles
