"""Campaign throughput and closed-loop speed. Prints the figures; no assertions.

1. Campaign throughput in runs per second with 1 and with 2 local workers: the same campaign
   (thesis case 1 with the elevator effectiveness drawn in 0.3..1.0, ``RUNS`` runs of
   ``DURATION_S`` s, one law, default ``adaptive`` on JSBSim) flown into a fresh temporary
   folder each time; the wall time includes starting the worker processes and each
   worker's design (what a user waits for). Each is flown twice: with an empty JSBSim trim
   store (``fdm_bridge.plants.trim_store``: a first campaign) and again with the trims the
   first left (a re-flown or resumed one). The benchmark's caches are a temporary folder
   (``ACFC_CACHE_DIR``), never the user's; its design is built before the first campaign.
2. Simulated seconds per wall second of each law on each plant: thesis case 1 flown for
   ``DURATION_S`` s after a warm-up flight; the timing includes the trim and the law's
   set-up, as a campaign run does.

Run: ``python benchmarks/bench_campaign.py [--runs N] [--law LAW] [--plant jsbsim|model]``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import tomllib
from pathlib import Path

from controller.design.aircraft import aircraft_design
from controller.design.design_cache import CACHE_DIR_ENV, cache_dir
from controller.laws.registry import LAW_NAMES
from fdm_bridge.campaigns.campaign import run_campaign
from fdm_bridge.campaigns.campaign_file import parse_campaign
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.plants.factory import PLANT_KINDS
from fdm_bridge.plants.trim_store import STORE_FILE

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "scenarios" / "thesis" / "case1_elevator.toml"
RUNS = 60
DURATION_S = 10.0


def throughput(runs: int, workers: int, law: str, plant: str) -> tuple[float, float]:
    """Runs per second and wall time (s) of a ``runs``-run campaign with ``workers`` workers."""
    spec = {"name": "bench", "scenario": str(CASE1), "laws": [law], "plant": plant, "runs": runs, "seed": 1,
            "duration_s": DURATION_S,
            "vary": [{"key": "fault[0].scale", "distribution": "uniform", "low": 0.3, "high": 1.0}]}
    campaign = parse_campaign(spec, ROOT / "benchmarks" / "bench.toml")
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_campaign(campaign, Path(out), workers=workers, progress=False)
        wall = time.perf_counter() - start
    return runs / wall, wall


def empty_trim_store() -> None:
    """Remove the benchmark's trim store (the database and SQLite's side files)."""
    for suffix in ("", "-wal", "-shm"):
        (cache_dir() / f"{STORE_FILE}{suffix}").unlink(missing_ok=True)


def law_speeds(design) -> None:
    """Print simulated s per wall s of every law on every plant (thesis case 1)."""
    data = tomllib.loads(CASE1.read_text())
    data["duration_s"] = DURATION_S
    scenario = parse_scenario(data, str(CASE1))
    print(f"\nsimulated seconds per wall second, thesis case 1, {DURATION_S:g} s (trim and law set-up included)")
    for plant in PLANT_KINDS:
        for law in LAW_NAMES:
            run_scenario(scenario, law, plant, design)  # warm-up: imports, caches
            start = time.perf_counter()
            flight = run_scenario(scenario, law, plant, design)
            wall = time.perf_counter() - start
            print(f"  {plant:7s} {law:10s} {flight.end_time_s / wall:8.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--law", default="adaptive", choices=LAW_NAMES)
    parser.add_argument("--plant", default="jsbsim", choices=PLANT_KINDS)
    args = parser.parse_args()
    os.environ[CACHE_DIR_ENV] = tempfile.mkdtemp(prefix="acfc-bench-cache-")  # inherited by the workers
    aircraft_design()  # the design cache the workers load
    rates = {}
    for workers in (1, 2):
        empty_trim_store()
        for store in ("empty", "stored"):
            rates[workers, store], wall = throughput(args.runs, workers, args.law, args.plant)
            print(f"campaign, {args.runs} runs x {DURATION_S:g} s, {args.law} on {args.plant}, {workers} worker(s), "
                  f"{store} trims: {rates[workers, store]:.2f} runs/s ({wall:.1f} s)")
    for store in ("empty", "stored"):
        print(f"speed-up with 2 workers, {store} trims: {rates[2, store] / rates[1, store]:.2f}x")
    law_speeds(aircraft_design())


if __name__ == "__main__":
    main()
