"""``Link(driver="loop")``, as the emulator runs its vehicles: many connections, each its own
MQTT session (client id, last will, QoS 1), all driven by the asyncio loop — no thread each —
through a broker restart, a crash (the will) and a clean goodbye (no will)."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

import pytest

from sitetwin.fleet.vda5050.emulator import EmulatedVehicle, EmulatorOptions, run_emulator
from sitetwin.fleet.vda5050.link import Link, Will
from vda5050.bus import Broker, new_interface, settle, write_fleet

N = 5


_EARLIER: set[str] = set()


def paho_threads() -> list[str]:
    """paho network threads started since the test began (``_EARLIER`` holds those an
    earlier test in this process left winding down, which are not this test's)."""
    names = [t.name for t in threading.enumerate() if t.name.startswith("paho-mqtt-client-")]
    return [n for n in names if n not in _EARLIER]


@pytest.fixture(autouse=True)
def _earlier_threads() -> None:
    _EARLIER.clear()
    _EARLIER.update(t.name for t in threading.enumerate() if t.name.startswith("paho-mqtt-"))


def test_loop_driven_links_share_the_loop_reconnect_and_leave_their_wills(bus: Broker) -> None:
    async def main() -> None:
        got: list[tuple[str, bytes]] = []
        base = f"{new_interface()}/v2/test"
        master = Link(
            bus.settings("sitetwin"),
            on_message=lambda topic, payload: got.append((topic, payload)),
            subscriptions=[f"{base}/+/state", f"{base}/+/connection"],
        )
        master.start()
        await master.wait_connected(10)
        assert len(paho_threads()) == 1  # the master's (driver="thread")
        vehicles: list[Link] = []

        def echo(i: int) -> None:
            vehicles[i].publish(f"{base}/V{i}/state", b"echo " + str(i).encode())

        for i in range(N):
            vehicles.append(
                Link(
                    bus.settings("vehicle"),
                    on_message=lambda _t, _p, i=i: echo(i),  # type: ignore[misc]
                    subscriptions=[f"{base}/V{i}/order"],
                    will=Will(f"{base}/V{i}/connection", b"broken"),
                    client_id=f"test-vehicle-{i}-{base}",
                    driver="loop",
                )
            )
        for v in vehicles:
            v.start()
        await asyncio.gather(*(v.wait_connected(10) for v in vehicles))
        assert len(paho_threads()) == 1  # no network thread per connection

        async def round_trip() -> None:
            got.clear()
            for i in range(N):
                master.publish(f"{base}/V{i}/order", b"go")
            want = {(f"{base}/V{i}/state", f"echo {i}".encode()) for i in range(N)}
            await settle(lambda: want <= set(got), 10)
            assert want <= set(got)

        await round_trip()
        await asyncio.to_thread(bus.stop)
        await settle(lambda: not any(v.connected for v in vehicles), 10)
        assert not any(v.connected for v in vehicles)
        await asyncio.to_thread(bus.start)
        await settle(lambda: master.connected and all(v.connects == 2 for v in vehicles), 20)
        assert [v.connects for v in vehicles] == [2] * N and all(v.connected for v in vehicles)
        assert len(paho_threads()) == 1
        await round_trip()

        await vehicles[0].abort()  # as a crash: the broker sends the will
        await vehicles[1].publish_confirmed(f"{base}/V1/state", b"bye")
        await vehicles[1].close()  # a goodbye: no will
        await settle(lambda: (f"{base}/V0/connection", b"broken") in got, 10)
        await asyncio.sleep(0.3)
        assert (f"{base}/V0/connection", b"broken") in got
        assert (f"{base}/V1/state", b"bye") in got
        assert (f"{base}/V1/connection", b"broken") not in got
        for v in vehicles[2:]:
            await v.close()
        await master.close()

    asyncio.run(main())


@pytest.mark.parametrize("driver", ["loop", "thread"])
def test_a_will_made_afresh_is_made_for_every_connect(
    bus: Broker, driver: Literal["loop", "thread"]
) -> None:
    """A VDA 5050 will carries a headerId and a timestamp; the one a vehicle leaves after a
    broker restart must be made for that connection, not be the first connection's again."""

    async def main() -> tuple[list[bytes], bytes]:
        wills: list[bytes] = []
        base = f"{new_interface()}/v2/test"
        master = Link(
            bus.settings("sitetwin"),
            on_message=lambda _topic, payload: wills.append(payload),
            subscriptions=[f"{base}/V/connection"],
        )
        made: list[bytes] = []

        def will() -> bytes:
            made.append(f"will {len(made) + 1}".encode())
            return made[-1]

        vehicle = Link(
            bus.settings("vehicle"),
            on_message=lambda _t, _p: None,
            will=Will(f"{base}/V/connection", will, retain=False),
            client_id=f"test-will-{base}",
            driver=driver,
        )
        master.start()
        vehicle.start()
        await master.wait_connected(10)
        await vehicle.wait_connected(10)
        await asyncio.to_thread(bus.stop)
        await asyncio.to_thread(bus.start)
        await settle(lambda: master.connected and vehicle.connects == 2, 20)
        wills.clear()  # (the broker may or may not have sent the first will as it went down)
        await vehicle.abort()
        await settle(lambda: bool(wills), 10)
        await master.close()
        assert made[0] == b"will 1" and len(made) >= 2  # (one per attempt while it was down)
        return wills, made[-1]

    wills, last = asyncio.run(main())
    assert wills == [last], "the will of the connection that broke, not the first one's"


def test_the_emulator_runs_its_fleet_without_a_network_thread_per_vehicle(
    bus: Broker, tmp_path: Path
) -> None:
    fleet = write_fleet(tmp_path / "fleet.yaml", new_interface(), {"R2": {"count": 6}})
    options = EmulatorOptions(broker=bus.settings("vehicle"), fleet=fleet, duration_s=0.3)
    seen: list[tuple[int, list[str]]] = []

    def ready(vehicles: Sequence[EmulatedVehicle]) -> None:
        seen.append((len(vehicles), paho_threads()))

    asyncio.run(run_emulator(options, ready=ready))
    assert seen == [(6, [])]
