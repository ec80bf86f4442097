"""The processes of ``sitetwin bench mqtt`` besides itself: a mosquitto and the emulator.

``LocalBroker`` runs Debian's ``mosquitto`` on a free loopback port (anonymous, no persistence,
``TCP_NODELAY``, as the test broker) for the bench's lifetime; ``Emulator`` is
``sitetwin robot-emulator`` in its own process, as vehicles are in a real deployment, so the
vehicles' work is not counted against the adapter. ``cpu_seconds`` reads a process's CPU time
from ``/proc`` to show where the machine's time went.
"""

from __future__ import annotations

import contextlib
import os
import queue
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import IO

from sitetwin.errors import SiteTwinError

__all__ = [
    "BenchProcessError",
    "Emulator",
    "LocalBroker",
    "cpu_seconds",
    "free_port",
    "mosquitto_binary",
    "wait_port",
]


class BenchProcessError(SiteTwinError):
    """A process the bench needs is missing, did not start, or died."""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_port(
    port: int, timeout_s: float = 10.0, *, proc: subprocess.Popen[bytes] | None = None
) -> None:
    """Return once something listens on 127.0.0.1:``port``; ``BenchProcessError`` if ``proc``
    (the process that should) exits first or nothing listens within ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc is not None and proc.poll() is not None:
            raise BenchProcessError(f"{proc.args!r} exited with code {proc.returncode}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.02)
    raise BenchProcessError(f"nothing listens on port {port} after {timeout_s:g} s")


def mosquitto_binary() -> str | None:
    """Where mosquitto is installed (Debian puts it in /usr/sbin), None if it is not."""
    return shutil.which("mosquitto") or (
        "/usr/sbin/mosquitto" if Path("/usr/sbin/mosquitto").exists() else None
    )


def _mosquitto() -> str:
    found = mosquitto_binary()
    if found is None:
        raise BenchProcessError(
            "mosquitto is not installed (apt-get install mosquitto, or pass --broker URL)"
        )
    return found


def cpu_seconds(pid: int | None) -> float | None:
    """User + system CPU seconds of a process so far (None where /proc cannot tell)."""
    if pid is None:
        return None
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class LocalBroker:
    """A throw-away mosquitto on 127.0.0.1 (see the module docstring)."""

    def __init__(self, workdir: Path) -> None:
        self.dir = workdir
        self.port = free_port()
        self.process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"mqtt://127.0.0.1:{self.port}"

    @property
    def pid(self) -> int | None:
        return self.process.pid if self.process is not None else None

    def start(self) -> None:
        binary = _mosquitto()
        conf = self.dir / "mosquitto.conf"
        conf.write_text(
            "# written by sitetwin bench mqtt\n"
            "persistence false\n"
            "allow_anonymous true\n"
            "log_dest stderr\n"
            "log_type error\n"
            "log_type warning\n"
            "set_tcp_nodelay true\n"
            "max_queued_messages 10000\n"
            f"listener {self.port} 127.0.0.1\n",
            encoding="utf-8",
        )
        with (self.dir / "mosquitto.log").open("ab") as log:
            self.process = subprocess.Popen(
                [binary, "-c", str(conf)], stdout=log, stderr=subprocess.STDOUT
            )
        wait_port(self.port, 10.0, proc=self.process)

    def stop(self) -> None:
        if self.process is None:
            return
        self.process.terminate()
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(5)
        self.process = None


class Emulator:
    """``python -m sitetwin.fleet.vda5050.emulator …``, ready once it prints its ready line."""

    def __init__(self, args: Sequence[str], env: dict[str, str] | None = None) -> None:
        self.args = [sys.executable, "-m", "sitetwin.fleet.vda5050.emulator", *args]
        self.output: list[str] = []
        self._lines: queue.Queue[str] = queue.Queue()
        self.process = subprocess.Popen(
            self.args,
            env={**os.environ, **(env or {})},
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        assert self.process.stdout is not None
        self._reader = threading.Thread(target=self._read, args=(self.process.stdout,), daemon=True)
        self._reader.start()

    @property
    def pid(self) -> int:
        return self.process.pid

    def _read(self, stream: IO[str]) -> None:
        for line in stream:
            self.output.append(line.rstrip())
            self._lines.put(line)

    def wait_ready(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self._lines.get(timeout=0.1)
            except queue.Empty:
                if self.process.poll() is not None:
                    break
                continue
            if '"emulator": "ready"' in line:
                return
        tail = "\n".join(self.output[-20:])
        raise BenchProcessError(f"the robot emulator did not get ready:\n{tail}")

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        self._reader.join(5)
        if self.process.stdout is not None:
            with contextlib.suppress(OSError):
                self.process.stdout.close()
