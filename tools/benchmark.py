"""The randomised benchmark of issue 15: fly every campaign of ``scenarios/campaigns/benchmark/``
and report each law against the PINN on the same runs.

    python tools/benchmark.py run OUT [--campaigns DIR] [--label LABEL] [--plant jsbsim|model]
                                      [--aircraft NAME] [--workers N]
    python tools/benchmark.py report OUT [OUT ...] [--figure PATH]

``run`` flies each campaign file of ``DIR`` (default ``scenarios/campaigns/benchmark/``, the
Bonanza's; ``benchmark-c182/`` is the stock c182's) with ``acfc campaign`` into
``OUT/<LABEL>/`` (default ``<plant>[-<aircraft>]``)
(resumable: a finished run is not flown again). ``report`` reads every ``campaign.csv`` under
the ``OUT`` folders (a law flown in two of them, the same runs drawn from the same seeds,
counts once) and prints, per plant and law: runs, completion and stall rates, runs that ended early
where the PINN completed, median and p95 of ``J / J_pinn`` (same run), the median gap closed
``(J_pinn - J) / (J_pinn - J_oracle)`` on the runs whose oracle gap ``1 - J_oracle / J_pinn``
exceeds 20 %, the medians of the tracking nMAE of gamma and V and of the control smoothness, and the median
and p95 of the tracking ratio (the nMAE of gamma plus that of V over the PINN's, same run: the
flying, without the cost's charge on the integrated error);
then ``J / J_pinn`` by turbulence level; and draws the distributions of ``J / J_pinn`` per law.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

BENCHMARK = Path(__file__).resolve().parents[1] / "scenarios" / "campaigns" / "benchmark"
ORACLE_GAP = 0.2


def run(out: Path, campaigns: Path, label: str | None, plant: str | None, aircraft: str | None,
        workers: int | None) -> None:
    """Fly every benchmark campaign with ``acfc campaign`` (module docstring)."""
    label = label or (plant or "jsbsim") + (f"-{aircraft}" if aircraft else "")
    for path in sorted(campaigns.glob("*.toml")):
        if path.name.startswith("base"):
            continue
        cmd = [sys.executable, "-m", "fdm_bridge.cli", "campaign", str(path), "--out", str(out / label)]
        cmd += ["--aircraft", aircraft] if aircraft else []
        cmd += ["--workers", str(workers)] if workers else []
        if plant:
            cmd += ["--plant", plant]
        print(" ".join(cmd[2:]), flush=True)
        subprocess.run(cmd, check=True)


def _per_run(table: pd.DataFrame) -> pd.DataFrame:
    """One row per (plant label, campaign, run, law) with ``J / J_pinn`` and the gap closed."""
    key = ["label", "campaign", "run"]
    costs = table.pivot_table(index=key, columns="law", values="cost_total", aggfunc="first")
    completed = table.pivot_table(index=key, columns="law", values="completed", aggfunc="first")
    tracking = (table.pivot_table(index=key, columns="law", values="gamma_nmae", aggfunc="first")
                + table.pivot_table(index=key, columns="law", values="V_nmae", aggfunc="first"))
    rows = []
    for law in costs.columns:
        both = (completed[law] == True) & (completed["pinn"] == True)  # noqa: E712
        ratio = (costs[law] / costs["pinn"]).where(both)
        frame = pd.DataFrame({"law": law, "ratio": ratio, "tracking_ratio": (tracking[law] / tracking["pinn"]).where(both),
                              "early": completed[law].notna() & (completed[law] != True)  # noqa: E712
                              & (completed["pinn"] == True)})  # noqa: E712
        if "oracle" in costs.columns:
            gap = costs["pinn"] - costs["oracle"]
            big = (gap > ORACLE_GAP * costs["pinn"]) & both & (completed["oracle"] == True)  # noqa: E712
            frame["gap_closed"] = ((costs["pinn"] - costs[law]) / gap).where(big)
        rows.append(frame.reset_index())
    return pd.concat(rows, ignore_index=True)


def load(outs: list[Path]) -> pd.DataFrame:
    """Every ``campaign.csv`` under ``outs``, labelled with its plant folder and campaign."""
    frames = []
    for out in outs:
        for path in sorted(out.glob("*/*/campaign.csv")):
            t = pd.read_csv(path)
            t["label"], t["campaign"] = path.parent.parent.name, path.parent.name
            frames.append(t)
    if not frames:
        raise SystemExit(f"no campaign.csv under {', '.join(map(str, outs))}")
    return pd.concat(frames, ignore_index=True).drop_duplicates(["label", "campaign", "run", "law"])


def report(outs: list[Path], figure: Path | None) -> pd.DataFrame:
    """Print the tables of the module docstring; draw the figure; return the per-law table."""
    table = load(outs)
    per_run = _per_run(table)
    rows = []
    for (label, law), t in table.groupby(["label", "law"], sort=False):
        r = per_run[(per_run["label"] == label) & (per_run["law"] == law)]
        done = t[t["completed"] == True]  # noqa: E712
        rows.append({
            "plant": label, "law": law, "runs": len(t), "completed": t["completed"].eq(True).mean(),
            "stalled": t["stalled"].eq(True).mean(), "ended_early_where_pinn_completed": int(r["early"].sum()),
            "J/J_pinn median": r["ratio"].median(), "J/J_pinn p95": r["ratio"].quantile(0.95),
            "worse_than_pinn_by_3pct": int((r["ratio"] > 1.03).sum()),
            "tracking/pinn median": r["tracking_ratio"].median(), "tracking/pinn p95": r["tracking_ratio"].quantile(0.95),
            "gap_closed median": r["gap_closed"].median() if "gap_closed" in r else np.nan,
            "gap_runs": int(r["gap_closed"].notna().sum()) if "gap_closed" in r else 0,
            "gamma_nmae": done["gamma_nmae"].median(), "V_nmae": done["V_nmae"].median(),
            "throttle_smooth": done["throttle_smoothness"].median(),
            "elevator_smooth_deg2": done["elevator_smoothness_deg2"].median(),
        })
    summary = pd.DataFrame(rows)
    pd.set_option("display.width", 250)
    print(summary.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    turb = table[["label", "campaign", "run", "plant.turbulence"]].drop_duplicates()
    by = per_run.merge(turb, on=["label", "campaign", "run"])
    print("\nJ / J_pinn median (p95) by turbulence level")
    cells = by.groupby(["label", "law", "plant.turbulence"])["ratio"].agg(
        lambda s: f"{s.median():.3f} ({s.quantile(0.95):.3f})")
    print(cells.unstack().to_string())
    print("\nJ / J_pinn median (p95) by campaign")
    print(by.groupby(["label", "law", "campaign"])["ratio"].agg(
        lambda s: f"{s.median():.3f} ({s.quantile(0.95):.3f})").unstack(1).to_string())
    if figure is not None:
        _figure(per_run, figure)
    return summary


def _figure(per_run: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = list(dict.fromkeys(per_run["label"]))
    laws = [law for law in dict.fromkeys(per_run["law"]) if law != "pinn"]
    fig, axes = plt.subplots(1, len(labels), figsize=(5.5 * len(labels), 4.2), squeeze=False, sharey=True)
    for ax, label in zip(axes[0], labels):
        data = [per_run[(per_run["label"] == label) & (per_run["law"] == law)]["ratio"].dropna() for law in laws]
        ax.boxplot([np.log10(d) for d in data], whis=(5, 95), showfliers=True, flierprops={"markersize": 2})
        ax.set_xticks(range(1, len(laws) + 1), laws, rotation=30)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_title(f"{label}: {len(data[0])} runs")
        ax.set_ylabel("log10 J / J_pinn (same run); whiskers 5-95 %")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("out", type=Path)
    r.add_argument("--campaigns", type=Path, default=BENCHMARK)
    r.add_argument("--label")
    r.add_argument("--plant")
    r.add_argument("--aircraft")
    r.add_argument("--workers", type=int)
    p = sub.add_parser("report")
    p.add_argument("outs", type=Path, nargs="+")
    p.add_argument("--figure", type=Path)
    args = parser.parse_args(argv)
    if args.command == "run":
        run(args.out, args.campaigns, args.label, args.plant, args.aircraft, args.workers)
    else:
        report(args.outs, args.figure)


if __name__ == "__main__":
    main()
