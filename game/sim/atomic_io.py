"""Atomic file writes: a file is either its old content or its new one, never half.

The text goes to a temporary file in the target's folder, is flushed and
fsynced, then replaces the target with :func:`os.replace` (atomic on POSIX and
Windows when both are on one file system); the folder is fsynced too where the
platform allows it. Any failure (a full disk, a read-only folder or file)
removes the temporary file, leaves the old file untouched and raises
:class:`AtomicWriteError` with a one-line message.
"""

from __future__ import annotations

import errno
import os
import tempfile


class AtomicWriteError(OSError):
    """A write that did not happen; the message is one line for the player."""


def _reason(error: OSError) -> str:
    if error.errno == errno.ENOSPC:
        return "the disk is full"
    if error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return "the file or its folder is read-only"
    if error.errno == errno.ENOENT:
        return "the folder does not exist"
    return error.strerror or type(error).__name__


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically.

    Raises
    ------
    AtomicWriteError
        When the file cannot be written; the old file, if any, is intact.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise AtomicWriteError(errno.EACCES, f"cannot save {path}: the file is read-only")
    data = text.encode("utf-8")
    temp_path = None
    try:
        descriptor, temp_path = tempfile.mkstemp(prefix=".tmp-", suffix=".part", dir=folder)
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        # mkstemp makes the file private (0600); a saved file keeps the old file's
        # mode, or gets what a plain open() would give it
        os.chmod(temp_path, _mode_for(path))
        os.replace(temp_path, path)
        temp_path = None
        _fsync_folder(folder)
    except OSError as error:
        raise AtomicWriteError(error.errno, f"cannot save {path}: {_reason(error)}") from None
    finally:
        if temp_path is not None:
            try:
                os.unlink(temp_path)
            except OSError:
                pass


def _mode_for(path: str) -> int:
    """Permission bits for ``path``: the existing file's, else 0666 less the umask."""
    try:
        return os.stat(path).st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _fsync_folder(folder: str) -> None:
    # Makes the rename itself durable; not possible on every platform.
    try:
        descriptor = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(descriptor)
    except OSError:
        pass
    finally:
        os.close(descriptor)
