"""``sitetwin demo``: the paper's case study on a served twin, simulated fleet at 60x, with
scripted disruptions, in a fresh database; prints the dashboard's URL first (what a person
opens), then the tokens to sign in with and the API's URLs.

With the bim extra, ``examples/demo-building.ifc`` (copied next to the database) is the
site's model and its elements are linked to the tasks through ``examples/demo-mapping.yaml``.
"""

from __future__ import annotations

import importlib.util
import shutil
import socket
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from sitetwin.api.auth import Role
from sitetwin.api.registry import SiteConfig
from sitetwin.api.runtime import Runtime
from sitetwin.api.serve import run_server, site_config
from sitetwin.domain import load_project, paper_case_study
from sitetwin.domain.models import Project

__all__ = ["DemoFiles", "banner", "demo_files", "free_port", "run_demo"]

SITE = "demo"
PROJECT = "paper-case-study.yaml"
SCENARIO = "demo-scenario.yaml"
MODEL = "demo-building.ifc"
MAPPING = "demo-mapping.yaml"


@dataclass(frozen=True)
class DemoFiles:
    project: Project
    config: SiteConfig
    described: str


def _examples() -> Path | None:
    for folder in (Path.cwd() / "examples", Path(__file__).resolve().parents[3] / "examples"):
        if (folder / PROJECT).is_file():
            return folder
    return None


def _bim(examples: Path, workdir: Path) -> tuple[Path, Path] | None:
    """The demo model copied to ``workdir`` and its task links, if IFC support is there."""
    if importlib.util.find_spec("ifcopenshell") is None or not (examples / MODEL).is_file():
        return None
    from sitetwin.bim.importer import import_model
    from sitetwin.bim.links import dump_links

    model = workdir / MODEL
    shutil.copyfile(examples / MODEL, model)
    links = workdir / "demo.bim.json"
    links.write_bytes(dump_links(import_model(model, examples / MAPPING).link))
    return model, links


def demo_files(workdir: Path, speed: float | None = 60.0) -> DemoFiles:
    """The demo site: project, scenario and (maybe) BIM model, from ``examples/``."""
    examples = _examples()
    if examples is None:  # an installed package without the repository's examples
        return DemoFiles(
            paper_case_study(), site_config(SITE, speed=speed), "the built-in case study"
        )
    bim = _bim(examples, workdir)
    config = site_config(
        SITE,
        speed=speed,
        scenario=examples / SCENARIO,
        bim_model=bim[0] if bim else None,
        bim_links=bim[1] if bim else None,
    )
    what = f"examples/{PROJECT}, disruptions from examples/{SCENARIO}"
    what += f", BIM model examples/{MODEL}" if bim else " (no BIM: the bim extra is not installed)"
    return DemoFiles(load_project(examples / PROJECT), config, what)


def banner(base: str, operator: str, viewer: str, described: str, speed: float | None) -> list[str]:
    """What the demo prints once it listens: the browser's URL first, then how to sign in."""
    ui = f"{base}/ui/sites/{SITE}"
    pace = f"at {speed:g}x" if speed else "at maximum speed"
    return [
        f"sitetwin demo: {described}; simulated fleet {pace}",
        "",
        f"  Open the dashboard in a browser:  {ui}",
        f"  It asks for a token first; the sign-in page is  {base}/ui/?next=/ui/sites/{SITE}",
        "  Paste one of these there (operator: command box and disruptions; viewer: watch):",
        f"    operator token  {operator}",
        f"    viewer token    {viewer}",
        "",
        f"  API       {base}/api/sites/{SITE}   (docs {base}/docs)",
        f'  try  curl -H "Authorization: Bearer {operator}" {base}/api/sites/{SITE}/tasks',
        f"  live curl -N '{base}/api/sites/{SITE}/stream?since=0&access_token={viewer}'",
        "Ctrl-C stops it.",
    ]


def free_port(host: str) -> int:
    """A port nobody listens on now, so ``--port 0`` still prints a URL that works."""
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def run_demo(
    host: str = "127.0.0.1",
    port: int = 8000,
    db: str | None = None,
    speed: float | None = 60.0,
    say: Callable[[str], None] = print,
) -> None:
    """Serve the demo until Ctrl-C; a fresh temporary database unless ``db`` is given."""
    workdir = Path(tempfile.mkdtemp(prefix="sitetwin-demo-"))
    try:
        files = demo_files(workdir, speed)
        url = db or f"sqlite:///{workdir / 'demo.db'}"
        runtime = Runtime(url, boot=[(files.config, files.project)])
        operator = runtime.tokens.create(Role.OPERATOR, "demo operator").token
        viewer = runtime.tokens.create(Role.VIEWER, "demo viewer").token
        port = port or free_port(host)
        shown = f"[{host}]" if ":" in host else host
        base = f"http://{'127.0.0.1' if host == '0.0.0.0' else shown}:{port}"

        def ready() -> None:
            for line in banner(base, operator, viewer, files.described, speed):
                say(line)

        run_server(runtime, host, port, on_ready=ready, log_level="warning")
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
