"""``sitetwin ifc ...`` as a user runs it: real processes, files, exit codes, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from bimtest import DEMO, MAPPING, TEMPLATES_YAML, add_element, ifc4_schedule, run

from sitetwin.bim.importer import import_model
from sitetwin.bim.links import load_links
from sitetwin.domain import load_project, paper_case_study


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """site.yaml (+ site.bim.json) imported from the demo building, and plan.json solved."""
    d = tmp_path_factory.mktemp("cli")
    proc = run("ifc", "import", DEMO, "--mapping", MAPPING, "-o", d / "site.yaml")
    assert proc.returncode == 0, proc.stderr
    assert "18 tasks from 6 elements" in proc.stdout
    solved = run("solve", d / "site.yaml", "--json", "--workers", "1", "--seed", "1")
    assert solved.returncode == 0, solved.stderr
    (d / "plan.json").write_text(solved.stdout)
    return d


def test_import_writes_project_and_links(site: Path) -> None:
    project = load_project(site / "site.yaml")
    assert project.tasks.keys() == paper_case_study().tasks.keys()
    link = load_links(site / "site.bim.json")
    assert link.model == "demo-building.ifc" and len(link.elements) == 6


def test_export_validate_mark_footprints(site: Path) -> None:
    out = site / "schedule.ifc"
    proc = run(
        "ifc", "export", site / "site.yaml", site / "plan.json", "--model", DEMO,
        "--start", "2025-01-06T08:00", "-o", out, "--json",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    summary: dict[str, Any] = json.loads(proc.stdout)
    assert summary["tasks"] == 18 and summary["products"] == 6 and summary["revision"] == 1
    assert summary["schedule_finish"] == "2025-01-06T13:15:00"
    assert summary["bytes"] == out.stat().st_size

    valid = run("ifc", "validate", out)
    assert valid.returncode == 0 and "is valid" in valid.stdout

    plan = {t["id"]: t for t in json.loads((site / "plan.json").read_text())["tasks"]}
    t2 = plan["T2"]
    mark = run(
        "ifc", "mark-built", out, "T2", *[a for r in t2["robots"] for a in ("--robot", r)],
        "--start", "2025-01-06T08:00", "--finish", "2025-01-06T08:15", "--json",
    )  # fmt: skip
    assert mark.returncode == 0, mark.stderr
    assert json.loads(mark.stdout)["revision"] == 2

    shapes = run("ifc", "footprints", out, "--json")
    assert shapes.returncode == 0, shapes.stderr
    assert {g["ifc_class"] for g in json.loads(shapes.stdout)} == {
        "IfcWall", "IfcWindow", "IfcDuctSegment", "IfcCableCarrierSegment",
    }  # fmt: skip

    back = import_model(out)
    assert back.project.tasks == load_project(site / "site.yaml").tasks


def _bad_inputs(d: Path, site: Path) -> list[tuple[list[str | Path], str, Path]]:
    """(arguments, what the error must say, output that must not appear or change)."""
    (d / "notes.ifc").write_text("not a model\n")
    (d / "ancient.ifc").write_text(
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
        "FILE_NAME('a','2000-01-01T00:00:00',(''),(''),'','','');\n"
        "FILE_SCHEMA(('IFC2X2_FINAL'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"
    )
    ifc4_schedule(d / "loop.ifc", cycle=True)
    (d / "templates.yaml").write_text(TEMPLATES_YAML)
    add_element(DEMO, d / "slab.ifc", "IfcSlab", "Floor")
    plan = json.loads((site / "plan.json").read_text())
    plan["tasks"][0]["id"] = "T99"
    (d / "other-plan.json").write_text(json.dumps(plan))
    (d / "kept.ifc").write_text("previous export\n")
    out, kept = d / "out.yaml", d / "kept.ifc"
    return [
        (["ifc", "import", d / "notes.ifc", "-o", out], "notes.ifc: not an IFC file", out),
        (["ifc", "import", d / "ancient.ifc", "-o", out], "unsupported schema IFC2X2_FINAL", out),
        (
            ["ifc", "import", d / "loop.ifc", "--mapping", d / "templates.yaml", "-o", out],
            "loop.ifc: IfcRelSequence cycle",
            out,
        ),
        (
            ["ifc", "import", d / "slab.ifc", "--mapping", MAPPING, "-o", out],
            "slab.ifc: no mapping rule for IfcSlab",
            out,
        ),
        (["ifc", "import", DEMO, "-o", out], "no IfcWorkSchedule with tasks", out),
        (
            ["ifc", "import", DEMO, "--mapping", MAPPING, "-o", d / "nowhere" / "site.yaml"],
            "nowhere/site.yaml: cannot write: No such file or directory",
            d / "nowhere" / "site.yaml",
        ),
        (
            ["ifc", "export", site / "site.yaml", d / "other-plan.json", "-o", d / "kept.ifc"],
            "other-plan.json: not a plan of",
            d / "kept.ifc",
        ),
        (
            [
                "ifc",
                "export",
                site / "site.yaml",
                site / "plan.json",
                "--start",
                "soon",
                "-o",
                kept,
            ],
            "--start: 'soon' is not an ISO 8601 date-time",
            kept,
        ),
    ]


def test_bad_input_is_one_line_exit_2_nothing_written(site: Path, tmp_path: Path) -> None:
    for args, needle, output in _bad_inputs(tmp_path, site):
        before = output.read_bytes() if output.exists() else None
        proc = run(*args)
        assert proc.returncode == 2, (args, proc.stdout, proc.stderr)
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), proc.stderr
        assert needle in lines[0], (needle, lines[0])
        assert "Traceback" not in proc.stderr
        after = output.read_bytes() if output.exists() else None
        assert after == before, args
        assert not (tmp_path / "out.bim.json").exists()


def test_cli_does_not_load_ifcopenshell_until_needed() -> None:
    """``sitetwin solve`` and friends stay free of the bim extra's import cost."""
    code = "import sys, sitetwin.cli, sitetwin.bim; print('ifcopenshell' in sys.modules)"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.strip() == "False", proc.stderr


def test_public_names_resolve() -> None:
    import sitetwin.bim as bim

    assert bim.__all__ == sorted(bim.__all__)
    for name in bim.__all__:
        assert getattr(bim, name) is not None, name
    with pytest.raises(AttributeError):
        _ = bim.nothing_here
