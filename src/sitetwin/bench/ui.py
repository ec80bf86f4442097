"""``sitetwin bench ui``: how fast the browser UI is, measured in the system Chromium
against a real server with the simulated fleet.

* **first paint** — a fresh tab opens a site's page (token already stored): time from
  navigation start to the first contentful paint (the page shell) and to the first frame
  painted with the dashboard in it (trackers filled with site data). The first run has a
  cold cache; the others reuse the static files, as a tablet does all day.
* **Gantt** — a 300-task / 50-robot site (``bench.twin.bench_project``): time from asking
  for the chart to the first frame painted with it (request, server rendering, transfer,
  parsing, layout), repeated.
* **SSE → DOM** — the case study running at ``--speed``: for each stored event, the time
  from its commit (its ``wall_time``) to the frame where the page shows it: the header's
  revision (every event) and the task tracker's row (``task_started``). Client and server
  share the machine and its clock.

The goals of the issue are printed next to the figures: first paint ≤ 1 s, a 300-task
Gantt ≤ 1 s, an update in the DOM ≤ 100 ms.
"""

from __future__ import annotations

import json
import shlex
import statistics
import tempfile
import time
import urllib.request
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from pydantic import BaseModel, ConfigDict

from sitetwin.bench.stats import percentile
from sitetwin.bench.svg import Target, target_plot

if TYPE_CHECKING:
    from playwright.sync_api import BrowserContext, Page

__all__ = [
    "GOALS_MS",
    "UiBenchConfig",
    "run_ui_bench",
    "summary",
    "targets_plot",
    "ui_cmd",
    "write_ui_reports",
]

GOALS_MS = {"first_paint": 1000.0, "gantt_300": 1000.0, "sse_to_dom": 100.0}
LIVE, BIG = "live", "big"

PAINT_PROBE = """
window.__bench = {};
new MutationObserver((_, obs) => {
  if (!document.getElementById("dashboard")) return;
  obs.disconnect();
  requestAnimationFrame(() => requestAnimationFrame(() => {
    window.__bench.dashboard = performance.now();
  }));
}).observe(document, {subtree: true, childList: true});
"""

DOM_PROBE = """
window.__dom = {revisions: [], started: []};
const ongoing = new Set();
const watch = () => {
  const summary = document.getElementById("summary-inner");
  if (summary) {
    const rev = Number(summary.dataset.revision);
    const seen = window.__dom.revisions;
    if (!seen.length || seen[seen.length - 1][1] !== rev) seen.push([Date.now(), rev]);
  }
  document.querySelectorAll("tr[data-task][data-status=ongoing]").forEach((tr) => {
    if (ongoing.has(tr.dataset.task)) return;
    ongoing.add(tr.dataset.task);
    window.__dom.started.push([Date.now(), tr.dataset.task]);
  });
};
new MutationObserver(watch).observe(document, {subtree: true, childList: true, attributes: true});
"""

GANTT_PROBE = """() => new Promise((resolve) => {
  const body = document.getElementById("gantt-body");
  const t0 = performance.now();
  const done = (e) => {
    if (e.detail.target !== body) return;
    document.removeEventListener("htmx:afterSettle", done);
    requestAnimationFrame(() => requestAnimationFrame(() => resolve({
      painted_ms: performance.now() - t0,
      bars: body.querySelectorAll("g.bar.plan").length,
      lanes: body.querySelectorAll("g.lane").length,
      html_bytes: body.innerHTML.length,
    })));
  };
  document.addEventListener("htmx:afterSettle", done);
  htmx.trigger(body, "refresh");
})"""


class UiBenchConfig(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    runs: int = 10
    """Fresh tabs for the first paint, and Gantt renders."""
    speed: float = 300.0
    """Pace of the live site (site hours per real hour)."""
    sse_seconds: float = 30.0
    gantt_tasks: int = 300
    gantt_robots: int = 50
    time_limit_s: float = 10.0
    """Solver limit for the 300-task site's first plan."""
    workers: int = 2
    width: int = 1280
    height: int = 800


def _stats(values: list[float]) -> dict[str, float]:
    if not values:
        return {"n": 0}
    return {
        "n": len(values),
        "median": round(statistics.median(values), 1),
        "p95": round(percentile(values, 95), 1),
        "max": round(max(values), 1),
        "min": round(min(values), 1),
    }


def _poll(page: Page, expression: str, timeout_s: float = 30.0) -> Any:
    """Evaluate until truthy (``wait_for_function`` would need eval, which the CSP forbids)."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = page.evaluate(expression)
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"waited {timeout_s:g} s for {expression}")
        time.sleep(0.01)


def _first_paint(ctx: BrowserContext, url: str, runs: int) -> dict[str, Any]:
    fcp, dashboard = [], []
    for _ in range(runs):
        page = ctx.new_page()
        page.add_init_script(PAINT_PROBE)
        page.goto(url)
        dashboard.append(_poll(page, "window.__bench && window.__bench.dashboard"))
        fcp.append(
            page.evaluate(
                "performance.getEntriesByName('first-contentful-paint')[0]?.startTime ?? -1"
            )
        )
        page.close()
    return {
        "dashboard_ms": [round(x, 1) for x in dashboard],
        "first_contentful_paint_ms": [round(x, 1) for x in fcp],
        "cold_dashboard_ms": round(dashboard[0], 1),
        "warm": _stats(dashboard[1:] or dashboard),
        "shell_fcp": _stats(fcp),
    }


def _gantt(ctx: BrowserContext, url: str, runs: int) -> dict[str, Any]:
    page = ctx.new_page()
    page.goto(url + "#gantt")
    page.wait_for_selector("svg.gantt-svg", timeout=60_000)
    page.wait_for_selector('#conn[data-state="live"]', timeout=30_000)
    samples = [page.evaluate(GANTT_PROBE) for _ in range(runs)]
    server = page.evaluate(
        "performance.getEntriesByType('resource').filter(e => e.name.includes('/panel/gantt?'))"
        ".map(e => e.responseEnd - e.requestStart)"
    )
    page.close()
    painted = [float(s["painted_ms"]) for s in samples]
    return {
        "painted_ms": [round(x, 1) for x in painted],
        "painted": _stats(painted),
        "request_to_response_end": _stats([float(x) for x in server]),
        "bars": samples[0]["bars"],
        "lanes": samples[0]["lanes"],
        "html_bytes": samples[0]["html_bytes"],
    }


def _events(base: str, site: str, token: str, since: int) -> list[dict[str, Any]]:
    request = urllib.request.Request(
        f"{base}/api/sites/{site}/events?since={since}&limit=10000",
        headers={"Authorization": f"Bearer {token}"},
    )
    with urllib.request.urlopen(request, timeout=30) as response:
        events: list[dict[str, Any]] = json.loads(response.read())["events"]
        return events


def _sse(ctx: BrowserContext, base: str, token: str, seconds: float) -> dict[str, Any]:
    page = ctx.new_page()
    page.add_init_script(DOM_PROBE)
    page.goto(f"{base}/ui/sites/{LIVE}")
    page.wait_for_selector('#conn[data-state="live"]', timeout=30_000)
    start = int(page.get_attribute("#dashboard", "data-revision") or 0)
    time.sleep(seconds)
    dom = page.evaluate("window.__dom")
    page.close()
    events = _events(base, LIVE, token, start)
    revisions: list[tuple[float, int]] = [(float(t), int(r)) for t, r in dom["revisions"]]
    started: dict[str, float] = {}
    for t, task in dom["started"]:
        started.setdefault(task, float(t))
    any_event, task_rows = [], []
    for e in events:
        committed = datetime.fromisoformat(e["wall_time"]).timestamp() * 1000
        shown = next((t for t, r in revisions if r >= e["revision"]), None)
        if shown is not None:
            any_event.append(shown - committed)
        if e["data"]["type"] == "task_started" and e["data"]["task"] in started:
            task_rows.append(started[e["data"]["task"]] - committed)
    return {
        "events": len(events),
        "shown": len(any_event),
        "summary": _stats(any_event),
        "task_started_row": _stats(task_rows),
        "seconds": seconds,
    }


def run_ui_bench(config: UiBenchConfig, say: Callable[[str], None] = print) -> dict[str, Any]:
    """Start the server and the browser, take the three measurements."""
    from playwright.sync_api import sync_playwright

    from sitetwin.api.auth import Role
    from sitetwin.api.registry import FleetConfig, SiteConfig
    from sitetwin.api.runtime import Runtime
    from sitetwin.bench.twin import bench_project
    from sitetwin.bench.uiserve import LiveServer, chromium
    from sitetwin.domain import paper_case_study
    from sitetwin.solver import SolveOptions
    from sitetwin.twin.orchestrator import TwinOptions

    big = bench_project(config.gantt_tasks, config.gantt_robots)
    with tempfile.TemporaryDirectory(prefix="sitetwin-bench-ui-") as tmp:
        runtime = Runtime(
            f"sqlite:///{Path(tmp) / 'ui.db'}",
            options=TwinOptions(
                solve=SolveOptions(time_limit_s=config.time_limit_s, workers=config.workers)
            ),
            boot=[
                (SiteConfig(id=LIVE, fleet=FleetConfig(speed=config.speed)), paper_case_study()),
                (SiteConfig(id=BIG, fleet=FleetConfig(speed=1.0)), big),
            ],
        )
        token = runtime.tokens.create(Role.OPERATOR, "bench ui").token
        say(f"bench ui: starting the server ({len(big.tasks)}-task site: first plan solve)")
        with (
            LiveServer(runtime) as server,
            sync_playwright() as p,
            chromium(p, viewport={"width": config.width, "height": config.height}) as ctx,
        ):
            ctx.add_init_script(
                f"try {{ localStorage.setItem('sitetwin.token', {json.dumps(token)}); }} catch {{}}"
            )
            say(f"bench ui: SSE -> DOM for {config.sse_seconds:g} s at {config.speed:g}x")
            sse = _sse(ctx, server.url, token, config.sse_seconds)
            say(f"bench ui: first paint, {config.runs} fresh tabs")
            paint = _first_paint(ctx, f"{server.url}/ui/sites/{LIVE}", config.runs)
            say(f"bench ui: {len(big.tasks)}-task Gantt, {config.runs} renders")
            gantt = _gantt(ctx, f"{server.url}/ui/sites/{BIG}", config.runs)
    return {"first_paint": paint, "gantt": gantt, "sse_to_dom": sse}


def summary(results: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """The headline figure of each measurement with its goal."""
    rows = {
        "first_paint": results["first_paint"]["warm"],
        "gantt_300": results["gantt"]["painted"],
        "sse_to_dom": results["sse_to_dom"]["summary"],
    }
    out = {}
    for key, stats in rows.items():
        p95 = float(stats.get("p95", float("inf")))
        out[key] = {**stats, "goal_ms": GOALS_MS[key], "meets_goal": p95 <= GOALS_MS[key]}
    return out


def markdown(report: dict[str, Any]) -> str:
    r = report["results"]
    head = summary(r)
    names = {
        "first_paint": "First paint of the dashboard (warm cache)",
        "gantt_300": f"Gantt, {r['gantt']['bars']} bars on {r['gantt']['lanes']} lanes",
        "sse_to_dom": "Event committed → shown in the page",
    }
    lines = [
        "# UI bench",
        "",
        f"`{report['command']}`",
        "",
        f"Machine: {report['machine'].get('platform')}, {report['machine'].get('cpu_count')} "
        f"CPUs, load {report['machine'].get('load_average')}, sitetwin "
        f"{report['machine'].get('git')}; {report['browser']}.",
        "",
        "| measurement | n | median ms | p95 ms | max ms | goal ms | meets goal (p95) |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, row in head.items():
        lines.append(
            f"| {names[key]} | {row.get('n', 0)} | {row.get('median', '-')} | "
            f"{row.get('p95', '-')} | {row.get('max', '-')} | {row['goal_ms']:g} | "
            f"{'yes' if row['meets_goal'] else 'no'} |"
        )
    fp, g, s = r["first_paint"], r["gantt"], r["sse_to_dom"]
    lines += [
        "",
        f"- First paint: cold cache {fp['cold_dashboard_ms']} ms; the page shell's first "
        f"contentful paint median {fp['shell_fcp'].get('median')} ms.",
        f"- Gantt: {g['html_bytes']} bytes of HTML; request to last byte median "
        f"{g['request_to_response_end'].get('median')} ms (server rendering and transfer).",
        f"- SSE → DOM: {s['shown']} of {s['events']} events in {s['seconds']:g} s; "
        f"task tracker row for task_started: median {s['task_started_row'].get('median')} ms, "
        f"p95 {s['task_started_row'].get('p95')} ms (n={s['task_started_row'].get('n')}).",
        "",
    ]
    return "\n".join(lines)


def write_ui_reports(out: Path, report: dict[str, Any]) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "report.json", out / "report.md", out / "targets.svg"]
    written[0].write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    written[1].write_text(markdown(report), encoding="utf-8")
    written[2].write_text(targets_plot(report["results"]), encoding="utf-8")
    return written


def targets_plot(results: dict[str, Any]) -> str:
    """``targets.svg``: each measurement's p95 against its goal."""
    labels = {"first_paint": "first paint", "gantt_300": "Gantt", "sse_to_dom": "SSE → DOM"}
    figures = [
        Target(labels[key], row.get("p95"), row["goal_ms"], "ms")
        for key, row in summary(results).items()
    ]
    return target_plot("UI bench: p95 against the goals", figures)


def _browser_version() -> str:
    import subprocess

    from sitetwin.bench.uiserve import find_chromium

    path = find_chromium()
    if path is None:
        return "missing"
    done = subprocess.run([path, "--version"], capture_output=True, text=True, check=False)
    return done.stdout.strip() or "unknown"


def ui_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for report.json and report.md.")],
    runs: Annotated[int, typer.Option(min=2, help="Fresh tabs / Gantt renders.")] = 10,
    speed: Annotated[float, typer.Option(min=1, help="Pace of the live site (x).")] = 300.0,
    sse_seconds: Annotated[float, typer.Option(min=5, help="How long to watch events.")] = 30.0,
    tasks: Annotated[int, typer.Option(min=14, help="Tasks of the Gantt site.")] = 300,
    robots: Annotated[int, typer.Option(min=7, help="Robots of the Gantt site.")] = 50,
) -> None:
    """The browser UI in the system Chromium: first paint, a 300-task Gantt, SSE → DOM."""
    from rich.console import Console

    from sitetwin.bench.machine import machine_info

    config = UiBenchConfig(
        runs=runs, speed=speed, sse_seconds=sse_seconds, gantt_tasks=tasks, gantt_robots=robots
    )
    argv = ["sitetwin", "bench", "ui", "--out", str(out_dir)]
    defaults = UiBenchConfig()
    for name, flag in (
        ("runs", "--runs"),
        ("speed", "--speed"),
        ("sse_seconds", "--sse-seconds"),
        ("gantt_tasks", "--tasks"),
        ("gantt_robots", "--robots"),
    ):
        if getattr(config, name) != getattr(defaults, name):
            argv += [flag, f"{getattr(config, name):g}"]
    err = Console(stderr=True, highlight=False)
    machine = machine_info()
    results = run_ui_bench(config, say=lambda line: err.print(line, markup=False))
    report = {
        "command": shlex.join(argv),
        "config": config.model_dump(),
        "machine": machine,
        "browser": _browser_version(),
        "summary": summary(results),
        "results": results,
    }
    written = write_ui_reports(out_dir, report)
    Console(highlight=False).print(json.dumps(report["summary"]), markup=False, soft_wrap=True)
    err.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)
