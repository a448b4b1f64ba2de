"""Scenario files (interfaces.md, "Scenario file"): TOML, validated, unknown keys rejected.

A scenario is an initial trimmed condition, any number of commands (``fdm_bridge.flight.commands``)
and any number of failures (``controller.assumed.failures``), each at its own time. Every error is a
:class:`ScenarioError` whose message is one line naming the file, the key (``fault[1].scale``)
and what is allowed. The schema's models are ``fdm_bridge.flight.scenario_schema``, the rules
across fields ``fdm_bridge.flight.scenario_checks``.

Rules beyond the types (decisions written down here):

* times (``t_s``) are >= 0 and **before** ``duration_s``: an event at or after the end could
  never act, so it is taken for a mistake;
* the commanded speed, trim speed plus the sum of the speed commands at every control step,
  stays between the clean stall speed (eq 72) and the maximum level speed of the assumed
  model at the initial altitude (``controller.assumed.envelope``), and so does the initial speed;
* the commanded flight-path angle stays within the loop's envelope limit
  (``fdm_bridge.flight.limits.GAMMA_LIMIT_DEG``);
* fault values obey the catalogue (``FailureKind.value_error``: ``scale >= 0``, ``cl_alpha``
  needs ``0 < scale <= 2``, ``alpha_stall`` needs ``deg > 0``, ``elevator_stuck`` takes ``deg``
  within the elevator travel, ``trim_offset_deg`` that keeps the assumed model's trim
  deflection at the initial condition inside it, or nothing); each fault carries only its
  kind's keys, and at most one of ``deg`` and ``trim_offset_deg`` (the plant's own trim plus
  the offset is checked again once it is trimmed);
* bounds that keep a file's cost finite: ``duration_s`` at most ``MAX_DURATION_S``, at most
  ``MAX_ITEMS`` commands and as many faults, a ``name`` of at most ``MAX_NAME_LENGTH``
  characters (it names a folder);
* a sine's ``period_s`` is at least ``MIN_SINE_STEPS`` control steps (a shorter one is
  aliased by the 20 Hz loop: a period of two steps samples zero), and a ramp's or doublet's
  ``duration_s`` at least one control step;
* the initial condition is a trim of the assumed model within the controls' limits (throttle
  0..1, elevator travel, alpha below the stall); if not, the error gives the flight-path
  angles this aircraft can trim at that speed and altitude;
* no number is subnormal (nonzero and closer to 0 than 2.2e-308: it would underflow);
* a fault kind acts at most once at a given time (two would leave the order undefined);
* ``[plant] aircraft`` and ``[law] design_aircraft`` name shipped aircraft (folders of
  ``aircraft/`` with an assumed model); the envelope and trim rules are the plant aircraft's,
  and a design aircraft other than the plant's must trim at the initial condition too (the
  laws are designed on its model there);
* ``[plant] turbulence`` is ``none``, ``light``, ``moderate`` or ``severe``
  (MIL-F-8785C, ``fdm_bridge.plants.turbulence``) and ``[plant] seed`` (an integer >= 0, default
  0) seeds it: the same seed flies the same gusts.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from controller.assumed.params import ModelParams, load_params
from controller.errors import ParameterError
from controller.toml_input import read_toml
from fdm_bridge.flight.scenario_checks import design_trim_error, first_semantic_error
from fdm_bridge.flight.scenario_schema import Scenario, allowed_keys
from fdm_bridge.flight.tomlio import pydantic_message


class ScenarioError(ParameterError):
    """A scenario file that cannot be read or is invalid (a ``ValueError``)."""


def parse_scenario(data: dict, source: str, params: ModelParams | None = None, aircraft: str | None = None,
                   design_aircraft: str | None = None, design_params: ModelParams | None = None) -> Scenario:
    """Validate a scenario given as a dict (the parsed TOML); ``source`` names it in errors.

    ``aircraft`` and ``design_aircraft`` replace the file's ``[plant] aircraft`` and ``[law]
    design_aircraft`` (``--aircraft``, ``--design-aircraft``); the envelope and trim rules
    are those of the plant's aircraft (its assumed model: ``params``, default loaded); a design
    aircraft other than the plant's must trim at the initial condition (its assumed model:
    ``design_params``, default loaded).

    Raises
    ------
    ScenarioError
        One line: ``<source>: '<key>': <what is wrong and what is allowed>``.
    """
    try:
        scenario = Scenario.model_validate(data)
        if aircraft is not None or design_aircraft is not None:
            scenario = scenario.with_aircraft(aircraft, design_aircraft)
    except ValidationError as exc:
        key, msg = pydantic_message(exc.errors()[0], allowed_keys)
        raise ScenarioError(f"{source}: '{key}': {msg}") from None
    if params is None:
        params = load_params(aircraft=scenario.plant.aircraft)
    error = first_semantic_error(scenario, params)
    if error is None and scenario.design_aircraft != scenario.plant.aircraft:
        if design_params is None:
            design_params = load_params(aircraft=scenario.design_aircraft)
        error = design_trim_error(scenario, design_params)
    if error is not None:
        raise ScenarioError(f"{source}: '{error[0]}': {error[1]}")
    return scenario


def load_scenario(path: str | Path, params: ModelParams | None = None, aircraft: str | None = None,
                  design_aircraft: str | None = None) -> Scenario:
    """Read and validate a scenario file.

    Parameters
    ----------
    path : path-like
        The TOML file.
    params : ModelParams, optional
        Assumed model for the envelope checks; default the plant aircraft's.
    aircraft, design_aircraft : str, optional
        Replace the file's ``[plant] aircraft`` and ``[law] design_aircraft``.

    Raises
    ------
    ScenarioError
        When the file is missing, not TOML, or invalid (one line naming file and key).
    """
    path = Path(path)
    data = read_toml(path, ScenarioError, "scenario")
    return parse_scenario(data, str(path), params, aircraft, design_aircraft)
