"""A flight's set-up, built once before its first step: plant, law, cost meter, failure
schedule, stop rules and log, assembled in that order from a scenario and a design.

The plant is the scenario's aircraft (``[plant] aircraft``), the laws are designed on
``[law] design_aircraft`` (default the same). The plant is trimmed at the scenario's initial
condition on the unfailed aircraft, in the scenario's turbulence (``[plant] turbulence`` and
``seed``) from the end of its still-air trim (and, on request, sending its flown frames to
FlightGear: ``fdm_bridge.plants.flightgear``); a fault's ``trim_offset_deg`` becomes its
``deg`` from that trim's elevator (``fdm_bridge.flight.failure_schedule.resolve_trim_offsets``);
the law is built there (the oracle told the scenario's failures) and reset; the cost is scored
on the yardstick's weights (``fdm_bridge.flight.yardstick``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from controller.assumed.params import ModelParams, aircraft_dir, load_params
from controller.design.aircraft import aircraft_design
from controller.design.phase import Design
from controller.errors import ParameterError
from controller.laws.pi import control_limits
from controller.laws.registry import ControlLaw, build_law
from controller.online.cost import CostMeter
from fdm_bridge.flight.commands import ReferenceGenerator
from fdm_bridge.flight.failure_schedule import FaultSchedule, resolve_trim_offsets
from fdm_bridge.flight.flight_log import FlightLog
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.flight.stop_rules import StopRules
from fdm_bridge.flight.yardstick import cost_meter, known_failures
from fdm_bridge.plants.factory import make_plant
from fdm_bridge.plants.plant import CONTROL_DT_S, Plant

if TYPE_CHECKING:
    from fdm_bridge.plants.flightgear import FlightGearStream


@dataclass
class FlightSetup:
    """Everything one flight steps, built before its first step.

    Attributes
    ----------
    plant : Plant
        Trimmed at the scenario's initial condition.
    law : ControlLaw
        Reset.
    meter : CostMeter
        The cost's yardstick.
    reference : ReferenceGenerator
        The pilot's command ``yc(t)``.
    faults : FaultSchedule
        The scenario's failures, applied when due.
    stops : StopRules
        When the flight stops early.
    log : FlightLog
        Room for every step's row.
    n_steps : int
        Control steps to the scenario's end time.
    dt_s : float
        Control step (the plant's).
    """

    plant: Plant
    law: ControlLaw
    meter: CostMeter
    reference: ReferenceGenerator
    faults: FaultSchedule
    stops: StopRules
    log: FlightLog
    n_steps: int
    dt_s: float

    @classmethod
    def assemble(cls, scenario: Scenario, law: ControlLaw, plant: Plant, meter: CostMeter,
                 params: ModelParams) -> FlightSetup:
        """Add a scenario's command, failures, stop rules and log to a trimmed plant, a law
        and a meter; resets the law. ``params``: the assumed model (the stall angle and
        stall speed in force, the overspeed limit)."""
        faults = FaultSchedule(scenario.fault, params)
        n_steps = scenario.n_steps(plant.dt_s)
        law.reset()
        return cls(plant, law, meter, scenario.reference(), faults, StopRules.for_flight(scenario.initial.h_ft, params),
                   FlightLog(n_steps + 1, list(faults.columns)), n_steps, plant.dt_s)


def check_design_step(design: Design, aircraft: str) -> None:
    """Raise ParameterError (one line naming ``aircraft``'s ``design.toml``) unless a discrete
    design's ``[lqr] dt_s`` is the control loop's step."""
    lqr = design.config.lqr
    if lqr.time == "discrete" and not math.isclose(lqr.dt_s, CONTROL_DT_S, rel_tol=1e-9):
        raise ParameterError(f"{aircraft_dir(aircraft) / 'design.toml'}: 'lqr.dt_s': {lqr.dt_s} s; a discrete "
                             f"design's step must be the control loop's, {CONTROL_DT_S} s")


def plant_model(scenario: Scenario, design: Design) -> ModelParams:
    """The assumed model of the scenario's plant aircraft: ``design``'s when the laws are
    designed on that aircraft, else the plant aircraft's own (envelope, stop rules, the
    ``model`` plant, the yardstick's stand-in equilibrium)."""
    if scenario.plant.aircraft == scenario.design_aircraft:
        return design.params
    return load_params(aircraft=scenario.plant.aircraft)


def set_up_flight(scenario: Scenario, law_name: str, plant_kind: str, design: Design,
                  yardstick: Design | None = None, stream: FlightGearStream | None = None) -> FlightSetup:
    """The set-up of ``scenario`` flown by the law ``law_name`` of ``design`` on ``plant_kind``
    (see the module docstring); the cost is scored with ``yardstick``'s weights (default the
    plant aircraft's design: ``design`` itself unless the laws are designed on another
    aircraft); ``stream``: send the flight to FlightGear (``jsbsim`` only)."""
    init = scenario.initial
    check_design_step(design, scenario.design_aircraft)
    params = plant_model(scenario, design)
    plant = make_plant(plant_kind, params, stream, aircraft=scenario.plant.aircraft)
    plant.set_turbulence(scenario.plant.turbulence, scenario.plant.seed)
    trimmed = plant.trim(init.V_fps, init.h_ft, math.radians(init.gamma_deg))
    scenario = scenario.model_copy(update={"fault": resolve_trim_offsets(scenario.fault, trimmed.elevator_rad,
                                                                          plant.limits)})
    dhp = scenario.law.dhp.config() if scenario.law is not None and scenario.law.dhp is not None else None
    idhp = scenario.law.idhp.config() if scenario.law is not None and scenario.law.idhp is not None else None
    law = build_law(law_name, design, init.V_fps, init.h_ft, plant.dt_s, dhp, known_failures(scenario), idhp)
    if yardstick is None:
        yardstick = design if params is design.params else aircraft_design(scenario.plant.aircraft)
    meter = cost_meter(scenario, params, yardstick, plant_kind, plant.dt_s, control_limits(design, plant.dt_s)[3])
    return FlightSetup.assemble(scenario, law, plant, meter, params)
