"""Speed of the bare plants: simulated seconds per wall-clock second, stepped at 20 Hz.

Each plant is trimmed at 181.23 ft/s, 3,000 ft and held at its trim controls for
``SIMULATED_S`` seconds (trim excluded from the timing); then the JSBSim plant's slowest trim
over the envelope (minimum-thrust to maximum level speed, 0-15,000 ft: the fast low corner is
where JSBSim's engine steady-state search used to diverge). Prints the figures; no assertions.
Run: ``python benchmarks/bench_plant.py``.
"""

from __future__ import annotations

import time

import numpy as np

from controller.assumed.envelope import max_level_speed_fps, min_thrust_speed_fps
from controller.assumed.params import load_params
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.model_plant import ModelPlant

SIMULATED_S = 120.0


def speed(plant) -> float:
    """Simulated seconds per wall second of ``plant`` over ``SIMULATED_S``."""
    info = plant.trim(181.23, 3000.0)
    steps = int(round(SIMULATED_S / plant.dt_s))
    start = time.perf_counter()
    for _ in range(steps):
        plant.step(info.throttle_norm, info.elevator_rad)
    return steps * plant.dt_s / (time.perf_counter() - start)


def slowest_trim_s(plant, altitudes_ft=(0.0, 5000.0, 10000.0, 15000.0), n: int = 5) -> tuple[float, float, float]:
    """``(wall s, V_fps, h_ft)`` of the slowest of ``plant``'s trims across the envelope."""
    p = load_params()
    worst = (0.0, float("nan"), float("nan"))
    for h_ft in altitudes_ft:
        for V_fps in np.linspace(float(min_thrust_speed_fps(h_ft, p)), max_level_speed_fps(h_ft, p), n):
            start = time.perf_counter()
            plant.trim(float(V_fps), h_ft)
            worst = max(worst, (time.perf_counter() - start, float(V_fps), h_ft))
    return worst


def main() -> None:
    for name, make in (("jsbsim", JSBSimPlant), ("model", ModelPlant)):
        start = time.perf_counter()
        plant = make()
        plant.trim(181.23, 3000.0)
        setup_s = time.perf_counter() - start
        print(f"{name:7s} {speed(plant):10.0f} simulated s per wall s at 20 Hz  (load + trim {setup_s * 1e3:.0f} ms)")
    wall_s, V_fps, h_ft = slowest_trim_s(JSBSimPlant())
    print(f"jsbsim  slowest trim over the envelope {wall_s * 1e3:.0f} ms (at {V_fps:.1f} ft/s, {h_ft:.0f} ft)")


if __name__ == "__main__":
    main()
