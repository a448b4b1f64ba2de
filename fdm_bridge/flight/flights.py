"""``acfc run`` and ``acfc compare``: fly a scenario with one or more laws and write the outputs.

Outputs go to ``OUT/<scenario name>/`` (interfaces.md): per law the flight log
``<law>-<plant>.csv`` and its summary ``<law>-<plant>.json``; the figures
(``fdm_bridge.flight.plots``) as ``<law>-<plant>-<figure>.png`` for a run and
``<plant>-<figure>.png`` (every law overlaid) for a comparison, which also writes
``comparison.csv``. Everything is validated before the first file is written.
"""

from __future__ import annotations

import time
from pathlib import Path

import pandas as pd

from controller.design.phase import Design
from controller.errors import ParameterError
from controller.laws.registry import LAW_NAMES
from fdm_bridge.flight.logs import run_stem, write_comparison, write_log, write_summary
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import PLANT_KINDS, Scenario


def check_choice(option: str, value: str, allowed) -> str:
    """Raise ParameterError (one line) unless ``value`` is one of ``allowed``."""
    if value not in allowed:
        raise ParameterError(f"{option} '{value}': unknown; allowed: {', '.join(allowed)}")
    return value


def fly_laws(scenario: Scenario, laws: list[str], plant: str, design: Design, out: Path) -> tuple[dict, list[dict]]:
    """Fly each law, write its log and summary; return the logs by law and the summaries."""
    for law in laws:
        check_choice("law", law, LAW_NAMES)
    check_choice("plant", plant, PLANT_KINDS)
    folder = Path(out) / scenario.name
    logs, summaries = {}, []
    for law in laws:
        start = time.perf_counter()
        flight = run_scenario(scenario, law, plant, design)
        wall = time.perf_counter() - start
        summary = summarize(flight, scenario.reference(), scenario.name, law, plant, wall_time_s=wall)
        write_log(flight.log, folder / f"{run_stem(law, plant)}.csv")
        write_summary(summary, folder / f"{run_stem(law, plant)}.json")
        logs[law] = flight.log
        summaries.append(summary)
    return logs, summaries


def run_one(scenario: Scenario, law: str, plant: str, design: Design, out: Path) -> dict:
    """``acfc run``: one law; returns its summary."""
    from fdm_bridge.flight.plots import write_figures

    logs, summaries = fly_laws(scenario, [law], plant, design, out)
    write_figures(logs, Path(out) / scenario.name, run_stem(law, plant), f"{scenario.name} ({law}, {plant})")
    return summaries[0]


def compare(scenario: Scenario, laws: list[str], plant: str, design: Design, out: Path) -> pd.DataFrame:
    """``acfc compare``: several laws on one plant; returns the comparison table."""
    from fdm_bridge.flight.plots import write_figures

    logs, summaries = fly_laws(scenario, laws, plant, design, out)
    folder = Path(out) / scenario.name
    write_figures(logs, folder, plant, f"{scenario.name} ({plant})")
    return write_comparison(summaries, folder / "comparison.csv")
