"""Writing files so that a reader never sees half of one, and writers take turns.

Every output of the bim package goes through ``atomic_write``: the bytes land in a temporary
file in the same directory, are flushed to disk, then renamed over the target. A failure
before the rename leaves the target untouched (or absent).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from sitetwin.errors import FileFormatError

__all__ = ["atomic_write", "locked", "sha256_bytes", "sha256_file"]


def atomic_write(path: str | Path, data: bytes) -> None:
    """Replace ``path`` with ``data`` in one rename (temp file + fsync + ``os.replace``).

    OS errors (no such directory, no permission) become a one-line ``FileFormatError``.
    """
    target = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as e:
        raise FileFormatError(f"cannot write: {e.strerror or e}", path=str(target)) from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException as e:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(e, OSError):
            raise FileFormatError(f"cannot write: {e.strerror or e}", path=str(target)) from None
        raise


@contextlib.contextmanager
def locked(path: str | Path) -> Iterator[None]:
    """Hold an exclusive lock on ``path`` (a ``.lock`` file beside it) while in the block.

    The lock serialises read-modify-write cycles of one model across threads and processes;
    readers need none, since writes are atomic renames.
    """
    lock_path = Path(path).with_name(Path(path).name + ".lock")
    with open(lock_path, "a+b") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
