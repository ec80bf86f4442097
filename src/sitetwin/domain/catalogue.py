"""The paper's catalogue (tasks T1-T14, robot types R1-R7) and builders for its scenarios.

Copies of a task group get ids ``T8.2``, ``T8.3``… and keep their dependencies inside the copy.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from sitetwin.domain.models import Project, RobotType, Task

__all__ = [
    "PAPER_CAPABILITIES",
    "PAPER_CASE_STUDY_COPIES",
    "PAPER_CASE_STUDY_FLEET",
    "PAPER_CONFLICT_SET",
    "PAPER_GROUPS",
    "copy_groups",
    "paper_case_study",
    "paper_catalogue",
]

PAPER_CAPABILITIES: dict[str, str] = {
    "cargo": "Cargo container",
    "high_payload": "High-payload",
    "suction_gripper": "Suction-based gripper",
    "precise_gripper": "Precise parallel gripper",
    "normal_gripper": "Normal parallel gripper",
    "sprayer": "Sprayer",
    "camera": "Camera",
    "iaq_sensor": "IAQ sensors",
}

_ROBOTS: dict[str, tuple[str, list[str]]] = {
    "R1": ("Cargo robot", ["cargo"]),
    "R2": ("Heavy precise manipulator", ["high_payload", "precise_gripper", "normal_gripper"]),
    "R3": ("Heavy suction manipulator", ["high_payload", "suction_gripper"]),
    "R4": ("Heavy manipulator", ["high_payload", "normal_gripper"]),
    "R5": ("Precise manipulator", ["precise_gripper"]),
    "R6": ("Sprayer robot", ["sprayer"]),
    "R7": ("Inspection robot", ["camera", "iaq_sensor"]),
}

_HEAVY_NORMAL = ["high_payload", "normal_gripper"]
_TASKS: dict[str, tuple[str, float, list[str], list[str]]] = {
    # id: (description, hours, requires, predecessors) — the paper's Table of tasks.
    "T1": ("Move Electrical Conduit", 0.25, ["cargo"], []),
    "T2": ("Move Window Frame", 0.25, ["cargo"], []),
    "T3": ("Move Window", 0.25, ["cargo"], []),
    "T4": ("Move Duct Structural Materials", 0.25, ["cargo"], []),
    "T5": ("Move Duct", 0.25, ["cargo"], []),
    "T6": ("Drill Wall", 0.5, _HEAVY_NORMAL, []),
    "T7": ("Install Electrical Conduit", 1.0, ["precise_gripper"], ["T1", "T6"]),
    "T8": ("Install Window Frame", 1.0, _HEAVY_NORMAL, ["T2"]),
    "T9": ("Install Window", 0.5, ["high_payload", "suction_gripper"], ["T3", "T8"]),
    "T10": ("Duct Structural Framing", 2.0, _HEAVY_NORMAL, ["T4"]),
    "T11": ("Install HVAC Duct", 2.0, _HEAVY_NORMAL, ["T5", "T10"]),
    "T12": ("Install Wiring", 2.0, ["precise_gripper"], ["T7"]),
    "T13": ("Wall Painting", 1.0, ["sprayer"], ["T12"]),
    "T14": ("Construction Site Inspection", 0.5, ["camera", "iaq_sensor"], []),
}

PAPER_GROUPS: tuple[tuple[str, ...], ...] = (
    ("T1", "T6", "T7", "T12", "T13"),
    ("T2", "T3", "T8", "T9"),
    ("T4", "T5", "T10", "T11"),
    ("T14",),
)
"""Task groups the paper's generator copies as a whole (T14 always once)."""

PAPER_CONFLICT_SET: tuple[str, ...] = ("T6", "T7", "T8", "T9", "T12", "T13")
"""Tasks that share one human worker in the paper's conflict family."""

PAPER_CASE_STUDY_FLEET: dict[str, int] = {"R1": 2, "R2": 2, "R3": 1, "R6": 1, "R7": 1}
PAPER_CASE_STUDY_COPIES: tuple[int, ...] = (1, 2, 1, 1)


def paper_catalogue() -> Project:
    """The paper's 14 tasks and 7 robot types, without a fleet."""
    return Project(
        name="Paper catalogue",
        capabilities=PAPER_CAPABILITIES,
        robot_types={
            rid: RobotType(name=name, capabilities=caps) for rid, (name, caps) in _ROBOTS.items()
        },
        tasks={
            tid: Task(name=desc, duration_hours=hours, requires=req, after=preds)
            for tid, (desc, hours, req, preds) in _TASKS.items()
        },
    )


def copy_groups(
    catalogue: Project,
    groups: Sequence[Sequence[str]],
    copies: Sequence[int],
    fleet: Mapping[str, int],
    name: str,
) -> Project:
    """A project with ``copies[g]`` copies of each task group ``groups[g]`` and the given fleet.

    The first copy keeps the catalogue id; copy k >= 2 is ``{id}.{k}``. Dependencies stay
    inside their copy.
    """
    tasks: dict[str, Task] = {}
    for group, n in zip(groups, copies, strict=True):
        members = set(group)
        for k in range(1, n + 1):

            def cid(tid: str, k: int = k) -> str:
                return tid if k == 1 else f"{tid}.{k}"

            for tid in group:
                base = catalogue.tasks[tid]
                tasks[cid(tid)] = base.model_copy(
                    update={
                        "after": [cid(p) if p in members else p for p in base.after],
                        "template": None if k == 1 else tid,
                    }
                )
    return Project(
        name=name,
        capabilities=catalogue.capabilities,
        robot_types=catalogue.robot_types,
        tasks=tasks,
        fleet=dict(fleet),
    )


def paper_case_study() -> Project:
    """The paper's case study: 2xR1, 2xR2, R3, R6, R7 and 18 tasks; optimum 5.25 h."""
    return copy_groups(
        paper_catalogue(),
        PAPER_GROUPS,
        PAPER_CASE_STUDY_COPIES,
        PAPER_CASE_STUDY_FLEET,
        name="Paper case study",
    )
