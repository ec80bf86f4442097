"""Where the external benchmark files live: ``--data``, ``$SITETWIN_BENCHMARKS``, or the
``shared/benchmarks`` folder beside the repository (where they were downloaded)."""

from __future__ import annotations

import os
from pathlib import Path

from sitetwin.errors import InputError

__all__ = ["DATA_ENV", "benchmarks_root", "default_root", "require"]

DATA_ENV = "SITETWIN_BENCHMARKS"
_REPO = Path(__file__).resolve().parents[4]
"""The checkout holding ``src/sitetwin`` (the package is installed editable)."""


def default_root() -> Path:
    """``$SITETWIN_BENCHMARKS`` if set, else ``<repo>/../shared/benchmarks``."""
    env = os.environ.get(DATA_ENV)
    return Path(env) if env else (_REPO.parent / "shared" / "benchmarks")


def benchmarks_root(option: Path | None = None) -> Path:
    """The benchmark folder to read, checked to exist (an ``InputError`` says how to set it)."""
    root = option if option is not None else default_root()
    if not root.is_dir():
        raise InputError(
            f"benchmark folder {root} not found: pass --data DIR or set ${DATA_ENV} "
            "(the sets are read in place, never copied into the repository)",
            field="data",
        )
    return root


def require(path: Path) -> Path:
    """``path`` if it exists; an ``InputError`` naming it otherwise."""
    if not path.exists():
        raise InputError(f"{path} not found in the benchmark folder", field="data")
    return path
