"""Projects for the natural-language tests: the paper's case study and a masonry site."""

from __future__ import annotations

from sitetwin.changes import AddConflict, RobotDown, SetDeadline, apply
from sitetwin.domain import Project, RobotType, Task, copy_groups, paper_case_study, paper_catalogue
from sitetwin.domain.catalogue import PAPER_CASE_STUDY_COPIES, PAPER_GROUPS


def case_study() -> Project:
    """The paper's case study (T8/T9 copied once: T8.2, T9.2)."""
    return paper_case_study()


def big_fleet() -> Project:
    """The case study with three robots of every type, so removals stay coverable."""
    fleet = dict.fromkeys(paper_catalogue().robot_types, 3)
    return copy_groups(
        paper_catalogue(), PAPER_GROUPS, PAPER_CASE_STUDY_COPIES, fleet, name="Big fleet"
    )


def with_history() -> Project:
    """Big fleet with a robot down and a conflict, so "back" and "again" have something to undo."""
    return apply(
        big_fleet(),
        [
            RobotDown(robot="R3-1"),
            AddConflict(tasks=("T6", "T12")),
            AddConflict(tasks=("T7", "T12")),
        ],
    )


def masonry() -> Project:
    """Another trade, with its own words: nothing in the reader may assume the paper's."""
    return Project(
        name="Masonry block",
        capabilities={
            "bricklaying": "Brick laying head",
            "concrete_printing": "Concrete extrusion nozzle",
            "panel_lifting": "Drywall panel lifting arm",
            "cart": "Material cart",
            "plaster_spray": "Plaster spraying nozzle",
        },
        robot_types={
            "BL": RobotType(
                name="Brick-laying robot", capabilities=["bricklaying"], aliases=["bricklayer bot"]
            ),
            "CP": RobotType(name="Concrete printer", capabilities=["concrete_printing"]),
            "DL": RobotType(name="Drywall lifter", capabilities=["panel_lifting"]),
            "MC": RobotType(name="Material cart", capabilities=["cart"]),
            "PS": RobotType(name="Plastering robot", capabilities=["plaster_spray"]),
        },
        tasks={
            "M1": Task(name="Deliver Bricks", duration_hours=0.5, requires=["cart"]),
            "M2": Task(name="Pour Concrete Slab", duration_hours=3, requires=["concrete_printing"]),
            "M3": Task(
                name="Lay Bricks", duration_hours=4, requires=["bricklaying"], after=["M1", "M2"]
            ),
            "M4": Task(
                name="Install Drywall",
                duration_hours=2,
                requires=["panel_lifting"],
                after=["M3"],
                aliases=["drywall hanging"],
            ),
            "M5": Task(
                name="Plaster Walls",
                description="Spray plaster on the new walls",
                duration_hours=1.5,
                requires=["plaster_spray"],
                after=["M4"],
            ),
            "M6": Task(name="Deliver Drywall Panels", duration_hours=0.5, requires=["cart"]),
        },
        conflicts=[("M2", "M6")],
        fleet={"BL": 2, "CP": 2, "DL": 2, "MC": 2, "PS": 2},
    )


def with_deadline() -> Project:
    """Big fleet where painting must finish by hour 8."""
    return apply(big_fleet(), [SetDeadline(task="T13", hours=8)])


def facade() -> Project:
    """A third trade: roofing and facade work, with a drone and a tile layer."""
    return Project(
        name="Roof and facade",
        capabilities={
            "nail_gun": "Pneumatic nail gun",
            "tile_gripper": "Tile gripper",
            "high_payload": "High payload arm",
            "sealant": "Sealant nozzle",
            "water_jet": "Water jet",
            "camera": "Camera",
            "cart": "Material cart",
        },
        robot_types={
            "NB": RobotType(name="Nailing robot", capabilities=["nail_gun"]),
            "TL": RobotType(name="Tile layer", capabilities=["tile_gripper", "high_payload"]),
            "SR": RobotType(name="Sealing robot", capabilities=["sealant"]),
            "WR": RobotType(name="Facade washer", capabilities=["water_jet"]),
            "DR": RobotType(name="Inspection drone", capabilities=["camera"], aliases=["drone"]),
            "CT": RobotType(name="Cart", capabilities=["cart"]),
        },
        tasks={
            "F1": Task(name="Deliver Roof Tiles", duration_hours=0.5, requires=["cart"]),
            "F2": Task(name="Install Roof Battens", duration_hours=2, requires=["nail_gun"]),
            "F3": Task(
                name="Lay Roof Tiles",
                duration_hours=4,
                requires=["tile_gripper", "high_payload"],
                after=["F1", "F2"],
            ),
            "F4": Task(name="Seal Facade Joints", duration_hours=1.5, requires=["sealant"]),
            "F5": Task(name="Clean Facade", duration_hours=1, requires=["water_jet"], after=["F4"]),
            "F6": Task(name="Scaffold Inspection", duration_hours=0.5, requires=["camera"]),
        },
        fleet={"NB": 2, "TL": 2, "SR": 1, "WR": 1, "DR": 1, "CT": 2},
    )


def fitout() -> Project:
    """A fourth trade, interior fit-out: plumbing, tiling and ceilings, with a pressure test."""
    return Project(
        name="Interior fit-out",
        capabilities={
            "pipe_tool": "Pipe press tool",
            "tile_head": "Tile placing head",
            "lift_platform": "Scissor lift platform",
            "pressure_gauge": "Pressure test gauge",
            "cart": "Material cart",
        },
        robot_types={
            "PF": RobotType(name="Pipe fitter", capabilities=["pipe_tool"]),
            "TR": RobotType(name="Tiling robot", capabilities=["tile_head"]),
            "CL": RobotType(name="Ceiling lifter", capabilities=["lift_platform"]),
            "PT": RobotType(name="Test rig", capabilities=["pressure_gauge"]),
            "CT": RobotType(name="Cart", capabilities=["cart"]),
        },
        tasks={
            "P1": Task(name="Deliver Copper Pipes", duration_hours=0.5, requires=["cart"]),
            "P2": Task(
                name="Install Plumbing", duration_hours=3, requires=["pipe_tool"], after=["P1"]
            ),
            "P3": Task(
                name="Pressure Test Plumbing",
                duration_hours=1,
                requires=["pressure_gauge"],
                after=["P2"],
            ),
            "P4": Task(name="Deliver Floor Tiles", duration_hours=0.5, requires=["cart"]),
            "P5": Task(
                name="Lay Floor Tiles", duration_hours=4, requires=["tile_head"], after=["P3", "P4"]
            ),
            "P6": Task(name="Install Ceiling Panels", duration_hours=2, requires=["lift_platform"]),
        },
        fleet={"PF": 2, "TR": 2, "CL": 1, "PT": 1, "CT": 2},
    )


def fitout_two_floors() -> Project:
    """The fit-out with its tiling done on two floors (P4/P5 copied: P4.2, P5.2)."""
    base = fitout()
    groups = [["P1", "P2", "P3", "P6"], ["P4", "P5"]]
    return copy_groups(base, groups, [1, 2], base.fleet or {}, name="Fit-out, two floors")
