"""The README's results tables, from runs made here.

``python tools/thesis_results.py [OUT]`` flies every thesis scenario with every law on both
plants and prints the thesis table; ``python tools/thesis_results.py --failures [OUT]`` flies
the thesis failure cases and the large failures of ``scenarios/failures/`` with ``pinn``,
``adaptive``, ``adaptive-id``, ``idhp`` and ``oracle`` on JSBSim and prints their costs and gap closed.
Run from the repository root (default OUT ``acfc-out/thesis``). Outputs go to
``OUT/<plant>/<scenario>/`` exactly as ``acfc compare`` writes them, so every number in the
README's tables comes from these commands. A few minutes each.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from controller.design.aircraft import aircraft_design
from controller.laws.registry import LAW_NAMES
from fdm_bridge.flight.flights import compare
from fdm_bridge.flight.scenario import load_scenario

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


FAILURE_LAWS = ("pinn", "adaptive", "adaptive-id", "idhp", "oracle")
LEARNING_LAWS = ("adaptive", "adaptive-id", "idhp")


def failures(out: Path) -> None:
    """The issue-8 table: cost and gap closed per law, JSBSim."""
    design = aircraft_design()
    paths = [ROOT / "scenarios" / "thesis" / f"{n}.toml" for n in SCENARIOS if n.startswith("case")]
    paths += sorted((ROOT / "scenarios" / "failures").glob("*.toml"))
    print("| scenario | " + " | ".join(f"J {law}" for law in FAILURE_LAWS) + " | oracle vs pinn | "
          + " | ".join(f"gap closed {law}" for law in LEARNING_LAWS) + " |")
    print("|" + "---|" * (2 + len(FAILURE_LAWS) + len(LEARNING_LAWS)))
    for path in paths:
        scenario = load_scenario(path, design.params)
        table = compare(scenario, list(FAILURE_LAWS), "jsbsim", design, out / "jsbsim")
        J = dict(zip(table["law"], table["cost_total"]))
        gap = dict(zip(table["law"], table["gap_closed"]))
        print(f"| {scenario.name} | " + " | ".join(f"{J[law]:.4g}" for law in FAILURE_LAWS)
              + f" | {100 * (J['oracle'] / J['pinn'] - 1):+.0f} % | "
              + " | ".join(f"{gap[law]:.2f}" for law in LEARNING_LAWS) + " |")


def main(out: Path) -> None:
    design = aircraft_design()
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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=Path("acfc-out/thesis"), help="output folder")
    parser.add_argument("--failures", action="store_true", help="the failure cases' table instead of the thesis table")
    args = parser.parse_args()
    (failures if args.failures else main)(args.out)
