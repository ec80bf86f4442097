"""When does a team of robots cover a task's capability needs?

Two rules, chosen per project (``Project.capability_mode``):

* ``amounts``: every robot brings all its capability amounts (a robot with ``high_payload``
  and ``normal_gripper`` covers both) — the paper's model;
* ``one_per_robot``: every robot contributes one unit of one of its capabilities — the
  multi-skill project scheduling (MSPSP) rule, where a worker does one job on an activity.
  Coverage is then a transportation problem, solved here as a small max-flow.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

__all__ = ["CapabilityMode", "covered_units", "team_covers"]

CapabilityMode = Literal["amounts", "one_per_robot"]


def team_covers(
    requires: Mapping[str, int],
    team: Mapping[str, int],
    capabilities: Mapping[str, Mapping[str, int]],
    mode: CapabilityMode = "amounts",
) -> bool:
    """Whether ``team`` (robot type -> count) covers ``requires`` (capability -> amount)."""
    return covered_units(requires, team, capabilities, mode) == sum(requires.values())


def covered_units(
    requires: Mapping[str, int],
    team: Mapping[str, int],
    capabilities: Mapping[str, Mapping[str, int]],
    mode: CapabilityMode = "amounts",
) -> int:
    """How many of the required capability units the team can provide at most."""
    if mode == "amounts":
        return sum(
            min(need, sum(n * capabilities[t].get(cap, 0) for t, n in team.items()))
            for cap, need in requires.items()
        )
    return _max_flow(requires, team, capabilities)


def _max_flow(
    requires: Mapping[str, int],
    team: Mapping[str, int],
    capabilities: Mapping[str, Mapping[str, int]],
) -> int:
    """Edmonds-Karp on source -> robot type (count) -> capability (if it has it) -> sink (need)."""
    src, sink = ("src", ""), ("sink", "")
    cap: dict[tuple[str, str], dict[tuple[str, str], int]] = {src: {}, sink: {}}

    def edge(a: tuple[str, str], b: tuple[str, str], c: int) -> None:
        cap.setdefault(a, {})[b] = cap.get(a, {}).get(b, 0) + c
        cap.setdefault(b, {}).setdefault(a, 0)

    total_need = sum(n for n in requires.values() if n > 0)
    for t, n in team.items():
        if n > 0:
            edge(src, ("type", t), n)
            for c, need in requires.items():
                if need > 0 and capabilities[t].get(c, 0) > 0:
                    edge(("type", t), ("cap", c), total_need)
    for c, need in requires.items():
        if need > 0:
            edge(("cap", c), sink, need)

    flow = 0
    while True:
        parent: dict[tuple[str, str], tuple[str, str]] = {src: src}
        queue = [src]
        for node in queue:
            for nxt, room in cap[node].items():
                if room > 0 and nxt not in parent:
                    parent[nxt] = node
                    queue.append(nxt)
        if sink not in parent:
            return flow
        path, node = [], sink
        while node != src:
            path.append((parent[node], node))
            node = parent[node]
        push = min(cap[a][b] for a, b in path)
        for a, b in path:
            cap[a][b] -= push
            cap[b][a] += push
        flow += push
