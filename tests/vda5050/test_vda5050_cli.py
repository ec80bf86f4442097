"""``sitetwin robot-emulator``: registered, documented, and bad input exits with code 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sitetwin.cli import app
from sitetwin.fleet.vda5050.cli import emulator_main


def test_robot_emulator_is_a_sitetwin_command() -> None:
    result = CliRunner().invoke(app, ["robot-emulator", "--help"], terminal_width=200)
    assert result.exit_code == 0
    for option in ("--broker", "--fleet", "--speed", "--scenario", "--username", "--ca-file"):
        assert option in result.output
    serve = CliRunner().invoke(app, ["serve", "--help"], terminal_width=200)
    for option in ("--ca-file", "--cert-file", "--key-file", "--tls-insecure"):
        assert option in serve.output


def test_bad_input_exits_with_2_and_names_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = subprocess.run(
        [
            sys.executable,
            "-m",
            "sitetwin.fleet.vda5050.emulator",
            "--fleet",
            str(tmp_path / "no.yaml"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert missing.returncode == 2 and "no.yaml: no such file" in missing.stderr
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("types: {R2: {count: 1}}\n", encoding="utf-8")
    scenario = tmp_path / "s.yaml"
    scenario.write_text("disruptions: [{at: 0, kind: material_delay, material: M, until: 1}]\n")
    cases = [
        (["--robots", "R5-1"], "robots: robot 'R5-1' is not in the fleet file"),
        (["--broker", "http://x"], "broker: 'http://x' is not an mqtt://HOST:PORT"),
        (["--scenario", str(scenario)], "s.yaml:1: disruptions[0]"),
        (["--ca-file", str(fleet)], "TLS options need an mqtts:// URL"),
        (["--broker", "mqtts://h", "--ca-file", "nope.pem"], "ca_file 'nope.pem': no such file"),
        (["--broker", "mqtts://h", "--key-file", str(fleet)], "needs its certificate"),
    ]
    for args, message in cases:
        assert emulator_main(["--fleet", str(fleet), *args]) == 2
        assert message in capsys.readouterr().err
