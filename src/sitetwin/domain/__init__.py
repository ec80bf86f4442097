"""Project model: immutable, validated data that every other module reads."""

from sitetwin.domain.catalogue import copy_groups, paper_case_study, paper_catalogue
from sitetwin.domain.io import dump_project, load_plan, load_project, parse_project, save_project
from sitetwin.domain.models import Assignment, Plan, Project, Robot, RobotType, Task, robot_id

__all__ = [
    "Assignment",
    "Plan",
    "Project",
    "Robot",
    "RobotType",
    "Task",
    "copy_groups",
    "dump_project",
    "load_plan",
    "load_project",
    "paper_case_study",
    "paper_catalogue",
    "parse_project",
    "robot_id",
    "save_project",
]
