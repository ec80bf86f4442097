"""paho's MQTT client with its socket reads (and, for ``Link(driver="loop")``, writes) buffered.

paho reads a packet with three or more ``recv`` calls (the command byte, each byte of the
remaining length, then the rest) and writes each packet with its own ``send``. A loop that
drives a hundred connections through a burst pays that per message: a loop turn per packet
and, on a machine shared with the broker, a possible switch to the broker on every ``send``.
Here one ``recv`` takes whatever the kernel has (``READ_SIZE``) and paho's small reads are
served from it; ``send`` only collects the bytes, and the owner calls ``flush`` once it has
queued what it wants to queue (``Link`` does at the end of the loop turn): one system call for
the orders of a burst, or a PUBACK and the state it answers with.

PUBLISH (QoS 0 and 1) and PUBACK packets of MQTT 3.1.1 that lie whole in the buffer are taken
from it in one go (``_packet_read``), not through paho's byte-by-byte reading: a PUBACK without
the reason code and properties objects paho makes for it (13 µs each, measured), a message
handed to ``on_message_data`` as (topic, payload) without an ``MQTTMessage``, and its PUBACK
put straight into the write buffer. Anything else (CONNACK, SUBACK, pings, MQTT 5, a packet
not wholly read yet) goes through paho as before.

The buffered bytes are the socket's: a closed socket drops them, after a last try to send what
is pending (paho closes the socket right after writing a DISCONNECT). A selector cannot see
these bytes: ``loop_read`` reads until the buffer is empty. For paho's own network thread
(``buffer_writes=False``) only the reading is buffered, and the PUBACKs of one ``loop_read``
join paho's write queue as one packet (one ``send`` for a burst's states, not one each).

Overrides paho 2.2's private ``_sock_recv``, ``_sock_send``, ``_sock_close``, ``_packet_read``
and ``_handle_on_message`` (paho-mqtt is pinned to that version).
"""

from __future__ import annotations

import contextlib
import logging
import ssl
from collections.abc import Callable
from typing import Any

import paho.mqtt.client as mqtt
from paho.mqtt.enums import MQTTErrorCode, MQTTProtocolVersion
from paho.mqtt.packettypes import PacketTypes
from paho.mqtt.properties import Properties
from paho.mqtt.reasoncodes import ReasonCode

__all__ = ["READ_SIZE", "BufferedClient"]

READ_SIZE = 1 << 16
"""Bytes asked of the kernel per ``recv``."""

log = logging.getLogger(__name__)

_PUBLISH, _PUBACK = 0x30, 0x40
_ACCEPTED = ReasonCode(PacketTypes.PUBACK)
"""What paho passes ``on_publish`` for an MQTT 3.1.1 PUBACK (one shared, never changed)."""
_NO_PROPERTIES = Properties(PacketTypes.PUBACK)  # type: ignore[no-untyped-call]


class BufferedClient(mqtt.Client):
    """``mqtt.Client`` with buffered socket I/O; see the module docstring."""

    def __init__(self, *args: Any, buffer_writes: bool = True, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.buffer_writes = buffer_writes
        """False for paho's own network thread: reads are buffered (``loop_read`` takes all
        that came), writes go out as paho writes them."""
        self._rbuf = b""
        self._rpos = 0
        self._wbuf = bytearray()
        self._acks = bytearray()
        """PUBACKs of the current ``loop_read`` (``buffer_writes=False``)."""
        self.on_message_data: Callable[[str, bytes], None] | None = None
        """Takes each message as (topic, payload) instead of paho's ``on_message``."""

    @property
    def buffered(self) -> bool:
        """Bytes read from the socket that paho has not taken yet."""
        return self._rpos < len(self._rbuf)

    @property
    def pending(self) -> bool:
        """Bytes paho wrote that ``flush`` has not got into the socket yet."""
        return bool(self._wbuf)

    def _sock_recv(self, bufsize: int) -> bytes:
        if self._rpos >= len(self._rbuf):
            data = super()._sock_recv(READ_SIZE)  # BlockingIOError when there is nothing
            if len(data) <= bufsize:
                return data  # b"" (the peer closed) included
            self._rbuf, self._rpos = data, 0
        start = self._rpos
        self._rpos = min(start + bufsize, len(self._rbuf))
        return self._rbuf[start : self._rpos]

    def loop_read(self, max_packets: int = 1) -> MQTTErrorCode:
        """paho's, then again while packets wait in the buffer (a selector cannot see them)."""
        rc = super().loop_read(max_packets)
        while rc == MQTTErrorCode.MQTT_ERR_SUCCESS and self._sock is not None and self.buffered:
            rc = super().loop_read(max_packets)
        if self._acks:
            # paho's thread: the read's PUBACKs as one packet of paho's queue, one ``send``
            acks, self._acks = self._acks, bytearray()
            if self._sock is not None:
                self._out_packet.append(
                    {
                        "command": _PUBACK,
                        "mid": 0,
                        "qos": 1,
                        "pos": 0,
                        "to_process": len(acks),
                        "packet": acks,
                        "info": None,
                    }
                )
        return rc

    def _sock_send(self, buf: bytes | bytearray) -> int:
        if not self.buffer_writes:
            return super()._sock_send(buf)
        if self._sock is None:
            raise ConnectionError("self._sock is None")
        self._wbuf += buf
        return len(buf)

    def flush(self) -> bool:
        """Send what is pending, as far as the socket takes it; True when all went."""
        sock = self._sock
        while self._wbuf and sock is not None:
            try:
                sent = sock.send(self._wbuf)
            except (BlockingIOError, ssl.SSLWantReadError, ssl.SSLWantWriteError):
                return False
            except OSError:
                self._wbuf.clear()  # the connection is gone; paho notices on its next read
                return True
            del self._wbuf[:sent]
        return not self._wbuf

    def _sock_close(self) -> None:
        with contextlib.suppress(OSError, ssl.SSLError):
            self.flush()
        self._wbuf.clear()
        self._rbuf, self._rpos = b"", 0
        super()._sock_close()

    def _packet_read(self) -> MQTTErrorCode:
        """One packet: a whole PUBLISH or PUBACK from the buffer here, the rest by paho."""
        if self._in_packet["command"] != 0 or self._protocol == MQTTProtocolVersion.MQTTv5:
            return super()._packet_read()
        if self._rpos >= len(self._rbuf):
            try:
                data = super()._sock_recv(READ_SIZE)
            except BlockingIOError:
                return MQTTErrorCode.MQTT_ERR_AGAIN
            except OSError as e:
                log.debug("mqtt: failed to receive on socket: %s", e)
                return MQTTErrorCode.MQTT_ERR_CONN_LOST
            if not data:
                return MQTTErrorCode.MQTT_ERR_CONN_LOST
            self._rbuf, self._rpos = data, 0
        buf, start, end = self._rbuf, self._rpos, len(self._rbuf)
        command = buf[start]
        kind = command & 0xF0
        if not (kind == _PUBACK or (kind == _PUBLISH and command & 0x06 in (0x00, 0x02))):
            return super()._packet_read()  # QoS 2 and everything else: paho's way
        length, shift, at = 0, 0, start + 1
        while True:
            if at >= end or shift > 21:
                return super()._packet_read()  # not all here yet (or malformed: paho says so)
            byte = buf[at]
            at += 1
            length |= (byte & 0x7F) << shift
            shift += 7
            if not byte & 0x80:
                break
        if at + length > end:
            return super()._packet_read()
        self._rpos = at + length
        body = buf[at : at + length]
        with self._msgtime_mutex:
            self._last_bytes_received = mqtt.time_func()
        if kind == _PUBACK:
            return self._puback(body)
        return self._publish(command, body)

    def _handle_on_message(self, message: mqtt.MQTTMessage) -> None:
        """A message paho read itself (cut across reads, QoS 2): to ``on_message_data`` too."""
        handler = self.on_message_data
        if handler is None:
            super()._handle_on_message(message)
            return
        try:
            topic = message.topic
        except UnicodeDecodeError:
            log.warning("mqtt: dropped a message on a topic that is not UTF-8")
            return
        with self._in_callback_mutex:
            handler(topic, bytes(message.payload))

    def _puback(self, body: bytes) -> MQTTErrorCode:
        if len(body) != 2:
            return MQTTErrorCode.MQTT_ERR_PROTOCOL
        mid = body[0] << 8 | body[1]
        with self._out_message_mutex:
            if mid in self._out_messages:
                return self._do_on_publish(mid, _ACCEPTED, _NO_PROPERTIES)
        return MQTTErrorCode.MQTT_ERR_SUCCESS

    def _publish(self, command: int, body: bytes) -> MQTTErrorCode:
        qos = (command >> 1) & 0x03
        name_end = 2 + (body[0] << 8 | body[1]) if len(body) >= 2 else len(body) + 1
        payload_at = name_end + (2 if qos else 0)
        if payload_at > len(body):
            return MQTTErrorCode.MQTT_ERR_PROTOCOL
        raw_topic, payload = body[2:name_end], body[payload_at:]
        handler = self.on_message_data
        if handler is None:
            message = mqtt.MQTTMessage(body[name_end] << 8 | body[name_end + 1] if qos else 0)
            message._topic = raw_topic
            message.qos, message.retain, message.dup = qos, bool(command & 1), bool(command & 8)
            message.payload = payload
            message.timestamp = mqtt.time_func()
            self._handle_on_message(message)
        else:
            try:
                topic = raw_topic.decode("utf-8")
            except UnicodeDecodeError:
                log.warning("mqtt: dropped a message on a topic that is not UTF-8")
            else:
                with self._in_callback_mutex:
                    handler(topic, payload)
        if qos and not self._manual_ack:
            puback = bytes((_PUBACK, 2, body[name_end], body[name_end + 1]))
            if self.buffer_writes:
                self._wbuf += puback  # the owner flushes ``pending``
            else:
                self._acks += puback  # queued at the end of ``loop_read``
        return MQTTErrorCode.MQTT_ERR_SUCCESS
