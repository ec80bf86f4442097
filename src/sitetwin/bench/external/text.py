"""Small parsing helpers shared by the loaders: integers with file:line errors."""

from __future__ import annotations

from pathlib import Path

from sitetwin.errors import FileFormatError

__all__ = ["ints", "read_lines"]


def read_lines(path: Path) -> list[str]:
    """The file's lines (any line ends); a ``FileFormatError`` if it cannot be read."""
    try:
        return path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise FileFormatError(f"cannot read: {e}", path=str(path)) from e


def ints(text: str, path: Path, line: int, what: str) -> list[int]:
    """Whitespace-separated integers of one line (``line`` counts from 1)."""
    try:
        return [int(x) for x in text.split()]
    except ValueError:
        raise FileFormatError(
            f"expected integers in {what}, got {text.strip()!r}", path=str(path), line=line
        ) from None
