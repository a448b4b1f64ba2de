"""Fly every shipped scenario with every law on both plants, or compare two such flights.

A refactoring must not change what the project computes. ``fly OUT`` runs ``acfc compare``
(the user's command, so the whole path from the file to the table is exercised) on every
shipped scenario (campaign files excluded, their base scenarios included) on ``jsbsim`` and
``model``, writing ``OUT/<plant>/<scenario>/comparison.csv``. ``diff BEFORE AFTER`` reads two
such folders and reports, per scenario, law and plant, the largest relative difference of
every numeric column of the comparison tables, and exits 1 if any exceeds ``--rtol``
(default 1e-9) or a run is missing or completed differently.

Usage::

    python tools/behaviour_check.py fly before/            # on the old tree
    python tools/behaviour_check.py fly after/             # on the new tree
    python tools/behaviour_check.py diff before/ after/ [--rtol 1e-9]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
PLANTS = ("jsbsim", "model")
#: Columns that are not results of the flight (timings, names, paths).
_NOT_RESULTS = {"wall_time_s", "real_time_factor", "scenario", "law", "plant", "reason", "log", "summary"}


def shipped_scenarios() -> list[Path]:
    """Every scenario file under ``scenarios/`` (campaign files are another schema)."""
    folder = ROOT / "scenarios"
    return sorted(p for p in folder.rglob("*.toml") if "campaigns" not in p.parts or p.parent.name == "base")


def fly(out: Path) -> None:
    """Run ``acfc compare`` on every shipped scenario and plant into ``out``."""
    from fdm_bridge.cli import main

    for plant in PLANTS:
        for path in shipped_scenarios():
            with contextlib.redirect_stdout(io.StringIO()):
                code = main(["compare", str(path), "--plant", plant, "--out", str(out / plant)])
            print(f"{plant:6s} {path.relative_to(ROOT)}: exit {code}", flush=True)


def _tables(folder: Path) -> pd.DataFrame:
    frames = []
    for csv in sorted(folder.glob("*/*/comparison*.csv")):  # comparison.csv before issue 16, then per plant
        frame = pd.read_csv(csv)
        frame["plant_folder"] = csv.parent.parent.name
        frame["scenario_folder"] = csv.parent.name
        frames.append(frame)
    if not frames:
        raise SystemExit(f"{folder}: no */*/comparison.csv")
    return pd.concat(frames, ignore_index=True).set_index(["plant_folder", "scenario_folder", "law"])


def diff(before: Path, after: Path, rtol: float) -> int:
    """Print the largest relative difference per run; return 1 if any exceeds ``rtol``."""
    old, new = _tables(before), _tables(after)
    missing = old.index.symmetric_difference(new.index)
    columns = [c for c in old.columns if c in new.columns and c not in _NOT_RESULTS
               and pd.api.types.is_numeric_dtype(old[c]) and pd.api.types.is_numeric_dtype(new[c])]
    new = new.reindex(old.index)
    a, b = old[columns].to_numpy(float), new[columns].to_numpy(float)
    same_nan = np.isnan(a) & np.isnan(b)
    scale = np.maximum(np.abs(a), 1e-12)
    rel = np.where(same_nan, 0.0, np.abs(a - b) / scale)
    rel = np.where(np.isnan(rel), np.inf, rel)
    worst = rel.max(axis=1)
    worst_col = [columns[i] for i in rel.argmax(axis=1)]
    report = pd.DataFrame({"max_rel_diff": worst, "column": worst_col}, index=old.index)
    with pd.option_context("display.max_rows", None, "display.width", 200):
        print(report.to_string(float_format=lambda v: f"{v:.2e}"))
    bad = report[report["max_rel_diff"] > rtol]
    print(f"\n{len(report)} runs compared on {len(columns)} columns; {len(bad)} differ by more than {rtol:g}; "
          f"{len(missing)} present in only one folder")
    return int(len(bad) > 0 or len(missing) > 0)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_fly = sub.add_parser("fly", help="fly every shipped scenario, every law, both plants")
    p_fly.add_argument("out", type=Path)
    p_diff = sub.add_parser("diff", help="compare two folders written by fly")
    p_diff.add_argument("before", type=Path)
    p_diff.add_argument("after", type=Path)
    p_diff.add_argument("--rtol", type=float, default=1e-9)
    args = parser.parse_args(argv)
    if args.command == "fly":
        fly(args.out)
        return 0
    return diff(args.before, args.after, args.rtol)


if __name__ == "__main__":
    sys.exit(main())
