"""Multi-skill project scheduling (MSPSP library ``.dzn``) instances as Projects.

Each resource (a multi-skilled worker) becomes a robot type of count 1 whose capabilities
are its mastered skills; an activity needing ``n`` units of skill ``s`` requires
``{s: n}``. ``capability_mode = "one_per_robot"`` gives MSPSP's rule that one resource
contributes at most one skill unit to an activity. Zero-duration (dummy) activities are
dropped, their precedences passed through; resources with no skill are left out.
"""

from __future__ import annotations

from pathlib import Path

from sitetwin.bench.external.dzn import parse_dzn
from sitetwin.bench.external.graph import real_predecessors
from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.errors import FileFormatError

__all__ = ["load_dzn"]


def load_dzn(path: Path) -> Project:
    """The project of an MSPSP ``.dzn`` instance (see the module docstring)."""
    d = parse_dzn(path)
    n_acts, n_skills, n_res = d.integer("nActs"), d.integer("nSkills"), d.integer("nResources")
    dur = d.ints("dur", n_acts)
    sreq = d.ints("sreq", n_acts * n_skills)
    mastery = d.bools("mastery", n_res * n_skills)
    n_precs = d.integer("nPrecs")
    pred, succ = d.ints("pred", n_precs), d.ints("succ", n_precs)
    acts = set(range(1, n_acts + 1))
    if bad := sorted(set(pred + succ) - acts):
        raise FileFormatError(f"precedence on activity {bad[0]} of 1..{n_acts}", path=str(path))
    skills = [f"s{k + 1}" for k in range(n_skills)]
    robot_types = {}
    for r in range(n_res):
        caps = {s: 1 for k, s in enumerate(skills) if mastery[r * n_skills + k]}
        if caps:
            robot_types[f"W{r + 1}"] = RobotType(
                name=f"resource {r + 1}", capabilities=caps, count=1
            )
    real = {a for a in acts if dur[a - 1] > 0}
    preds: dict[int, set[int]] = {a: set() for a in acts}
    for p, s in zip(pred, succ, strict=True):
        preds[s].add(p)
    after = real_predecessors(preds, real)
    tasks = {}
    for a in sorted(real):
        row = sreq[(a - 1) * n_skills : a * n_skills]
        tasks[f"A{a}"] = Task(
            duration_hours=dur[a - 1],
            requires={s: q for s, q in zip(skills, row, strict=True) if q > 0},
            after=[f"A{p}" for p in after[a]],
        )
    return Project(
        name=path.stem, robot_types=robot_types, tasks=tasks, capability_mode="one_per_robot"
    )
