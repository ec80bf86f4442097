"""Hall-type skill pools of robot-by-robot (``one_per_robot``, MSPSP-like) instances.

Each robot covers at most one capability unit of a task, so at any time the units that a
set ``S`` of capabilities needs, summed over the running tasks, cannot exceed the robots
that have at least one capability of ``S`` (Hall's condition of the unit-to-robot
matching). Each such ``S`` is a cumulative with fixed demands, which CP-SAT propagates
well, and an energy pool for ``solver.energy``. Singletons and the whole set are the
per-capability and "every robot" pools; the sets in between are what lifts the bound when
a few robots share two scarce skills (MSPSP 2a ``n18_l8_m10_00``: best single skill 95,
all robots 58, ``{s1, s2}`` 124, optimum 129).

Only *closed* sets are kept: adding a capability whose holders are all in ``H(S)`` raises
the demand at the same capacity, so the largest set with a given holder set dominates.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from sitetwin.solver.instance import Instance

__all__ = ["SkillPool", "skill_pools"]

MAX_EXACT_SKILLS = 12
"""Up to this many capabilities every subset is tried (4096 bitmasks); above, pairs."""
MAX_POOLS = 12
"""Of the sets between singletons and the whole, the tightest ones kept (at most)."""


@dataclass(frozen=True)
class SkillPool:
    """Capabilities ``skills``, the robots up that have one of them, and each task's units."""

    skills: frozenset[str]
    holders: int
    demand: dict[str, int]
    """task -> units of ``skills`` it needs (tasks that need none left out)."""


def _masks(n: int) -> list[int]:
    """Every non-empty subset of n capabilities, or (many capabilities) the pairs."""
    if n <= MAX_EXACT_SKILLS:
        return list(range(1, 1 << n))
    return [(1 << i) | (1 << j) for i in range(n) for j in range(i + 1, n)]


def skill_pools(inst: Instance, limit: int = MAX_POOLS) -> list[SkillPool]:
    """The closures of singletons, the whole set and the ``limit`` tightest closed sets in
    between.

    Tightness is the set's energy over its holders (its makespan bound). A set in between
    is kept only if its bound beats every singleton's and the whole set's: one that does not
    lifts no root bound, and its cumulative only slows the few-robot models (MSPSP 2c at
    10 s). Sets that no time point can overload (total demand within the holders) are left
    out.
    """
    project = inst.project
    needs = {t: project.tasks[t].requires for t in inst.tasks}
    skills = sorted({c for need in needs.values() for c in need})
    if not skills:
        return []
    up = sorted(inst.up)
    caps = {r: project.robot_types[project.robot_by_id[r].type].capabilities for r in up}
    holder_bits = [sum(1 << k for k, r in enumerate(up) if caps[r].get(c, 0) > 0) for c in skills]
    duration = {t: min(m.duration for m in d.modes) for t, d in inst.tasks.items()}
    energy = [sum(duration[t] * needs[t].get(c, 0) for t in inst.tasks) for c in skills]
    n, full = len(skills), (1 << len(skills)) - 1

    def holders(mask: int) -> int:
        bits = 0
        for k in range(n):
            if mask >> k & 1:
                bits |= holder_bits[k]
        return bits

    def closure(mask: int) -> int:
        h = holders(mask)
        return sum(1 << k for k in range(n) if holder_bits[k] & ~h == 0)

    def pool(mask: int) -> SkillPool:
        chosen = frozenset(skills[k] for k in range(n) if mask >> k & 1)
        demand = {t: q for t in inst.tasks if (q := sum(needs[t].get(c, 0) for c in chosen))}
        return SkillPool(chosen, holders(mask).bit_count(), demand)

    def bound(mask: int) -> Fraction:
        """Energy over holders: the makespan bound of the set (0 if nobody holds it)."""
        count = holders(mask).bit_count()
        if not count:
            return Fraction(0)
        return Fraction(sum(energy[k] for k in range(n) if mask >> k & 1), count)

    base = {closure(1 << k) for k in range(n)} | {full}
    best = max(bound(m) for m in base)
    middle: dict[int, Fraction] = {}
    for mask in _masks(n):
        closed = closure(mask)
        if closed not in base and closed not in middle and (b := bound(closed)) > best:
            middle[closed] = b
    ranked = sorted(middle, key=lambda m: (-middle[m], m))[:limit]
    pools = [pool(m) for m in sorted(base) + ranked]
    return [p for p in pools if p.holders > 0 and sum(p.demand.values()) > p.holders]
