"""The UI in a real browser against a real server: the simulated fleet at high speed, signed
in with tokens; statuses change live without a reload, a spoken or typed update is
previewed and confirmed into a new plan version, viewers get no operator control, every
view works at 1280x800 and 1024x768 (screenshots in artifacts/ui/), no console errors."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from playwright.sync_api import Locator, Playwright

from sitetwin.api.auth import Role
from sitetwin.bench.uiserve import LiveServer, chromium, two_sprayer_case_study
from sitetwin.domain import paper_case_study
from ui.support import FakeTranscriber, Watched, bim_site, serve, sign_in, site, wait_for

FAST, CALM, BIM = "fast", "calm", "bim"
FAST_SPEED = 720.0
"""Site hours per real hour: the case study's 5.25 h take about 26 s."""
CALM_SPEED = 60.0
VIEWS = ("tasks", "robots", "gantt", "site", "events", "disruptions")
SIZES = ((1280, 800), (1024, 768))
OpenPage = Callable[..., Watched]

RECORDER = """() => {
  window.__marker = Math.random();
  window.__seen = {tasks: {}, robots: {}};
  const scan = () => {
    const books = [["tr[data-task]", "task", "tasks"], ["tr[data-robot]", "robot", "robots"]];
    for (const [sel, key, book] of books) {
      document.querySelectorAll(sel).forEach((tr) => {
        const seq = (window.__seen[book][tr.dataset[key]] ||= []);
        if (seq[seq.length - 1] !== tr.dataset.status) seq.push(tr.dataset.status);
      });
    }
  };
  scan();
  const all = {subtree: true, childList: true, attributes: true};
  new MutationObserver(scan).observe(document.body, all);
  return window.__marker;
}"""


def _loaded(view: Locator) -> Callable[[], bool | None]:
    return lambda: None if view.locator(".loading").count() else True


def _in_order(seq: list[str], wanted: list[str]) -> bool:
    it = iter(seq)
    return all(any(s == w for s in it) for w in wanted)


@pytest.fixture(scope="module")
def served(
    tmp_path_factory: pytest.TempPathFactory,
) -> Iterator[tuple[LiveServer, dict[Role, str]]]:
    db: Path = tmp_path_factory.mktemp("ui") / "ui.db"
    server, tokens = serve(
        db,
        [
            (site(FAST, FAST_SPEED), paper_case_study()),
            (site(CALM, CALM_SPEED), two_sprayer_case_study()),
        ],
    )
    with server:
        yield server, tokens


@pytest.fixture(scope="module")
def bim_served(
    tmp_path_factory: pytest.TempPathFactory,
) -> Iterator[tuple[LiveServer, dict[Role, str]]]:
    pytest.importorskip("ifcopenshell")
    folder = tmp_path_factory.mktemp("ui-bim")
    server, tokens = serve(folder / "ui.db", [bim_site(BIM, CALM_SPEED * 4, folder)])
    with server:
        yield server, tokens


def test_task_and_robot_statuses_change_live_without_a_reload(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    tasks, robots = open_page(), open_page()
    sign_in(tasks, server.url, tokens[Role.OPERATOR], FAST)
    sign_in(robots, server.url, tokens[Role.VIEWER], FAST)
    robots.page.click("#tab-robots")
    marks = [w.page.evaluate(RECORDER) for w in (tasks, robots)]

    def seen(w: Watched, book: str, wanted: list[str]) -> str | None:
        sequences: dict[str, list[str]] = w.page.evaluate(f"window.__seen.{book}")
        return next((k for k, seq in sequences.items() if _in_order(seq, wanted)), None)

    task = wait_for(
        lambda: seen(tasks, "tasks", ["uninitiated", "ongoing", "completed"]),
        60,
        "a task to go uninitiated -> ongoing -> completed",
    )
    robot = wait_for(
        lambda: seen(robots, "robots", ["idle", "working", "idle"]),
        60,
        "a robot to go idle -> working -> idle",
    )
    assert [w.page.evaluate("window.__marker") for w in (tasks, robots)] == marks, "reloaded"
    row = tasks.page.locator(f"#task-{re.escape(task)}")
    assert "completed" in row.inner_text()
    assert robots.page.locator(f"#robot-{re.escape(robot)}").is_visible()
    tasks.shot("live-tasks-fast-site")
    robots.shot("live-robots-fast-site")


def test_a_typed_update_is_previewed_then_confirmed_into_a_new_plan(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
    before = int(page.inner_text("#plan-version").lstrip("v"))
    page.fill("#command-text", "one of the spray robots is down")
    page.click("#command-preview")
    card = page.wait_for_selector("#command-preview-card", timeout=20_000)
    assert card is not None
    text = card.inner_text()
    assert "Sprayer" in text and "2 → 1" in text and "->" not in text, text
    assert page.evaluate("document.activeElement.id") == "command-confirm"
    w.shot("command-preview")
    assert int(page.inner_text("#plan-version").lstrip("v")) == before, "applied too early"

    page.click("#command-confirm")
    applied = page.wait_for_selector("#command-applied", timeout=60_000)
    assert applied is not None
    result = applied.inner_text()
    assert f"Plan v{before + 1} adopted" in result
    assert "makespan" in result and "2 → 1" in result and "->" not in result, result
    w.shot("command-applied")
    wait_for(
        lambda: True if page.inner_text("#plan-version") == f"v{before + 1}" else None,
        20,
        "the summary to show the new version (over SSE)",
    )
    page.click("#command-applied [data-show-tab=gantt]")
    heading = page.wait_for_selector(f'.gantt-heading[data-version="{before + 1}"]', timeout=20_000)
    assert heading is not None
    assert f"What moved from v{before} to v{before + 1}" in page.inner_text("#gantt-body")
    # the version pickers are their own live panel, refreshed on the same event
    wait_for(
        lambda: page.locator("#gantt-version option", has_text=f"v{before + 1}").count() or None,
        20,
        "the version picker to offer the new version",
    )
    w.shot("gantt-after-confirm")


def test_cancel_drops_the_update_and_nothing_changes(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
    before = page.inner_text("#plan-version")
    page.fill("#command-text", "Installing the window frame will take 2 hours.")
    page.press("#command-text", "Enter")
    page.wait_for_selector("#command-preview-card", timeout=20_000)
    assert "Install Window Frame" in page.inner_text("#command-preview-card")
    page.click("#command-cancel")
    page.wait_for_selector("#command-dropped", timeout=20_000)
    assert "nothing was changed" in page.inner_text("#command-dropped")
    assert page.inner_text("#plan-version") == before


def test_a_viewer_sees_no_command_box_and_no_operator_control(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.VIEWER], CALM)
    assert page.locator("#command").count() == 0
    assert page.locator("#command-text").count() == 0
    assert page.locator("#tab-disruptions").count() == 0
    assert page.locator(".role").inner_text() == "viewer"
    html = page.content()
    assert "/interventions" not in html and "/disruptions" not in html
    assert [t.inner_text() for t in page.locator('[role="tab"]').all()] == [
        "Tasks",
        "Robots",
        "Gantt",
        "Site",
        "Events",
    ]
    w.shot("viewer-dashboard")
    page.goto(f"{server.url}/ui/")
    link = page.wait_for_selector(f"#site-list a[href='/ui/sites/{CALM}']")
    assert link is not None and "Signed in as viewer" in page.inner_text("#signin-message")


def test_the_disruptions_panel_marks_a_robot_down_and_repaired(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
    page.click("#tab-disruptions")
    page.wait_for_selector("#disrupt-down-robot")
    page.select_option("#disrupt-down-robot", "R1-2")
    page.click("#disrupt-robot_breakdown button")
    page.wait_for_selector(".disrupt-message", timeout=20_000)
    assert "R1-2 marked down" in page.inner_text(".disrupt-message")
    wait_for(
        lambda: True if "R1-2" in page.inner_text("#disruptions-list") else None,
        30,
        "the breakdown in the list (reported by the fleet)",
    )
    caption = page.inner_text("#disruptions-list caption")
    assert re.fullmatch(r"(1 disruption|([2-9]|\d\d+) disruptions), newest first", caption), caption
    w.shot("disruptions-robot-down")
    page.click("#tab-robots")
    row = page.locator("#robot-R1-2")
    wait_for(lambda: True if row.get_attribute("data-status") in ("offline", "error") else None)
    assert "⚠" in row.inner_text(), "a broken robot is marked by a symbol, not colour alone"
    w.shot("robots-one-down")
    page.click("#tab-disruptions")
    page.wait_for_selector(
        "#disrupt-up-robot option[value='R1-2']", state="attached", timeout=20_000
    )
    page.select_option("#disrupt-up-robot", "R1-2")
    page.click("#disrupt-robot_repaired button")
    page.wait_for_selector(".disrupt-message:has-text('R1-2 marked repaired')", timeout=20_000)


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_every_view_fits_and_is_drawn_at_desktop_and_tablet_size(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage, width: int, height: int
) -> None:
    server, tokens = served
    w = open_page(width, height)
    page = w.page
    page.goto(f"{server.url}/ui/")
    w.shot(f"{width}x{height}-sign-in")
    sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
    for view in VIEWS:
        page.click(f"#tab-{view}")
        body = page.locator(f"#view-{view}")
        wait_for(_loaded(body), 20, f"the {view} view")
        assert body.is_visible()
        overflow = page.evaluate("document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 0, f"{view} is {overflow}px too wide at {width}x{height}"
        w.shot(f"{width}x{height}-{view}")


def test_keyboard_reaches_the_command_box_the_views_and_the_gantt(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
    page.locator("body").focus()
    reached = set()
    for _ in range(25):
        page.keyboard.press("Tab")
        reached.add(page.evaluate("document.activeElement.id || document.activeElement.tagName"))
    assert {"command-text", "speak", "command-preview", "tab-tasks", "signout"} <= reached
    page.focus("#tab-tasks")
    page.keyboard.press("ArrowRight")
    assert page.evaluate("document.activeElement.id") == "tab-robots"
    assert page.locator("#view-robots").is_visible()
    page.keyboard.press("End")
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("ArrowLeft")
    assert page.evaluate("document.activeElement.id") == "tab-gantt"
    page.wait_for_selector("svg.gantt-svg")
    page.focus("svg.gantt-svg")
    page.keyboard.press("ArrowRight")
    detail = page.inner_text("#gantt-detail")
    assert "planned" in detail, detail
    assert page.locator("g.bar.focus").count() >= 1


def test_pointing_at_a_gantt_bar_shows_its_dependencies(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.VIEWER], CALM)
    page.click("#tab-gantt")
    bar = page.wait_for_selector('g.bar.plan[data-task="T7"]')
    assert bar is not None
    bar.hover()
    assert page.locator('g.bar.pred[data-task="T1"]').count() >= 1
    assert page.locator('g.bar.pred[data-task="T6"]').count() >= 1
    assert page.locator('g.bar.succ[data-task="T12"]').count() >= 1
    assert page.locator("#gantt-deps path").count() >= 3
    assert "waits for T1, T6" in page.inner_text("#gantt-detail")
    assert page.locator("g.bar.crit").count() >= 1
    assert page.locator("#gantt-now line").count() == 1
    w.shot("gantt-dependencies-on-hover")
    before = float(page.get_attribute("#gantt-now line", "x1") or 0)
    wait_for(
        lambda: float(page.get_attribute("#gantt-now line", "x1") or 0) > before or None,
        10,
        "the now line to move",
    )


def test_a_wrong_token_is_refused_on_the_sign_in_page(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, _ = served
    w = open_page()
    page = w.page
    page.goto(f"{server.url}/ui/sites/{CALM}")
    page.wait_for_url(re.compile(r"/ui/\?next="))
    page.fill("#token", "stk_not-a-token")
    page.press("#token", "Enter")
    page.wait_for_selector("#signin-message:has-text('unknown')")
    assert "/ui/?next=" in page.url


def test_the_events_log_filters_by_kind_and_text(
    served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage
) -> None:
    server, tokens = served
    w = open_page()
    page = w.page
    sign_in(w, server.url, tokens[Role.VIEWER], CALM)
    page.click("#tab-events")
    page.wait_for_selector("#events-body table")
    page.select_option("#events-group", "plans")
    rows = "[...document.querySelectorAll('#events-body tr[data-group]')]"
    wait_for(
        lambda: page.evaluate(f"{rows}.every(r => r.dataset.group === 'plans') || null"),
        20,
        "only plan events",
    )
    assert "plan v1 adopted" in page.inner_text("#events-body")
    page.select_option("#events-group", "")
    page.fill("#events-q", "T14 started")
    wait_for(lambda: page.evaluate(f"{rows}.length === 1 || null"), 20, "one matching event")
    assert "Construction Site Inspection (T14) started" in page.inner_text("#events-body")


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_the_site_view_draws_the_bim_model_when_the_site_has_one(
    bim_served: tuple[LiveServer, dict[Role, str]], open_page: OpenPage, width: int, height: int
) -> None:
    server, tokens = bim_served
    w = open_page(width, height)
    page = w.page
    sign_in(w, server.url, tokens[Role.VIEWER], BIM)
    page.click("#tab-site")
    page.wait_for_selector("svg.site-svg")
    assert "from the BIM model" in page.inner_text("#site-body")
    assert page.locator("g.element[data-element]").count() == 5
    assert page.locator("#site-body tr", has_text="Wall A").count() == 1
    wait_for(
        lambda: True if page.locator("g.element.el-in_progress").count() else None,
        30,
        "an element in progress",
    )
    assert page.evaluate("document.documentElement.scrollWidth - window.innerWidth") <= 0
    w.shot(f"{width}x{height}-site-bim")


FAKE_MICROPHONE = ("--use-fake-device-for-media-stream", "--use-fake-ui-for-media-stream")


def test_speaking_sends_the_recording_to_the_transcription_endpoint(
    served: tuple[LiveServer, dict[Role, str]],
    playwright: Playwright,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    server, tokens = served
    said = "one of the spray robots is down"
    with (
        FakeTranscriber(said) as fake,
        chromium(playwright, extra_args=FAKE_MICROPHONE, permissions=["microphone"]) as ctx,
    ):
        monkeypatch.setenv("SITETWIN_TRANSCRIBE_URL", fake.url)
        w = Watched(ctx.new_page())
        page = w.page
        sign_in(w, server.url, tokens[Role.OPERATOR], CALM)
        speak = page.locator("#speak")
        assert speak.get_attribute("data-speech") == "server" and speak.is_visible()
        speak.click()
        wait_for(lambda: speak.get_attribute("aria-pressed") == "true" or None, 10, "recording")
        assert "Stop" in speak.inner_text()
        page.wait_for_timeout(1200)
        speak.click()
        wait_for(lambda: page.input_value("#command-text") == said or None, 20, "the transcript")
        [upload] = fake.uploads
        assert b"Content-Type: audio/webm" in upload.body and len(upload.body) > 1000
        page.click("#command-preview")
        page.wait_for_selector("#command-preview-card", timeout=20_000)
        page.click("#command-cancel")
        page.wait_for_selector("#command-dropped", timeout=20_000)
        page.close()
        w.assert_clean()


MARKERS_ON_THEIR_WORK = """() => {
  const box = (n) => n.getBoundingClientRect();
  const out = [];
  document.querySelectorAll("#site-body g.robot[data-status=working][data-task]").forEach((g) => {
    const task = g.dataset.task;
    const mark = box(g.querySelector("circle, polygon"));
    const x = mark.left + mark.width / 2, y = mark.top + mark.height / 2;
    const els = [...document.querySelectorAll("#site-body g.element[data-tasks]")]
      .filter((e) => e.dataset.tasks.split(" ").includes(task));
    const gaps = els.map((e) => {
      const b = box(e.querySelector("polygon"));
      return Math.max(b.left - x, 0, x - b.right) + Math.max(b.top - y, 0, y - b.bottom);
    });
    out.push({robot: g.dataset.robot, task, gap: gaps.length ? Math.min(...gaps) : null});
  });
  return out;
}"""


def test_a_working_robot_is_drawn_on_the_element_it_builds_and_idle_ones_in_view(
    tmp_path: Path, open_page: OpenPage
) -> None:
    """A site of its own, just started: robots are at work and lots on site while it looks
    (the module's BIM site may have finished by the time this test runs)."""
    server, tokens = serve(tmp_path / "ui.db", [bim_site(BIM, CALM_SPEED * 2, tmp_path)])
    w = open_page()
    with server:
        _check_site_frame(server, tokens, w)
        w.page.close()  # before the server goes: its live requests would fail


def _check_site_frame(server: LiveServer, tokens: dict[Role, str], w: Watched) -> None:
    page = w.page
    sign_in(w, server.url, tokens[Role.VIEWER], BIM)
    page.click("#tab-site")
    page.wait_for_selector("svg.site-svg g.robot")

    def on_elements() -> list[dict[str, object]] | None:
        """Working robots whose task builds a drawn element (a storey has no footprint)."""
        found: list[dict[str, object]] = page.evaluate(MARKERS_ON_THEIR_WORK)
        return [r for r in found if r["gap"] is not None] or None

    working = wait_for(on_elements, 60, "a robot working on an element of the BIM model")
    assert [r for r in working if float(str(r["gap"])) > 12] == [], working
    assert page.locator("text.store", has_text="elsewhere").count() == 0
    assert page.locator("g.robot.off-plan").count() == 0, "every robot is in the plan's frame"
    svg = page.locator("svg.site-svg").bounding_box()
    scroller = page.locator(".site-scroll").bounding_box()
    assert svg is not None and scroller is not None
    assert svg["height"] <= scroller["height"], "the whole plan is in view without scrolling"
    assert page.locator(".legend li", has_text="material on site").count() == 1
    lots = wait_for(lambda: page.locator("svg.site-svg g.lot").all() or None, 30, "a lot on site")
    for thing in [*page.locator("svg.site-svg g.robot").all(), *lots]:
        b = thing.bounding_box()
        assert (
            b is not None
            and svg["y"] <= b["y"]
            and b["y"] + b["height"] <= svg["y"] + svg["height"]
        )
    w.shot("site-robots-on-their-elements")
