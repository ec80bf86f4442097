"""One MQTT connection (paho-mqtt in its own network thread, or driven by the asyncio loop),
bridged into an asyncio loop.

paho reconnects by itself after the broker goes away; every (re)connect resubscribes and
calls ``on_connect`` so the owner can resend what was not acknowledged. Callbacks run on the
asyncio loop, never on paho's thread, so the owner needs no locks. QoS 1 throughout.

Messages reach the loop in batches: paho's thread queues each one and wakes the loop only when
the queue was empty, so a burst costs one wake-up, not one per message. Either driver reads
through ``buffered.BufferedClient``: one ``recv`` for all the kernel holds, and whole PUBLISH
and PUBACK packets taken from it without paho's per-packet objects (in a 5-round bench the
adapter's process and the emulator each used 15-25 % less CPU a round). (Driving paho from the
loop itself, without the thread, was tried and measured slower on 2 busy cores: the thread does
the socket work in parallel with the loop's Python.)

``driver="loop"`` has no thread: the asyncio loop watches the socket and calls paho's
``loop_read``/``loop_write``/``loop_misc`` itself (paho's external event loop), reconnecting
with the same backoff. It is for processes with many connections — the robot emulator runs
a hundred vehicles, each its own connection, on one loop instead of a hundred paho threads
that take the GIL from each other for every packet. Callbacks then run straight from the
read, and ``stop``/``drop`` must be called on the loop (``close``/``abort`` work in either
mode). The TCP connect and TLS handshake run in a worker thread, so a broker that does not
answer never stalls the loop. Its socket I/O is buffered (``buffered.BufferedClient``): one
``recv`` serves every packet the kernel holds, and what the loop turn queued (the PUBACKs of a
read and the state that answers them) goes out in one ``send``. The adapter keeps
``driver="thread"``: measured against the loop on 2 busy cores, the thread doing the socket
work beside the loop's Python wins.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import socket
import ssl
import threading
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import paho.mqtt.client as mqtt
from paho.mqtt.enums import CallbackAPIVersion
from paho.mqtt.properties import Properties
from paho.mqtt.reasoncodes import ReasonCode

from sitetwin.errors import SiteTwinError
from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings
from sitetwin.fleet.vda5050.buffered import BufferedClient

__all__ = ["BrokerError", "Link", "Will"]

log = logging.getLogger(__name__)

QOS = 1
MAX_INFLIGHT = 1000
"""QoS 1 messages sent and not yet acknowledged by the broker. paho's default of 20 holds a
burst of orders to a large fleet back by a broker round trip per 20 messages."""


_NAME_MISMATCH = (62, 64)
"""OpenSSL's X509_V_ERR_HOSTNAME_MISMATCH and X509_V_ERR_IP_ADDRESS_MISMATCH."""


def _tls_reason(e: BaseException) -> str:
    """A failed TLS handshake in words a person can act on."""
    if isinstance(e, ssl.SSLCertVerificationError):
        why = str(e.verify_message or e.reason or e).rstrip(".")
        if e.verify_code in _NAME_MISMATCH:
            hint = "connect by a name the certificate holds, or skip the check (tls_insecure)"
        else:
            hint = "check ca_file: it must hold the CA that signed the broker's certificate"
        return f"TLS: the broker's certificate is not trusted ({why}); {hint}"
    if isinstance(e, ssl.SSLError):
        if "CERTIFICATE_REQUIRED" in str(e.reason):
            return "TLS: the broker wants a client certificate (cert_file, key_file)"
        return f"TLS handshake failed ({e.reason or e})"
    return f"TLS handshake failed ({e})"


def _tls_context(tls: TlsSettings, on_error: Callable[[str], None]) -> ssl.SSLContext:
    """The context for ``tls``; ``on_error`` hears why a handshake failed (paho only says
    that the connection failed)."""
    try:
        ctx = ssl.create_default_context(cafile=str(tls.ca_file) if tls.ca_file else None)
        if tls.cert_file is not None:
            ctx.load_cert_chain(str(tls.cert_file), str(tls.key_file) if tls.key_file else None)
    except (OSError, ssl.SSLError) as e:
        raise BrokerError(f"cannot load the TLS files: {e}") from None
    if tls.insecure:
        ctx.check_hostname = False

    class ClosingSSLSocket(ssl.SSLSocket):
        """Closes itself when the TLS handshake fails (paho would leave it open)."""

        def do_handshake(self, block: bool = False) -> None:
            try:
                super().do_handshake(block)
            except BaseException as e:
                on_error(_tls_reason(e))
                self.close()
                raise

        def recv(self, buflen: int = 1024, flags: int = 0) -> bytes:
            try:
                return super().recv(buflen, flags)
            except (ssl.SSLWantReadError, ssl.SSLWantWriteError):
                raise
            except ssl.SSLError as e:  # TLS 1.3: a refused client certificate comes after
                on_error(_tls_reason(e))  # the handshake, with the broker's first bytes
                raise

    ctx.sslsocket_class = ClosingSSLSocket
    return ctx


def _no_delay(_client: mqtt.Client, _userdata: object, sock: object) -> None:
    """Send small packets at once: with Nagle's algorithm a PUBACK followed by a PUBLISH
    waits for the peer's delayed ACK (tens of milliseconds per message)."""
    if isinstance(sock, socket.socket):
        with contextlib.suppress(OSError):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)


class BrokerError(SiteTwinError):
    """The broker cannot be reached or refused us (bad credentials, TLS, ACL)."""


@dataclass(frozen=True)
class Will:
    """The last will the broker publishes if this connection breaks without a goodbye."""

    topic: str
    payload: bytes | Callable[[], bytes]
    """The bytes, or a function that makes them afresh before every (re)connect: a VDA 5050
    will carries a headerId and a timestamp, and the same bytes left again after a reconnect
    are, to a receiver, a duplicate of the will it saw at the first break (and dropped)."""
    retain: bool = True


class Link:
    """A QoS 1 MQTT session that survives broker restarts. See the module docstring."""

    def __init__(
        self,
        broker: BrokerSettings,
        *,
        on_message: Callable[[str, bytes], None],
        on_connect: Callable[[], None] | None = None,
        on_disconnect: Callable[[str], None] | None = None,
        subscriptions: Sequence[str] = (),
        will: Will | None = None,
        client_id: str | None = None,
        loop: asyncio.AbstractEventLoop | None = None,
        driver: Literal["thread", "loop"] = "thread",
    ) -> None:
        self.broker = broker
        self._loop = loop or asyncio.get_running_loop()
        self._on_message = on_message
        self._on_connect = on_connect
        self._on_disconnect = on_disconnect
        self._subscriptions = list(subscriptions)
        self.client_id = client_id or f"sitetwin-{uuid.uuid4().hex[:12]}"
        self.connected = False
        self.connects = 0
        self.last_error: str | None = None
        self._up = asyncio.Event()
        self._refusal = asyncio.Event()
        self._started = False
        self._incoming: list[tuple[str, bytes]] = []
        self._incoming_lock = threading.Lock()
        self._tls_error: str | None = None
        self.driver = driver
        self._sock: socket.socket | None = None
        """The socket the loop watches (``driver="loop"``)."""
        self._misc: asyncio.TimerHandle | None = None
        self._retry: asyncio.TimerHandle | None = None
        self._delay_s = 0.0
        self._flush_due = False
        self._reading = False
        """Inside ``_readable``: what is sent now waits for the end of the read."""
        self._writing = False
        """The loop watches the socket for room to write the rest."""
        self._connecting = False
        """``_connect_blocking`` runs in a worker thread."""
        self._opened: socket.socket | None = None
        """The socket it opened, for ``_connect_done``."""
        c = BufferedClient(
            CallbackAPIVersion.VERSION2,
            client_id=self.client_id,
            clean_session=True,
            protocol=mqtt.MQTTv311,
            buffer_writes=driver == "loop",
        )
        if broker.username is not None:
            password = broker.password.get_secret_value() if broker.password else None
            c.username_pw_set(broker.username, password)
        if broker.tls is not None:
            c.tls_set_context(_tls_context(broker.tls, self._tls_failed))
            if broker.tls.insecure:
                c.tls_insecure_set(True)
        self._will = will
        c.max_inflight_messages_set(MAX_INFLIGHT)
        c.reconnect_delay_set(1, broker.reconnect_max_s)
        c.on_connect = self._paho_connect
        c.on_disconnect = self._paho_disconnect
        c.on_connect_fail = self._paho_connect_fail
        c.on_socket_open = _no_delay
        if will is not None and callable(will.payload) and driver == "thread":
            c.on_pre_connect = self._arm_will  # in paho's thread, before each connect
        c.on_message_data = self._message_data
        if driver == "loop":
            c.on_socket_open = self._socket_open
            c.on_socket_close = self._socket_close
            c.on_socket_register_write = self._want_write
            c.on_socket_unregister_write = self._written
        self._client = c
        if will is not None and not callable(will.payload):
            c.will_set(will.topic, will.payload, qos=QOS, retain=will.retain)

    def _arm_will(self, *_: object) -> None:
        """Give paho a will made afresh for the next CONNECT (``Will.payload`` a function)."""
        will = self._will
        if will is not None and callable(will.payload):
            self._client.will_set(will.topic, will.payload(), qos=QOS, retain=will.retain)

    # -- control (asyncio side) ----------------------------------------------------------------

    def start(self) -> None:
        """Connect in the background (retrying until the broker answers)."""
        if self._started:
            return
        self._started = True
        self._client.connect_async(self.broker.host, self.broker.port, self.broker.keepalive_s)
        if self.driver == "loop":
            self._loop.call_soon(self._try_connect)
        else:
            self._client.loop_start()

    async def wait_connected(self, timeout_s: float) -> None:
        """Return once connected; ``BrokerError`` with the reason as soon as the broker refuses
        us (credentials, ACL), or after the timeout if it never answers."""
        waits = [asyncio.ensure_future(e.wait()) for e in (self._up, self._refusal)]
        try:
            await asyncio.wait(waits, timeout=timeout_s, return_when=asyncio.FIRST_COMPLETED)
        finally:
            for w in waits:
                w.cancel()
            await asyncio.gather(*waits, return_exceptions=True)
        if not self._up.is_set():
            why = self.last_error or "no answer"
            raise BrokerError(f"cannot connect to the MQTT broker at {self.broker.url}: {why}")

    @property
    def waiting(self) -> bool:
        """Messages paho's thread has read that the loop has not handed over yet."""
        return bool(self._incoming)

    def publish(self, topic: str, payload: bytes, *, retain: bool = False) -> None:
        """Send at QoS 1; while disconnected paho queues it (owners resend on reconnect too).

        ``driver="loop"``: it goes into the socket now (with the PUBACKs waiting for the end
        of the turn: a vehicle's answer to an order and the order's PUBACK leave together);
        sent from a message handler, at the end of the turn with the read's PUBACKs."""
        now = self.driver == "loop" and not self._reading
        if now:
            self._flush_due = True  # no flush at the end of the turn as well: we do it here
        self._client.publish(topic, payload, qos=QOS, retain=retain)
        if now:
            self._flush()

    def publish_and_wait(
        self, topic: str, payload: bytes, *, retain: bool = False, timeout_s: float = 2.0
    ) -> None:
        """Send and wait (blocking) until the broker has it; for goodbyes before a disconnect.
        Not with ``driver="loop"`` (it would block the loop that must read the broker's
        answer): use ``publish_confirmed``."""
        if self.driver == "loop":
            raise RuntimeError("publish_and_wait blocks the loop that drives this link")
        info = self._client.publish(topic, payload, qos=QOS, retain=retain)
        if self.connected:
            with contextlib.suppress(RuntimeError, ValueError):
                info.wait_for_publish(timeout_s)

    async def publish_confirmed(
        self, topic: str, payload: bytes, *, retain: bool = False, timeout_s: float = 2.0
    ) -> None:
        """``publish_and_wait`` without blocking the loop (either driver)."""
        if self.driver == "thread":
            await asyncio.to_thread(
                self.publish_and_wait, topic, payload, retain=retain, timeout_s=timeout_s
            )
            return
        info = self._client.publish(topic, payload, qos=QOS, retain=retain)
        deadline = self._loop.time() + timeout_s
        while self.connected and not info.is_published() and self._loop.time() < deadline:
            await asyncio.sleep(0.005)

    def stop(self) -> None:
        """Disconnect cleanly (no last will) and end the network thread. Blocks briefly
        (``driver="loop"``: sends the DISCONNECT and returns; call it on the loop)."""
        if not self._started:
            return
        self._started = False
        self._client.disconnect()
        if self.driver == "loop":
            self._cancel_timers()
            if self._sock is not None:
                self._flush()  # the DISCONNECT now; paho closes (and flushes) the socket after it
        else:
            self._client.loop_stop()
        self.connected = False

    def drop(self) -> None:
        """End the connection without a goodbye, as a crash would: the broker sends the will.

        Blocks up to a second (paho's network loop notices the stop between reads;
        ``driver="loop"``: closes the socket at once; call it on the loop).
        """
        if not self._started:
            return
        self._started = False
        if self.driver == "loop":
            self._cancel_timers()
            watched, self._sock = self._sock, None
            if watched is not None:
                self._unwatch(watched)
                watched.close()
        else:
            self._client.loop_stop()
            sock = self._client.socket()
            if sock is not None:
                sock.close()
        self.connected = False

    async def close(self) -> None:
        """``stop`` without blocking the loop (either driver)."""
        if self.driver == "loop":
            self.stop()
        else:
            await asyncio.to_thread(self.stop)

    async def abort(self) -> None:
        """``drop`` without blocking the loop (either driver)."""
        if self.driver == "loop":
            self.drop()
        else:
            await asyncio.to_thread(self.drop)

    # -- the loop as paho's network loop (driver="loop") ---------------------------------------

    def _try_connect(self) -> None:
        """paho's ``reconnect`` in a worker thread: the TCP connect and the TLS handshake
        block (up to paho's connect timeout for a broker that does not answer), the loop
        must not. Its socket joins the loop in ``_connect_done``."""
        self._retry = None
        if not self._started or self._sock is not None or self._connecting:
            return
        self._arm_will()  # on the loop, not in the worker thread
        try:
            future = self._loop.run_in_executor(None, self._connect_blocking)
        except RuntimeError:  # the loop is shutting down
            return
        self._connecting = True
        future.add_done_callback(self._connect_done)

    def _connect_blocking(self) -> bool:
        try:
            self._client.reconnect()
        except OSError:  # refused, unreachable, TLS (ssl.SSLError is an OSError)
            return False
        return True

    def _connect_done(self, future: asyncio.Future[bool]) -> None:
        self._connecting = False
        opened, self._opened = self._opened, None
        ok = not future.cancelled() and future.exception() is None and future.result()
        if not ok or opened is None:
            self._failed()
            self._reconnect_later()
            return
        if not self._started:  # stopped or dropped meanwhile
            opened.close()
            return
        self._sock = opened
        self._loop.add_reader(opened, self._readable)
        self._flush()  # the CONNECT
        if self._misc is None:
            self._misc = self._loop.call_later(1.0, self._housekeep)

    def _reconnect_later(self) -> None:
        if not self._started or self._retry is not None:
            return
        self._delay_s = min(max(1.0, 2 * self._delay_s), float(self.broker.reconnect_max_s))
        self._retry = self._loop.call_later(self._delay_s, self._try_connect)

    def _housekeep(self) -> None:
        """Keepalive pings and their timeout, once a second (paho's ``loop_misc``)."""
        self._misc = None
        if not self._started:
            return
        if self._sock is not None:
            self._client.loop_misc()
        self._misc = self._loop.call_later(1.0, self._housekeep)

    def _cancel_timers(self) -> None:
        for t in (self._misc, self._retry):
            if t is not None:
                t.cancel()
        self._misc = self._retry = None

    def _socket_open(self, client: mqtt.Client, userdata: object, sock: object) -> None:
        """(In ``_connect_blocking``'s thread: the loop takes the socket in ``_connect_done``.)"""
        _no_delay(client, userdata, sock)
        if isinstance(sock, socket.socket):
            self._opened = sock

    def _socket_close(self, _client: mqtt.Client, _userdata: object, sock: object) -> None:
        if isinstance(sock, socket.socket):
            self._unwatch(sock)
            if sock is self._sock:
                self._sock = None

    def _unwatch(self, sock: socket.socket) -> None:
        self._writing = False
        with contextlib.suppress(ValueError, OSError):  # already closed
            self._loop.remove_reader(sock)
            self._loop.remove_writer(sock)

    def _want_write(self, _client: mqtt.Client, _userdata: object, sock: object) -> None:
        """paho has a packet to send: send it, with whatever else this loop turn queues, at
        the end of the turn (``_flush``)."""
        if not isinstance(sock, socket.socket) or sock is not self._sock or self._reading:
            return  # (``_readable`` sees to it when the read is done)
        self._flush_soon()

    def _flush_soon(self) -> None:
        if self._flush_due:
            return
        try:
            self._loop.call_soon(self._flush)
        except RuntimeError:  # the loop is closed: we are shutting down, send it now
            self._flush()
            return
        self._flush_due = True

    def _flush(self) -> None:
        self._flush_due = False
        sock = self._sock
        if sock is None:
            return
        self._client.loop_write()  # paho's queue into the buffer (and its bookkeeping)
        self._send_buffered(sock)

    def _send_buffered(self, sock: socket.socket) -> None:
        """Into the socket; the loop finishes it when the socket's buffer is full."""
        client = self._client
        assert isinstance(client, BufferedClient)
        done = client.flush()
        if sock is not self._sock:
            return
        if done and not client.want_write():
            self._unwrite(sock)
        elif not self._writing:
            self._writing = True
            self._loop.add_writer(sock, self._write_more)

    def _unwrite(self, sock: socket.socket) -> None:
        if self._writing:
            self._writing = False
            with contextlib.suppress(ValueError, OSError):
                self._loop.remove_writer(sock)

    def _write_more(self) -> None:
        sock = self._sock
        if sock is not None:
            self._client.loop_write()
            self._send_buffered(sock)

    def _written(self, client: mqtt.Client, _userdata: object, sock: object) -> None:
        if isinstance(sock, socket.socket) and sock is self._sock:
            if isinstance(client, BufferedClient) and client.pending:
                return  # ``_send_buffered`` removes the writer once the buffer is out
            self._unwrite(sock)

    def _readable(self) -> None:
        client = self._client
        assert isinstance(client, BufferedClient)
        sock = self._sock
        self._reading = True
        try:
            client.loop_read()
            # packets already read into the buffer, or decrypted bytes TLS holds: the selector
            # sees neither
            while (
                sock is not None
                and sock is self._sock
                and (client.buffered or (isinstance(sock, ssl.SSLSocket) and sock.pending() > 0))
            ):
                client.loop_read()
        finally:
            self._reading = False
        if self._sock is not None and (client.pending or client.want_write()):
            self._flush_soon()  # the PUBACKs, with what the handlers sent and will send

    # -- paho's thread -------------------------------------------------------------------------

    def _post(self, fn: Callable[..., None], *args: object) -> None:
        if self.driver == "loop":  # we are on the loop already
            fn(*args)
            return
        with contextlib.suppress(RuntimeError):  # the loop is closed: we are shutting down
            self._loop.call_soon_threadsafe(fn, *args)

    def _paho_connect(
        self,
        client: mqtt.Client,
        _userdata: object,
        _flags: mqtt.ConnectFlags,
        reason: ReasonCode,
        _properties: Properties | None,
    ) -> None:
        if reason.is_failure:
            self._post(self._refused, str(reason))
            return
        if self._subscriptions:
            client.subscribe([(s, QOS) for s in self._subscriptions])
        self._post(self._connected)

    def _paho_connect_fail(self, _client: mqtt.Client, _userdata: object) -> None:
        # (driver="loop": never called, ``_try_connect`` calls ``_failed`` itself)
        self._post(self._failed)

    def _tls_failed(self, reason: str) -> None:
        self._tls_error = reason  # read on the loop by ``_failed``, posted after this

    def _paho_disconnect(
        self,
        _client: mqtt.Client,
        _userdata: object,
        _flags: mqtt.DisconnectFlags,
        reason: ReasonCode,
        _properties: Properties | None,
    ) -> None:
        self._post(self._disconnected, str(reason))
        if self.driver == "loop":
            self._reconnect_later()  # nothing when we stopped or dropped

    def _message_data(self, topic: str, payload: bytes) -> None:
        """A message read (``BufferedClient.on_message_data``): ``driver="loop"``, straight to
        the owner; ``driver="thread"``, queued for the loop."""
        if self.driver == "loop":
            try:
                self._on_message(topic, payload)
            except Exception:  # one message must not keep the rest from the owner
                log.exception("mqtt %s: error handling a message on %s", self.client_id, topic)
            return
        with self._incoming_lock:
            self._incoming.append((topic, payload))
            if len(self._incoming) > 1:
                return  # the loop has been woken for the batch already
        self._post(self._deliver)

    # -- back on the loop ----------------------------------------------------------------------

    def _deliver(self) -> None:
        """Hand every queued message to the owner, in the order they came."""
        while True:
            with self._incoming_lock:
                batch, self._incoming = self._incoming, []
            if not batch:
                return
            for topic, payload in batch:
                try:
                    self._on_message(topic, payload)
                except Exception:  # one message must not keep the rest from the owner
                    log.exception("mqtt %s: error handling a message on %s", self.client_id, topic)

    def _refused(self, reason: str) -> None:
        self.last_error = f"refused: {reason}"
        self._refusal.set()
        log.warning(
            "mqtt %s: broker %s refused the connection: %s", self.client_id, self.broker.url, reason
        )

    def _failed(self) -> None:
        tls, self._tls_error = self._tls_error, None
        self.last_error = tls or "connection failed (nothing listening, network, or TLS handshake)"
        if tls is not None:
            self._refusal.set()  # retrying will not make the certificate trusted

    def _connected(self) -> None:
        self._delay_s = 0.0
        self.connected = True
        self.connects += 1
        self.last_error = None
        self._up.set()
        if self._on_connect is not None:
            self._on_connect()

    def _disconnected(self, reason: str) -> None:
        if self._tls_error is not None and not self.connected:
            self._failed()  # refused by TLS after the handshake (no client certificate)
        was = self.connected
        self.connected = False
        self._up.clear()
        if was:
            log.info("mqtt %s: lost the broker at %s (%s)", self.client_id, self.broker.url, reason)
        if self._on_disconnect is not None:
            self._on_disconnect(reason)
