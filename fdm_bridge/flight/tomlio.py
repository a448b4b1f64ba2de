"""Reading the TOML input files (scenarios, campaigns): one reader, one error mapping, one key-path formatter.

Every way a file can fail to be read becomes one line naming the file: missing, a folder,
unreadable (permissions, a symlink loop, a name longer than the system allows), larger
than ``MAX_FILE_BYTES``, not UTF-8, nested too deep, or not TOML. A UTF-8 byte-order mark
(which some editors write) is accepted and dropped.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

MAX_FILE_BYTES = 1_000_000  # a scenario or campaign file is a few hundred bytes
MAX_NESTING = 32  # arrays and tables nested deeper than any input file needs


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


def read_toml(path: Path, error: type[Exception], what: str) -> dict:
    """Parse ``path``; raises ``error`` with one line naming the file when it cannot be read
    (``what`` names the kind of file: ``scenario``, ``campaign``)."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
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
        raise error(f"{path}: not valid TOML ({exc})") from None
    except RecursionError:
        raise error(f"{path}: arrays or tables nested too deep") from None


def key_path(loc) -> str:
    """``('fault', 1, 'scale') -> 'fault[1].scale'``."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _shown(value) -> str:
    """A value quoted in an error, cut short so the message stays one readable line."""
    text = repr(value).replace("\n", " ")
    return text if len(text) <= 60 else text[:57] + "..."


def pydantic_message(err: dict, allowed_keys) -> tuple[str, str]:
    """``(key path, message)`` of one pydantic error (``ValidationError.errors()[i]``).

    Parameters
    ----------
    err : dict
        The error.
    allowed_keys : callable
        ``parent location -> the keys allowed there`` (for an unknown key).
    """
    loc = err["loc"]
    kind = err["type"]
    if kind == "extra_forbidden":
        return key_path(loc), f"unknown key; allowed keys here: {allowed_keys(loc[:-1])}"
    if kind == "missing":
        return key_path(loc), "required key is missing"
    if kind == "value_error":  # our validators' messages already quote the value
        return key_path(loc), err["msg"].removeprefix("Value error, ")
    if kind == "finite_number":
        return key_path(loc), f"must be a finite number (no nan or inf), got {_shown(err['input'])}"
    return key_path(loc), f"{err['msg']}, got {_shown(err['input'])}"
