"""What meeting the 10 s steady-state bounds would cost: the README's weight trade-off.

``python tools/weight_tradeoff.py [--law pinn] [--plant jsbsim]`` designs the PI-LQR with
the shipped weights (``design.toml``) and with weight sets a search found to meet
|V sse| < 0.2 ft/s and |gamma sse| < 0.05 deg at the end of the four 10 s failure cases
(``CANDIDATES``), and prints one Markdown table: Table 1 at the 37 design points; the linear
loop's worst settling time (5 % band), overshoot, elevator and throttle excursions and the
flight-path swing of a +3 ft/s step, over five design points spread across the envelope and
three steps (+3 ft/s, +2 deg, both); then, flown on the plant, the steady-state errors of
the four failure cases and the cost of every thesis scenario relative to the shipped
weights'. Every cost is scored with the shipped weights (a law designed with other weights
would otherwise be judged by its own yardstick). Run from the repository root; about a
minute.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from controller.design.aircraft import aircraft_design
from controller.design.linear_loop import output_error, step_response
from controller.design.phase import Design, run_design
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
FAILURE_CASES = ("case1_elevator", "case2_thrust", "case3_cm", "case3_cdk")
OTHER_CASES = ("design_point", "interpolation_point", "case4_stall")
#: Weight sets (Qm_diag, R0_diag, Qxi_diag) that met both bounds in all four failure cases on
#: JSBSim in a search of ~530 sets around the shipped ones (the README's findings).
CANDIDATES = {
    "Qxi [1, 2000]": ((10.0, 100.0, 10.0, 100.0), (10.0, 1.0), (1.0, 2000.0)),
    "A": ((3.0, 100.0, 10.0, 100.0), (100.0, 1.0), (0.4, 1500.0)),
    "B": ((3.0, 100.0, 10.0, 100.0), (200.0, 1.0), (0.5, 2000.0)),
    "C": ((3.0, 100.0, 10.0, 100.0), (100.0, 1.0), (0.3, 2000.0)),
}
STEPS = ((3.0, 0.0), (0.0, math.radians(2.0)), (3.0, math.radians(2.0)))  # [dV ft/s, dgamma rad]


def _five_points(design: Design):
    """Both speed ends at the lowest and highest altitude, and the thesis design point."""
    points = design.points
    chosen = []
    for h_ft in (min(p.linear.op.h_ft for p in points), max(p.linear.op.h_ft for p in points)):
        level = sorted((p for p in points if p.linear.op.h_ft == h_ft), key=lambda p: p.linear.op.V_fps)
        chosen += [level[0], level[-1]]
    chosen += [min(points, key=lambda p: abs(p.linear.op.V_fps - 211.74) + abs(p.linear.op.h_ft - 5000.0))]
    return chosen


def _settling_s(t_s, error, band) -> float:
    outside = np.nonzero(np.abs(error) > band)[0]
    if outside.size == 0:
        return 0.0
    return math.inf if outside[-1] == len(t_s) - 1 else float(t_s[outside[-1] + 1])


def linear_loop_figures(design: Design, duration_s: float = 40.0) -> dict[str, float]:
    """Worst figures of the linear closed loop over the five points and three steps."""
    worst = {"V settling s": 0.0, "V overshoot %": 0.0, "gamma settling s": 0.0, "gamma overshoot %": 0.0,
             "elevator deg": 0.0, "throttle": 0.0, "gamma swing of +3 ft/s deg": 0.0}
    for pt in _five_points(design):
        for dyc in STEPS:
            t, dx, du = step_response(pt, dyc, duration_s)
            err = output_error(dx, dyc)
            for i, name in ((0, "V"), (1, "gamma")):
                if dyc[i] == 0.0:
                    continue
                worst[f"{name} settling s"] = max(worst[f"{name} settling s"], _settling_s(t, err[:, i], 0.05 * abs(dyc[i])))
                overshoot = max(0.0, float(np.max(err[:, i] * np.sign(dyc[i])))) / abs(dyc[i]) * 100.0
                worst[f"{name} overshoot %"] = max(worst[f"{name} overshoot %"], overshoot)
            worst["elevator deg"] = max(worst["elevator deg"], math.degrees(float(np.max(np.abs(du[:, 1])))))
            worst["throttle"] = max(worst["throttle"], float(np.max(np.abs(du[:, 0]))))
            if dyc[1] == 0.0:
                swing = math.degrees(float(np.max(np.abs(err[:, 1]))))
                worst["gamma swing of +3 ft/s deg"] = max(worst["gamma swing of +3 ft/s deg"], swing)
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--law", default="pinn")
    parser.add_argument("--plant", default="jsbsim", choices=("jsbsim", "model"))
    args = parser.parse_args()
    shipped = aircraft_design()
    params, shipped_config = shipped.params, shipped.config
    sets = {"shipped": shipped}
    for label, (qm, r0, qxi) in CANDIDATES.items():
        weights = shipped_config.weights.model_copy(update={"Qm_diag": qm, "R0_diag": r0, "Qxi_diag": qxi})
        sets[label] = run_design(params, shipped_config.model_copy(update={"weights": weights}))
    rows, base_costs = [], {}
    for label, design in sets.items():
        w = design.config.weights
        row = {"weights": label, "Qm / R0 / Qxi": f"{list(w.Qm_diag)} / {list(w.R0_diag)} / {list(w.Qxi_diag)}",
               "Table 1 (37 points)": "met" if all(p.meets_handling_qualities for p in design.points) else "NOT met"}
        row.update({k: f"{v:.3g}" for k, v in linear_loop_figures(design).items()})
        for case in FAILURE_CASES + OTHER_CASES:
            scenario = load_scenario(ROOT / "scenarios" / "thesis" / f"{case}.toml", design.params)
            flight = run_scenario(scenario, args.law, args.plant, design, yardstick=shipped)
            summary = summarize(flight, scenario.reference(), scenario.name, args.law, args.plant)
            if case in FAILURE_CASES:
                row[f"{case} V / gamma sse"] = f"{summary['V_sse_fps']:+.2f} / {summary['gamma_sse_deg']:+.3f}"
            base_costs.setdefault(case, summary["cost_total"])
            row[f"{case} J"] = f"{100.0 * (summary['cost_total'] / base_costs[case] - 1.0):+.0f} %" if label != "shipped" \
                else f"{summary['cost_total']:.4g}"
        rows.append(row)
    columns = list(rows[0])
    print(f"`{args.law}` on `{args.plant}`; costs of the candidates relative to the shipped weights'\n")
    print("| " + " | ".join(columns) + " |")
    print("|" + "---|" * len(columns))
    for row in rows:
        print("| " + " | ".join(row[c] for c in columns) + " |")


if __name__ == "__main__":
    main()
