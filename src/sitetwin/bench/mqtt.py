"""``sitetwin bench mqtt``: sitetwin's VDA 5050 adapter driving N emulated vehicles over MQTT.

It starts a mosquitto on a free loopback port (or uses ``--broker``), runs the vehicles in
``sitetwin robot-emulator`` processes, dispatches a task to every vehicle at once per round and
measures order → state acknowledgement latency and messages per second (``mqtt_run``); the
reports go to ``--out`` (``mqtt_report``). Exit 0 when every task finished and every order
update was acknowledged, 1 otherwise (a missed latency target is reported, not a failure),
2 on bad input or a missing broker.
"""

from __future__ import annotations

import json
import shlex
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated

import typer
from pydantic import ValidationError
from rich.console import Console

__all__ = ["mqtt_cmd"]


def _argv(out_dir: Path, given: Mapping[str, object], defaults: Mapping[str, object]) -> list[str]:
    """The command line as run, with the options that differ from their defaults."""
    argv = ["sitetwin", "bench", "mqtt", "--out", str(out_dir)]
    for name, value in given.items():
        if value is not None and value != defaults.get(name):
            shown = f"{value:g}" if isinstance(value, float) else str(value)
            argv += [f"--{name.replace('_', '-')}", shown]
    return argv


def mqtt_cmd(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for report.json, .md, .svg.")],
    vehicles: Annotated[int, typer.Option(min=1, max=2000, help="Emulated vehicles.")] = 100,
    rounds: Annotated[int, typer.Option(min=1, max=1000, help="Rounds of one task each.")] = 5,
    broker: Annotated[
        str | None,
        typer.Option(help="mqtt[s]://HOST:PORT of a broker to use (default: start a mosquitto)."),
    ] = None,
    username: Annotated[str | None, typer.Option(envvar="SITETWIN_MQTT_USERNAME")] = None,
    password: Annotated[str | None, typer.Option(envvar="SITETWIN_MQTT_PASSWORD")] = None,
    ca_file: Annotated[Path | None, typer.Option(help="--broker over TLS: CA (PEM).")] = None,
    cert_file: Annotated[Path | None, typer.Option(help="Client certificate (PEM).")] = None,
    key_file: Annotated[Path | None, typer.Option(help="Client key (PEM).")] = None,
    tls_insecure: Annotated[bool, typer.Option(help="Skip the TLS host name check.")] = False,
    emulators: Annotated[
        int, typer.Option(min=1, max=16, help="Emulator processes the vehicles are split over.")
    ] = 1,
    speed: Annotated[float, typer.Option(min=1, help="Site hours per real hour.")] = 600.0,
    work: Annotated[float, typer.Option(min=1, help="Site seconds of work per task.")] = 120.0,
    spread: Annotated[
        float, typer.Option(min=0, help="Seconds to spread a round's dispatches over (0: burst).")
    ] = 0.0,
    state_every: Annotated[
        float, typer.Option(min=0.05, help="Real seconds between periodic states.")
    ] = 1.0,
    target_p95: Annotated[
        float, typer.Option(min=0.1, help="Latency target (ms) the report compares with.")
    ] = 20.0,
) -> None:
    """VDA 5050 vehicles over MQTT: order → state latency and messages per second."""
    from sitetwin.api.serve import SWITCH_INTERVAL_S
    from sitetwin.bench.machine import machine_info
    from sitetwin.bench.mqtt_report import measured, write_reports
    from sitetwin.bench.mqtt_run import MqttBenchConfig, run
    from sitetwin.errors import SiteTwinError
    from sitetwin.fleet.vda5050.broker import BrokerSettings, tls_options, url_with_tls

    err = Console(stderr=True, highlight=False)

    def fail(message: str) -> None:
        err.print(f"error: {message}", markup=False, soft_wrap=True)
        raise typer.Exit(2)

    try:
        tls = tls_options(ca_file, cert_file, key_file, tls_insecure)
        if tls is not None and broker is None:
            fail("--ca-file, --cert-file, --key-file and --tls-insecure need --broker mqtts://…")
        if broker is not None:
            broker = url_with_tls(broker, tls)
            BrokerSettings.from_url(broker)  # a bad URL is bad input, named before anything runs
        config = MqttBenchConfig(
            vehicles=vehicles,
            rounds=rounds,
            broker=broker,
            username=username,
            password=password,
            emulators=emulators,
            speed=speed,
            work_s=work,
            state_every_s=state_every,
            spread_s=spread,
            target_p95_ms=target_p95,
        )
    except SiteTwinError as e:
        fail(str(e))
    except ValidationError as e:
        first = e.errors()[0]
        fail(f"{'.'.join(str(p) for p in first['loc'])}: {first['msg']}")
    shown_broker = BrokerSettings.from_url(broker).url if broker is not None else None
    argv = _argv(
        out_dir,
        {
            "vehicles": vehicles,
            "rounds": rounds,
            "broker": shown_broker,  # never the credentials
            "emulators": emulators,
            "speed": speed,
            "work": work,
            "spread": spread,
            "state_every": state_every,
            "target_p95": target_p95,
        },
        {"vehicles": 100, "rounds": 5, "emulators": 1, "speed": 600.0, "work": 120.0}
        | {"spread": 0.0, "state_every": 1.0, "target_p95": 20.0},
    )
    machine = machine_info()
    # the adapter runs as in `sitetwin serve`, which sets this GIL switch interval
    previous = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    machine["switch_interval_s"] = SWITCH_INTERVAL_S
    try:
        err.print(f"mqtt: {vehicles} vehicles, {rounds} rounds", markup=False)
        result = run(config)
    except SiteTwinError as e:
        fail(str(e))
    finally:
        sys.setswitchinterval(previous)
    written = write_reports(out_dir, result, shlex.join(argv), machine)
    summary = {"ok": result.ok, **measured(result), "problems": result.problems}
    Console(highlight=False).print(json.dumps(summary), markup=False, soft_wrap=True)
    err.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)
    if not result.ok:
        raise typer.Exit(1)
