"""The views as pure functions of hand-built public models: what a site manager must be
able to read in them (status words next to every colour, planned next to actual, the
critical path, what moved), and that nothing from the data can inject markup."""

from __future__ import annotations

import re
from datetime import UTC, datetime

from sitetwin.api.schemas.commands import InterventionPublic
from sitetwin.api.schemas.plans import ActualBar, GanttPublic, PlanSummary, PlanVersionPublic
from sitetwin.api.schemas.sites import FleetPublic, SitePublic
from sitetwin.api.schemas.status import (
    ActualPublic,
    BoxPublic,
    ElementPublic,
    MaterialPublic,
    RobotPublic,
    TaskPublic,
)
from sitetwin.changes import RobotCount
from sitetwin.domain.models import Plan
from sitetwin.fleet.adapter import RobotStatus
from sitetwin.plan.gantt import Bar, Lane
from sitetwin.twin.diff import PlanDiff, TaskMove, Window
from sitetwin.twin.events import (
    Event,
    EventData,
    InterventionReceived,
    PlanAdopted,
    Preview,
    RobotStatusChanged,
    TaskStarted,
)
from sitetwin.twin.state import ElementState, ElementStatus
from sitetwin.ui.command_view import render_command_box, render_confirmed, render_preview
from sitetwin.ui.diff_view import makespan_text, move_text, render_diff
from sitetwin.ui.disruptions_view import render_disruption_forms
from sitetwin.ui.events_view import describe_event, event_group, filter_events, render_events
from sitetwin.ui.fmt import clock, duration, signed
from sitetwin.ui.gantt_view import GanttOptions, render_gantt, render_gantt_controls
from sitetwin.ui.html import Markup, el, esc
from sitetwin.ui.pages import Tab, dashboard, page, site_page
from sitetwin.ui.robots_view import render_robot_tracker
from sitetwin.ui.site_plan import bim_elements, render_site_panel, schematic_elements
from sitetwin.ui.summary_view import render_summary
from sitetwin.ui.tasks_view import filter_tasks, render_task_tracker

LABELS = {"T2": "Move Window Frame", "T8": "Install Window Frame", "T9": "Install Window"}


def task(
    tid: str,
    status: str,
    planned: tuple[float, float, tuple[str, ...]] | None = (0.0, 1.0, ("R2-1",)),
    actual: tuple[float, float | None, tuple[str, ...]] | None = None,
    **extra: object,
) -> TaskPublic:
    return TaskPublic.model_validate(
        {
            "id": tid,
            "name": LABELS.get(tid, tid),
            "status": status,
            "planned": (
                {"start_hours": planned[0], "end_hours": planned[1], "robots": planned[2]}
                if planned
                else None
            ),
            "actual": (
                ActualPublic(start_hours=actual[0], end_hours=actual[1], robots=actual[2])
                if actual
                else None
            ),
            "progress": 0.0,
            "duration_hours": 1.0,
            "after": (),
            "release_hours": 0.0,
            "deadline_hours": None,
            "order_id": None,
            "attempts": 0,
            "blocked_by": None,
            "failure": None,
            "material": None,
            **extra,
        }
    )


def robot(rid: str, status: str, task_id: str | None = None, **extra: object) -> RobotPublic:
    values: dict[str, object] = {
        "id": rid,
        "type": rid.split("-")[0],
        "type_name": "Cargo robot",
        "status": status,
        "task": task_id,
        "task_description": LABELS.get(task_id or "", ""),
        "battery": 0.8,
        "x": 10.0,
        "y": 5.0,
        "paused": False,
        "down": False,
        "in_fleet": True,
        "last_report_hours": 1.0,
    }
    values.update(extra)
    return RobotPublic.model_validate(values)


def event(revision: int, data: EventData, at: float = 0.5) -> Event:
    return Event(site="s", revision=revision, at_hours=at, wall_time=datetime.now(UTC), data=data)


# -- building blocks ----------------------------------------------------------------------------


def test_text_is_escaped_and_markup_is_not() -> None:
    assert esc('<b>&"') == "&lt;b&gt;&amp;&quot;"
    assert esc(Markup("<b>")) == "<b>"
    assert el("td", "<script>", class_="x", hidden=True, title=None) == (
        '<td class="x" hidden>&lt;script&gt;</td>'
    )
    html = render_task_tracker([task("T1", "ongoing", name="<img src=x onerror=alert(1)>")])
    assert "<img" not in html and "&lt;img" in html


def test_times_are_site_clock_and_durations_in_words() -> None:
    assert clock(1.25) == "1:15" and clock(0) == "0:00" and clock(None) == "\u2013"
    assert duration(1.5) == "1 h 30 min" and duration(0.25) == "15 min" and duration(2) == "2 h"
    assert signed(1.0) == "+1 h" and signed(-0.25) == "\u221215 min" and signed(0) == "±0"


# -- task status tracker ------------------------------------------------------------------------


def test_the_task_tracker_counts_every_status_and_says_each_in_words() -> None:
    tasks = [
        task("T1", "completed", actual=(0.0, 0.3, ("R1-1",))),
        task("T2", "ongoing", actual=(0.2, None, ("R1-2",))),
        task("T3", "uninitiated"),
        task("T4", "blocked", blocked_by="material M-T4 on order"),
        task("T5", "failed", failure="robot R1-1 broke down"),
    ]
    html = render_task_tracker(tasks)
    for status, n in (("uninitiated", 1), ("ongoing", 1), ("completed", 1), ("blocked", 1)):
        assert re.search(rf'class="n">{n}</span> {status}', html), status
    assert 'class="n">1</span> failed' in html
    for t in tasks:  # the status is a word in every row, never a colour alone
        row = re.search(rf'<tr id="task-{t.id}".*?</tr>', html)
        assert row is not None and f"</span> {t.status}</span>" in row.group(0)
    assert "material M-T4 on order" in html and "robot R1-1 broke down" in html
    assert "0:12 \u2013 <time>running</time>" in html.replace("<time>0:12</time>", "0:12")


def test_the_task_tracker_shows_planned_next_to_actual_and_lateness() -> None:
    late = task("T8", "completed", planned=(0.25, 1.25, ("R2-2",)), actual=(1.25, 2.5, ("R2-1",)))
    html = render_task_tracker([late])
    assert "<time>0:15</time> \u2013 <time>1:15</time>" in html
    assert "<time>1:15</time> \u2013 <time>2:30</time>" in html
    assert "late +1 h" in html
    assert "R2-1" in html and "planned R2-2" in html


def test_the_task_filter_is_by_status_and_by_every_word_of_the_search() -> None:
    tasks = [task("T8", "ongoing"), task("T9", "uninitiated"), task("T2", "ongoing")]
    assert [t.id for t in filter_tasks(tasks, "ongoing")] == ["T8", "T2"]
    assert [t.id for t in filter_tasks(tasks, "", "window install")] == ["T8", "T9"]
    assert [t.id for t in filter_tasks(tasks, "", "r2-1 frame")] == ["T8", "T2"]
    html = render_task_tracker(tasks, status="ongoing", q="frame")
    assert "2 of 3 tasks" in html and 'aria-pressed="true"' in html
    assert "No task matches" in render_task_tracker(tasks, q="nothing like it")


# -- robot status tracker -----------------------------------------------------------------------


def test_offline_and_error_robots_stand_out_by_a_mark_and_a_word() -> None:
    robots = [
        robot("R1-1", "working", "T2"),
        robot("R1-2", "idle"),
        robot("R2-1", "offline", down=True),
        robot("R2-2", "error", battery=0.1),
    ]
    html = render_robot_tracker(robots, now_hours=1.5)
    assert "<strong>T2</strong> \u2013 Move Window Frame" in html
    row = re.search(r'<tr id="robot-R1-2".*?</tr>', html)
    assert row is not None and ">idle</span>" in row.group(0)
    for rid, word in (("R2-1", "offline"), ("R2-2", "error")):
        row = re.search(rf'<tr id="robot-{rid}"[^>]*class="alert".*?</tr>', html)
        assert row is not None, rid
        assert "⚠" in row.group(0) and f"</span> {word}</span>" in row.group(0)
    assert "out of service" in html and " low" in html
    assert "<time>1:00</time>" in html and "30 min ago" in html


# -- Gantt ----------------------------------------------------------------------------------------


def gantt(now: float = 0.5) -> GanttPublic:
    return GanttPublic(
        version=2,
        now_hours=now,
        makespan_hours=1.75,
        lanes=[
            Lane(
                robot="R1-1",
                robot_type="R1",
                bars=(Bar(task="T2", label="Move Window Frame", start=0, end=0.25),),
            ),
            Lane(
                robot="R2-1",
                robot_type="R2",
                down=True,
                bars=(Bar(task="T8", label="Install Window Frame", start=0.25, end=1.25),),
            ),
            Lane(
                robot="R3-1",
                robot_type="R3",
                bars=(Bar(task="T9", label="Install Window", start=1.25, end=1.75),),
            ),
        ],
        actual=[
            ActualBar(robot="R1-1", task="T2", start=0.0, end=0.3),
            ActualBar(robot="R2-1", task="T8", start=0.3, end=None),
        ],
        critical_path=["T2", "T8", "T9"],
        after={"T8": ["T2"], "T9": ["T8"]},
    )


def options(**kw: object) -> GanttOptions:
    values: dict[str, object] = {
        "labels": LABELS,
        "templates": {t: t for t in LABELS},
        "type_names": {"R1": "Cargo robot", "R2": "Heavy precise manipulator"},
        "speed": 60.0,
    }
    values.update(kw)
    return GanttOptions(**values)  # type: ignore[arg-type]


def test_the_gantt_has_a_lane_per_robot_planned_above_actual_and_the_critical_path() -> None:
    svg = render_gantt(gantt(), options())
    assert svg.count('<g class="lane') == 3
    assert "R2-1 (down)" in svg and 'class="lane down' in svg
    assert len(re.findall(r'class="bar plan', svg)) == 3
    assert len(re.findall(r'class="bar actual', svg)) == 2
    assert 'class="bar actual running"' in svg
    assert len(re.findall(r'class="bar plan c\d+ crit"', svg)) == 3
    assert "◆ T8" in svg and "on the critical path" in svg
    assert 'data-task="T9" data-after="T8"' in svg and "waits for T8" in svg
    assert 'id="gantt-now"' in svg and "now 0:30" in svg
    assert 'data-speed="60"' in svg and 'data-live="1"' in svg
    assert "Heavy precise manipulator" in svg


def test_the_now_line_sits_at_the_site_clock_and_a_running_bar_reaches_it() -> None:
    svg = render_gantt(gantt(now=1.0), options())
    now = re.search(r'<g class="now" id="gantt-now"><line x1="([\d.]+)"', svg)
    running = re.search(
        r'class="bar actual running".*?<rect x="([\d.]+)" y="[\d.]+" width="([\d.]+)"',
        svg,
        re.S,
    )
    assert now is not None and running is not None
    assert abs(float(running.group(1)) + float(running.group(2)) - float(now.group(1))) < 0.2


def test_the_gantt_marks_where_moved_tasks_were_in_the_compared_version() -> None:
    diff = PlanDiff(
        moved=(
            TaskMove(
                task="T9",
                before=Window(start_hours=1.0, end_hours=1.5, robots=("R3-1",)),
                after=Window(start_hours=1.25, end_hours=1.75, robots=("R3-1",)),
            ),
        ),
        makespan_before_hours=1.5,
        makespan_after_hours=1.75,
    )
    svg = render_gantt(gantt(), options(compare=diff, compare_version=1))
    assert svg.count('class="ghost"') == 1 and "T9 in v1: 1:00\u20131:30" in svg
    assert 'class="bar plan c2 crit moved"' in svg


def test_the_version_pickers_follow_the_latest_plan_unless_one_is_chosen() -> None:
    versions = [
        PlanSummary(
            version=v,
            reason=r,
            at_hours=None,
            adopted_hours=h,
            makespan_hours=m,
            moved=0,
            status="optimal",
            objective=None,
        )
        for v, r, h, m in ((1, "initial plan", 0.0, 5.25), (2, "robot R2-1 is down", 1.0, 5.75))
    ]
    html = render_gantt_controls(versions, selected=None, against=None, panel_url="/u")
    assert '<option value="" selected>latest (v2)</option>' in html
    assert "v2 · 1:00 · robot R2-1 is down · 5 h 45 min" in html
    assert '<option value="1">v1</option>' in html and '<option value="2">v2</option>' not in html
    chosen = render_gantt_controls(versions, selected=1, against=0, panel_url="/u")
    assert '<option value="1" selected>' in chosen and '<option value="0" selected>' in chosen


# -- diffs ---------------------------------------------------------------------------------------


def test_a_moved_task_reads_as_a_sentence() -> None:
    moved = TaskMove(
        task="T8",
        before=Window(start_hours=0.25, end_hours=1.25, robots=("R2-2",)),
        after=Window(start_hours=1.25, end_hours=3.25, robots=("R2-1",)),
    )
    assert move_text(moved, LABELS) == (
        "Install Window Frame (T8): start 0:15 → 1:15 (+1 h); duration 1 h → 2 h; team R2-2 → R2-1"
    )
    new = TaskMove(
        task="T9", before=None, after=Window(start_hours=1, end_hours=2, robots=("R3-1",))
    )
    assert move_text(new, LABELS) == "Install Window (T9): new, 1:00\u20132:00 with R3-1"
    gone = TaskMove(task="T2", before=Window(start_hours=0, end_hours=1, robots=()), after=None)
    assert move_text(gone, LABELS) == "Move Window Frame (T2): no longer in the plan"
    diff = PlanDiff(moved=(moved, new), makespan_before_hours=5.25, makespan_after_hours=5.75)
    assert makespan_text(diff) == "makespan 5 h 15 min → 5 h 45 min (+30 min)"
    html = render_diff(diff, LABELS, limit=1)
    assert "2 tasks moved" in html and "… and 1 more" in html


# -- command box ----------------------------------------------------------------------------------


def intervention(preview: Preview, status: str = "pending") -> InterventionPublic:
    return InterventionPublic(
        id="abc123",
        text="one of the spray robots is down",
        status=status,
        preview=preview,
        received_revision=10,
        decided_revision=None,
        reason="",
        applied=False,
    )


def test_the_preview_lists_the_changes_and_confirms_only_what_can_apply() -> None:
    ok = intervention(
        Preview(
            backend="rules",
            changes=(RobotCount(robot_type="R6", delta=-1),),
            descriptions=("R6 Sprayer robots: 2 -> 1",),
        )
    )
    html = render_preview(ok, "/ui/sites/s")
    assert "R6 Sprayer robots: 2 → 1" in html and "(read by rules)" in html
    assert 'hx-post="/ui/sites/s/interventions/abc123/confirm"' in html
    assert 'id="command-confirm"' in html
    assert not re.search(r'id="command-confirm"[^>]* disabled', html)
    asks = intervention(Preview(backend="rules", questions=("Which robot is meant?",)))
    html = render_preview(asks, "/ui/sites/s")
    assert "Which robot is meant?" in html and "No change could be read" in html
    assert re.search(r'id="command-confirm"[^>]* disabled', html)
    broken = intervention(
        Preview(changes=(RobotCount(robot_type="R6", delta=-5),), error="fleet below 0")
    )
    assert re.search(r'id="command-confirm"[^>]* disabled', render_preview(broken, "/u"))
    assert "Cannot apply: fleet below 0" in render_preview(broken, "/u")


def test_a_confirmed_update_shows_the_new_plan_and_what_moved() -> None:
    i = intervention(Preview(descriptions=("R6 Sprayer robots: 2 -> 1",)), "confirmed")
    plan = PlanVersionPublic(
        version=3,
        reason="text change",
        at_hours=1.0,
        adopted_hours=1.0,
        makespan_hours=5.75,
        moved=1,
        status="optimal",
        objective=None,
        revision=40,
        tasks=[],
        diff=PlanDiff(makespan_before_hours=5.25, makespan_after_hours=5.75),
    )
    html = render_confirmed(i, plan, LABELS)
    assert "Plan v3 adopted at 1:00 (text change)." in html
    assert "makespan 5 h 15 min → 5 h 45 min (+30 min)" in html
    assert 'data-show-tab="gantt"' in html


def test_the_command_box_offers_typing_and_speech() -> None:
    html = render_command_box("/ui/sites/s", "browser")
    assert 'hx-post="/ui/sites/s/interventions"' in html
    assert 'data-speech="browser"' in html and "Speak" in html
    assert '<label for="command-text"' in html


# -- site view -----------------------------------------------------------------------------------


def test_the_schematic_site_plan_colours_elements_and_says_their_state() -> None:
    elements = {
        "T7": ElementState(task="T7", status=ElementStatus.AS_BUILT),
        "T8": ElementState(task="T8", status=ElementStatus.IN_PROGRESS),
        "T9": ElementState(task="T9"),
    }
    plan = schematic_elements(elements, LABELS, lambda t: (10.0 + int(t[1:]), 5.0))
    materials = [
        MaterialPublic(
            id="M-T2",
            name="Window Frame",
            status="carried",
            delivered_by="T2",
            installed_by=("T8",),
            location=None,
            robots=("R1-1",),
            eta_hours=None,
            updated_hours=0.2,
        ),
        MaterialPublic(
            id="M-T3",
            name="Window",
            status="delivered",
            delivered_by="T3",
            installed_by=("T9",),
            location="dropped at (18, 19)",
            robots=(),
            eta_hours=None,
            updated_hours=0.3,
        ),
    ]
    robots = [robot("R1-1", "working", "T8"), robot("R2-1", "error", x=None, y=None)]
    html = render_site_panel(plan, robots, materials, source="schematic")
    assert 'class="element el-as_built"' in html and 'class="element el-in_progress"' in html
    assert "Install Window (task): unbuilt" in html
    assert "carrying Window Frame" in html and 'class="robot-link"' in html
    assert 'data-material="M-T3"' in html and "No position reported yet: R2-1" in html
    assert "schematic (no BIM model)" in html


def test_bim_footprints_are_drawn_in_plan_view() -> None:
    element = ElementPublic(
        global_id="1JtNFyDuzS7vgxU3bJX9al",
        ifc_class="IfcWall",
        name="Wall A",
        bbox=BoxPublic(xmin=0, ymin=0, zmin=0, xmax=6, ymax=0.2, zmax=3),
        footprint=[],
        tasks=("T6", "T13"),
        state="in_progress",
    )
    [drawn] = bim_elements([element])
    assert drawn.polygon == ((0, 0), (6, 0), (6, 0.2), (0, 0.2))
    away = robot("R1-1", "working", "T6", x=40.0, y=20.0)
    near = robot("R1-2", "idle", x=3.0, y=0.1)
    html = render_site_panel([drawn], [away, near], [], source="bim")
    assert "Wall A (IfcWall): in progress · tasks T6, T13" in html
    assert "from the BIM model" in html
    assert "elsewhere on site:" in html
    assert "R1-1 (Cargo robot): working on T6 at (40, 20) m, outside this plan" in html
    assert "R1-2 (Cargo robot): idle at (3, 0.1) m;" not in html
    assert "R1-2 (Cargo robot): idle at (3, 0.1) m<" in html
    assert 'class="robot-link"' in html, "the robot away still points to its element"


# -- events, disruptions, summary, pages -----------------------------------------------------------


def test_every_event_reads_as_a_line_and_belongs_to_a_filter_group() -> None:
    events = [
        event(1, TaskStarted(task="T8", order_id="o1", robots=("R2-1",))),
        event(2, RobotStatusChanged(robot="R2-1", status=RobotStatus.WORKING, task="T8")),
        event(
            3,
            PlanAdopted(
                version=2,
                reason="robot R2-1 is down",
                plan=Plan(tasks=[]),
                diff=PlanDiff(makespan_after_hours=5.75),
            ),
        ),
        event(4, InterventionReceived(intervention="i", text="hi", preview=Preview())),
    ]
    assert describe_event(events[0].data, LABELS) == "Install Window Frame (T8) started by R2-1"
    assert describe_event(events[1].data, LABELS) == "R2-1 working on T8, battery 100 %"
    assert describe_event(events[2].data, LABELS).startswith("plan v2 adopted (robot R2-1")
    assert [event_group(e.data) for e in events] == ["tasks", "robots", "plans", "interventions"]
    assert [e.revision for e, _ in filter_events(events, LABELS, "tasks")] == [1]
    assert [e.revision for e, _ in filter_events(events, LABELS, "", "r2-1")] == [3, 2, 1]
    html = render_events(events, LABELS)
    assert html.index('data-revision="4"') < html.index('data-revision="1"'), "newest first"


def test_the_disruption_forms_offer_only_robots_that_can_go_down_or_come_back() -> None:
    robots = [robot("R1-1", "working"), robot("R2-1", "offline")]
    html = render_disruption_forms("/ui/sites/s", robots, [task("T8", "ongoing")], [], now_hours=1)
    down = html.split('id="disrupt-down-robot"')[1].split("</select>")[0]
    up = html.split('id="disrupt-up-robot"')[1].split("</select>")[0]
    assert "R1-1" in down and "R2-1" not in down
    assert "R2-1" in up and "R1-1" not in up
    assert 'value="2:00"' in html and "now 1:00" in html


def site(**kw: object) -> SitePublic:
    values: dict[str, object] = {
        "id": "s",
        "name": "Case",
        "revision": 5,
        "clock_hours": 1.5,
        "complete": False,
        "running": True,
        "error": None,
        "fleet": FleetPublic(kind="sim", speed=60.0),
        "has_bim": False,
        "plan_version": 2,
        "planned_makespan_hours": 5.25,
        "plan_makespan_hours": 5.75,
        "actual_makespan_hours": None,
        "tasks": {"completed": 3, "ongoing": 2, "uninitiated": 9},
        "robots": {"idle": 3},
        "pending_interventions": 1,
        "replans_failed": 0,
        "last_replan_failure": None,
        "duplicates_ignored": 0,
        "reports_rejected": 0,
    }
    values.update(kw)
    return SitePublic.model_validate(values)


def test_the_summary_says_the_clock_the_plan_and_what_needs_attention() -> None:
    html = render_summary(site())
    assert ">1:30<" in html and "simulated at 60\u00d7" in html
    assert ">v2<" in html and "5 h 45 min" in html and "+30 min on v1" in html
    assert "3/14" in html and "1 update awaiting confirmation" in html
    failed = render_summary(site(replans_failed=1, last_replan_failure="no plan"))
    assert "replan failed: no plan" in failed
    done = render_summary(site(complete=True, actual_makespan_hours=5.5))
    assert "complete at 5:30" in done


def test_pages_carry_no_inline_script_and_viewers_get_no_command_box() -> None:
    shell = site_page("s", ["task_started"])
    assert not re.search(r"<script(?![^>]*\bsrc=)", shell), "inline scripts break the CSP"
    assert " on" not in re.sub(r'"[^"]*"', "", shell).replace(" one", ""), "no on* handlers"
    assert 'data-event-types="task_started"' in shell
    shown = page("t", Markup("<p>x</p>"))
    assert shown.startswith("<!doctype html>") and "&quot;allowEval&quot;: false" in shown
    tabs = [Tab("tasks", "Tasks", "*", Markup("<p>tasks</p>"))]
    common = {
        "ui": "/ui/sites/s",
        "site_id": "s",
        "site_name": "Case",
        "revision": 3,
        "who": "ann",
        "summary": Markup(""),
        "tabs": tabs,
    }
    viewer = dashboard(role="viewer", command=None, **common)  # type: ignore[arg-type]
    assert 'id="command"' not in viewer and 'data-role="viewer"' in viewer
    operator = dashboard(
        role="operator",
        command=render_command_box("/ui/sites/s", "browser"),
        **common,  # type: ignore[arg-type]
    )
    assert 'id="command"' in operator and 'data-revision="3"' in operator
