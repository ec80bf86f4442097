"""``sitetwin bench mqtt`` end to end, small: a real mosquitto, the emulator in its own process,
the real adapter; the reports must add up."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from sitetwin.bench.cli import bench_app
from sitetwin.bench.mqtt_procs import LocalBroker


def bench(*args: str) -> Any:
    return CliRunner().invoke(bench_app, ["mqtt", *args])


def ordered(stats: dict[str, Any]) -> None:
    assert stats["n"] > 0
    assert 0 < stats["p50"] <= stats["p95"] <= stats["max"]
    assert stats["p50"] <= stats["max"] and stats["mean"] <= stats["max"]


def check_report(out: Path, vehicles: int, rounds: int) -> dict[str, Any]:
    report: dict[str, Any] = json.loads((out / "report.json").read_text())
    assert report["ok"] is True, report["problems"]
    assert report["problems"] == []
    assert report["vehicles"] == vehicles
    assert report["command"].startswith("sitetwin bench mqtt --out ")
    assert len(report["machine"]["load_average"]) == 3
    assert len(report["load_average_end"]) == 3
    assert [r["round"] for r in report["rounds"]] == list(range(1, rounds + 1))
    for r in report["rounds"]:
        assert r["orders"] == r["finished"] == vehicles
        assert not r["failed"] and not r["timed_out"]
        assert r["order_updates_sent"] == r["order_updates_acked"] == 2 * vehicles
        assert r["order_updates_resent"] == 0 and r["rejected"] == 0
        assert r["messages_out"] >= 2 * vehicles
        assert r["messages_in"] >= 2 * vehicles  # at least one state per order update
        assert r["messages_per_s"] > 0 and r["wall_s"] > 0
        ordered(r["latency_ms"])
        assert r["latency_ms"]["n"] == 2 * vehicles
        part = r["until_vehicle_sent_state_ms"]  # clocks to the ms: within 1 ms of the whole
        assert part["n"] == 2 * vehicles and part["max"] <= r["latency_ms"]["max"] + 1
        assert sorted(r["latency_ms_by_update"]) == ["0", "1"]
        assert 0 < r["dispatch_ms"] < r["all_new_orders_acked_ms"]
        assert r["cpu_s"]["adapter_loop"] > 0
    o = report["overall"]
    assert o["orders"] == o["finished"] == vehicles * rounds
    assert o["order_updates_acked"] == o["order_updates_sent"] == 2 * vehicles * rounds
    assert o["messages_in"] == sum(r["messages_in"] for r in report["rounds"])
    ordered(o["latency_ms"])
    samples = report["samples"]
    assert len(samples) == o["latency_ms"]["n"] == 2 * vehicles * rounds
    assert all(s["latency_ms"] > 0 for s in samples)
    assert max(s["latency_ms"] for s in samples) == o["latency_ms"]["max"]
    assert {(s["round"], s["robot"], s["update"]) for s in samples} == {
        (k, robot, u)
        for k in range(1, rounds + 1)
        for robot in {s["robot"] for s in samples}
        for u in (0, 1)
    }
    measured = report["measured"]
    assert measured["order_to_state_ack_ms"] == o["latency_ms"]
    assert measured["target_met"] == (o["latency_ms"]["p95"] <= measured["target_p95_ms"])
    assert report["adapter"]["orders_acked"] == 2 * vehicles * rounds
    md = (out / "report.md").read_text()
    assert f"| {o['latency_ms']['p95']} |" in md and report["command"] in md
    svg = ET.parse(out / "latency.svg").getroot()
    dots = svg.findall(".//{http://www.w3.org/2000/svg}circle")
    assert len(dots) == 2 * len(samples) + 1  # each round, all rounds, and the legend's
    return report


def test_a_few_vehicles_two_rounds_on_a_broker_of_its_own(tmp_path: Path) -> None:
    result = bench("--vehicles", "4", "--rounds", "2", "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    report = check_report(tmp_path, vehicles=4, rounds=2)
    assert report["broker_started"] is True
    assert "--vehicles 4 --rounds 2" in report["command"]
    assert json.loads(result.stdout.strip().splitlines()[-1])["ok"] is True


def test_on_a_broker_given_by_url(tmp_path: Path) -> None:
    broker = LocalBroker(tmp_path)
    broker.start()
    try:
        result = bench(
            "--vehicles",
            "3",
            "--rounds",
            "1",
            "--broker",
            broker.url,
            "--out",
            str(tmp_path / "out"),
        )
    finally:
        broker.stop()
    assert result.exit_code == 0, result.output
    report = check_report(tmp_path / "out", vehicles=3, rounds=1)
    assert report["broker_started"] is False
    assert report["broker"] == broker.url


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--vehicles", "0"], "--vehicles"),
        (["--broker", "http://127.0.0.1:1883"], "broker"),
        (["--broker", "mqtt://127.0.0.1:99999"], "bad port"),
        (["--tls-insecure"], "need --broker mqtts://"),
        (["--broker", "mqtt://127.0.0.1:1883", "--tls-insecure"], "need an mqtts:// URL"),
    ],
)
def test_bad_input_exits_2_and_names_it(tmp_path: Path, args: list[str], message: str) -> None:
    result = bench(*args, "--out", str(tmp_path))
    assert result.exit_code == 2
    assert message in result.output
    assert not (tmp_path / "report.json").exists()


def test_a_broker_that_is_not_there_is_a_clear_error(tmp_path: Path) -> None:
    from sitetwin.bench.mqtt_procs import free_port

    url = f"mqtt://127.0.0.1:{free_port()}"
    result = bench("--vehicles", "2", "--rounds", "1", "--broker", url, "--out", str(tmp_path))
    assert result.exit_code == 2
    assert "cannot connect to the MQTT broker" in result.output
