"""``sitetwin demo`` tells a person where the dashboard is before anything else, and the
printed URL and tokens really open it (``--port 0`` included)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
from pathlib import Path

import httpx

from sitetwin.api.demo import banner

ROOT = Path(__file__).resolve().parents[2]


def test_the_banner_leads_with_the_dashboard_url_and_how_to_sign_in() -> None:
    lines = banner("http://127.0.0.1:8123", "stk_op", "stk_view", "the case study", 60.0)
    urls = [u for ln in lines for u in re.findall(r"http://\S+", ln)]
    assert urls[0] == "http://127.0.0.1:8123/ui/sites/demo", urls
    assert "http://127.0.0.1:8123/ui/?next=/ui/sites/demo" in urls
    text = "\n".join(lines)
    assert text.index("/ui/sites/demo") < text.index("stk_op") < text.index("/api/sites/demo")
    assert "Paste one of these there" in text and "viewer token    stk_view" in text


def test_demo_on_port_0_prints_a_dashboard_url_that_opens_with_its_token() -> None:
    script = Path(sys.executable).with_name("sitetwin")
    proc = subprocess.Popen(
        [str(script), "demo", "--port", "0", "--speed", "max"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=ROOT,
    )
    try:
        assert proc.stdout is not None
        lines: list[str] = []
        for line in proc.stdout:
            lines.append(line)
            if line.startswith("Ctrl-C"):
                break
        text = "".join(lines)
        dashboard = re.search(r"Open the dashboard in a browser:\s+(http://\S+)", text)
        assert dashboard is not None, text
        url = dashboard.group(1)
        base = url.removesuffix("/ui/sites/demo")
        assert base != url and not base.endswith(":0"), url
        token = next(ln.split()[-1] for ln in lines if ln.strip().startswith("operator token"))
        with httpx.Client(base_url=base, timeout=30) as c:
            shell = c.get(url)
            assert shell.status_code == 200 and 'data-site="demo"' in shell.text
            signin = c.get(f"{base}/ui/?next=/ui/sites/demo")
            assert signin.status_code == 200 and 'id="signin-form"' in signin.text
            who = c.post("/ui/signin", json={"token": token}).json()
            assert who["ok"] and who["role"] == "operator", who
            assert [s["url"] for s in who["sites"]] == ["/ui/sites/demo"]
            board = c.get("/ui/sites/demo/dashboard", headers={"Authorization": f"Bearer {token}"})
            assert board.status_code == 200 and 'id="command-form"' in board.text, board.text[:300]
    finally:
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=60)
        if proc.stdout is not None:
            proc.stdout.close()
    assert code == 0
