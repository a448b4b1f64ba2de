"""Fly every thesis scenario with every law on both plants; print the README's results table.

Run from the repository root: ``python tools/thesis_results.py [OUT]`` (default
``acfc-out/thesis``). Each plant's outputs go to ``OUT/<plant>/<scenario>/`` exactly as
``acfc compare`` writes them; the table printed at the end (Markdown) is the one in the
README, so every number there comes from this command. Takes about a minute.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from controller.config import load_design_config
from controller.design import run_design
from controller.laws import LAW_NAMES
from controller.params import load_params
from fdm_bridge.flights import compare
from fdm_bridge.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ("design_point", "interpolation_point", "case1_elevator", "case2_thrust", "case3_cm", "case3_cdk",
             "case4_stall")
COLUMNS = {
    "cost_total": "cost J", "V_overshoot_pct": "V overshoot %", "gamma_overshoot_pct": "gamma overshoot %",
    "V_settling_s": "V settling s", "gamma_settling_s": "gamma settling s", "V_sse_fps": "V sse ft/s",
    "gamma_sse_deg": "gamma sse deg", "min_V_fps": "min V ft/s", "max_alpha_deg": "max alpha deg",
    "stalled": "stalled",
}


def _cell(value) -> str:
    if isinstance(value, bool) or value is None or (isinstance(value, float) and pd.isna(value)):
        return "-" if value is None or (isinstance(value, float) and pd.isna(value)) else str(value).lower()
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def main(out: Path) -> None:
    design = run_design(load_params(), load_design_config())
    tables = []
    for plant in ("jsbsim", "model"):
        for name in SCENARIOS:
            scenario = load_scenario(ROOT / "scenarios" / "thesis" / f"{name}.toml", design.params)
            tables.append(compare(scenario, list(LAW_NAMES), plant, design, out / plant))
            print(f"flown {name} on {plant}", file=sys.stderr)
    table = pd.concat(tables, ignore_index=True)
    header = ["scenario", "plant", "law", *COLUMNS.values()]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for _, row in table.iterrows():
        cells = [row["scenario"], row["plant"], row["law"], *(_cell(row[c]) for c in COLUMNS)]
        print("| " + " | ".join(str(c) for c in cells) + " |")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("acfc-out/thesis"))
