"""Precedences through dropped dummy activities (PSPLIB and MSPSP start/end nodes)."""

from __future__ import annotations

from collections.abc import Mapping, Set

__all__ = ["real_predecessors"]


def real_predecessors(preds: Mapping[int, Set[int]], real: Set[int]) -> dict[int, list[int]]:
    """For each real node, its nearest real predecessors, looking through dropped nodes.

    Dropping a zero-duration node keeps every ordering it implied: its predecessors become
    predecessors of its successors.
    """
    memo: dict[int, set[int]] = {}

    def through(node: int) -> set[int]:
        if node not in memo:
            memo[node] = set()
            out: set[int] = set()
            for p in preds.get(node, ()):
                out |= {p} if p in real else through(p)
            memo[node] = out
        return memo[node]

    return {n: sorted(through(n)) for n in sorted(real)}
