"""Speed of the bare plants: simulated seconds per wall-clock second, stepped at 20 Hz.

Each plant is trimmed at 181.23 ft/s, 3,000 ft and held at its trim controls for
``SIMULATED_S`` seconds (trim excluded from the timing). Prints the figures; no assertions.
Run: ``python benchmarks/bench_plant.py``.
"""

from __future__ import annotations

import time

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


def main() -> None:
    for name, make in (("jsbsim", JSBSimPlant), ("model", ModelPlant)):
        start = time.perf_counter()
        plant = make()
        plant.trim(181.23, 3000.0)
        setup_s = time.perf_counter() - start
        print(f"{name:7s} {speed(plant):10.0f} simulated s per wall s at 20 Hz  (load + trim {setup_s * 1e3:.0f} ms)")


if __name__ == "__main__":
    main()
