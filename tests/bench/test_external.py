"""External sets: loaders (mapping, typed errors) and the bench commands as real processes.

The real sets are read in place (``$SITETWIN_BENCHMARKS`` or ``../shared/benchmarks``) and are
not part of a clean clone: loaders and commands are tested on our own miniature tree in
``test_external_mini.py``; this module keeps the tests that need no benchmark files.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from sitetwin.bench.external import load_dzn, load_fjs
from sitetwin.errors import FileFormatError

SITETWIN = Path(sys.executable).parent / "sitetwin"


def bench(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(SITETWIN), "bench", *map(str, args)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        timeout=180,
    )


def report(out: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((out / "report.json").read_text())
    return data


# -- loaders -------------------------------------------------------------------------------


def _broken(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_malformed_dzn_names_statement_line(tmp_path: Path) -> None:
    text = "nActs = 2;\nnSkills = 1;\nnResources = 1;\n% comment\ndur = [1,\n x];\n"
    path = _broken(tmp_path, "bad.dzn", text)
    with pytest.raises(FileFormatError) as e:
        load_dzn(path)
    assert e.value.line == 5
    assert "dur" in str(e.value)


def test_malformed_fjs_names_line(tmp_path: Path) -> None:
    path = _broken(tmp_path, "bad.fjs", "2 2 1\n1 1 1 5\n2 1 3 4 1 2 6\n")
    with pytest.raises(FileFormatError) as e:
        load_fjs(path)
    assert e.value.line == 3
    assert "machine 3" in str(e.value)


# -- commands --------------------------------------------------------------------------------


def _all_at_known(out: Path) -> dict[str, Any]:
    data = report(out)
    assert data["ok"], data["failed"]
    assert (out / "report.md").is_file()
    assert (out / "times.svg").is_file()
    assert "## Against the known values" in (out / "report.md").read_text()
    return data


def test_missing_data_folder_is_bad_input(tmp_path: Path) -> None:
    proc = bench("psplib", "--data", tmp_path / "nowhere", "--out", tmp_path / "out")
    assert proc.returncode == 2
    assert "benchmark folder" in proc.stderr
    assert "SITETWIN_BENCHMARKS" in proc.stderr
