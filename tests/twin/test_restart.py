"""``kill -9`` in the middle of a run, restart on the same database: nothing acknowledged is
lost, the state is the fold of the log, and the run completes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

from sitetwin.twin.orchestrator import state_digest
from sitetwin.twin.state import fold
from sitetwin.twin.store import EventStore
from twin.twin_support import DISRUPTIONS, audit_plans

SITE = "k9"


def command(db_url: str, scenario: Path) -> list[str]:
    return [
        sys.executable,
        "-m",
        "sitetwin.twin.run",
        "--db",
        db_url,
        "--site",
        SITE,
        "--scenario",
        str(scenario),
        "--duplicate-rate",
        "0.2",
        "--print-acks",
        "--json",
    ]


def run_and_kill(cmd: list[str], after_acks: int, log: Path) -> list[str]:
    """Start a run, SIGKILL it once it has acknowledged ``after_acks`` reports."""
    acked: list[str] = []
    with log.open("a") as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=err, text=True)
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith("ack "):
                acked.append(line.split()[1])
                if len(acked) >= after_acks:
                    os.kill(proc.pid, signal.SIGKILL)
                    break
        proc.stdout.close()
        assert proc.wait(timeout=60) == -signal.SIGKILL
    return acked


def stored_keys(db_url: str) -> list[str]:
    with EventStore(db_url) as store:
        return [e.key for e in store.events(SITE) if e.key]


def test_kill_9_mid_run_and_restart(db_url: str, tmp_path: Path) -> None:
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(DISRUPTIONS)
    cmd = command(db_url, scenario)
    log = tmp_path / "stderr.log"

    acked = run_and_kill(cmd, 60, log)
    acked += run_and_kill(cmd, 80, log)
    with EventStore(db_url) as store:
        events = store.events(SITE)
    assert [e.revision for e in events] == list(range(1, len(events) + 1))
    assert not fold(events).complete, "the kills came too late to test anything"
    keys = set(stored_keys(db_url))
    assert all(f"report:{k}" in keys for k in acked), "an acknowledged report was lost"

    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    acked += [line.split()[1] for line in lines if line.startswith("ack ")]
    summary = json.loads(lines[-1])
    assert summary["complete"]

    with EventStore(db_url) as store:
        events = store.events(SITE)
    state = fold(events)
    assert state.complete
    assert summary["state_digest"] == state_digest(state)
    keys_list = stored_keys(db_url)
    assert len(keys_list) == len(set(keys_list))
    assert all(f"report:{k}" in keys_list for k in acked)
    assert summary["duplicates_ignored"] > 0
    assert all(not found for _, found in audit_plans(events))
