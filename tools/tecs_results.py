"""TECS head to head: every thesis scenario and the extended scenarios, flown on JSBSim by
``tecs``, ``scheduled``, ``pinn`` and ``adaptive``; prints one Markdown table.

Run from the repository root: ``python tools/tecs_results.py [OUT]`` (default
``acfc-out/tecs``). The scenarios are ``scenarios/thesis/*.toml`` then ``scenarios/*.toml``;
each one's outputs go to ``OUT/<scenario>/`` exactly as ``acfc compare`` writes them
(logs, summaries, overlaid figures, ``comparison.csv``), so every number in the table comes
from this command. Columns as in ``tools/thesis_results.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from controller.design.aircraft import aircraft_design
from fdm_bridge.flight.flights import compare
from fdm_bridge.flight.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
LAWS = ("tecs", "scheduled", "pinn", "adaptive")
PLANT = "jsbsim"
COLUMNS = {
    "cost_total": "cost J", "V_overshoot_pct": "V overshoot %", "gamma_overshoot_pct": "gamma overshoot %",
    "V_settling_s": "V settling s", "gamma_settling_s": "gamma settling s", "V_sse_fps": "V sse ft/s",
    "gamma_sse_deg": "gamma sse deg", "min_V_fps": "min V ft/s", "max_alpha_deg": "max alpha deg",
    "stalled": "stalled",
}


def scenario_paths() -> list[Path]:
    """The thesis scenarios, then the extended ones, each group sorted by file name."""
    folder = ROOT / "scenarios"
    return sorted((folder / "thesis").glob("*.toml")) + sorted(folder.glob("*.toml"))


def _cell(value) -> str:
    if value is None or (isinstance(value, float) and pd.isna(value)):
        return "-"
    if isinstance(value, bool):
        return str(value).lower()
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def markdown_table(table: pd.DataFrame) -> str:
    """The comparison rows as a Markdown table (scenario, law, then ``COLUMNS``)."""
    header = ["scenario", "law", *COLUMNS.values()]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, row in table.iterrows():
        cells = [row["scenario"], row["law"], *(_cell(row[c]) for c in COLUMNS)]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines)


def main(out: Path) -> None:
    design = aircraft_design()
    tables = []
    for path in scenario_paths():
        scenario = load_scenario(path, design.params)
        tables.append(compare(scenario, list(LAWS), PLANT, design, out))
        print(f"flown {scenario.name} on {PLANT}", file=sys.stderr)
    print(markdown_table(pd.concat(tables, ignore_index=True)))


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("acfc-out/tecs"))
