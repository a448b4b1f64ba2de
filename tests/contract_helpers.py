"""Shared pieces of the contract tests (issue 16): short scenario and campaign files and the
check that a command kept the contract."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pandas as pd

from controller.assumed.params import aircraft_dir
from fdm_bridge.cli import main

ROOT = Path(__file__).resolve().parents[1]

SHORT = """\
name = "short"
duration_s = 0.5

[initial]
V_fps = 211.74
h_ft = 5000.0

[[command]]
channel = "gamma_deg"
shape = "step"
t_s = 0.0
delta = 1.0
"""

CAMPAIGN = """\
name = "camp"
scenario = "short.toml"
laws = ["lqr"]
plant = "model"
runs = 2
seed = 3

[[vary]]
key = "command[0].delta"
distribution = "uniform"
low = -1.0
high = 1.0
"""


def write(folder: Path, name: str, text: str | bytes) -> Path:
    """Write ``text`` to ``folder/name`` (bytes as they are); return the path."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def cli(argv: list[str], capsys) -> tuple[int, str]:
    """Run ``acfc`` in-process; return its exit code and stderr (stdout is discarded)."""
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def assert_bad_input(code: int, err: str, out: Path, *words: str) -> None:
    """Exit 2, one line on stderr naming ``words``, no traceback, nothing under ``out``."""
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("acfc: error: "), err
    assert "Traceback" not in err
    for word in words:
        assert word in err, (word, err)
    assert not out.exists() or not any(out.rglob("*")), sorted(out.rglob("*"))


def assert_complete_run(folder: Path, law: str, plant: str) -> dict:
    """The run's log and summary are there, complete and consistent; returns the summary."""
    log = pd.read_csv(folder / f"{law}-{plant}.csv")
    summary = json.loads((folder / f"{law}-{plant}.json").read_text())
    assert len(log) >= 1 and summary["law"] == law and summary["plant"] == plant
    assert summary["end_time_s"] == log["time_s"].iloc[-1]
    assert not list(folder.glob(".*.tmp"))
    return summary


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if v != v else ("inf" if v == float("inf") else ("-inf" if v == -float("inf") else repr(v)))
    if isinstance(v, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" for c in v) + '"'
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    return "[" + ", ".join(_toml_value(x) for x in v) + "]"


def _toml_key(k: str) -> str:
    return k if k and all(c.isalnum() or c in "_-" for c in k) and k.isascii() else _toml_value(k)


def to_toml(data: dict, prefix: str = "") -> str:
    """A TOML text of ``data`` (tables as ``[a.b]``, lists of tables as ``[[a]]``)."""
    def is_tables(v):
        return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)

    lines = [f"{_toml_key(k)} = {_toml_value(v)}" for k, v in data.items()
             if not isinstance(v, dict) and not is_tables(v)]
    for k, v in data.items():
        name = f"{prefix}{_toml_key(k)}"
        if isinstance(v, dict):
            lines += ["", f"[{name}]", to_toml(v, name + ".")]
        elif is_tables(v):
            for item in v:
                lines += ["", f"[[{name}]]", to_toml(item, name + ".")]
    return "\n".join(lines) + "\n"


#: The name of a test's copy of the stock c182 (``copy_c182``).
MINE = "my-c182"


def copy_c182(tmp_path: Path, monkeypatch) -> Path:
    """A copy of the stock c182's folder, ``MINE``, on ``$ACFC_AIRCRAFT_PATH``, to be broken by a test."""
    folder = tmp_path / "aircraft" / MINE
    shutil.copytree(aircraft_dir("c182"), folder)
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    return folder


def edit_once(path: Path, pattern: str, replacement: str) -> None:
    """Replace the first match of ``pattern`` (multi-line) in the file ``path``; it must match."""
    text, n = re.subn(pattern, replacement, path.read_text(), count=1, flags=re.MULTILINE)
    assert n == 1, pattern
    path.write_text(text)
