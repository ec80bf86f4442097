"""Buffered socket I/O of ``Link(driver="loop")``: paho's small reads served from one
``recv``, its writes collected and sent in one go, bursts in both directions intact, and the
connect off the loop."""

from __future__ import annotations

import asyncio
import socket
import struct
import time

from paho.mqtt.enums import CallbackAPIVersion, _ConnectionState

from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings
from sitetwin.fleet.vda5050.buffered import BufferedClient
from sitetwin.fleet.vda5050.link import Link
from vda5050.bus import Broker, new_interface, settle


def _client_on(sock: socket.socket) -> BufferedClient:
    client = BufferedClient(CallbackAPIVersion.VERSION2, client_id="buffered-test")
    client._sock = sock  # what paho's reconnect sets; the overrides read and write through it
    return client


def test_small_reads_come_from_one_recv_and_writes_leave_together() -> None:
    ours, peer = socket.socketpair()
    ours.setblocking(False)
    client = _client_on(ours)
    try:
        peer.sendall(b"\x30\x03abc\x40\x02\x00\x01")  # a PUBLISH and a PUBACK, one write
        assert client._sock_recv(1) == b"\x30"
        assert client.buffered  # the rest came with the first recv
        assert client._sock_recv(1) == b"\x03"
        assert client._sock_recv(10) == b"abc\x40\x02\x00\x01"[:10]
        assert not client.buffered
        try:
            client._sock_recv(1)
        except BlockingIOError:
            pass
        else:
            raise AssertionError("an empty socket must say so, as paho expects")

        assert client._sock_send(b"one") == 3 and client._sock_send(b"two") == 3
        assert client.pending
        peer.setblocking(False)
        try:
            peer.recv(16)
        except BlockingIOError:
            pass  # nothing went out before ``flush``
        else:
            raise AssertionError("a write went out before flush")
        peer.setblocking(True)
        assert client.flush() and not client.pending
        assert peer.recv(16) == b"onetwo"
    finally:
        ours.close()
        peer.close()


def _publish_packet(topic: bytes, payload: bytes, mid: int, qos: int = 1) -> bytes:
    body = struct.pack("!H", len(topic)) + topic + (struct.pack("!H", mid) if qos else b"")
    body += payload
    assert len(body) < 128 * 128
    length = (
        bytes([len(body)]) if len(body) < 128 else bytes([len(body) & 127 | 128, len(body) >> 7])
    )
    return bytes([0x30 | qos << 1]) + length + body


def test_whole_publishes_and_pubacks_are_read_straight_from_the_buffer() -> None:
    """Messages (QoS 0 and 1, one cut across two ``recv``) reach ``on_message_data`` whole
    and in order, each QoS 1 one's PUBACK is buffered, a PUBACK completes its publish; a
    QoS 2 message still goes through paho (PUBREC)."""
    ours, peer = socket.socketpair()
    ours.setblocking(False)
    client = _client_on(ours)
    client._state = _ConnectionState.MQTT_CS_CONNECTED
    got: list[tuple[str, bytes]] = []
    client.on_message_data = lambda topic, payload: got.append((topic, payload))
    try:
        info = client.publish("a/state", b"s", qos=1)
        client.loop_write()
        client._wbuf.clear()
        assert not info.is_published()
        big = bytes(range(256)) * 2  # a two-byte remaining length
        data = _publish_packet(b"a/order", b"one", 7) + _publish_packet(b"a/order", big, 8)
        data += _publish_packet(b"a/x", b"zero", 0, qos=0)
        data += b"\x40\x02" + struct.pack("!H", info.mid)
        cut = 30  # inside the second message
        peer.sendall(data[:cut])
        while client.buffered or not got:
            client.loop_read()
        peer.sendall(data[cut:])
        time.sleep(0.05)
        for _ in range(10):
            client.loop_read()
        assert got == [("a/order", b"one"), ("a/order", big), ("a/x", b"zero")]
        assert bytes(client._wbuf) == b"\x40\x02\x00\x07\x40\x02\x00\x08"
        assert info.is_published() and not client._out_messages
        client._wbuf.clear()
        peer.sendall(_publish_packet(b"a/order", b"two", 9, qos=2))
        time.sleep(0.05)
        client.loop_read()
        client.loop_write()
        assert bytes(client._wbuf) == b"\x50\x02\x00\x09"  # paho's PUBREC
    finally:
        ours.close()
        peer.close()


def test_in_paho_thread_a_reads_pubacks_leave_as_one_packet_of_its_queue() -> None:
    """``buffer_writes=False`` (the adapter's paho thread): writes go out as paho writes them,
    and the PUBACKs of everything one ``loop_read`` took are one packet of paho's queue."""
    ours, peer = socket.socketpair()
    ours.setblocking(False)
    client = BufferedClient(CallbackAPIVersion.VERSION2, client_id="t", buffer_writes=False)
    client._sock = ours
    client._state = _ConnectionState.MQTT_CS_CONNECTED
    got: list[bytes] = []
    client.on_message_data = lambda _topic, payload: got.append(payload)
    try:
        peer.sendall(b"".join(_publish_packet(b"a/state", b"%d" % i, i + 1) for i in range(3)))
        time.sleep(0.05)
        client.loop_read()  # max_packets 1, but it takes all that came
        assert got == [b"0", b"1", b"2"] and not client.buffered
        assert [p["packet"] for p in client._out_packet] == [
            b"\x40\x02\x00\x01\x40\x02\x00\x02\x40\x02\x00\x03"
        ]
        client.loop_write()
        assert not client.pending and not client._out_packet
        assert peer.recv(64) == b"\x40\x02\x00\x01\x40\x02\x00\x02\x40\x02\x00\x03"
    finally:
        ours.close()
        peer.close()


def test_a_full_socket_keeps_the_rest_until_the_peer_reads() -> None:
    ours, peer = socket.socketpair()
    ours.setblocking(False)
    ours.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4096)
    client = _client_on(ours)
    data = bytes(range(256)) * 4096  # 1 MiB: more than the socket buffers hold
    try:
        client._sock_send(data)
        assert not client.flush() and client.pending
        got = bytearray()
        peer.settimeout(2)
        while len(got) < len(data):
            got += peer.recv(1 << 16)
            client.flush()
        assert bytes(got) == data and not client.pending
    finally:
        ours.close()
        peer.close()


def test_bursts_arrive_whole_and_in_order_both_ways(bus: Broker) -> None:
    """200 messages to a loop-driven link (many per ``recv``), and 200 sent back from its
    message handler (sent together at the end of each read)."""

    async def main() -> None:
        base = f"{new_interface()}/v2/burst"
        master_got: list[bytes] = []
        vehicle_got: list[bytes] = []
        vehicle: Link | None = None

        def on_order(_topic: str, payload: bytes) -> None:
            vehicle_got.append(payload)
            assert vehicle is not None
            vehicle.publish(f"{base}/V/state", b"ack " + payload)

        master = Link(
            bus.settings("sitetwin"),
            on_message=lambda _t, p: master_got.append(p),
            subscriptions=[f"{base}/+/state"],
            driver="loop",
        )
        vehicle = Link(
            bus.settings("vehicle"),
            on_message=on_order,
            subscriptions=[f"{base}/V/order"],
            driver="loop",
        )
        for link in (master, vehicle):
            link.start()
        await asyncio.gather(master.wait_connected(10), vehicle.wait_connected(10))
        sent = [b"%03d" % i + b"x" * 900 for i in range(200)]
        for payload in sent:
            master.publish(f"{base}/V/order", payload)
        await settle(lambda: len(master_got) >= len(sent), 10)
        assert vehicle_got == sent
        assert master_got == [b"ack " + p for p in sent]
        await vehicle.close()
        await master.close()

    asyncio.run(main())


def test_a_broker_that_never_answers_the_handshake_does_not_stall_the_loop() -> None:
    """paho's TLS handshake blocks until its timeout; it runs in a worker thread."""

    async def main() -> None:
        silent = socket.create_server(("127.0.0.1", 0))
        port = silent.getsockname()[1]
        link = Link(
            BrokerSettings(host="127.0.0.1", port=port, tls=TlsSettings()),
            on_message=lambda _t, _p: None,
            driver="loop",
        )
        link.start()
        longest, last = 0.0, time.monotonic()
        deadline = last + 1.0
        while time.monotonic() < deadline:
            await asyncio.sleep(0.01)
            now = time.monotonic()
            longest, last = max(longest, now - last), now
        assert not link.connected
        assert longest < 0.5, f"the loop stalled for {longest:.2f} s"
        link.stop()
        silent.close()  # the handshake fails now, and the worker thread ends

    asyncio.run(main())
