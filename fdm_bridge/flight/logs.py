"""Flight logs, run summaries, comparison tables and figures on disk, each written atomically.

A file is written to a temporary name (``.<name>.<random>.tmp``) in its destination folder
and renamed into place (``os.replace``, atomic on POSIX and Windows), so a crash never leaves
a half-written file under its final name; :func:`remove_stale_temporaries` removes what a
killed process left. Files get the mode the umask gives a new file (the temporary file's
private mode is not kept).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Callable

import pandas as pd

from fdm_bridge.flight.metrics import SUMMARY_KEYS
from fdm_bridge.flight.output_folder import OutputError

TEMPORARY_PATTERN = ".*.tmp"


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: What :func:`atomic_write`'s temporary name adds to a file's (``.`` + name + ``.XXXXXXXX.tmp``).
_TEMPORARY_EXTRA_CHARS = 14
_NAME_MAX = 255  # the file systems acfc writes to (ext4, XFS, APFS, NTFS) allow 255 characters a name


def check_file_name(path: Path) -> None:
    """Refuse to write ``path`` where something other than a file has its name (a folder, which
    the rename cannot replace, or a device or pipe, which it would), or whose name, with the
    temporary name's extra characters, is longer than a file name may be (two aircraft names
    of 100 characters in a figure's name): OutputError, one line."""
    if len(path.name.encode()) + _TEMPORARY_EXTRA_CHARS > _NAME_MAX:
        raise OutputError(f"--out {path.parent}: the file name {path.name[:40]}... is {len(path.name)} characters, "
                          f"over the {_NAME_MAX - _TEMPORARY_EXTRA_CHARS} a file acfc writes may have; allowed: "
                          f"shorter aircraft or scenario names")
    if path.exists() and not path.is_file():
        kind = "a folder" if path.is_dir() else "not a regular file"
        raise OutputError(f"--out {path}: is {kind}, where acfc writes a file; allowed: remove or rename it")


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(temporary path)``, then rename the temporary file to ``path`` (OutputError
    if something other than a file has its name, :func:`check_file_name`)."""
    path = Path(path)
    check_file_name(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    return atomic_write(path, lambda tmp: tmp.write_text(text, newline=""))


def remove_stale_temporaries(folder: Path) -> None:
    """Remove the temporary files a killed write left in ``folder`` (call with the folder locked)."""
    for stale in Path(folder).glob(TEMPORARY_PATTERN):
        stale.unlink(missing_ok=True)


def run_stem(law: str, plant: str) -> str:
    """``<law>-<plant>``: the file stem of a run's log and summary (interfaces.md)."""
    return f"{law}-{plant}"


def write_log(log: pd.DataFrame, path: Path) -> Path:
    """Write a flight log as CSV (full float precision, one row per control step)."""
    return atomic_write_text(path, log.to_csv(index=False, float_format="%.9g", lineterminator="\n"))


def write_summary(summary: dict, path: Path) -> Path:
    """Write a run summary as JSON (the required keys first, in the contract's order)."""
    ordered = {k: summary[k] for k in SUMMARY_KEYS} | {k: v for k, v in summary.items() if k not in SUMMARY_KEYS}
    return atomic_write_text(path, json.dumps(ordered, indent=2, allow_nan=False) + "\n")


GAP_FLOOR = 0.01  # a gap below 1 % of the PINN's cost is not a gap


def gap_closed(costs: dict) -> dict:
    """``(J_pinn - J_law) / (J_pinn - J_oracle)`` per law (issue 8), when both are flown.

    1 means the law does as well as the oracle, 0 as well as the PINN; NaN where either was
    not flown or the two costs are within ``GAP_FLOOR`` of the PINN's of each other (no gap
    to close: the ratio would be noise).
    """
    if "pinn" not in costs or "oracle" not in costs or abs(costs["pinn"] - costs["oracle"]) < GAP_FLOOR * abs(costs["pinn"]):
        return {law: float("nan") for law in costs}
    gap = costs["pinn"] - costs["oracle"]
    return {law: (costs["pinn"] - J) / gap for law, J in costs.items()}


def write_comparison(summaries: list[dict], path: Path) -> pd.DataFrame:
    """Write ``comparison.csv``: one row per law, the summary keys as columns (in the order
    of the contract), then ``gap_closed`` (issue 8), then any further keys."""
    table = pd.DataFrame(summaries)
    keys = [*SUMMARY_KEYS, *(c for c in table.columns if c not in SUMMARY_KEYS)]
    table = table[keys]
    gaps = gap_closed(dict(zip(table["law"], table["cost_total"])))
    table.insert(len(SUMMARY_KEYS), "gap_closed", [gaps[law] for law in table["law"]])
    atomic_write_text(path, table.to_csv(index=False, float_format="%.9g", lineterminator="\n"))
    return table
