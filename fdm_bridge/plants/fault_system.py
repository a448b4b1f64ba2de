"""The failure system a wrapper adds to a stock JSBSim aircraft (``stock_wrapper``), as XML.

Every kind of ``controller.assumed.failures`` acts through the ``fault/*`` properties the
Bonanza's own definition uses (``fdm_bridge.plants.properties``), so that
``fdm_bridge.plants.faults.jsbsim_writes`` applies it unchanged, and each is built from the
stock aircraft's own coefficient functions (every ``<function name="aero/coefficient/...">``
of an ``<axis>`` is a property, evaluated before the functions after it in that axis):

* a multiplier ``s`` of terms ``F`` (``plant.toml [failures]``): a function appended to the
  axis of each term, ``(s - 1) F``, so the axis sums ``s F``; ``cl_alpha`` about the terms'
  zero-alpha lift: ``(s - 1) (F - qbar S CL(0))``;
* the stall angle ``a_s`` (stock stall ``a_0``, ``[alpha] stall_deg``): in the lift axis
  ``-(1 + r) CL_a qbar S (max(0, alpha - a_s) - max(0, alpha - a_0))``: from ``a_s`` on the
  lift slope falls by ``(1 + r) CL_a``, to about ``-r CL_a``, so the lift peaks at ``a_s``;
* the thrust: an ``<external_reactions>`` force ``(s - 1) T_i`` at each thruster, along its
  axis (its ``<orient>`` pitch and yaw);
* a stuck elevator: a switch appended to the flight controls, after every stock channel,
  writing ``fault/elevator-stuck-rad`` over the elevator position while
  ``fault/elevator-stuck`` is set.

At the clean values every added term is an exact zero (``(1 - 1) F = 0``; the stall's two
ramps are the same number) and the switch passes the stock position through, so the wrapper
flies bit-identically to the stock aircraft (tested).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from controller.assumed.atmosphere import P0_PSF
from controller.assumed.failures import FAILURES, MULTIPLIERS
from fdm_bridge.errors import PlantConfigError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.definition_files import (
    command_writers,
    lever_writers,
    mixture_schedules,
)
from fdm_bridge.plants.engines import each_engine, engine_count
from fdm_bridge.plants.plant_config import TERM_MULTIPLIERS, PlantConfig
from fdm_bridge.plants.xml_elements import element as _el

DEG_TO_RAD = 0.017453292519943295  # the constant of JSBSim's own conversions (FGJSBBase::degtorad)
QBAR_S = ("aero/qbar-psf", "metrics/Sw-sqft")


def _prop(name: str) -> ET.Element:
    return _el("property", name)


def _value(x: float) -> ET.Element:
    return _el("value", repr(float(x)))


def _scale_minus_one(prop: jp.JSBSimProperty) -> ET.Element:
    return _el("difference", children=[_prop(prop.name), _value(1.0)])


def _ramp(alpha_stall: ET.Element) -> ET.Element:
    """``max(0, alpha - alpha_stall)``."""
    return _el("max", children=[_value(0.0), _el("difference", children=[_prop(jp.ANGLE_OF_ATTACK.name), alpha_stall])])


def _deg_to_rad(deg: ET.Element) -> ET.Element:
    return _el("product", children=[deg, _value(DEG_TO_RAD)])


def _axes(root: ET.Element) -> dict[str, str]:
    """Stock coefficient function -> the axis (``LIFT``, ``PITCH`` ...) that sums it."""
    return {f.get("name"): axis.get("name") for axis in root.iter("axis") for f in axis.findall("function")}


def _axis(root: ET.Element, name: str, cfg: PlantConfig) -> ET.Element:
    for axis in root.iter("axis"):
        if axis.get("name") == name:
            return axis
    raise PlantConfigError(f"{cfg.path}: [failures]: the stock '{cfg.model}' has no <aerodynamics><axis name=\"{name}\"> "
                           f"for the failures' terms; allowed: aerodynamics given in JSBSim's LIFT, DRAG "
                           f"and PITCH axes")


def fault_properties(cfg: PlantConfig) -> list[ET.Element]:
    """The ``fault/*`` properties at their clean values (``<property value=...>``)."""
    props = [_el("property", jp.FAULT_MULTIPLIERS[m].name, value=1.0) for m in MULTIPLIERS]
    props.append(_el("property", jp.FAULT_ALPHA_STALL.name, value=repr(cfg.alpha.stall_deg)))
    props.append(_el("property", jp.FAULT_ELEVATOR_STUCK.name, value=0.0))
    props.append(_el("property", jp.FAULT_ELEVATOR_STUCK_RAD.name, value=0.0))
    return props


def stuck_elevator_channel() -> ET.Element:
    """A channel (appended after the stock ones) holding the elevator at the stuck deflection."""
    switch = _el("switch", name="fault/elevator-switch-rad", children=[
        _el("default", value=jp.ELEVATOR_POS.name),
        _el("test", f"{jp.FAULT_ELEVATOR_STUCK.name} GE 0.5", value=jp.FAULT_ELEVATOR_STUCK_RAD.name),
        _el("output", jp.ELEVATOR_POS.name),
    ])
    return _el("channel", name="Faults (acfc)", children=[switch])


def add_term_faults(root: ET.Element, cfg: PlantConfig) -> None:
    """Append ``(s - 1) x`` the listed stock terms to their axes, and the stall term to lift.

    Raises
    ------
    PlantConfigError
        When ``plant.toml`` names a term that is no coefficient function of an axis.
    """
    axes = _axes(root)
    for multiplier in TERM_MULTIPLIERS:
        by_axis: dict[str, list[str]] = {}
        for term in cfg.failures.terms(multiplier):
            if term not in axes:
                raise PlantConfigError(
                    f"{cfg.path}: [failures] {multiplier}: '{term}' is no function of an <axis> of the stock "
                    f"'{cfg.model}'; allowed: {sorted(axes)}")
            by_axis.setdefault(axes[term], []).append(term)
        for axis, terms in by_axis.items():
            total = _el("sum", children=[_prop(t) for t in terms]) if len(terms) > 1 else _prop(terms[0])
            if multiplier == "cl_alpha_scale":
                total = _el("difference", children=[total, _el("product", children=[
                    *map(_prop, QBAR_S), _value(cfg.failures.cl_alpha_zero_CL)])])
            name = f"aero/coefficient/fault-{multiplier.replace('_', '-')}-{axis.lower()}"
            _axis(root, axis, cfg).append(_el("function", name=name, children=[
                _el("description", f"acfc failure: ({jp.FAULT_MULTIPLIERS[multiplier].name} - 1) x {' + '.join(terms)}"),
                _el("product", children=[_scale_minus_one(jp.FAULT_MULTIPLIERS[multiplier]), total])])
            )
    slope = (1.0 + cfg.failures.post_stall_slope_ratio) * cfg.failures.stall_lift_slope_per_rad
    stall = _deg_to_rad(_prop(jp.FAULT_ALPHA_STALL.name))
    stock_stall = _deg_to_rad(_value(cfg.alpha.stall_deg))
    _axis(root, "LIFT", cfg).append(_el("function", name="aero/coefficient/fault-alpha-stall-lift", children=[
        _el("description", f"acfc failure: {FAILURES['alpha_stall'].meaning}"),
        _el("product", children=[*map(_prop, QBAR_S), _value(-slope),
                                 _el("difference", children=[_ramp(stall), _ramp(stock_stall)])])]))


def thrust_forces(root: ET.Element) -> list[ET.Element]:
    """``(thrust_scale - 1) x`` each thruster's thrust, at the thruster, along its axis."""
    forces = []
    for i, engine in enumerate(root.findall("propulsion/engine")):
        thruster = engine.find("thruster")
        loc = thruster.find("location")
        orient = thruster.find("orient")
        pitch, yaw = (math.radians(float(orient.findtext(k, "0"))) if orient is not None else 0.0 for k in ("pitch", "yaw"))
        direction = (math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), -math.sin(pitch))
        magnitude = _el("product", children=[_scale_minus_one(jp.FAULT_THRUST_SCALE),
                                             _prop(f"propulsion/engine[{i}]/thrust-lbs")])
        forces.append(_el("force", name=f"fault-thrust-{i}", frame="BODY", children=[
            _el("function", children=[magnitude]),
            _el("location", unit=loc.get("unit", "IN"), children=[_el(k, loc.findtext(k).strip()) for k in "xyz"]),
            _el("direction", children=[_el(k, repr(v)) for k, v in zip("xyz", direction)]),
        ]))
    return forces


def engine_channel(cfg: PlantConfig, engines: int, override_lever: bool = False) -> ET.Element | None:
    """The engine management ``plant.toml`` asks of the wrapper, after the stock channels
    (JSBSim copies each engine's command to its position before any channel runs, so these
    outputs stand), each written to every one of the ``engines`` (``fdm_bridge.plants.engines``):
    the throttle map (``[throttle]`` with ``map_*``) from the one commanded throttle, or with
    several engines and no map (or ``override_lever``: the stock definition writes the lever
    itself) that throttle passed to every lever (the controller writes engine 0's command
    only); and the automatic mixture (``[mixture] mode = "auto"``, the
    Bonanza's: ``min(1, p / p0)``). None when none of them."""
    components = []
    thr = cfg.throttle
    levers = [_el("output", p) for p in each_engine(jp.THROTTLE_LEVER.name, engines)]
    if thr.has_map():
        header = "".join(f" {h:g}" for h in thr.map_altitudes_ft)
        rows = "".join(f"\n {c:g} " + " ".join(f"{v:.6g}" for v in row) for c, row in zip(thr.map_commands, thr.map_levers))
        table = _el("table", children=[_el("independentVar", thr.property, lookup="row"),
                                       _el("independentVar", jp.ALTITUDE.name, lookup="column"),
                                       _el("tableData", f"\n{header}{rows}\n")])
        components.append(_el("fcs_function", name="fcs/throttle-map-norm", children=[
            _el("function", children=[table]),
            _el("clipto", children=[_el("min", "0.0"), _el("max", "1.0")]), *levers]))
    elif engines > 1 or override_lever:
        components.append(_el("fcs_function", name="fcs/throttle-all-norm", children=[
            _el("function", children=[_prop(thr.property)]),
            _el("clipto", children=[_el("min", "0.0"), _el("max", "1.0")]), *levers]))
    if cfg.mixture.mode == "auto":
        ratio = _el("quotient", children=[_prop("atmosphere/P-psf"), _value(P0_PSF)])
        components.append(_el("fcs_function", name="fcs/auto-mixture-norm", children=[
            _el("function", children=[_el("min", children=[_value(1.0), ratio])]),
            *(_el("output", p) for p in each_engine(jp.MIXTURE_POS.name, engines))]))
    return _el("channel", name="Engine (acfc)", children=components) if components else None


def add_failure_system(root: ET.Element, cfg: PlantConfig) -> None:
    """Add the failure system, and the engine management of ``engine_channel``, to the parsed
    stock definition ``root`` (in place); declare at 0 the FlightGear properties ``[jsbsim]
    flightgear_properties`` lists (JSBSim binds a component's inputs when it first runs, so a
    declaration anywhere in the definition serves)."""
    fcs = root.find("flight_control")
    if fcs is None:
        raise PlantConfigError(f"{cfg.path}: the stock '{cfg.model}' has no <flight_control> for the elevator fault")
    scheduled = mixture_schedules(root)
    if cfg.mixture.mode == "auto" and scheduled:
        raise PlantConfigError(f"{cfg.path}: [mixture] mode 'auto': the stock '{cfg.model}' schedules the mixture in "
                               f"its own flight controls (output {scheduled[0]}), which the wrapper's would override; "
                               f"allowed: 'fcs' (its own schedule) or 'held'")
    overwritten = command_writers(root, cfg.throttle.property)
    if overwritten:
        raise PlantConfigError(f"{cfg.path}: [throttle] property: the stock '{cfg.model}' writes {cfg.throttle.property} "
                               f"itself (output {overwritten[0]} in its own flight controls or systems), overwriting the "
                               f"controller's throttle every frame (override_stock_lever does not help: the lever follows "
                               f"that command); allowed: an aircraft whose systems leave the throttle command to the pilot")
    writers = lever_writers(root)
    if writers and not cfg.throttle.override_stock_lever:
        raise PlantConfigError(f"{cfg.path}: [throttle]: the stock '{cfg.model}' writes the throttle lever itself "
                               f"(output {writers[0]} in its own flight controls or systems), so {cfg.throttle.property} does not reach "
                               f"the engine; allowed: override_stock_lever = true (the wrapper writes the lever "
                               f"after the stock channels, bypassing them)")
    declared = [_el("property", name, value=0.0) for name in cfg.jsbsim.flightgear_properties]
    for i, prop in enumerate([*declared, *fault_properties(cfg)]):
        fcs.insert(i, prop)
    fcs.append(stuck_elevator_channel())
    engine = engine_channel(cfg, engine_count(root), bool(writers))
    if engine is not None:
        fcs.append(engine)
    add_term_faults(root, cfg)
    reactions = root.find("external_reactions")
    if reactions is None:
        reactions = _el("external_reactions")
        root.append(reactions)
    reactions.extend(thrust_forces(root))
