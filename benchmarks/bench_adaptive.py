"""Cost of one adaptive control step, and speed of a full adaptive run on JSBSim.

Flies ``scenarios/thesis/case1_elevator.toml`` on the JSBSim plant with the ``adaptive``
law, timing every ``law.step`` call (the DHP adaptation plus the control), and reports
the median and 90th-percentile step cost and the simulated seconds per wall second of the
whole run (loop, plant, law, cost, log). Run: ``python benchmarks/bench_adaptive.py``
(for a one-core figure: ``OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1``). No assertions.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from controller.assumed.params import load_params
from controller.design.config import load_design_config
from controller.design.phase import design_at, run_design
from controller.laws.registry import build_law
from controller.laws.setpoint import TrimSetPoint
from controller.online.cost import CostMeter
from fdm_bridge.flight.loop import fly, make_plant
from fdm_bridge.flight.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "thesis" / "case1_elevator.toml"


class _TimedLaw:
    """Wraps a law and records the wall time of each step."""

    def __init__(self, law):
        self.law, self.times = law, []

    def __getattr__(self, name):
        return getattr(self.law, name)

    def step(self, x, h_ft, yc):
        start = time.perf_counter()
        u = self.law.step(x, h_ft, yc)
        self.times.append(time.perf_counter() - start)
        return u


def main() -> None:
    design = run_design(load_params(), load_design_config())
    scenario = load_scenario(SCENARIO, design.params)
    init = scenario.initial
    for law_name in ("pinn", "adaptive"):
        plant = make_plant("jsbsim")
        plant.trim(init.V_fps, init.h_ft, np.radians(init.gamma_deg))
        law = _TimedLaw(build_law(law_name, design, init.V_fps, init.h_ft, plant.dt_s))
        meter = CostMeter(design_at(design, init.V_fps, init.h_ft), TrimSetPoint(design.params), plant.dt_s)
        start = time.perf_counter()
        flight = fly(scenario, law, plant, meter, design.params, plant.dt_s)
        wall = time.perf_counter() - start
        steps = np.array(law.times) * 1e3
        print(f"{law_name:9s} on jsbsim, {scenario.name}: law step median {np.median(steps):.3f} ms, "
              f"90th percentile {np.percentile(steps, 90):.3f} ms over {len(steps)} steps; "
              f"run {flight.end_time_s:.1f} s simulated in {wall:.2f} s wall = {flight.end_time_s / wall:.1f} x real time")


if __name__ == "__main__":
    main()
