"""The cost's yardstick of a flight: the design whose weights score it and the true set points.

Every law is scored with the weights of a PI-LQR designed at the initial condition
(``controller.online.cost``) against the equilibrium of the aircraft as it is from each
failure's onset (``fdm_bridge.plants.reference``).
"""

from __future__ import annotations

from controller.assumed.failures import FAILURES
from controller.assumed.params import ModelParams
from controller.design.phase import Design, design_at
from controller.laws.oracle import KnownFailure
from controller.laws.setpoint import TrimSetPoint
from controller.laws.shaping import CommandShaper
from controller.laws.trim_map import TrimMapSetPoint
from controller.online.cost import CostMeter
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.plants.factory import make_plant
from fdm_bridge.plants.reference import PlantTrimMap


def known_failures(scenario: Scenario) -> list[KnownFailure]:
    """The scenario's failures as model-parameter changes, those the catalogue says the
    oracle is told (``FailureKind.told_to_oracle``; not a stuck elevator)."""
    return [KnownFailure(f.t_s, fk.model_changes(f.value))
            for f in scenario.fault if (fk := FAILURES[f.kind]).told_to_oracle]


def true_set_points(scenario: Scenario, params: ModelParams, plant_kind: str) -> list:
    """``(t_s, set point)`` of the aircraft as it is from each failure's onset: the cost's
    yardstick (``controller.online.cost``, ``fdm_bridge.plants.reference``); ``params``: the
    assumed model of the scenario's plant aircraft (``[plant] aircraft``).

    The assumed model with the failures so far applied; on JSBSim, JSBSim's own trim with
    those failures set, the assumed model's equilibrium standing in where JSBSim has none.
    Where the failed aircraft has no equilibrium, the previous phase's set point stands in,
    and for the first phase the unfailed aircraft's. With a stuck elevator in force (a failure
    without a model parameter) JSBSim is not trimmed, and the assumed model (which does not
    model a stuck elevator) stands in: stuck where it is, it has no deflection before the flight;
    at a given one, JSBSim's trim with the surface held holds only the one speed that deflection
    trims at, and fails at every other command (0.03-0.1 s a failed trim, at every new command
    of a moving one). ``aircraft``: the JSBSim plant's.
    """
    faults = sorted(scenario.fault, key=lambda f: f.t_s)
    phases = []
    unfailed = TrimSetPoint(params)
    for t_s in [0.0] + sorted({f.t_s for f in faults if f.t_s > 0.0}):
        in_force = [f for f in faults if f.t_s <= t_s]
        for failure in known_failures(scenario):
            if failure.t_s <= t_s and (not phases or failure.t_s > phases[-1][0]):
                params = params.with_faults(**failure.changes)
        model = TrimMapSetPoint(params, fallback=phases[-1][1] if phases else unfailed)
        if plant_kind == "jsbsim" and all(FAILURES[f.kind].model_parameter is not None for f in in_force):
            reference = make_plant(plant_kind, params, aircraft=scenario.plant.aircraft)
            for f in in_force:
                reference.apply_fault(f.kind, f.value)
            identity = (plant_kind, scenario.plant.aircraft, tuple((f.kind, f.value) for f in in_force))
            phases.append((t_s, PlantTrimMap(reference, model, identity)))
        else:
            phases.append((t_s, model))
    return phases


def cost_meter(scenario: Scenario, params: ModelParams, yardstick: Design, plant_kind: str, dt_s: float,
               shaper: CommandShaper) -> CostMeter:
    """The meter of a flight: ``yardstick``'s weights at the initial condition (the plant
    aircraft's design, or another design's, to compare laws designed with other weights on
    one scale) and the true set points of the plant aircraft (assumed model ``params``) on
    ``plant_kind``; scored against the pilot's command, or with ``[cost] command = "shaped"``
    against it shaped by ``shaper`` (the laws' own, ``controller.laws.pi.control_limits``)."""
    init = scenario.initial
    return CostMeter(design_at(yardstick, init.V_fps, init.h_ft), true_set_points(scenario, params, plant_kind), dt_s,
                     shaper if scenario.cost.command == "shaped" else None)
