"""paho's MQTT client with its socket reads and writes buffered, for ``Link(driver="loop")``.

paho reads a packet with three or more ``recv`` calls (the command byte, each byte of the
remaining length, then the rest) and writes each packet with its own ``send``. A loop that
drives a hundred connections through a burst pays that per message: a loop turn per packet
and, on a machine shared with the broker, a possible switch to the broker on every ``send``.
Here one ``recv`` takes whatever the kernel has (``READ_SIZE``) and paho's small reads are
served from it; ``send`` only collects the bytes, and the owner calls ``flush`` once it has
queued what it wants to queue (``Link`` does at the end of the loop turn): one system call for
the orders of a burst, or a PUBACK and the state it answers with.

The buffered bytes are the socket's: a closed socket drops them, after a last try to send what
is pending (paho closes the socket right after writing a DISCONNECT). Only for a loop that
calls ``loop_read`` while ``buffered`` is true (the selector cannot see these bytes), so not
for paho's own network thread. Overrides paho 2.2's private ``_sock_recv``, ``_sock_send``
and ``_sock_close`` (paho-mqtt is pinned to that version).
"""

from __future__ import annotations

import contextlib
import ssl
from typing import Any

import paho.mqtt.client as mqtt

__all__ = ["READ_SIZE", "BufferedClient"]

READ_SIZE = 1 << 16
"""Bytes asked of the kernel per ``recv``."""


class BufferedClient(mqtt.Client):
    """``mqtt.Client`` with buffered socket I/O; see the module docstring."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._rbuf = b""
        self._rpos = 0
        self._wbuf = bytearray()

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

    def _sock_send(self, buf: bytes | bytearray) -> int:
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
