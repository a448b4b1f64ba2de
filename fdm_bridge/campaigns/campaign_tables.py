"""A campaign's result tables, rebuilt from its run files: ``campaign.csv`` (a row per run and
law), ``campaign_summary.csv`` (a row per law), the success criterion of a run and the
figures (``fdm_bridge.campaigns.campaign`` describes the columns).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from fdm_bridge.campaigns.campaign_file import Campaign
from fdm_bridge.campaigns.campaign_plan import RUN_FOLDER, Task
from fdm_bridge.flight.logs import atomic_write_text
from fdm_bridge.flight.metrics import SUMMARY_KEYS, TRACKING_KEYS

SSE_LIMIT_GAMMA_DEG = 0.05
SSE_LIMIT_V_FPS = 0.2
#: Tracking-nMAE bounds of a turbulent run (``fdm_bridge.flight.metrics``). Flight path: a law that
#: ignored a step held from t = 0 would score 1, so 0.5 asks it to remove at least half of that
#: error. Speed, uncommanded in the shipped campaigns and so relative to its 0.5 ft/s floor: a mean
#: error of 5 ft/s, under 3 % of case 1's 181 ft/s trim and below the mean longitudinal gust of
#: light MIL-F-8785C turbulence at 3000 ft (0.8 sigma_u, sigma_u = 7.2 ft/s), so a law must reject
#: part of the gusts.
NMAE_LIMIT_GAMMA = 0.5
NMAE_LIMIT_V = 10.0
#: Summary keys that are not campaign.csv metrics (already columns, or machine-dependent).
_NOT_METRICS = ("scenario", "law", "plant", "wall_time_s")


def succeeded(summary: dict, turbulent: bool = False) -> bool:
    """Completed, not stalled, and within the bounds (``fdm_bridge.campaigns.campaign``).

    The bounds are on the steady-state errors in still air, on the tracking nMAE of both
    channels in turbulence (``turbulent``), where gusts make the end-of-run error meaningless.
    """
    if turbulent:
        keys, limits = ("V_nmae", "gamma_nmae"), (NMAE_LIMIT_V, NMAE_LIMIT_GAMMA)
    else:
        keys, limits = ("V_sse_fps", "gamma_sse_deg"), (SSE_LIMIT_V_FPS, SSE_LIMIT_GAMMA_DEG)
    values = [summary.get(k) for k in keys]
    return bool(summary.get("completed") and not summary.get("stalled") and None not in values
                and all(abs(v) <= limit for v, limit in zip(values, limits)))


def campaign_table(campaign: Campaign, folder: Path) -> pd.DataFrame:
    """``campaign.csv`` as a table, from the run files (every task must have one)."""
    rows = []
    for r in campaign.runs:
        for law in campaign.laws:
            record = json.loads((folder / RUN_FOLDER / f"{Task(r.index, law).stem}.json").read_text())
            summary = record.get("summary") or {}
            row = {"run": r.index, "law": law, "plant": campaign.plant, "status": record["status"],
                   "error": record.get("error", ""), **r.values,
                   "success": succeeded(summary, r.scenario.plant.turbulence != "none")}
            row.update({k: v for k, v in summary.items() if k not in _NOT_METRICS})
            rows.append(row)
    table = pd.DataFrame(rows)
    metrics = [k for k in SUMMARY_KEYS if k not in _NOT_METRICS]
    for k in (*metrics, *TRACKING_KEYS):  # columns of the contract even when every run failed
        if k not in table:
            table[k] = np.nan
    first = ["run", "law", "plant", "status", "error", *campaign.keys, "success", *metrics]
    return table[first + [c for c in table.columns if c not in first]]


def _completed_costs(table: pd.DataFrame, law: str) -> pd.Series:
    """Total cost of each run ``law`` completed, indexed by run."""
    t = table[(table["law"] == law) & (table["completed"] == True)]  # noqa: E712 (NaN for failed runs)
    return t.set_index("run")["cost_total"].astype(float)


def summary_table(campaign: Campaign, table: pd.DataFrame) -> pd.DataFrame:
    """``campaign_summary.csv``: a row per law (module docstring)."""
    numeric = [k for k in campaign.keys if pd.api.types.is_numeric_dtype(table[k]) and k != "plant.seed"]
    pinn = _completed_costs(table, "pinn") if "pinn" in campaign.laws else None
    rows = []
    for law in campaign.laws:
        t = table[table["law"] == law]
        completed = t[t["completed"] == True]  # noqa: E712 (NaN for failed runs)
        cost = completed["cost_total"].astype(float)
        row = {"law": law, "runs": len(t), "failed": int((t["status"] != "ok").sum()),
               "completed": len(completed), "stalled": int((t["stalled"] == True).sum()),  # noqa: E712
               "successes": int(t["success"].sum()), "success_rate": float(t["success"].mean()),
               "cost_median": float(cost.median()) if len(cost) else np.nan,
               "cost_p90": float(cost.quantile(0.9)) if len(cost) else np.nan}
        row.update({f"{k}_median": float(completed[k].astype(float).median()) if len(completed) else np.nan
                    for k in TRACKING_KEYS})
        if pinn is not None:  # J / J_pinn on the runs both completed
            ratio = (_completed_costs(table, law) / pinn).dropna()
            row["cost_vs_pinn_median"] = float(ratio.median()) if len(ratio) else np.nan
            row["cost_vs_pinn_p95"] = float(ratio.quantile(0.95)) if len(ratio) else np.nan
        for key in numeric:
            for label, part in (("succeeded", t[t["success"]]), ("other", t[~t["success"]])):
                row[f"{key} {label} min"] = float(part[key].min()) if len(part) else np.nan
                row[f"{key} {label} max"] = float(part[key].max()) if len(part) else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def write_outputs(campaign: Campaign, folder: Path) -> pd.DataFrame:
    """Write campaign.csv, campaign_summary.csv and the figures; return the summary table."""
    from fdm_bridge.campaigns.campaign_plots import write_campaign_figures

    table = campaign_table(campaign, folder)
    summary = summary_table(campaign, table)
    atomic_write_text(folder / "campaign.csv", table.to_csv(index=False, float_format="%.9g", lineterminator="\n"))
    atomic_write_text(folder / "campaign_summary.csv",
                      summary.to_csv(index=False, float_format="%.6g", lineterminator="\n"))
    write_campaign_figures(table, campaign.keys, campaign.laws, folder, campaign.name)
    return summary
