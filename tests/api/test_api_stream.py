"""The event stream: live, one message per stored event, and resumable with Last-Event-ID
without a gap or a repeat."""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from datetime import datetime

import httpx
import pytest

from api.support import ServerThread, all_events, messages, site_config
from sitetwin.api import ApiSettings
from sitetwin.api.auth import Role
from sitetwin.domain import paper_case_study
from twin.twin_support import disruption_scenario

SITE = "live"
SPEED = 2400.0
"""Site hours per real hour: the case study (about 8 h with the disruptions) in ~12 s."""


@pytest.fixture
def server(sqlite_url: str) -> Iterator[ServerThread]:
    config = site_config(SITE, SPEED, disruption_scenario())
    settings = ApiSettings(stream_ping_s=0.5)
    with ServerThread(sqlite_url, [(config, paper_case_study())], settings=settings) as s:
        yield s


def final_revision(server: ServerThread) -> int | None:
    handle = server.runtime.handle(SITE)
    return None if handle.running else handle.site.state.revision


def read_until(stream: httpx.Response, stop: int) -> list[tuple[int, str, str, float]]:
    out = []
    for m in messages(stream):
        out.append((m.revision, m.event or "", m.data, m.at))
        if m.revision >= stop:
            break
    return out


def test_live_then_resume_without_gaps_or_repeats(server: ServerThread) -> None:
    viewer = server.client(Role.VIEWER)
    url = f"/api/sites/{SITE}/stream"
    with viewer.stream("GET", url, params={"since": 0}) as first:
        part1 = read_until(first, 60)
    assert [r for r, *_ in part1] == list(range(1, 61))
    resumed_from = part1[-1][0]
    live: list[tuple[int, str, str, float]] = []

    def follow_to_the_end() -> None:
        with viewer.stream("GET", url, headers={"Last-Event-ID": str(resumed_from)}) as again:
            for m in messages(again, pings=True):
                if m.id is not None:
                    live.append((m.revision, m.event or "", m.data, m.at))
                final = final_revision(server)
                if final is not None and live and live[-1][0] >= final:
                    break

    reader = threading.Thread(target=follow_to_the_end)
    reader.start()
    reader.join(150)
    assert not reader.is_alive()
    revisions = [r for r, *_ in part1] + [r for r, *_ in live]
    final = final_revision(server)
    assert final is not None and final > 200
    assert revisions == list(range(1, final + 1)), "a gap or a repeat"
    stored = {e.revision: e for e in all_events(viewer, SITE)}
    for rev, kind, data, _ in part1 + live:
        assert kind == stored[rev].type
        assert json.loads(data) == stored[rev].model_dump(mode="json")
    delays = sorted(
        at - datetime.fromisoformat(json.loads(data)["wall_time"]).timestamp()
        for _, _, data, at in live[20:]
    )
    p95 = delays[int(0.95 * (len(delays) - 1))]
    median = delays[len(delays) // 2]
    print(f"\nSSE delivery: median {median * 1000:.1f} ms, p95 {p95 * 1000:.1f} ms")
    assert p95 < 1.0, "events are not arriving live"


def test_filters_and_bad_resume_points(server: ServerThread) -> None:
    viewer = server.client(Role.VIEWER)
    url = f"/api/sites/{SITE}/stream"
    with viewer.stream("GET", url, params={"since": 0, "types": "task_started"}) as s:
        got = []
        for m in messages(s):
            got.append(m)
            if len(got) == 3:
                break
    assert {m.event for m in got} == {"task_started"}
    assert [m.revision for m in got] == sorted(m.revision for m in got)
    for headers, params, field in (
        ({"Last-Event-ID": "abc"}, {}, "Last-Event-ID"),
        ({"Last-Event-ID": "999999"}, {}, "Last-Event-ID"),
        ({}, {"since": 999999}, "since"),
        ({}, {"types": "nonsense"}, "types"),
    ):
        r = viewer.get(url, headers=headers, params=params)
        assert r.status_code == 422, r.text
        assert r.json()["field"] == field
