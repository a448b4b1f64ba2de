"""The assumed model's propulsion (``controller.assumed.propulsion``) fitted to a JSBSim aircraft.

The model: shaft power ``P = throttle P_SL (sigma - c) / (1 - c)`` and thrust
``T = eta P / (V^4 + V0^4)^(1/4)``, ``V0 = eta P_SL / T_static`` (one efficiency, built for a
governed constant-speed propeller). JSBSim's engine and propeller are measured in a wind
tunnel: the trimmed aircraft is held in place (``forces/hold-down``) in a head wind of the
airspeed wanted and stepped through the plant's own ``step`` (so the throttle means what the
plant's throttle means) until the thrust settles; thrust and shaft power are the sums over the
engines (``fdm_bridge.plants.engines.total``: the model has one power plant), the rpm engine
0's (every engine is driven alike). Then:

* ``P_SL`` and ``c``: the full-throttle shaft power at each altitude of the grid (at the
  middle wind speed) is linear in the density ratio, ``P = a sigma + b``: ``P_SL = a + b``,
  ``c = -b / a`` (least squares); a ``c`` below the model's bound 0 (a power falling a little
  more slowly than the density: the stock Camel's mixture schedule) is held at 0, ``P = P_SL
  sigma`` fitted alone, where that fit is within :data:`LAPSE_HELD_MAX_ERROR` at every altitude
  (else refused, as a ``c`` of 1 or more is);
* ``eta`` and ``T_static``: the pair that makes the model's thrust closest (least squares,
  in lbf) to the measured full-throttle thrust at every speed of the grid and every altitude,
  the static point (sea level, no wind) included; the measured static thrust is reported
  beside the fitted one (they differ where one efficiency cannot describe the propeller);
* ``rated_rpm``: the engine speed at full throttle at sea level and the fastest wind speed;
* linearity in throttle (the model's thrust is proportional to it): the thrust at
  throttle 0.25 .. 1 at sea level and the middle speed, fitted through zero.

A fixed-pitch propeller has no single efficiency (its ``T V / P`` rises and falls with the
advance ratio): the fit is the best single one and its residual says how far that is.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from controller.assumed.atmosphere import density_ratio
from controller.errors import ParameterError
from fdm_bridge.derive.fitting import Fit, fit_linear
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.engines import total

HP_FTLBFPS = 550.0  # ft lbf/s per mechanical horsepower (definition)
SETTLE_S, SETTLE_MAX_S, SETTLE_CHECK_S, SETTLED_LBF = 6.0, 30.0, 0.5, 0.05
THROTTLES = (0.25, 0.5, 0.75, 1.0)
ETA_BOUNDS = (0.2, 1.0)
STATIC_BOUNDS = (0.5, 3.0)  # static-thrust search range, times the measured static thrust
#: Largest relative error of the lapse held at c = 0 that is accepted: the spread the throttle
#: maps already carry (their fraction off by 0.2-2.3 % at +-30 ft/s, commands >= 0.35, plant.toml).
LAPSE_HELD_MAX_ERROR = 0.02


@dataclass(frozen=True)
class TunnelPoint:
    """One settled wind-tunnel measurement."""

    V_fps: float
    h_ft: float
    throttle: float
    thrust_lbf: float
    power_hp: float
    rpm: float
    settled: bool


@dataclass(frozen=True)
class PropulsionFit:
    """The propulsion coefficients and the measurements and fits they came from."""

    power_sl_hp: float
    lapse_offset: float
    lapse: Fit
    static_thrust_lbf: float
    measured_static_thrust_lbf: float
    prop_efficiency: float
    thrust_rms_lbf: float
    thrust_r2: float
    thrust_max_rel_err: float
    rated_rpm: float
    rpm_range: tuple[float, float]
    throttle: Fit
    points: tuple[TunnelPoint, ...]
    lapse_note: str = ""  # how c was held at its bound, for the source strings

    @property
    def unsettled(self) -> int:
        """Measurements whose thrust was still moving by more than SETTLED_LBF at SETTLE_MAX_S."""
        return sum(not p.settled for p in self.points)


def tunnel(plant, V_fps: float, h_ft: float, throttle: float, elevator_rad: float, psi_rad: float) -> TunnelPoint:
    """Settled thrust, power and rpm of the held-down ``plant`` in a head wind ``V_fps``."""
    plant.set_property(jp.WIND_NORTH.name, -V_fps * math.cos(psi_rad))
    plant.set_property("atmosphere/wind-east-fps", -V_fps * math.sin(psi_rad))

    def run(seconds: float) -> None:
        for _ in range(int(round(seconds / plant.dt_s))):
            plant.step(throttle, elevator_rad)

    run(SETTLE_S)
    elapsed, last = SETTLE_S, total(plant, jp.PROP_THRUST.name)
    settled = False
    while elapsed < SETTLE_MAX_S and not settled:
        run(SETTLE_CHECK_S)
        elapsed += SETTLE_CHECK_S
        now = total(plant, jp.PROP_THRUST.name)
        settled, last = abs(now - last) <= SETTLED_LBF, now
    return TunnelPoint(V_fps, h_ft, throttle, total(plant, jp.PROP_THRUST.name), total(plant, jp.ENGINE_POWER.name),
                       plant.get_property(jp.ENGINE_RPM.name), settled)


def model_thrust_lbf(V_fps, h_ft, eta: float, power_sl_hp: float, lapse_offset: float, static_thrust_lbf: float):
    """``controller.assumed.propulsion.thrust_lbf`` at full throttle for trial coefficients."""
    p_sl = power_sl_hp * HP_FTLBFPS
    lapse = (density_ratio(np.asarray(h_ft, dtype=float)) - lapse_offset) / (1.0 - lapse_offset)
    v0 = eta * p_sl / static_thrust_lbf
    V = np.asarray(V_fps, dtype=float)
    return eta * p_sl * lapse / (V**4 + v0**4) ** 0.25


def measure(plant, altitudes_ft, speeds_fps, trim_at) -> list[TunnelPoint]:
    """Wind-tunnel points: full throttle at ``speeds_fps`` (and 0) at every altitude, and the
    throttle sweep at the first altitude and the middle speed.

    ``trim_at(h_ft)`` trims the plant at that altitude and returns its ``TrimInfo``; the
    plant is then held down there (trim it again before flying it).
    """
    points = []
    mid = float(speeds_fps[len(speeds_fps) // 2])
    for k, h in enumerate(altitudes_ft):
        info = trim_at(h)
        psi = plant.get_property(jp.HEADING.name)
        plant.set_property(jp.HOLD_DOWN.name, 1.0)
        speeds = ([0.0] if k == 0 else []) + [float(v) for v in speeds_fps]
        points += [tunnel(plant, V, h, 1.0, info.elevator_rad, psi) for V in speeds]
        if k == 0:
            points += [tunnel(plant, mid, h, thr, info.elevator_rad, psi) for thr in THROTTLES[:-1]]
        plant.set_property(jp.HOLD_DOWN.name, 0.0)
    return points


def _lapse_refusal(by_altitude: list[TunnelPoint], slope: float, offset: float, V_fps: float) -> str:
    """The one line refusing full-throttle powers (``by_altitude``, lowest first) whose least-squares
    lapse ``P = slope sigma + b`` has ``c = offset`` outside ``0 <= c < 1``, saying which way the
    power departs from the model's lapse (which falls at least as fast as the density)."""
    low, high = by_altitude[0], by_altitude[-1]
    rises = [(a, b) for a, b in itertools.pairwise(by_altitude) if b.power_hp >= a.power_hp]
    if rises:
        a, b = rises[0]
        how = f"it rises with altitude ({a.power_hp:.0f} hp at {a.h_ft:.0f} ft, {b.power_hp:.0f} hp at {b.h_ft:.0f} ft)"
    elif slope > 0.0 and offset < 0.0:
        ratio = float(density_ratio(high.h_ft) / density_ratio(low.h_ft))
        how = (f"it falls more slowly than the air density ({high.power_hp / low.power_hp:.1%} of the power where "
               f"the density is {ratio:.1%})")
    else:
        how = "the fit puts the power's zero at or above the lowest altitude's density"
    return (f"full-throttle shaft power {low.power_hp:.0f} hp at {low.h_ft:.0f} ft and {high.power_hp:.0f} hp at "
            f"{high.h_ft:.0f} ft ({V_fps:.0f} ft/s): the assumed model's power lapse, P_SL (sigma - c) / (1 - c) "
            f"with 0 <= c < 1, cannot express it (c = {offset:.3g}): {how}; allowed: an engine whose power falls "
            f"at least as fast as the air density")


def fit_propulsion(points: list[TunnelPoint], speeds_fps) -> PropulsionFit:
    """The model's propulsion coefficients from :func:`measure`'s points."""
    mid = float(speeds_fps[len(speeds_fps) // 2])
    full = [p for p in points if p.throttle == 1.0]
    h0 = min(p.h_ft for p in full)
    at_mid = [p for p in full if p.V_fps == mid]
    lapse = fit_linear([[1.0, float(density_ratio(p.h_ft))] for p in at_mid], [p.power_hp for p in at_mid],
                       ("0", "sigma"))
    power_sl = lapse["0"] + lapse["sigma"]
    offset = -lapse["0"] / lapse["sigma"]
    note = ""
    if offset < 0.0 < lapse["sigma"]:  # held at the bound where P = P_SL sigma fits as closely as the maps do
        sigma, power = (np.array(v) for v in zip(*[(float(density_ratio(p.h_ft)), p.power_hp) for p in at_mid]))
        held = fit_linear(sigma[:, None], power, ("sigma",))
        error = float(np.max(np.abs(held["sigma"] * sigma - power) / power))
        if error <= LAPSE_HELD_MAX_ERROR:
            note = (f"; c fitted {offset:.3g}, below the lapse's bound 0, held there: P = P_SL sigma, "
                    f"{held.quality()}, largest error {error:.1%}")
            power_sl, offset, lapse = held["sigma"], 0.0, held
    if not 0.0 <= offset < 1.0:  # the power does not fall with the density as the model's lapse can
        raise ParameterError(_lapse_refusal(sorted(at_mid, key=lambda p: p.h_ft), lapse["sigma"], offset, mid))
    measured_static = next(p.thrust_lbf for p in full if p.V_fps == 0.0 and p.h_ft == h0)
    V, h, T = (np.array([getattr(p, k) for p in full]) for k in ("V_fps", "h_ft", "thrust_lbf"))

    def residual(z):
        return model_thrust_lbf(V, h, z[0], power_sl, offset, z[1]) - T

    lower = (ETA_BOUNDS[0], STATIC_BOUNDS[0] * measured_static)
    upper = (ETA_BOUNDS[1], STATIC_BOUNDS[1] * measured_static)
    sol = least_squares(residual, x0=(0.8, measured_static), bounds=(lower, upper),
                        x_scale=(0.1, 0.1 * measured_static),
                        xtol=1e-12, ftol=1e-12)
    eta, static = (float(v) for v in sol.x)
    resid = residual(sol.x)
    sweep = [p for p in points if p.V_fps == mid and p.h_ft == h0]
    throttle = fit_linear([[p.throttle] for p in sweep], [p.thrust_lbf for p in sweep], ("per_throttle",))
    fastest = max(p.V_fps for p in full if p.h_ft == h0)
    rpms = [p.rpm for p in full if p.V_fps > 0]
    return PropulsionFit(
        power_sl_hp=power_sl, lapse_offset=offset, lapse=lapse, static_thrust_lbf=static,
        measured_static_thrust_lbf=measured_static, prop_efficiency=eta,
        thrust_rms_lbf=float(np.sqrt(np.mean(resid**2))),
        thrust_r2=1.0 - float(np.sum(resid**2) / np.sum((T - T.mean()) ** 2)),
        thrust_max_rel_err=float(np.max(np.abs(resid) / T)),
        rated_rpm=next(p.rpm for p in full if p.h_ft == h0 and p.V_fps == fastest),
        rpm_range=(min(rpms), max(rpms)), throttle=throttle, points=tuple(points), lapse_note=note,
    )
