"""``sitetwin token`` stores only hashes; ``sitetwin demo`` serves the case study, prints the
URL and an operator token, and stops cleanly on Ctrl-C."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import httpx
import sqlalchemy as sa
from typer.testing import CliRunner

from api.support import free_port
from sitetwin.api import tables
from sitetwin.api.auth import TokenStore, hash_token
from sitetwin.cli import app
from sitetwin.twin.store import EventStore


def test_token_create_list_revoke(sqlite_url: str) -> None:
    runner = CliRunner()
    made = runner.invoke(app, ["token", "create", "--role", "operator", "--db", sqlite_url])
    assert made.exit_code == 0, made.output
    token = made.output.strip()
    assert token.startswith("stk_") and len(token) > 40
    with EventStore(sqlite_url) as store:
        with store.engine.connect() as conn:
            rows = conn.execute(sa.select(tables.tokens)).mappings().all()
        assert [r["hash"] for r in rows] == [hash_token(token)]
        assert token not in str(rows)
        principal = TokenStore(store.engine).verify(token)
        assert principal is not None and principal.role.value == "operator"
    listed = runner.invoke(app, ["token", "list", "--db", sqlite_url])
    assert principal.token_id in listed.output and "operator" in listed.output
    revoked = runner.invoke(app, ["token", "revoke", principal.token_id, "--db", sqlite_url])
    assert revoked.exit_code == 0
    again = runner.invoke(app, ["token", "revoke", principal.token_id, "--db", sqlite_url])
    assert again.exit_code == 2
    bad = runner.invoke(app, ["token", "create", "--role", "root", "--db", sqlite_url])
    assert bad.exit_code == 2


def test_demo_prints_url_and_token_and_serves() -> None:
    port = free_port()
    script = Path(sys.executable).with_name("sitetwin")
    proc = subprocess.Popen(
        [str(script), "demo", "--port", str(port), "--speed", "max"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
    )
    try:
        assert proc.stdout is not None
        lines = []
        for line in proc.stdout:
            lines.append(line)
            if line.startswith("Ctrl-C"):
                break
        text = "".join(lines)
        assert f"http://127.0.0.1:{port}/api/sites/demo" in text, text
        token = next(ln.split()[-1] for ln in lines if "operator token" in ln)
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30) as c:
            site = c.get("/api/sites/demo", headers={"Authorization": f"Bearer {token}"})
            assert site.status_code == 200, site.text
            assert site.json()["name"] == "Paper case study"
            assert site.json()["fleet"] == {"kind": "sim", "speed": None}
            me = c.get("/api/me", headers={"Authorization": f"Bearer {token}"}).json()
            assert me["role"] == "operator"
    finally:
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=60)
        if proc.stdout is not None:
            proc.stdout.close()
    assert code == 0
