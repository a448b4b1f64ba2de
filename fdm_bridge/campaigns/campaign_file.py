"""Campaign files: many runs of one base scenario with sampled quantities (TOML, validated).

A campaign flies a base scenario (``fdm_bridge.flight.scenario``) ``runs`` times with each law of
``laws``, each run with its own values of the quantities under ``[[vary]]``. Every value of
every run is drawn up front from ``seed`` (numpy ``Generator``), so the same file gives the
same runs whoever flies them and in whatever order.

Schema::

    name = "case1-elevator-sweep"         # [a-z0-9-]+, names the output folder
    description = "..."                   # optional
    scenario = "../thesis/case1_elevator.toml"   # base scenario, relative to this file
    laws = ["pinn", "adaptive"]           # controller.laws.registry.LAW_NAMES
    plant = "jsbsim"                      # optional: jsbsim | model (default: the base's [plant] kind)
    runs = 200                            # number of runs (each flown by every law)
    seed = 1                              # integer >= 0
    duration_s = 60.0                     # optional: replaces the base scenario's duration

    [[vary]]                              # any number
    key = "fault[0].scale"                # what to vary (below)
    distribution = "uniform"              # uniform | normal | choice | grid
    low = 0.3                             # uniform: low, high
    high = 1.0
    # normal: mean, std, optional low / high (values outside are drawn again)
    # choice: values = [...]  (each run draws one, equally likely)
    # grid:   values = [...], or low, high and n (n values from low to high, both included)

Keys that can vary (the scenario key paths of ``fdm_bridge.flight.scenario``; the indexed command
or fault must exist in the base scenario):

* ``initial.V_fps``, ``initial.h_ft``, ``initial.gamma_deg``
* ``command[i].delta``, ``command[i].t_s`` (command sizes and times), ``command[i].shape``
  and ``command[i].channel`` (choice or grid of names), ``command[i].duration_s`` and
  ``command[i].period_s`` (each applied where the run's shape takes it)
* ``fault[i].scale``, ``fault[i].deg``, ``fault[i].trim_offset_deg``, ``fault[i].t_s`` (failure
  sizes and start times; the value applied where the run's kind takes it), ``fault[i].kind`` (choice or grid of
  catalogue kinds and ``none``, which removes the fault from the run: singles and pairs in
  one campaign)
* ``plant.turbulence`` (choice or grid of ``none | light | moderate | severe``),
  ``plant.seed`` (choice or grid of integers) and ``plant.aircraft`` (choice or grid of
  shipped aircraft: each run's envelope rules are its aircraft's).

``acfc campaign --aircraft NAME --design-aircraft NAME`` replace the base scenario's
``[plant] aircraft`` and ``[law] design_aircraft`` (a varied ``plant.aircraft`` replaces the
former per run).

Rules (decisions written down here):

* grids combine as a full factorial in the order given (the last one fastest), and run ``i``
  takes combination ``i mod n`` of the ``n`` combinations: with ``runs`` a multiple of ``n``
  every combination is flown ``runs / n`` times;
* random quantities are drawn in the order given, ``runs`` values each;
* when the runs can be turbulent (the base scenario or a ``plant.turbulence`` value is not
  ``none``) and ``plant.seed`` is not varied, each run gets its own turbulence seed, drawn
  after the quantities (the same for every law of that run, so the laws fly the same gusts);
* at most ``MAX_RUNS`` runs, and a grid of at most ``MAX_RUNS`` combinations (a bigger one
  could never be flown whole); at most ``MAX_VARY`` varied keys;
* every run's scenario is validated before anything is flown: a value the scenario rules
  reject is an error of the campaign file naming the run and the key.

Errors are :class:`CampaignError`, one line naming the file and the key (``vary[1].low``).
The schema's models are ``fdm_bridge.campaigns.campaign_schema``; this module draws the runs.
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from controller.assumed.failures import FAILURES
from controller.assumed.params import DEFAULT_AIRCRAFT, ModelParams, load_params, shipped_aircraft
from controller.errors import ParameterError
from controller.toml_input import read_toml
from fdm_bridge.campaigns.campaign_schema import (FAULT_VALUES, ITEM_KEY, NO_FAULT, SECTION_KEY, CampaignFile,
                                                  allowed_keys)
from fdm_bridge.flight.commands import SHAPE_PARAMETER, SHAPES
from fdm_bridge.flight.scenario import ScenarioError, load_scenario, parse_scenario
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.flight.tomlio import pydantic_message

SEED_LIMIT = 2**31  # scenario seeds are in 0 .. 2**31 - 1


class CampaignError(ParameterError):
    """A campaign file that cannot be read or is invalid (a ``ValueError``)."""


@dataclass(frozen=True)
class Run:
    """One run of a campaign: its index, the values drawn for it and its scenario."""

    index: int
    values: dict
    scenario: Scenario


@dataclass(frozen=True)
class Campaign:
    """A validated campaign with every run drawn and validated.

    Attributes
    ----------
    source : Path
        The campaign file.
    spec : CampaignFile
        Its contents.
    plant : str
        The plant every run flies.
    runs : list of Run
        The runs, index 0 .. ``spec.runs - 1``.
    keys : list of str
        The varied keys, in the order of ``runs[i].values`` (a derived ``plant.seed`` last).
    """

    source: Path
    spec: CampaignFile
    plant: str
    runs: list[Run]
    keys: list[str]

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def laws(self) -> list[str]:
        return list(self.spec.laws)


def _set_value(data: dict, key: str, value) -> None:
    """Write ``value`` at the scenario key path ``key`` of the scenario dict ``data``."""
    section = SECTION_KEY.match(key)
    if section is not None:
        data.setdefault(section[1], {})[section[2]] = value
        return
    item = ITEM_KEY.match(key)
    data[item[1]][int(item[2])][item[3]] = value


def _tidy(data: dict) -> None:
    """After a run's values are set: a fault of kind ``none`` is removed, and keys that a
    command's shape or a fault's kind does not take are dropped (a varied ``period_s``
    applies where the drawn shape is a sine, a varied ``deg`` where the kind takes degrees)."""
    data["fault"] = [f for f in data.get("fault", []) if f.get("kind") != NO_FAULT]
    for f in data["fault"]:
        for key in FAULT_VALUES:
            if f.get("kind") in FAILURES and not _entry_takes(f, key):
                f.pop(key, None)
    for c in data.get("command", []):
        needs = {"ramp": "duration_s", "doublet": "duration_s", "sine": "period_s"}.get(c.get("shape"))
        for key in ("duration_s", "period_s"):
            if c.get("shape") in SHAPES and key != needs:
                c.pop(key, None)


def _taken(data: dict, key: str) -> bool:
    """Whether a run's scenario dict (values set, before :func:`_tidy`) takes the varied ``key``:
    a fault's ``scale`` or ``deg`` where its kind takes that unit, a command's ``duration_s``
    or ``period_s`` where its shape does; every other key always."""
    item = ITEM_KEY.match(key)
    return item is None or _entry_takes(data[item[1]][int(item[2])], item[3])


def _entry_takes(entry: dict, leaf: str) -> bool:
    """Whether a fault or command entry takes ``leaf`` (:func:`_taken`)."""
    if leaf in FAULT_VALUES:
        fk = FAILURES.get(entry.get("kind"))
        return fk is not None and (fk.unit == leaf or (leaf == "trim_offset_deg" and fk.trim_offset))
    if leaf in ("duration_s", "period_s"):
        return SHAPE_PARAMETER.get(entry.get("shape")) == leaf
    return True


def _may_be_taken(spec: CampaignFile, base: dict, key: str) -> bool:
    """Whether a run of the campaign could take ``key`` although none drawn did: its item's
    fault kind or command shape is itself varied, over values one of which takes it (a
    ``period_s`` beside a shape drawn from step, ramp and sine, in a campaign of few runs
    that drew no sine). Values drawn from a continuous distribution cannot name a kind."""
    item = ITEM_KEY.match(key)
    if item is None:
        return True
    selector = "kind" if item[3] in FAULT_VALUES else "shape"
    choices = next((v.values for v in spec.vary if v.key == f"{item[1]}[{item[2]}].{selector}"), None) or ()
    entry = base[item[1]][int(item[2])]
    return any(_entry_takes({**entry, selector: choice}, item[3]) for choice in choices)


def _missing_items(spec: CampaignFile, base: dict):
    """``(key, message)`` for each varied command or fault that the base scenario lacks."""
    for i, v in enumerate(spec.vary):
        item = ITEM_KEY.match(v.key)
        n = len(base.get(item[1], [])) if item is not None else 0
        if item is not None and int(item[2]) >= n:
            has = f"indices 0..{n - 1}" if n else "none"
            yield f"vary[{i}].key", f"'{v.key}': the base scenario has {n} [[{item[1]}]] ({has})"


def _draw(spec: CampaignFile, turbulent: bool) -> tuple[list[str], list[dict]]:
    """The varied keys and each run's values (module docstring: order of the draws)."""
    rng = np.random.default_rng(spec.seed)
    grids = [v for v in spec.vary if v.distribution == "grid"]
    cells = list(itertools.product(*(g.grid_values() for g in grids)))
    columns = {}
    for v in spec.vary:
        if v.distribution == "grid":
            k = grids.index(v)
            columns[v.key] = [cells[i % len(cells)][k] for i in range(spec.runs)]
        else:
            columns[v.key] = v.draw(rng, spec.runs)
    if turbulent and "plant.seed" not in columns:
        columns["plant.seed"] = [int(s) for s in rng.integers(0, SEED_LIMIT, spec.runs)]
    keys = [v.key for v in spec.vary] + [k for k in columns if k not in {v.key for v in spec.vary}]
    return keys, [{k: columns[k][i] for k in keys} for i in range(spec.runs)]


def parse_campaign(data: dict, source: Path, params: ModelParams | None = None, aircraft: str | None = None,
                   design_aircraft: str | None = None, plant: str | None = None) -> Campaign:
    """Validate a campaign given as a dict (the parsed TOML) read from ``source``;
    ``aircraft`` and ``design_aircraft`` replace the base scenario's and ``plant`` the file's
    plant (``None``: kept; ``acfc campaign --aircraft --design-aircraft --plant``);
    ``params``: the assumed model of every run's envelope rules (default each run's aircraft's).

    Raises
    ------
    CampaignError
        One line: ``<source>: '<key>': <what is wrong and what is allowed>``.
    """
    source = Path(source)
    try:
        spec = CampaignFile.model_validate(data)
    except ValidationError as exc:
        key, msg = pydantic_message(exc.errors()[0], allowed_keys)
        raise CampaignError(f"{source}: '{key}': {msg}") from None
    base_path = (source.parent / spec.scenario).resolve()
    try:
        load_scenario(base_path, params, aircraft, design_aircraft)
        base = read_toml(base_path, ScenarioError, "scenario")
    except ScenarioError as exc:
        raise CampaignError(f"{source}: 'scenario': the base scenario is invalid: {exc}") from None
    if spec.duration_s is not None:
        base["duration_s"] = spec.duration_s
    for key, msg in _missing_items(spec, base):
        raise CampaignError(f"{source}: '{key}': {msg}")
    plant = plant or spec.plant or base.get("plant", {}).get("kind", "jsbsim")
    turbulence_values = next((v.values for v in spec.vary if v.key == "plant.turbulence"), None)
    turbulent = any(t != "none" for t in (turbulence_values or [base.get("plant", {}).get("turbulence", "none")]))
    try:
        keys, values = _draw(spec, turbulent)
    except ValueError as exc:
        raise CampaignError(f"{source}: 'vary': {exc}") from None
    if aircraft is not None:
        base.setdefault("plant", {})["aircraft"] = aircraft
    if design_aircraft is not None:
        base.setdefault("law", {})["design_aircraft"] = design_aircraft
    models, known = {}, set(shipped_aircraft())  # aircraft -> its assumed model (loaded once); the folders read once
    runs, unused = [], {v.key for v in spec.vary}  # the varied keys no run has taken yet
    for i, run_values in enumerate(values):
        data_i = copy.deepcopy(base)
        data_i.setdefault("plant", {})["kind"] = plant
        for key, value in run_values.items():
            _set_value(data_i, key, value)
        unused -= {key for key in unused if _taken(data_i, key)}
        _tidy(data_i)
        name = data_i["plant"].get("aircraft", DEFAULT_AIRCRAFT)
        law = data_i.get("law")
        design = law.get("design_aircraft", name) if isinstance(law, dict) else name
        for each in {name, design}:
            if isinstance(each, str) and each in known and each not in models:
                models[each] = load_params(aircraft=each)
        try:
            scenario = parse_scenario(data_i, f"{source} run {i}", params or models.get(name),
                                      design_params=models.get(design) if isinstance(design, str) else None)
        except ScenarioError as exc:
            raise CampaignError(str(exc)) from None
        runs.append(Run(i, run_values, scenario))
    for i, v in enumerate(spec.vary):
        if v.key in unused and not _may_be_taken(spec, base, v.key):  # a column that could change nothing
            raise CampaignError(f"{source}: 'vary[{i}].key': '{v.key}' is taken by no run (no run's fault kind or "
                                f"command shape uses it); allowed: a key the varied item's kind or shape takes")
    return Campaign(source, spec, plant, runs, keys)


def load_campaign(path: str | Path, params: ModelParams | None = None, aircraft: str | None = None,
                  design_aircraft: str | None = None, plant: str | None = None) -> Campaign:
    """Read, validate and draw a campaign file (``aircraft``, ``design_aircraft``, ``plant``:
    see :func:`parse_campaign`).

    Raises
    ------
    CampaignError
        When the file is missing, not TOML, or invalid (one line naming the file and key).
    """
    path = Path(path)
    data = read_toml(path, CampaignError, "campaign")
    return parse_campaign(data, path, params, aircraft, design_aircraft, plant)
