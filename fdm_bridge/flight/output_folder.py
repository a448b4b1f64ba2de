"""The output folder of a command: checked before any flying, and held by one process at a time.

:func:`claimed_folder` makes ``OUT/<name>/`` (or finds it), proves it writable with a probe
file, and locks it (``flock`` on the folder itself, released by the system when the process
ends, even by SIGKILL), so that a second ``acfc`` writing into the same folder is refused
with one line instead of mixing its files with the first's. Problems (``--out`` is a file,
read-only, a name too long) are a :class:`OutputError`, one line, found before anything is
flown. A folder this call made is removed again if the command stops with bad input before
writing into it.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from pathlib import Path

from controller.errors import ParameterError

LONGEST_FILE_NAME = 64  # the longest name acfc writes in a folder, temporary suffix included
PATH_MAX = 4096  # Linux's limit on a path

try:
    import fcntl
except ImportError:  # Windows: no advisory locks; concurrent commands are not detected
    fcntl = None


class OutputError(ParameterError):
    """The output folder cannot be made, written, or is in use by another acfc."""


def _make(folder: Path, option: str) -> list[Path]:
    """Create ``folder`` and its missing parents; return those made (outermost first)."""
    try:
        name_max = os.pathconf(folder.anchor or ".", "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    for part in folder.parts:
        if len(os.fsencode(part)) > name_max:
            raise OutputError(f"{option}: the name '{part[:40]}...' is longer than the {name_max} bytes "
                              f"this file system allows")
    if len(os.fsencode(str(folder.absolute()))) + LONGEST_FILE_NAME >= PATH_MAX:
        raise OutputError(f"{option} {str(folder)[:40]}...: the path is too long (files in it would pass the "
                          f"system's {PATH_MAX} bytes)")
    missing = []
    p = folder
    while not p.exists() and p != p.parent:
        missing.append(p)
        p = p.parent
    for q in [folder, *folder.parents]:
        if q.exists() and not q.is_dir():
            raise OutputError(f"{option} {folder}: {q} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{option} {folder}: cannot make the folder ({exc.strerror or exc})") from None
    return missing[::-1]


def _probe(folder: Path, option: str) -> None:
    """Write and remove a file with the longest name acfc uses: proves the folder writable."""
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix="." + "x" * (LONGEST_FILE_NAME - 16), suffix=".tmp"):
            pass
    except OSError as exc:
        reason = "a path too long" if exc.errno in (errno.ENAMETOOLONG,) else (exc.strerror or str(exc))
        raise OutputError(f"{option} {folder}: cannot write into the folder ({reason})") from None


@contextlib.contextmanager
def claimed_folder(folder: Path, option: str = "--out"):
    """Make, check and lock ``folder`` for the duration of the ``with`` block (module docstring).

    Raises
    ------
    OutputError
        The folder cannot be made or written, or another acfc holds it.
    """
    folder = Path(folder)
    made = _make(folder, option)
    try:
        _probe(folder, option)
        fd = os.open(folder, os.O_RDONLY)
        try:
            if fcntl is not None:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    raise OutputError(f"{option}: another acfc is writing into {folder}; wait for it to finish "
                                      f"or choose another --out") from None
            yield folder
        finally:
            os.close(fd)  # releases the lock
    except ParameterError:
        for p in reversed(made):  # bad input found before anything was written: leave no folder
            with contextlib.suppress(OSError):
                p.rmdir()
        raise


def check_output_file(path: Path, option: str = "--out") -> None:
    """Before a long computation, that ``path`` can be written as a file (renamed into place,
    ``fdm_bridge.flight.logs.atomic_write``): it is a regular file or nothing yet (a folder,
    a device such as ``/dev/null``, a pipe would be replaced by it), below no file, and its
    nearest existing folder is writable. Nothing is made here.

    Raises
    ------
    OutputError
        Naming the option, the path and what is allowed.
    """
    path = Path(path)
    if path.exists() and not path.is_file():
        kind = "a folder" if path.is_dir() else "not a regular file (a device, a pipe or a socket)"
        raise OutputError(f"{option} {path}: is {kind}; allowed: a file name (written, or replaced if it is a file)")
    for folder in path.absolute().parents:
        if folder.exists():
            if not folder.is_dir():
                raise OutputError(f"{option} {path}: {folder} is a file, not a folder")
            if not os.access(folder, os.W_OK | os.X_OK):
                raise OutputError(f"{option} {path}: cannot write into {folder} (permission denied)")
            return
