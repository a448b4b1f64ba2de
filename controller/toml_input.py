"""Reading a TOML input file: every way it can fail to be read as one line naming the file.

Missing, a folder, unreadable (permissions, a symlink loop, a name longer than the system
allows), larger than ``MAX_FILE_BYTES``, not UTF-8, nested too deep, or not TOML: each is the
caller's error type with one line. A UTF-8 byte-order mark (which some editors write) is
accepted and dropped. Used for the scenarios and campaigns (``fdm_bridge.flight.tomlio``) and
the aircraft's files (``assumed_model.toml``, ``design.toml``, ``plant.toml``).
"""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path
from typing import get_args

from pydantic import BaseModel

try:
    import fcntl
except ImportError:  # Windows: no named pipes of this kind
    fcntl = None

MAX_FILE_BYTES = 1_000_000  # an input file is a few hundred bytes to a few kilobytes
MAX_NESTING = 32  # arrays and tables nested deeper than any input file needs
_AT_LINE = re.compile(r"\(at line (\d+), column \d+\)")
_SHOWN_CHARS = 60  # of the line a parse error is at


def _parse_error(text: str, exc: tomllib.TOMLDecodeError) -> str:
    """tomllib's message and the line it is at (tomllib names only the line's number: a key
    given twice was "Cannot overwrite a value (at line 3, column 16)")."""
    found = _AT_LINE.search(str(exc))
    lines = text.splitlines()
    if found is None or not 1 <= int(found.group(1)) <= len(lines):
        return str(exc)
    line = lines[int(found.group(1)) - 1].strip()
    shown = line if len(line) <= _SHOWN_CHARS else f"{line[:_SHOWN_CHARS - 3]}..."
    return f"{exc}: {shown!r}"


def _depth(text: str) -> int:
    """Upper bound on the bracket/brace nesting of ``text`` (strings not excluded: an over-estimate
    only for files with many brackets inside strings, which no input file has)."""
    depth = deepest = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth = max(depth - 1, 0)
    return deepest


def _opened(path: Path):
    """``path`` opened for reading without waiting for a writer: a named pipe nothing writes to
    reads as empty instead of blocking the command forever (one a process writes to, as
    ``acfc run <(...)`` gives, is read as it is written)."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    if fcntl is not None:
        fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
    return os.fdopen(fd, "rb")


def read_toml(path: Path, error: type[Exception], what: str) -> dict:
    """Parse ``path``; raises ``error`` with one line naming the file when it cannot be read
    (``what`` names the kind of file: ``scenario``, ``campaign``, ``aircraft model``)."""
    path = Path(path)
    try:
        with _opened(path) as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except (FileNotFoundError, NotADirectoryError):
        raise error(f"{path}: {what} file not found") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder; a {what} file (TOML) is needed") from None
    except OSError as exc:  # permissions, symlink loops, over-long names, devices
        raise error(f"{path}: cannot read the {what} file ({exc.strerror or exc})") from None
    if len(raw) > MAX_FILE_BYTES:
        raise error(f"{path}: larger than {MAX_FILE_BYTES} bytes; a {what} file is a short TOML text")
    try:
        text = raw.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError:
        raise error(f"{path}: not a UTF-8 text file") from None
    if _depth(text) > MAX_NESTING:
        raise error(f"{path}: arrays or tables nested more than {MAX_NESTING} deep")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML ({_parse_error(text, exc)})") from None
    except RecursionError:
        raise error(f"{path}: arrays or tables nested too deep") from None


def section_model(model: type[BaseModel], loc) -> type[BaseModel] | None:
    """The pydantic model of the table at pydantic location ``loc`` of a file whose schema is
    ``model`` (``()``: the file's own), or None where ``loc`` is no table (for an unknown key's
    message: the keys allowed there)."""
    for part in loc:
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        model = next((t for t in (field.annotation, *get_args(field.annotation))
                      if isinstance(t, type) and issubclass(t, BaseModel)), None)
        if model is None:
            return None
    return model


def allowed_keys(model: type[BaseModel], table_loc, hidden=()) -> str | None:
    """What an unknown key's message says is allowed in the table at pydantic location
    ``table_loc`` of a file whose schema is ``model``: ``"allowed sections: ..."`` for the
    file's own table, ``"allowed keys here: ..."`` for a section; None where ``table_loc`` is
    no table or allows no key (``hidden``: fields the loader sets, never the file)."""
    section = section_model(model, table_loc)
    keys = [k for k in section.model_fields if k not in hidden] if section is not None else []
    if not keys:
        return None
    return f"allowed {'sections' if len(table_loc) == 0 else 'keys here'}: {', '.join(keys)}"
