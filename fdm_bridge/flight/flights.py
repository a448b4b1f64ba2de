"""``acfc run`` and ``acfc compare``: fly a scenario with one or more laws and write the outputs.

Outputs go to ``OUT/<scenario name>/`` (interfaces.md): per law the flight log
``<law>-<plant>.csv`` and its summary ``<law>-<plant>.json``; the figures
(``fdm_bridge.flight.plots``) as ``<law>-<plant>-<figure>.png`` for a run and
``<plant>-<figure>.png`` (every law overlaid) for a comparison, which also writes
``comparison-<plant>.csv`` (one per plant, so comparisons on both plants share a folder;
``<plant>`` is the plant's label, :func:`plant_label`, which names another aircraft than the
Bonanza and a design aircraft other than the plant's). Each summary names the aircraft
(``aircraft``, ``design_aircraft``).
Everything is validated before the first file is written, and the folder is checked and
locked (``fdm_bridge.flight.output_folder``) before the first flight. Before its first
write a command removes the temporary files a killed one left, and a comparison its previous
table and figures, so an interrupted one never leaves an old table beside new logs.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from controller.assumed.params import DEFAULT_AIRCRAFT, ModelParams
from controller.assumed.trim import RESIDUAL_TOL, solve_level_trim
from controller.design.phase import Design
from controller.errors import ParameterError
from controller.laws.registry import LAW_NAMES
from fdm_bridge.errors import PlantTrimError, TrimOffsetError
from fdm_bridge.flight.logs import (
    check_file_name,
    remove_stale_temporaries,
    run_stem,
    write_comparison,
    write_log,
    write_summary,
)
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.output_folder import claimed_folder
from fdm_bridge.flight.scenario import ScenarioError
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.flight.setup import plant_model, set_up_flight
from fdm_bridge.flight.yardstick import known_failures
from fdm_bridge.plants.factory import PLANT_KINDS

if TYPE_CHECKING:
    from fdm_bridge.plants.flightgear import FlightGearStream


def check_choice(option: str, value: str, allowed, note: str = "") -> str:
    """Raise ParameterError (one line, ``note`` after "unknown") unless ``value`` is one of ``allowed``."""
    if value not in allowed:
        raise ParameterError(f"{option} '{value}': unknown{note}; allowed: {', '.join(allowed)}")
    return value


def plant_label(scenario: Scenario, plant: str) -> str:
    """The plant's part of the output files' names: ``<plant>`` for the Bonanza with laws
    designed on it, ``<plant>-<aircraft>`` for another aircraft, and
    ``<plant>-<aircraft>-design-<design aircraft>`` for laws designed on another aircraft's
    model (so flights of one scenario on several aircraft share a folder)."""
    aircraft, design = scenario.plant.aircraft, scenario.design_aircraft
    if aircraft == design == DEFAULT_AIRCRAFT:
        return plant
    return f"{plant}-{aircraft}" + ("" if design == aircraft else f"-design-{design}")


def yardstick_note(scenario: Scenario, params: ModelParams) -> str | None:
    """Why the cost's yardstick is not the failed aircraft's own trim at the start, or None.

    With failures at ``t_s = 0`` that leave the aircraft no equilibrium at the initial
    condition (no thrust, no elevator authority, a stall angle below the trim's), the cost
    is scored against the unfailed aircraft's equilibrium (``fdm_bridge.flight.yardstick.true_set_points``);
    the flight is flown and this note goes into its summary (``yardstick``).
    """
    changes = {}
    for failure in known_failures(scenario):
        if failure.t_s == 0.0:
            changes.update(failure.changes)
    if not changes:
        return None
    init = scenario.initial
    _, res, _, _ = solve_level_trim(init.V_fps, init.h_ft, params.with_faults(**changes), math.radians(init.gamma_deg))
    if np.all(np.isfinite(res)) and np.max(np.abs(res)) <= RESIDUAL_TOL:
        return None
    return ("the failed aircraft has no equilibrium at the initial condition: the cost is scored against the "
            "unfailed aircraft's")


def fly_one(scenario: Scenario, law: str, plant: str, design: Design, source: str = "scenario",
            stream: FlightGearStream | None = None) -> tuple[pd.DataFrame, dict]:
    """Fly one law (sent to FlightGear by ``stream``, if given); return its log and summary
    (with the yardstick note, if any).

    Raises
    ------
    ScenarioError
        When the plant has no trim at the scenario's initial condition (``initial``), or its
        trim elevator plus a fault's ``trim_offset_deg`` is outside its travel.
    """
    start = time.perf_counter()
    try:
        flight = fly(set_up_flight(scenario, law, plant, design, stream=stream))
    except PlantTrimError as exc:  # the assumed model trims there (validated): this plant does not
        raise ScenarioError(f"{source}: 'initial': the {plant} plant has no trim at the initial condition ({exc}); "
                            f"choose initial values that this plant trims") from None
    except TrimOffsetError as exc:  # known once the plant is trimmed
        raise ScenarioError(f"{source}: {exc}") from None
    wall = time.perf_counter() - start
    summary = summarize(flight, scenario.reference(), scenario.name, law, plant, wall_time_s=wall)
    summary.update(aircraft=scenario.plant.aircraft, design_aircraft=scenario.design_aircraft)
    note = yardstick_note(scenario, plant_model(scenario, design))
    if note is not None:
        summary["yardstick"] = note
    return flight.log, summary


def fly_laws(scenario: Scenario, laws: list[str], plant: str, design: Design, folder: Path,
             source: str = "scenario", stale: tuple[str, ...] = (),
             stream: FlightGearStream | None = None) -> tuple[dict, list[dict]]:
    """Fly each law (sent to FlightGear by ``stream``, if given), write its log and summary
    into ``folder``; return the logs by law and the summaries.

    The files named in ``stale`` are removed before the first write (after the first flight,
    so that bad input found by the plant's trim leaves the folder as it was).
    """
    logs, summaries = {}, []
    for law in laws:
        log, summary = fly_one(scenario, law, plant, design, source, stream)
        if not logs:
            stems = [run_stem(each, plant_label(scenario, plant)) for each in laws]
            for name in (*stale, *(f"{stem}.{ext}" for stem in stems for ext in ("csv", "json"))):
                check_file_name(folder / name)  # before the first write: nothing written on this error
            remove_stale_temporaries(folder)
            for name in stale:
                (folder / name).unlink(missing_ok=True)
        write_log(log, folder / f"{run_stem(law, plant_label(scenario, plant))}.csv")
        write_summary(summary, folder / f"{run_stem(law, plant_label(scenario, plant))}.json")
        logs[law] = log
        summaries.append(summary)
    return logs, summaries


def _check(laws: list[str], plant: str) -> None:
    for law in laws:
        check_choice("law", law, LAW_NAMES)
    if len(set(laws)) != len(laws):
        raise ParameterError(f"law listed twice in {','.join(laws)}; give each law once")
    check_choice("plant", plant, PLANT_KINDS)


def run_one(scenario: Scenario, law: str, plant: str, design: Design, out: Path, source: str = "scenario",
            stream: FlightGearStream | None = None) -> dict:
    """``acfc run``: one law (sent to FlightGear by ``stream``, if given); returns its summary."""
    from fdm_bridge.flight.plots import FIGURES, write_figures

    _check([law], plant)
    with claimed_folder(Path(out) / scenario.name) as folder:
        label = plant_label(scenario, plant)
        for name in FIGURES:
            check_file_name(folder / f"{run_stem(law, label)}-{name}.png")
        logs, summaries = fly_laws(scenario, [law], plant, design, folder, source, stream=stream)
        write_figures(logs, folder, run_stem(law, label), f"{scenario.name} ({law}, {label})")
    return summaries[0]


def comparison_file(plant: str) -> str:
    """``comparison-<plant>.csv``: the comparison table's file name (``plant``: its label)."""
    return f"comparison-{plant}.csv"


def compare(scenario: Scenario, laws: list[str], plant: str, design: Design, out: Path,
            source: str = "scenario") -> pd.DataFrame:
    """``acfc compare``: several laws on one plant; returns the comparison table."""
    from fdm_bridge.flight.plots import FIGURES, write_figures

    _check(laws, plant)
    label = plant_label(scenario, plant)
    stale = (comparison_file(label), *(f"{label}-{name}.png" for name in FIGURES))
    with claimed_folder(Path(out) / scenario.name) as folder:
        logs, summaries = fly_laws(scenario, laws, plant, design, folder, source, stale)
        write_figures(logs, folder, label, f"{scenario.name} ({label})")
        return write_comparison(summaries, folder / comparison_file(label))
