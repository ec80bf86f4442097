"""One task's team, followed through its members' state messages (no I/O here).

``Team.observe`` takes each member's latest ``StateView``; ``Team.events`` says what that
changed for the task as a whole:

* ``release`` — every member holds at its staging node (see ``orders``): send update 1 to all;
* ``started`` — every member has a work action past WAITING (INITIALIZING, RUNNING, PAUSED or
  FINISHED); its time is the last member's;
* ``progress`` — the share of the team's work actions FINISHED grew;
* ``finished`` — every member finished all its work actions and has no base left;
* ``failed`` — a member rejected the order, a work action FAILED, or a member was lost
  (offline, fatal error) after the start.

Each of started / finished / failed happens once; after finished or failed (or a cancel) the
team ignores everything.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from sitetwin.fleet.adapter import TaskOrder
from sitetwin.fleet.vda5050.messages import BUSY, StateView
from sitetwin.fleet.vda5050.orders import Route

__all__ = ["Member", "Team", "TeamEvent"]

End = Literal["finished", "failed", "cancelled"]


@dataclass
class Member:
    robot: str
    route: Route | None = None
    """None until the order went out (the vehicle was busy or unheard of)."""
    sent: int = -1
    """Highest order update sent."""
    acked: int = -1
    """Highest order update the vehicle's state shows."""
    sent_at: float = 0.0
    first_sent: dict[int, float] = field(default_factory=dict)
    """``time.perf_counter()`` when each update first went out (for ``OrderAck``)."""
    ready: bool = False
    started_at: float | None = None
    finished_at: float | None = None
    done: int = 0
    total: int = 1
    failure: str | None = None
    failed_at: float | None = None
    tracked: bool = False
    """Taken over after a restart: its work actions are whatever order actions it reports."""


@dataclass(frozen=True)
class TeamEvent:
    kind: Literal["release", "started", "progress", "finished", "failed"]
    at_unix: float
    fraction: float = 0.0
    reason: str = ""


@dataclass
class Team:
    order: TaskOrder
    vda_order_id: str
    members: dict[str, Member] = field(default_factory=dict)
    released: bool = False
    started: bool = False
    ended: End | None = None
    fraction: float = 0.0
    last_at: float = 0.0
    """The newest state time seen from any member."""

    def __post_init__(self) -> None:
        if not self.members:
            self.members = {r: Member(r) for r in self.order.robots}

    @classmethod
    def tracked(cls, order: TaskOrder, vda_order_id: str) -> Team:
        """A team already released before we started (after a restart of the twin)."""
        team = cls(order, vda_order_id)
        team.released = True
        for m in team.members.values():
            m.sent = m.acked = 1
            m.tracked = True
        return team

    @property
    def active(self) -> bool:
        return self.ended is None

    def lose(self, robot: str, reason: str, at_unix: float) -> None:
        """A member went offline or broke down: fatal for the task once it has started."""
        m = self.members.get(robot)
        if m is not None and self.active and self.started and m.failure is None:
            m.failure, m.failed_at = reason, at_unix

    def order_of(self, m: Member) -> str:
        """The orderId a member's work goes under (a held order's, if it continues one)."""
        return m.route.order_id if m.route is not None else self.vda_order_id

    def _ours(self, m: Member, view: StateView) -> bool:
        if view.order_id == self.order_of(m):
            return True
        # taken over after a restart: its order may be a held one, carrying our work's actions
        prefix = self.vda_order_id + ":"
        return m.tracked and any(a.startswith(prefix) for a in view.actions)

    def observe(self, robot: str, view: StateView) -> None:
        """Take in a member's state."""
        m = self.members.get(robot)
        if m is None or not self.active or m.failure is not None:
            return
        self.last_at = max(self.last_at, view.at_unix)
        for e in view.errors:
            if e.ref("orderId") == self.order_of(m) and e.ref("topic") in (None, "order"):
                update = e.ref("orderUpdateId")
                if update is None or update == str(m.sent):
                    m.failure = f"{robot} rejected the order: {e.description or e.type}"
                    m.failed_at = view.at_unix
                    return
        if not self._ours(m, view):
            return
        m.acked = max(m.acked, view.order_update_id)
        if not self.released:
            m.ready = (
                m.route is not None
                and m.acked >= m.route.first_update
                and view.last_node_id == m.route.staging
                and view.last_node_seq == m.route.staging_seq
                and not view.base_left
            )
            return
        if m.route is not None and m.acked < m.route.release_update:
            return
        if m.tracked or m.route is None:
            prefix = self.vda_order_id + ":"
            actions = [a for a in view.actions.values() if a.id.startswith(prefix)] or [
                a for a in view.actions.values() if not a.id.startswith("ia-")
            ]
        else:
            actions = [view.actions[i] for i in m.route.work_actions if i in view.actions]
            if len(actions) < len(m.route.work_actions):
                return  # not all in the state yet
        failed = [a for a in actions if a.status == "FAILED"]
        if failed:
            a = failed[0]
            m.failure = f"{robot}: action {a.type} failed" + (f" ({a.result})" if a.result else "")
            m.failed_at = view.at_unix
            return
        m.total = max(1, len(actions))
        m.done = sum(1 for a in actions if a.status == "FINISHED")
        if m.started_at is None and any(
            a.status in BUSY or a.status == "FINISHED" for a in actions
        ):
            m.started_at = view.at_unix
        if actions and m.done == len(actions) and not view.base_left:
            m.finished_at = view.at_unix
            if m.started_at is None:
                m.started_at = view.at_unix

    def events(self) -> list[TeamEvent]:
        """What changed since the last call (see the module docstring)."""
        if not self.active:
            return []
        members = list(self.members.values())
        failed = [m for m in members if m.failure is not None]
        if failed:
            self.ended = "failed"
            at = max(m.failed_at or 0.0 for m in failed)
            return [TeamEvent("failed", at, reason="; ".join(m.failure or "" for m in failed))]
        out: list[TeamEvent] = []
        if not self.released and all(m.ready for m in members):
            self.released = True
            return [TeamEvent("release", 0.0)]
        if not self.released:
            return out
        if not self.started and all(m.started_at is not None for m in members):
            self.started = True
            out.append(TeamEvent("started", max(m.started_at or 0.0 for m in members)))
        if not self.started:
            return out
        if all(m.finished_at is not None for m in members):
            self.ended = "finished"
            out.append(TeamEvent("finished", max(m.finished_at or 0.0 for m in members)))
            return out
        fraction = sum(m.done for m in members) / sum(m.total for m in members)
        if fraction > self.fraction + 1e-9 and fraction < 1.0:
            self.fraction = fraction
            out.append(TeamEvent("progress", self.last_at, fraction=round(fraction, 4)))
        return out
