"""Wall time of the whole design phase (trim, linearise, PI-LQR at every design point).

Run: ``python benchmarks/bench_design.py``. Prints the best of several runs on one core
(set ``OMP_NUM_THREADS=1`` / ``OPENBLAS_NUM_THREADS=1`` for a strict one-core figure);
no assertions.
"""

from __future__ import annotations

import time

from controller.assumed.envelope import flight_envelope
from controller.assumed.params import load_params
from controller.design.config import load_design_config
from controller.design.phase import run_design

REPEATS = 5


def main() -> None:
    params, cfg = load_params(), load_design_config()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        design = run_design(params, cfg)
        times.append(time.perf_counter() - start)
    start = time.perf_counter()
    flight_envelope(params)
    envelope_s = time.perf_counter() - start
    print(f"design phase ({len(design.points)} points, {cfg.lqr.time} LQR): best {min(times):.3f} s, "
          f"median {sorted(times)[REPEATS // 2]:.3f} s over {REPEATS} runs")
    print(f"envelope table for the figure (41 altitudes): {envelope_s:.3f} s")


if __name__ == "__main__":
    main()
