"""The reports of ``sitetwin bench mqtt`` in ``--out``: ``report.json``, ``report.md``,
``latency.svg`` (order → state acknowledgement per round and overall, on ``svg.time_plot``)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sitetwin.bench.mqtt_run import MqttBenchResult, latency_summary
from sitetwin.bench.svg import Point, Series, time_plot

__all__ = ["markdown", "measured", "plot", "write_reports"]


def measured(result: MqttBenchResult) -> dict[str, Any]:
    """The headline figures: latency percentiles, messages per second, the target."""
    lat = result.overall["latency_ms"]
    p95 = lat["p95"]
    target = result.config.target_p95_ms
    return {
        "order_to_state_ack_ms": lat,
        "messages_per_s": result.overall["messages_per_s"],
        "messages_per_adapter_cpu_s": result.overall["messages_per_adapter_cpu_s"],
        "target_p95_ms": target,
        "target_met": p95 is not None and p95 <= target,
    }


def plot(result: MqttBenchResult) -> str:
    """Box-and-strip of every order update's latency per round and for all rounds; a point over
    the target is drawn hollow red (``time_plot``'s "not proven" style, relabelled)."""
    target_s = result.config.target_p95_ms / 1000
    by_round: dict[str, list[Point]] = {}
    for s in result.samples:
        seconds = s["latency_ms"] / 1000
        point = Point(seconds=seconds, proven=seconds <= target_s)
        by_round.setdefault(f"round {s['round']}", []).append(point)
        by_round.setdefault("all", []).append(point)
    groups = [g for g in by_round if g != "all"] + (["all"] if by_round else [])
    target = f"target p95 {result.config.target_p95_ms:g} ms"
    svg = time_plot(
        f"Order → first state acknowledging it, {len(result.robots)} VDA 5050 vehicles",
        groups,
        [Series("order update latency", by_round)],
        references={g: [(target, target_s)] for g in groups},
    )
    return svg.replace("not proven optimal", f"over the {result.config.target_p95_ms:g} ms target")


def _ms(stats: Mapping[str, Any]) -> list[str]:
    return [str(stats.get(k)) for k in ("n", "p50", "p95", "max", "mean")]


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(r) + " |" for r in rows]


def markdown(result: MqttBenchResult, command: str, machine: Mapping[str, Any]) -> str:
    c, o, m = result.config, result.overall, measured(result)
    lat = o["latency_ms"]
    verdict = "met" if m["target_met"] else "missed"
    rounds = [
        [
            str(r["round"]),
            str(r["orders"]),
            str(r["finished"]),
            f"{r['order_updates_acked']}/{r['order_updates_sent']}",
            str(r["wall_s"]),
            str(r["messages_in"] + r["messages_out"]),
            str(r["messages_per_s"]),
            *_ms(r["latency_ms"])[1:4],
            str(r["dispatch_ms"]),
            str(r["all_new_orders_acked_ms"]),
            ", ".join(f"{k} {v}" for k, v in r["cpu_s"].items()),
        ]
        for r in result.rounds
    ]
    by_update: dict[str, list[float]] = {}
    for s in result.samples:
        by_update.setdefault(str(s["update"]), []).append(s["latency_ms"])
    updates = [[u, *_ms(latency_summary(v))] for u, v in sorted(by_update.items())]
    lines = [
        "# VDA 5050 over MQTT (`sitetwin bench mqtt`)",
        "",
        f"Command: `{command}`",
        "",
        f"Machine: {machine.get('cpu_count')} CPUs, {machine.get('platform')}, Python "
        f"{machine.get('python')}, sitetwin {machine.get('sitetwin')} ({machine.get('git')}), "
        f"{machine.get('date')}; load average {machine.get('load_average')} at the start, "
        f"{result.load_average_end} at the end. Broker, emulator and adapter share these CPUs "
        "(and with whatever else ran on the machine).",
        "",
        f"Result: **{'ok' if result.ok else 'FAILED'}** — "
        + ("every task finished and every order update was acknowledged." if result.ok else "")
        + "".join(f"\n- {p}" for p in result.problems),
        "",
        "| figure | measured | target | |",
        "|---|---|---|---|",
        f"| order → state ack p95, {len(result.robots)} vehicles (ms) | {lat['p95']} | "
        f"≤ {c.target_p95_ms:g} | {verdict} |",
        f"| order → state ack p50 / max (ms) | {lat['p50']} / {lat['max']} | | |",
        f"| of which until the vehicle sent its state, p50 / p95 (ms) | "
        f"{o['until_vehicle_sent_state_ms']['p50']} / {o['until_vehicle_sent_state_ms']['p95']} "
        "| | |",
        f"| messages through the adapter per second of the rounds | {o['messages_per_s']} | | |",
        "| messages per CPU second of the adapter's process (its capacity) | "
        f"{o['messages_per_adapter_cpu_s']} | | |",
        "",
        "## Setup",
        "",
        f"{len(result.robots)} emulated vehicles of the paper's robot types (`sitetwin "
        f"robot-emulator`, {c.emulators} process(es), {c.speed:g}x site speed, a state every "
        f"{c.state_every_s:g} s besides those on every change) and sitetwin's `VdaAdapter` in the "
        f"bench's process, on {'a mosquitto the bench started at ' * result.broker_started}"
        f"{result.broker} (interface `{result.interface}`, QoS 1, every message received "
        "schema-checked, on both sides; the adapter's orders are built from typed parts whose "
        "shapes the tests check). Each round dispatches one task to every vehicle "
        + (f"spread evenly over {c.spread_s:g} s" if c.spread_s else "at once (a burst)")
        + ": update 0 "
        "sends it to a staging node at the work place, update 1 releases the work when it "
        f"stands there; {c.work_s:g} site seconds of work. The round ends when every task's "
        "finished report is in. Latency: from the adapter beginning to send an order update to "
        "the adapter having handled the first state of that vehicle showing its orderId and "
        "orderUpdateId. Messages: received plus sent by the adapter, over the round's wall time.",
        "",
        "## Rounds",
        "",
        *_table(
            [
                "round",
                "tasks",
                "finished",
                "updates acked/sent",
                "wall (s)",
                "messages",
                "msg/s",
                "p50 (ms)",
                "p95 (ms)",
                "max (ms)",
                "all dispatched after (ms)",
                "all update 0 acked after (ms)",
                "CPU (s)",
            ],
            rounds,
        ),
        "",
        "## By order update",
        "",
        *_table(["update", "n", "p50 (ms)", "p95 (ms)", "max (ms)", "mean (ms)"], updates),
        "",
        f"Overall: {o['orders']} tasks, {o['order_updates_acked']} of {o['order_updates_sent']} "
        f"order updates acknowledged, {o['order_updates_resent']} resent, {o['rejected']} "
        f"messages rejected; {o['messages_in']} messages in and {o['messages_out']} out in "
        f"{o['wall_s']} s of rounds. CPU seconds over the rounds: "
        + ", ".join(f"{k} {v}" for k, v in o["cpu_s"].items())
        + f". Bench wall time {result.wall_s} s. Latency distribution: `latency.svg`.",
    ]
    return "\n".join(lines) + "\n"


def write_reports(
    out: Path, result: MqttBenchResult, command: str, machine: Mapping[str, Any]
) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    report = {
        "title": "VDA 5050 over MQTT",
        "command": command,
        "machine": dict(machine),
        "load_average_end": result.load_average_end,
        "settings": result.config.model_dump(),
        "ok": result.ok,
        "problems": result.problems,
        "measured": measured(result),
        "broker": result.broker,
        "broker_started": result.broker_started,
        "interface": result.interface,
        "vehicles": len(result.robots),
        "rounds": result.rounds,
        "overall": result.overall,
        "adapter": result.adapter,
        "samples": result.samples,
        "wall_s": result.wall_s,
    }
    written = [out / "report.json", out / "report.md", out / "latency.svg"]
    written[0].write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    written[1].write_text(markdown(result, command, machine), encoding="utf-8")
    written[2].write_text(plot(result), encoding="utf-8")
    return written
