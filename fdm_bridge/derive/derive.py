"""``acfc derive-model``: the thesis's assumed model (eqs 143-149) identified from a JSBSim aircraft.

Steps (each coefficient's ``source`` in the written file names its method and fit quality):

1. trims of the JSBSim aircraft over the grid speeds x altitudes x flight-path angles (the
   conditions where it has no steady flight are skipped and counted);
2. aerodynamics (``fdm_bridge.derive.aero_fit``): coefficients sampled at dt = 0 at every trim
   and its perturbations; rate and elevator terms from central differences at fixed angle of
   attack, static terms by least squares over the trims, the stall from a sweep;
3. propulsion (``fdm_bridge.derive.propulsion_fit``): wind-tunnel thrust, power and rpm;
4. mass, inertia and geometry as JSBSim read them from the definition, the propeller diameter
   from its file, the elevator's travel and rate as the plant moves it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from controller.assumed.params import aircraft_dir, load_params
from controller.design.config import load_design_config
from controller.errors import ParameterError, TrimError
from fdm_bridge.derive.aero_fit import ALPHA_STEP_RAD, ELEVATOR_STEP_RAD, GRAVITY_TILT_RAD, Q_STEP_RADPS, fit_aero
from fdm_bridge.derive.aircraft_source import (
    AircraftSource,
    elevator_limits,
    mass_and_geometry,
    open_aircraft,
    propeller_diameter_ft,
)
from fdm_bridge.derive.check import describe, trim_differences
from fdm_bridge.derive.model_file import write_model
from fdm_bridge.derive.probe import AeroProbe
from fdm_bridge.derive.propulsion_fit import fit_propulsion, measure
from fdm_bridge.errors import PlantTrimError

G_FPS2 = 32.174  # standard gravity 9.80665 m/s^2 (ICAO Doc 7488)
DEFAULT_SPEEDS_FPS = tuple(float(v) for v in range(100, 281, 20))
#: Fewest of the default speeds an aircraft must trim level at, at the grid's lowest altitude,
#: for them to be kept (:func:`default_speeds`); the search step and slowest speed tried beyond them.
MIN_DEFAULT_SPEEDS, SPEED_STEP_FPS, SLOWEST_FPS = 4, 10.0, 20.0
DEFAULT_GAMMAS_DEG = (-3.0, 0.0, 3.0)
DEFAULT_ALTITUDES_FT = (0.0, 4000.0, 8000.0)


def default_altitudes(aircraft: str) -> tuple[float, ...]:
    """The altitudes of the aircraft's ``design.toml`` grid when it has one, else
    :data:`DEFAULT_ALTITUDES_FT` (a GA single's envelope below its ceiling)."""
    try:
        path = aircraft_dir(aircraft) / "design.toml"
    except ParameterError:
        return DEFAULT_ALTITUDES_FT
    if path.is_file():
        return tuple(load_design_config(path).grid.altitudes_ft)  # a malformed file: one line naming it
    return DEFAULT_ALTITUDES_FT


@dataclass(frozen=True)
class Grid:
    """Trim conditions: every speed at every altitude and flight-path angle (``speeds_fps``
    None: :func:`default_speeds`)."""

    altitudes_ft: tuple[float, ...] = DEFAULT_ALTITUDES_FT
    speeds_fps: tuple[float, ...] | None = DEFAULT_SPEEDS_FPS
    gammas_deg: tuple[float, ...] = DEFAULT_GAMMAS_DEG


def _trims_level(plant, V_fps: float, h_ft: float) -> bool:
    try:
        plant.trim(V_fps, h_ft, 0.0)
    except (PlantTrimError, TrimError):
        return False
    return True


def default_speeds(plant, h_ft: float) -> tuple[float, ...]:
    """The grid's speeds when none are given: :data:`DEFAULT_SPEEDS_FPS`, sized for the larger
    singles (the Bonanza, the Cessnas, the pa28, the c310 trim level at 6-10 of them), unless
    the aircraft trims level at fewer than :data:`MIN_DEFAULT_SPEEDS` of them at ``h_ft`` (the
    J3Cub: 100 and 120 ft/s). Then as many speeds spread evenly over the range it trims level
    at there, found in :data:`SPEED_STEP_FPS` steps below the slowest default that trims (or,
    where none does, from the slowest default down to :data:`SLOWEST_FPS`) and above the fastest."""
    flown = [V for V in DEFAULT_SPEEDS_FPS if _trims_level(plant, V, h_ft)]
    if len(flown) >= MIN_DEFAULT_SPEEDS:
        return DEFAULT_SPEEDS_FPS
    low = min(flown, default=None)
    V = min(DEFAULT_SPEEDS_FPS) if low is None else low
    while V - SPEED_STEP_FPS >= SLOWEST_FPS:  # down to the first that does not trim below one that does
        V -= SPEED_STEP_FPS
        if _trims_level(plant, V, h_ft):
            low = V
        elif low is not None:
            break
    if low is None:
        return DEFAULT_SPEEDS_FPS  # nothing trims: derive_model says so
    high = max(flown, default=low)
    while _trims_level(plant, high + SPEED_STEP_FPS, h_ft):
        high += SPEED_STEP_FPS
    return tuple(round(float(V), 1) for V in np.linspace(low, high, len(DEFAULT_SPEEDS_FPS)))


@dataclass(frozen=True)
class Derived:
    """The written model's entries ``(section, key) -> (value, source)``, its header, the run time."""

    entries: dict
    header: list
    elapsed_s: float
    trims: int
    failed: int


def envelope_trims(plant, grid: Grid):
    """Trims at the grid conditions the aircraft can fly steadily, and how many were not.

    The speeds are tried in increasing order at each altitude and flight-path angle; after a
    failure above a speed that trimmed (past the power available) the faster ones are
    skipped and counted as failed (a failing JSBSim trim is the slow part of a derivation).
    """
    trims, failed = [], 0
    for h in grid.altitudes_ft:
        for gamma in grid.gammas_deg:
            flown = False
            for k, V in enumerate(sorted(grid.speeds_fps)):
                try:
                    trims.append(plant.trim(V, h, math.radians(gamma)))
                    flown = True
                except (PlantTrimError, TrimError):
                    failed += 1
                    if flown:
                        failed += len(grid.speeds_fps) - k - 1
                        break
    return trims, failed


def derive_model(aircraft: str, grid: Grid, out: Path | None = None) -> Derived:
    """Identify the assumed model of ``aircraft`` on ``grid``; write it to ``out`` if given.

    Raises
    ------
    AircraftNotFoundError
        When the aircraft has no JSBSim definition.
    PlantTrimError
        When too few grid conditions trim (fewer than two per altitude used).
    """
    start = time.perf_counter()
    src = open_aircraft(aircraft)
    plant = src.plant
    if grid.speeds_fps is None:
        grid = replace(grid, speeds_fps=default_speeds(plant, min(grid.altitudes_ft)))
    trims, failed = envelope_trims(plant, grid)
    level = [t for t in trims if abs(t.gamma_rad) < 1e-3]
    if len(trims) < 2 or not level:
        raise PlantTrimError(f"aircraft '{aircraft}': {len(trims)} of {len(trims) + failed} grid conditions trim "
                             f"({len(level)} level); allowed: a grid with at least two conditions that trim, one of "
                             f"them level (gamma 0), at speeds and altitudes inside its envelope")
    plant.trim(level[0].V_fps, level[0].h_ft, 0.0)
    lo_rad, hi_rad, rate_radps, rate_limited = elevator_limits(plant, level[0])
    probe = AeroProbe(plant, (-1.0 / lo_rad, 1.0 / hi_rad))
    try:
        aero = fit_aero(probe, trims)
    except ParameterError as exc:  # a stall the model's lift cannot express
        raise ParameterError(f"aircraft '{aircraft}': {exc}") from None
    h0 = min(grid.altitudes_ft + (0.0,))
    tunnel_alts = sorted({0.0, *grid.altitudes_ft})
    at_h0 = sorted(t.V_fps for t in level if t.h_ft == min(t.h_ft for t in level))
    speeds = (at_h0[0], at_h0[len(at_h0) // 2], at_h0[-1])
    trim_speed = {}
    for t in level:
        trim_speed.setdefault(round(t.h_ft), t.V_fps)
    try:
        prop = fit_propulsion(measure(plant, tunnel_alts, speeds,
                                      lambda h: plant.trim(trim_speed.get(round(h), speeds[1]), h, 0.0)), speeds)
    except ParameterError as exc:  # a power plant the model's propulsion cannot express
        raise ParameterError(f"aircraft '{aircraft}': {exc}") from None
    mass = mass_and_geometry(plant)
    entries = _entries(src, aero, prop, mass, (lo_rad, hi_rad, rate_radps, rate_limited), speeds, h0)
    elapsed = time.perf_counter() - start
    header = [
        f"Assumed 3-DOF longitudinal model of the JSBSim aircraft '{aircraft}' (thesis eqs 143-149), written by",
        f"`acfc derive-model --aircraft {aircraft}` (fdm_bridge/derive) from {src.describe()}.",
        f"Trims: speeds {list(grid.speeds_fps)} ft/s x altitudes {list(grid.altitudes_ft)} ft x flight-path angles",
        f"{list(grid.gammas_deg)} deg: {len(trims)} trimmed, {failed} without a steady flight (skipped).",
        f"Throttle: {src.throttle_meaning}.",
        "Each source names its method and fit quality (residual rms, R^2, condition number of the scaled",
        f"regressors, number of points). Derived in {elapsed:.0f} s. Angles in degrees here (radians on load).",
    ]
    if out is not None:
        write_model(out, header, entries)
        check = trim_differences(load_params(out), trims)
        header.append(describe(check))
        write_model(out, header, entries)
    return Derived(entries, header, elapsed, len(trims), failed)


def _entries(src: AircraftSource, aero, prop, mass, elevator, speeds, h0) -> dict:
    file = src.definition.name
    rates = (f"central differences at fixed alpha at every trim (q +-{math.degrees(Q_STEP_RADPS):.0f} deg/s, "
             f"elevator +-{math.degrees(ELEVATOR_STEP_RAD):.0f} deg, "
             f"flight path +{math.degrees(GRAVITY_TILT_RAD):.0f} deg), "
             "least squares")
    static = (f"static part (rate and elevator terms removed) at every trim and alpha +-"
              f"{math.degrees(ALPHA_STEP_RAD):.1f} deg, least squares")
    st = aero.stall
    stall_at = f"static-lift sweep at {st.V_fps:.0f} ft/s, {st.h_ft:.0f} ft"
    tunnel = (f"wind tunnel (held down, head wind, settled), full throttle at {', '.join(f'{v:.0f}' for v in speeds)} "
              f"ft/s x {len(set(p.h_ft for p in prop.points))} altitudes")
    lo, hi, rate, limited = elevator
    d = "derive-model: "
    return {
        ("geometry", "wing_area_ft2"): (mass["wing_area_ft2"],
                                        f"{d}{file} <metrics> wingarea (JSBSim metrics/Sw-sqft)"),
        ("geometry", "span_ft"): (mass["span_ft"], f"{d}{file} <metrics> wingspan (JSBSim metrics/bw-ft)"),
        ("geometry", "mac_ft"): (mass["mac_ft"], f"{d}{file} <metrics> chord (JSBSim metrics/cbarw-ft)"),
        ("mass", "weight_lbf"): (mass["weight_lbf"], f"{d}{file} <mass_balance> empty weight + point masses + fuel as "
                                 "loaded (JSBSim inertia/weight-lbs), fuel burn frozen"),
        ("mass", "Iyy_slugft2"): (mass["Iyy_slugft2"], f"{d}{file} <mass_balance> iyy with point masses and fuel about "
                                  "the loaded CG (JSBSim inertia/iyy-slugs_ft2)"),
        ("lift", "CL0"): (aero.lift["0"], f"{d}{static}, {aero.lift.quality()}"),
        ("lift", "CL_alpha_per_rad"): (aero.lift["alpha"], f"{d}{static}, {aero.lift.quality()}"),
        ("lift", "CL_alphadot_per_rad"): (aero.lift_rates["alphadot_hat"], f"{d}{rates}, {aero.lift_rates.quality()}"),
        ("lift", "CL_q_per_rad"): (aero.lift_rates["q_hat"], f"{d}{rates}, {aero.lift_rates.quality()}"),
        ("lift", "CL_de_per_rad"): (aero.lift_rates["de"], f"{d}{rates}, {aero.lift_rates.quality()}"),
        ("lift", "alpha_stall_deg"): (math.degrees(st.alpha_stall_rad),
                                      f"{d}lift peak of a {stall_at}, CLmax {st.cl_max:.3f}"),
        ("lift", "stall_rounding_deg"): (math.degrees(st.rounding_rad), f"{d}width that gives the measured CLmax "
                                         f"{st.cl_max:.3f} = CL0 + CL_alpha (alpha_stall - w/2), {stall_at}"),
        ("lift", "post_stall_slope_ratio"): (st.post_stall_slope_ratio, f"{d}least squares of the {stall_at} to the "
                                             f"model's post-stall shape over alpha_stall .. alpha_stall + w + 4 deg, "
                                             f"residual rms {st.post_stall_rms:.2e} in CL, 17 points"),
        ("drag", "CD0"): (aero.drag["0"], f"{d}CD = CD0 + CDk CL^2 over the static samples, {aero.drag.quality()}"),
        ("drag", "CDk"): (aero.drag["CL2"], f"{d}CD = CD0 + CDk CL^2 over the static samples, {aero.drag.quality()}"),
        ("pitch", "Cm0"): (aero.pitch["0"], f"{d}aerodynamic moment about the CG, {static}, {aero.pitch.quality()}"),
        ("pitch", "Cm_alpha_per_rad"): (aero.pitch["alpha"],
                                        f"{d}aerodynamic moment about the CG, {static}, {aero.pitch.quality()}"),
        ("pitch", "Cm_alphadot_per_rad"): (aero.pitch_rates["alphadot_hat"],
                                           f"{d}{rates}, {aero.pitch_rates.quality()}"),
        ("pitch", "Cm_q_per_rad"): (aero.pitch_rates["q_hat"], f"{d}{rates}, {aero.pitch_rates.quality()}"),
        ("pitch", "Cm_de_per_rad"): (aero.pitch_rates["de"], f"{d}{rates}, {aero.pitch_rates.quality()}"),
        ("pitch", "lift_arm_mac"): (aero.lift_arm["arm"], f"{d}dCm/dCL of the static lift about the CG, "
                                    f"{aero.lift_arm_method}, {aero.lift_arm.quality()}"),
        ("propulsion", "power_sl_hp"): (prop.power_sl_hp, f"{d}{tunnel}: shaft power at {speeds[1]:.0f} ft/s, "
                                        f"P = a sigma + b, P_SL = a + b, {prop.lapse.quality()}{prop.lapse_note}"),
        ("propulsion", "rated_rpm"): (prop.rated_rpm, f"{d}{tunnel}: engine rpm at {h0:.0f} ft, {speeds[-1]:.0f} ft/s "
                                      f"(range over the flight speeds "
                                      f"{prop.rpm_range[0]:.0f}-{prop.rpm_range[1]:.0f})"),
        ("propulsion", "lapse_offset"): (prop.lapse_offset, f"{d}{tunnel}: c = -b / a of P = a sigma + b, "
                                         f"{prop.lapse.quality()}{prop.lapse_note}"),
        ("propulsion", "prop_efficiency"): (prop.prop_efficiency, f"{d}{_efficiency_source(prop, tunnel)}"),
        ("propulsion", "static_thrust_lbf"): (prop.static_thrust_lbf, f"{d}{tunnel}: fitted with prop_efficiency "
                                              "(same fit); measured at full throttle, 0 ft, no wind: "
                                              f"{prop.measured_static_thrust_lbf:.0f} lbf"),
        ("propulsion", "prop_diameter_ft"): (propeller_diameter_ft(src.propeller),
                                             f"{d}{src.propeller.name} <diameter>"),
        ("controls", "elevator_min_deg"): (math.degrees(lo), f"{d}deflection reached commanding beyond the "
                                           "trailing-edge-up stop (fcs/elevator-pos-rad)"),
        ("controls", "elevator_max_deg"): (math.degrees(hi), f"{d}deflection reached commanding beyond the "
                                           "trailing-edge-down stop (fcs/elevator-pos-rad)"),
        ("controls", "elevator_rate_dps"): (math.degrees(rate), f"{d}fastest deflection change per control step "
                                            "crossing the travel" + ("" if limited else ": no rate limit in the FCS "
                                            "(full travel within one step), so the travel per step")),
        ("environment", "g_fps2"): (G_FPS2, "standard gravity 9.80665 m/s^2 (ICAO Doc 7488, ISA 1976)"),
    }


def _efficiency_source(prop, tunnel: str) -> str:
    """The source of the efficiency: its fit, and how linear the thrust is in the throttle."""
    bound = ("efficiency at its upper bound 1 (thrust nearly flat in speed, as a fixed-pitch propeller's: the "
             "model's shape comes closest so), " if prop.prop_efficiency > 0.999 else "")
    return (f"{tunnel} and static: efficiency and static thrust closest to the thrust, rms {prop.thrust_rms_lbf:.1f} "
            f"lbf, R^2 {prop.thrust_r2:.4f}, max error {100 * prop.thrust_max_rel_err:.1f} %, {bound}"
            f"{sum(p.throttle == 1 for p in prop.points)} points; thrust vs throttle through 0: "
            f"R^2 {prop.throttle.r2:.4f}; {prop.unsettled} unsettled points")
