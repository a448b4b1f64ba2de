"""The input files' errors as one line (scenarios, campaigns): the key path of a value and
pydantic's message with what is allowed. The files are read by ``controller.toml_input``.
"""

from __future__ import annotations


#: The member types a union's errors add to their location (``values[0].float``: a number
#: of ``list[float | int | str]`` that is not finite); no key of a file is named so.
_UNION_MEMBERS = frozenset({"float", "int", "str"})


#: The longest key path an error shows (a file's keys are a few words; an unknown key of 900,000
#: characters was echoed whole).
_MAX_SHOWN_KEY = 100


def key_path(loc) -> str:
    """``('fault', 1, 'scale') -> 'fault[1].scale'``; a union's member types left out, a path
    longer than ``_MAX_SHOWN_KEY`` characters cut short."""
    out = ""
    for part in loc:
        if part not in _UNION_MEMBERS:
            out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out if len(out) <= _MAX_SHOWN_KEY else out[:_MAX_SHOWN_KEY - 3] + "..."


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
