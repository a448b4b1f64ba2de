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

from controller.design.aircraft import aircraft_design
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.scenario import load_scenario
from fdm_bridge.flight.setup import set_up_flight

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "thesis" / "case1_elevator.toml"


class _TimedLaw:
    """Wraps a law and records the wall time of each step."""

    def __init__(self, law):
        self.law, self.times = law, []

    def __getattr__(self, name):
        return getattr(self.law, name)

    def step(self, t_s, x, h_ft, yc):
        start = time.perf_counter()
        u = self.law.step(t_s, x, h_ft, yc)
        self.times.append(time.perf_counter() - start)
        return u


def main() -> None:
    design = aircraft_design()
    scenario = load_scenario(SCENARIO, design.params)
    for law_name in ("pinn", "adaptive"):
        setup = set_up_flight(scenario, law_name, "jsbsim", design)
        law = setup.law = _TimedLaw(setup.law)
        start = time.perf_counter()
        flight = fly(setup)
        wall = time.perf_counter() - start
        steps = np.array(law.times) * 1e3
        print(f"{law_name:9s} on jsbsim, {scenario.name}: law step median {np.median(steps):.3f} ms, "
              f"90th percentile {np.percentile(steps, 90):.3f} ms over {len(steps)} steps; "
              f"run {flight.end_time_s:.1f} s simulated in {wall:.2f} s wall = {flight.end_time_s / wall:.1f} x real time")


if __name__ == "__main__":
    main()
