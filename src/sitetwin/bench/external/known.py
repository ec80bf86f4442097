"""The published values the external sets are measured against (optima, best known, bounds)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

from sitetwin.bench.external.data import require
from sitetwin.errors import FileFormatError

__all__ = ["Known", "read_fjsp_known", "read_mspsp_known", "read_psplib_known"]


@dataclass(frozen=True)
class Known:
    """Best known makespan of an instance; ``proven`` when it is a proven optimum."""

    value: int
    proven: bool
    lower_bound: int | None = None


def _rows(path: Path) -> list[tuple[int, dict[str, str]]]:
    with require(path).open(encoding="utf-8", newline="") as f:
        reader = csv.DictReader(f, skipinitialspace=True)
        return [(reader.line_num, row) for row in reader]


def _int(text: str | None, path: Path, line: int, column: str) -> int:
    try:
        return int(text or "")
    except ValueError:
        raise FileFormatError(
            f"column {column!r}: expected an integer, got {text!r}", path=str(path), line=line
        ) from None


def read_psplib_known(path: Path) -> dict[str, Known]:
    """``j30_optimum_kobe.csv``: file name -> proven optimum."""
    out = {}
    for line, row in _rows(path):
        value = _int(row.get("optimum"), path, line, "optimum")
        out[row["problem"]] = Known(value, proven=True, lower_bound=value)
    return out


def _sibling(instance: str, k: int) -> str:
    """``..._00.dzn`` -> ``..._0k.dzn``: where the k-th repeated row of a name belongs."""
    stem, _, _ = instance.rpartition("_")
    return f"{stem}_{k:02d}.dzn"


def read_mspsp_known(path: Path) -> dict[str, tuple[str, Known]]:
    """``mspsp_bks.csv``: instance path -> (subset, optimum or best known upper bound).

    In set 2c the table names 20 ``_01`` instances ``_00`` (each ``_00`` name appears twice,
    the ``_01`` files not at all). The k-th row of a repeated name is attributed to the
    ``_0k`` file, in row order; solving both files of several pairs to optimality agrees.
    """
    out: dict[str, tuple[str, Known]] = {}
    for line, row in _rows(path):
        known = Known(
            _int(row.get("makespan"), path, line, "makespan"),
            proven=row.get("optimal") == "1",
            lower_bound=_int(row.get("LB"), path, line, "LB"),
        )
        instance, k = row["instance"], 0
        while instance in out:
            k += 1
            instance = _sibling(row["instance"], k)
        out[instance] = (row["subset"], known)
    return out


def read_fjsp_known(bks: Path, bounds: Path) -> dict[str, Known]:
    """Brandimarte: ``Mk01`` -> best known (PyJobShop Experiments) with kobe's lower bound."""
    lower: dict[str, int] = {}
    for line, row in _rows(bounds):
        lo, _, hi = (row.get("optimum") or "").partition("..")
        lower[Path(row["problem"]).stem] = _int(lo, bounds, line, "optimum")
        if hi:
            _int(hi, bounds, line, "optimum")
    out = {}
    for line, row in _rows(bks):
        k = _int(Path(row.get("instance") or "").stem, bks, line, "instance")
        name = f"Mk{k:02d}"
        value = _int(row.get("bks"), bks, line, "bks")
        lb = lower.get(name)
        out[name] = Known(value, proven=lb == value, lower_bound=lb)
    return out
