"""A reader for the MiniZinc data (``.dzn``) subset the MSPSP library uses.

Statements ``name = value;`` with integers, booleans, 1-D arrays ``[...]`` and 2-D arrays
``[| a, b, | c, d, |]`` (read row-major, flattened). Sets and anything else are kept as
raw text; only what a loader asks for is interpreted, with the statement's line in errors.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from sitetwin.bench.external.text import read_lines
from sitetwin.errors import FileFormatError

__all__ = ["DznData", "parse_dzn"]

_STATEMENT = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*?)\s*;", re.S)
_TOKEN = re.compile(r"-?\d+|true|false")


@dataclass(frozen=True)
class DznData:
    path: Path
    values: dict[str, tuple[int, str]]
    """name -> (line of the statement, raw value text)."""

    def _get(self, name: str) -> tuple[int, str]:
        if name not in self.values:
            raise FileFormatError(f"no '{name} = ...;' statement", path=str(self.path))
        return self.values[name]

    def _error(self, name: str, message: str) -> FileFormatError:
        return FileFormatError(
            f"{name}: {message}", path=str(self.path), line=self._get(name)[0], field=None
        )

    def integer(self, name: str) -> int:
        _, text = self._get(name)
        if not re.fullmatch(r"-?\d+", text):
            raise self._error(name, f"expected an integer, got {text[:40]!r}")
        return int(text)

    def _array(self, name: str, length: int) -> list[str]:
        _, text = self._get(name)
        if not (text.startswith("[") and text.endswith("]")):
            raise self._error(name, "expected an array [...]")
        body = text[1:-1].replace("|", ",")
        tokens = [t.strip() for t in body.split(",") if t.strip()]
        if bad := [t for t in tokens if not _TOKEN.fullmatch(t)]:
            raise self._error(name, f"unexpected element {bad[0]!r}")
        if len(tokens) != length:
            raise self._error(name, f"expected {length} elements, got {len(tokens)}")
        return tokens

    def ints(self, name: str, length: int) -> list[int]:
        tokens = self._array(name, length)
        if any(t in ("true", "false") for t in tokens):
            raise self._error(name, "expected integers, got booleans")
        return [int(t) for t in tokens]

    def bools(self, name: str, length: int) -> list[bool]:
        tokens = self._array(name, length)
        if any(t not in ("true", "false") for t in tokens):
            raise self._error(name, "expected booleans (true/false)")
        return [t == "true" for t in tokens]


def parse_dzn(path: Path) -> DznData:
    lines = read_lines(path)
    # Drop comments, keep line breaks so that offsets map back to line numbers.
    text = "\n".join(line.split("%", 1)[0] for line in lines)
    values: dict[str, tuple[int, str]] = {}
    pos = 0
    while text[pos:].strip():
        pos += len(text[pos:]) - len(text[pos:].lstrip())
        line = text.count("\n", 0, pos) + 1
        m = _STATEMENT.match(text, pos)
        if m is None:
            raise FileFormatError("expected 'name = value;'", path=str(path), line=line)
        values[m.group(1)] = (line, m.group(2))
        pos = m.end()
    return DznData(path, values)
