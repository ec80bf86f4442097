"""The site clock of a real (or emulated) fleet, and VDA 5050 timestamps.

Vehicles stamp their messages with wall-clock UTC time. The site clock is hours since the
site started (``epoch``, Unix seconds), running ``speed`` site hours per real hour (1 for a real
site, 60 for the demo, more in tests): the adapter and the emulator share the rule, so a
timestamp means the same site time on both sides.
"""

from __future__ import annotations

import math
import time
from datetime import UTC, datetime

__all__ = ["SiteClock", "parse_stamp", "utc_stamp"]


class SiteClock:
    """Site hours from wall-clock time: ``(unix - epoch) * speed / 3600``."""

    def __init__(self, speed: float = 1.0, epoch: float | None = None) -> None:
        if not speed > 0:
            raise ValueError("speed must be positive")
        self.speed = speed
        self.epoch = time.time() if epoch is None else epoch

    def now_hours(self) -> float:
        return self.hours_at(time.time())

    def hours_at(self, unix: float) -> float:
        return max(0.0, (unix - self.epoch) * self.speed / 3600.0)

    def unix_at(self, hours: float) -> float:
        return self.epoch + hours * 3600.0 / self.speed

    def real_seconds(self, site_seconds: float) -> float:
        """How long ``site_seconds`` of site time take in real time."""
        return site_seconds / self.speed


_second: list[tuple[int, str]] = [(-1, "")]
"""The last whole second formatted (``strftime`` is most of a stamp's cost, ~4 µs, and a
burst stamps hundreds of messages within the same second)."""


def utc_stamp(unix: float | None = None) -> str:
    """ISO 8601 UTC with milliseconds, as VDA 5050 writes it: ``2024-05-01T10:00:03.120Z``."""
    t = time.time() if unix is None else unix
    frac, whole = math.modf(t)
    us = round(frac * 1e6)  # as ``datetime.fromtimestamp`` rounds
    if us >= 1_000_000:
        whole, us = whole + 1, us - 1_000_000
    elif us < 0:
        whole, us = whole - 1, us + 1_000_000
    second, left = int(whole), us // 1000
    cached, prefix = _second[0]
    if cached != second:
        prefix = datetime.fromtimestamp(second, tz=UTC).strftime("%Y-%m-%dT%H:%M:%S.")
        _second[0] = (second, prefix)
    return f"{prefix}{left:03d}Z"


def parse_stamp(text: str) -> float:
    """Unix seconds of an ISO 8601 timestamp with a zone (``Z`` or ``+hh:mm``).

    ``ValueError`` if it is not one (the schemas say ``format: date-time``, which
    ``jsonschema`` does not check without extra packages, so we check it here).
    """
    t = datetime.fromisoformat(text)
    if t.tzinfo is None:
        raise ValueError(f"timestamp {text!r} has no time zone")
    return t.timestamp()
