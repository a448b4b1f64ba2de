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
from fdm_bridge.flight.metrics import SUMMARY_KEYS

SSE_LIMIT_GAMMA_DEG = 0.05
SSE_LIMIT_V_FPS = 0.2
#: Summary keys that are not campaign.csv metrics (already columns, or machine-dependent).
_NOT_METRICS = ("scenario", "law", "plant", "wall_time_s")


def succeeded(summary: dict) -> bool:
    """Completed, not stalled, and steady-state errors within the bounds (``fdm_bridge.campaigns.campaign``)."""
    V, gamma = summary.get("V_sse_fps"), summary.get("gamma_sse_deg")
    return bool(summary.get("completed") and not summary.get("stalled") and V is not None and gamma is not None
                and abs(V) <= SSE_LIMIT_V_FPS and abs(gamma) <= SSE_LIMIT_GAMMA_DEG)


def campaign_table(campaign: Campaign, folder: Path) -> pd.DataFrame:
    """``campaign.csv`` as a table, from the run files (every task must have one)."""
    rows = []
    for r in campaign.runs:
        for law in campaign.laws:
            record = json.loads((folder / RUN_FOLDER / f"{Task(r.index, law).stem}.json").read_text())
            summary = record.get("summary") or {}
            row = {"run": r.index, "law": law, "plant": campaign.plant, "status": record["status"],
                   "error": record.get("error", ""), **r.values, "success": succeeded(summary)}
            row.update({k: v for k, v in summary.items() if k not in _NOT_METRICS})
            rows.append(row)
    table = pd.DataFrame(rows)
    metrics = [k for k in SUMMARY_KEYS if k not in _NOT_METRICS]
    for k in metrics:  # columns of the contract even when every run failed
        if k not in table:
            table[k] = np.nan
    first = ["run", "law", "plant", "status", "error", *campaign.keys, "success", *metrics]
    return table[first + [c for c in table.columns if c not in first]]


def summary_table(campaign: Campaign, table: pd.DataFrame) -> pd.DataFrame:
    """``campaign_summary.csv``: a row per law (module docstring)."""
    numeric = [k for k in campaign.keys if pd.api.types.is_numeric_dtype(table[k]) and k != "plant.seed"]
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
