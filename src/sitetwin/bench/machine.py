"""Where and with what a bench ran, so that a report can be compared with another."""

from __future__ import annotations

import datetime as dt
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

from sitetwin import __version__

__all__ = ["machine_info"]


def _git_revision() -> str | None:
    """``git describe --always --dirty`` of the source tree, if it is a git checkout."""
    here = Path(__file__).resolve().parent
    try:
        proc = subprocess.run(
            ["git", "describe", "--always", "--dirty"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout.strip() or None if proc.returncode == 0 else None


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def _load_average() -> list[float] | None:
    """1/5/15-minute load when the run starts: other work on the machine skews times."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def machine_info() -> dict[str, Any]:
    return {
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "python": sys.version.split()[0],
        "ortools": _version("ortools"),
        "sitetwin": __version__,
        "git": _git_revision(),
        "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "load_average": _load_average(),
    }
