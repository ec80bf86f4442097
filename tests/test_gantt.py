"""Gantt views: lane data, the terminal chart, the SVG and the critical path."""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET

from hypothesis import given, settings
from hypothesis import strategies as st

from sitetwin.domain import Assignment, Plan, Project, RobotType, Task, paper_case_study
from sitetwin.plan import Bar, Lane, check, critical_path, lanes, svg_gantt, text_gantt

SVG = "{http://www.w3.org/2000/svg}"


def a(tid: str, start: float, end: float, *robots: str) -> Assignment:
    return Assignment(id=tid, start_hours=start, end_hours=end, robots=list(robots))


def tiny(**update: object) -> Project:
    """Two X robots (X-2 down) and three tasks: a then b on X-1, c on X-2."""
    data: dict[str, object] = {
        "name": "tiny",
        "robot_types": {"X": RobotType(capabilities=["dig"])},
        "tasks": {
            "a": Task(name="Dig", duration_hours=1.0, requires=["dig"]),
            "b": Task(name="Pour", duration_hours=2.0, requires=["dig"], after=["a"]),
            "c": Task(name="Check", duration_hours=1.0, requires=["dig"]),
        },
        "fleet": {"X": 2},
        "robots_down": ["X-2"],
    }
    data.update(update)
    return Project.model_validate(data)


TINY_PLAN = Plan(tasks=[a("a", 0, 1, "X-1"), a("b", 1, 3, "X-1"), a("c", 0, 1, "X-2")])

PAPER = paper_case_study()
# A valid plan of the paper case study, laid out by hand (makespan 7.5 h).
PAPER_PLAN = Plan(
    tasks=[
        a("T1", 0.0, 0.25, "R1-1"),
        a("T6", 0.0, 0.5, "R2-1"),
        a("T7", 0.5, 1.5, "R2-2"),
        a("T12", 1.5, 3.5, "R2-1"),
        a("T13", 3.5, 4.5, "R6-1"),
        a("T2", 0.0, 0.25, "R1-2"),
        a("T3", 0.25, 0.5, "R1-1"),
        a("T8", 1.5, 2.5, "R2-2"),
        a("T9", 2.5, 3.0, "R3-1"),
        a("T2.2", 0.25, 0.5, "R1-2"),
        a("T3.2", 0.5, 0.75, "R1-1"),
        a("T8.2", 2.5, 3.5, "R2-2"),
        a("T9.2", 3.5, 4.0, "R3-1"),
        a("T4", 0.5, 0.75, "R1-2"),
        a("T5", 0.75, 1.0, "R1-1"),
        a("T10", 3.5, 5.5, "R2-1"),
        a("T11", 5.5, 7.5, "R2-2"),
        a("T14", 0.0, 0.5, "R7-1"),
    ]
)


def test_paper_plan_of_these_tests_is_valid() -> None:
    assert check(PAPER, PAPER_PLAN) == []


# --- lanes --------------------------------------------------------------------------------------


def test_one_lane_per_robot_in_fleet_order() -> None:
    result = lanes(PAPER, PAPER_PLAN)
    assert [lane.robot for lane in result] == [r.id for r in PAPER.robots]
    assert [lane.robot_type for lane in result] == [r.type for r in PAPER.robots]
    assert sum(len(lane.bars) for lane in result) == sum(len(x.robots) for x in PAPER_PLAN.tasks)


def test_lane_bars_are_sorted_and_labelled() -> None:
    result = lanes(tiny(), TINY_PLAN)
    assert result == [
        Lane(
            robot="X-1",
            robot_type="X",
            bars=(
                Bar(task="a", label="Dig", start=0, end=1),
                Bar(task="b", label="Pour", start=1, end=3),
            ),
        ),
        Lane(
            robot="X-2",
            robot_type="X",
            down=True,
            bars=(Bar(task="c", label="Check", start=0, end=1),),
        ),
    ]


def test_idle_robot_gets_an_empty_lane_and_strangers_none() -> None:
    plan = Plan(tasks=[a("a", 0, 1, "X-1", "Z-1"), a("zz", 1, 2, "X-1")])
    result = lanes(tiny(robots_down=[]), plan)
    assert [(lane.robot, [b.task for b in lane.bars]) for lane in result] == [
        ("X-1", ["a", "zz"]),
        ("X-2", []),
    ]
    assert result[0].bars[1].label == "zz"  # unknown task: labelled by id
    assert not result[1].down


def test_lanes_serialise_for_the_ui() -> None:
    data = lanes(tiny(), TINY_PLAN)[1].model_dump(mode="json")
    assert data == {
        "robot": "X-2",
        "robot_type": "X",
        "down": True,
        "bars": [{"task": "c", "label": "Check", "start": 0.0, "end": 1.0}],
    }


# --- text ---------------------------------------------------------------------------------------


def test_text_gantt_golden() -> None:
    assert text_gantt(tiny(), TINY_PLAN, width=40) == (
        "tiny: makespan 3 h, 3 tasks\n"
        "X-1        |####a####========b=========|\n"
        "X-2 (down) |####c####                  |\n"
        "           +--------+--------+--------+ h\n"
        "           0        1        2        3\n"
    )


def test_text_gantt_paper_rows_ids_and_axis() -> None:
    text = text_gantt(PAPER, PAPER_PLAN)
    assert text == text_gantt(PAPER, PAPER_PLAN)  # deterministic
    lines = text.splitlines()
    assert lines[0] == "Paper case study: makespan 7.5 h, 18 tasks"
    rows = lines[1 : 1 + len(PAPER.robots)]
    assert [row.split(" |")[0].strip() for row in rows] == [r.id for r in PAPER.robots]
    assert all(len(row) == 72 for row in rows)
    for tid in ("T6", "T7", "T8", "T10", "T11", "T12", "T13"):
        assert tid in text
    assert lines[-2].endswith(" h")
    assert lines[-1].split() == [str(h) for h in range(8)]


@settings(max_examples=40, deadline=None)
@given(width=st.integers(min_value=1, max_value=200))
def test_text_gantt_respects_width(width: int) -> None:
    lines = text_gantt(PAPER, PAPER_PLAN, width=width).splitlines()
    rows = lines[1 : 1 + len(PAPER.robots)]
    assert len({len(row) for row in rows}) == 1
    assert len(rows[0]) == max(width, len("R1-1") + 3 + 10)
    assert all(len(line) <= len(rows[0]) + 2 for line in lines[1:])  # axis adds " h"


def test_text_gantt_of_an_empty_plan() -> None:
    text = text_gantt(tiny(), Plan(tasks=[]), width=30)
    assert "makespan 0 h, 0 tasks" in text
    assert "#" not in text
    assert text.splitlines()[-1].split()[0] == "0"


# --- svg ----------------------------------------------------------------------------------------


def bars(svg: str) -> list[ET.Element]:
    root = ET.fromstring(svg)
    return [el for el in root.iter(f"{SVG}rect") if el.get("class") == "bar"]


def test_svg_is_well_formed_with_one_bar_per_task_and_robot() -> None:
    svg = svg_gantt(PAPER, PAPER_PLAN)
    root = ET.fromstring(svg)
    assert root.tag == f"{SVG}svg"
    assert len(bars(svg)) == sum(len(x.robots) for x in PAPER_PLAN.tasks)
    groups = [g for g in root.iter(f"{SVG}g") if g.get("class") == "task"]
    assert len(groups) == len(bars(svg))
    for g in groups:
        tid = g.get("data-task")
        assert tid in PAPER.tasks
        title = g.find(f"{SVG}title")
        assert title is not None
        assert title.text is not None
        assert title.text.startswith(f"{tid} {PAPER.tasks[tid].name}\n")
        assert "robots: R" in title.text
    assert "href" not in svg  # standalone: no external assets


def test_svg_gridlines_axis_and_labels() -> None:
    root = ET.fromstring(svg_gantt(PAPER, PAPER_PLAN))
    ticks = [t.text for t in root.iter(f"{SVG}text") if t.get("class") == "tick"]
    assert ticks == [str(h) for h in range(8)]
    grid = [el for el in root.iter(f"{SVG}line") if el.get("class") == "grid"]
    assert len(grid) == len(ticks)
    robots = [t.text for t in root.iter(f"{SVG}text") if t.get("class") == "robot"]
    assert robots == [r.id for r in PAPER.robots]
    labels = {t.text for t in root.iter(f"{SVG}text") if t.get("class") is None}
    assert {"T7", "T10", "T11", "T12"} <= labels


def test_svg_escapes_names_and_multi_robot_tasks() -> None:
    project = tiny(
        name='Site <A> & "B"',
        tasks={"a": Task(name="Pipes & <valves>", duration_hours=1, requires=["dig"])},
    )
    plan = Plan(tasks=[a("a", 0, 1, "X-1", "X-2")])
    svg = svg_gantt(project, plan)
    root = ET.fromstring(svg)
    assert len(bars(svg)) == 2
    titles = [t.text or "" for t in root.iter(f"{SVG}title")]
    assert titles[0] == 'Site <A> & "B": makespan 1 h'
    assert titles[1:] == ["a Pipes & <valves>\n0-1 h\nrobots: X-1, X-2"] * 2
    robots = [t.text for t in root.iter(f"{SVG}text") if t.get("class") == "robot"]
    assert robots == ["X-1", "X-2 (down)"]


def test_svg_of_an_empty_plan() -> None:
    svg = svg_gantt(tiny(), Plan(tasks=[]))
    assert bars(svg) == []
    ET.fromstring(svg)


# --- critical path -----------------------------------------------------------------------------


def test_critical_path_of_the_paper_plan() -> None:
    """T6 -> T7 (precedence) -> T12 (precedence) -> T10 (robot R2-1) -> T11 (precedence)."""
    path = critical_path(PAPER, PAPER_PLAN)
    assert path[-1] == "T11"
    assert path == ["T6", "T7", "T12", "T10", "T11"]
    by_id = PAPER_PLAN.by_id
    for before, after in itertools.pairwise(path):
        assert by_id[before].end_hours == by_id[after].start_hours
    assert by_id[path[0]].start_hours == 0


def test_critical_path_follows_precedence_then_robot() -> None:
    assert critical_path(tiny(), TINY_PLAN) == ["a", "b"]
    plan = Plan(tasks=[a("a", 0, 1, "X-1"), a("c", 1, 2, "X-1"), a("b", 2, 4, "X-1")])
    assert critical_path(tiny(), plan) == ["a", "c", "b"]  # a->b is not tight, c->b is


def test_critical_path_stops_at_a_release() -> None:
    project = tiny(
        tasks={
            "a": Task(duration_hours=1.0, requires=["dig"]),
            "late": Task(duration_hours=1.0, requires=["dig"], release_hours=5.0),
        }
    )
    plan = Plan(tasks=[a("a", 0, 1, "X-1"), a("late", 5, 6, "X-1")])
    assert critical_path(project, plan) == ["late"]


def test_critical_path_prefers_grounded_chains() -> None:
    """An unexplained gap (x starts at 2 for no reason) loses to a chain from time 0."""
    project = tiny(
        tasks={t: Task(duration_hours=1.0, requires=["dig"]) for t in ("x", "y", "z")},
        robots_down=[],
    )
    plan = Plan(tasks=[a("x", 2, 3, "X-1"), a("z", 0, 3, "X-2"), a("y", 3, 4, "X-1", "X-2")])
    assert critical_path(project, plan) == ["z", "y"]


def test_critical_path_through_a_conflict() -> None:
    project = tiny(
        tasks={t: Task(duration_hours=1.0, requires=["dig"]) for t in ("p", "q")},
        conflicts=[("p", "q")],
        robots_down=[],
    )
    plan = Plan(tasks=[a("p", 0, 1, "X-1"), a("q", 1, 2, "X-2")])
    assert critical_path(project, plan) == ["p", "q"]


def test_critical_path_of_an_empty_plan() -> None:
    assert critical_path(tiny(), Plan(tasks=[])) == []


@settings(max_examples=50, deadline=None)
@given(quarters=st.lists(st.integers(min_value=1, max_value=12), min_size=1, max_size=12))
def test_back_to_back_tasks_on_one_robot_are_all_critical(quarters: list[int]) -> None:
    ids = [f"k{i}" for i in range(len(quarters))]
    project = tiny(
        tasks={
            t: Task(duration_hours=q / 4, requires=["dig"])
            for t, q in zip(ids, quarters, strict=True)
        },
        robots_down=[],
    )
    entries, t = [], 0.0
    for tid, q in zip(ids, quarters, strict=True):
        entries.append(a(tid, t, t + q / 4, "X-1"))
        t += q / 4
    plan = Plan(tasks=entries[::-1])
    assert check(project, plan) == []
    assert critical_path(project, plan) == ids
