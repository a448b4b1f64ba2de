"""Lift, drag and pitching-moment coefficients of the assumed model fitted to a JSBSim aircraft.

At every trimmed state of the envelope grid the aerodynamic coefficients are sampled
(:class:`fdm_bridge.derive.probe.AeroProbe`) at the trim, at central perturbations of angle
of attack, pitch rate and elevator, and with the flight path tilted by 45 deg at the same
angle of attack, airspeed and pitch rate (only the weight's normal component changes, so only
the angle-of-attack rate does, ``alphadot = q - dgamma/dt``: the one clean way to move it
alone). The rate and elevator derivatives are least-squares fits of the differences at fixed
angle of attack (the q pair, the elevator pair, the tilted-vs-trim pair; a stock aircraft's
tables in alpha cancel there); the static terms are least-squares fits over the trims and
their angle-of-attack perturbations, rate and elevator terms removed (thesis eqs 147-149):

    CL = CL0 + CL_alpha alpha + CL_alphadot alphadot_hat + CL_q q_hat + CL_de de
    Cm = Cm0 + Cm_alpha alpha + Cm_alphadot alphadot_hat + Cm_q q_hat + Cm_de de
    CD = CD0 + CDk CL^2

The lift's moment arm ``lift_arm_mac`` (``dCm / dCL`` of the static lift about the CG, the share
``lift_arm_mac CL_alpha`` of ``Cm_alpha`` that a lift-slope failure moves) is measured with the
plant's own lift-slope failure where it has one (an acfc plant, ``fault/cl-alpha-scale``): at
the trims' static samples, the same state flown at the clean lift slope and at
``ARM_LIFT_SCALE``, ``dCm = lift_arm_mac dCL`` by least squares, rate terms removed from both
(the changed lift changes alpha-dot in JSBSim's evaluation). Without one (a stock aircraft
without its ``plant.toml``) it is the geometry of a lift force at JSBSim's aerodynamic reference
point (``AeroProbe.lift_arm_mac``) at each sample's alpha, weighted by the lift above ``CL0``.

The stall (``controller.assumed.model.stall_shape_rad``) comes from a sweep of the static
lift ``CL - CL_alphadot alphadot_hat - CL_q q_hat - CL_de de`` in angle of attack at the
slowest trimmed speed: the lift peak is ``alpha_stall``; the rounding width ``w`` is the one
that gives the measured ``CLmax = CL0 + CL_alpha (alpha_stall - w/2)``; the post-stall slope
ratio is the least-squares fit of the model's shape past the peak to the sweep from
``alpha_stall`` to ``alpha_stall + w + 4 deg``. Samples past ``alpha_stall - w`` (the rounded
top) are left out of the static fits, which are then repeated. An aircraft with stall
hysteresis (the c172p's ``<hysteresis_limits>``) is brought back to low angle of attack
before each approach to the peak, so the sweep's rising branch is the attached-flow one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from controller.errors import ParameterError
from fdm_bridge.derive.fitting import Fit, fit_linear
from fdm_bridge.derive.probe import AeroProbe, AeroSample
from fdm_bridge.plants.plant import TrimInfo

#: Central perturbations about each trim: angle of attack, pitch rate, elevator, airspeed
#: fraction. Large enough to average over the breakpoints of a stock aircraft's tables
#: (typically 2-4 deg apart), small enough to stay in the linear range.
ALPHA_STEP_RAD = math.radians(1.5)
Q_STEP_RADPS = math.radians(3.0)
ELEVATOR_STEP_RAD = math.radians(2.0)
#: The flight path tilted at fixed angle of attack, airspeed and pitch rate: only the weight's
#: normal component changes, so only the angle-of-attack rate does (``alphadot = q - dgamma/dt``).
GRAVITY_TILT_RAD = math.radians(45.0)
#: The lift slope the lift's moment arm is measured at (a fraction of the clean one).
ARM_LIFT_SCALE = 0.5
SWEEP_DEG = (-4.0, 30.0, 0.5)  # stall sweep: first, last, step
POST_STALL_SPAN_DEG = 4.0
RATE_TERMS = ("alphadot_hat", "q_hat", "de")
_STALL_PASSES = 4
_MIN_KEPT = 0.75  # a lift curve that bends all the way up (no linear range): stop dropping samples


@dataclass(frozen=True)
class StallFit:
    """The stall shape's three numbers and how they were measured."""

    alpha_stall_rad: float
    rounding_rad: float
    post_stall_slope_ratio: float
    cl_max: float
    V_fps: float
    h_ft: float
    post_stall_rms: float


@dataclass(frozen=True)
class AeroFit:
    """The fitted terms: ``lift`` / ``pitch`` (``0``, ``alpha``), ``lift_rates`` / ``pitch_rates``
    (``alphadot_hat``, ``q_hat``, ``de``), ``drag`` (``0``, ``CL2``), ``lift_arm`` (``arm``, by
    the method ``lift_arm_method`` names), the stall, the static samples used."""

    lift: Fit
    lift_rates: Fit
    pitch: Fit
    pitch_rates: Fit
    drag: Fit
    lift_arm: Fit
    lift_arm_method: str
    stall: StallFit
    samples: tuple[AeroSample, ...]


def perturbation_samples(probe: AeroProbe, trims: list[TrimInfo]) -> list[list[AeroSample]]:
    """Per trim: the samples at the trim and at its perturbations, in the order of
    ``_PERTURBATIONS`` (trim, +-alpha, +-q, +-elevator, flight path + GRAVITY_TILT_RAD)."""
    return [[probe.sample(t.V_fps, t.h_ft, t.alpha_rad + da, dq, t.elevator_rad + dde, t.gamma_rad + dg)
             for da, dq, dde, dg in _PERTURBATIONS] for t in trims]


_PERTURBATIONS = ((0, 0, 0, 0), (ALPHA_STEP_RAD, 0, 0, 0), (-ALPHA_STEP_RAD, 0, 0, 0), (0, Q_STEP_RADPS, 0, 0),
                  (0, -Q_STEP_RADPS, 0, 0), (0, 0, ELEVATOR_STEP_RAD, 0), (0, 0, -ELEVATOR_STEP_RAD, 0),
                  (0, 0, 0, GRAVITY_TILT_RAD))
_STATIC, _PAIRS = (0, 1, 2), ((3, 4), (5, 6), (7, 0))  # samples at the trim's own q, elevator; pairs at fixed alpha


def _rate_fit(groups, coefficient: str) -> Fit:
    """Central differences at fixed alpha: ``d C = C_alphadot d adot_hat + C_q d q_hat + C_de d de``."""
    rows, rhs = [], []
    for group in groups:
        for i, j in _PAIRS:
            a, b = group[i], group[j]
            rows.append([a.adot_hat - b.adot_hat, a.q_hat - b.q_hat, a.elevator_rad - b.elevator_rad])
            rhs.append(getattr(a, coefficient) - getattr(b, coefficient))
    return fit_linear(rows, rhs, RATE_TERMS)


def without_rates(sample: AeroSample, rates: Fit, coefficient: str) -> float:
    """The sample's coefficient less its fitted alpha-dot, pitch-rate and elevator terms."""
    return (getattr(sample, coefficient) - rates["alphadot_hat"] * sample.adot_hat - rates["q_hat"] * sample.q_hat
            - rates["de"] * sample.elevator_rad)


def _static_fit(samples, rates: Fit, coefficient: str) -> Fit:
    """``C - rate terms = C0 + C_alpha alpha`` over the static samples."""
    return fit_linear([[1.0, s.alpha_rad] for s in samples], [without_rates(s, rates, coefficient) for s in samples],
                      ("0", "alpha"))


def fit_stall(probe: AeroProbe, static: Fit, rates: Fit, V_fps: float, h_ft: float) -> StallFit:
    """Lift peak, rounding width and post-stall slope ratio from an angle-of-attack sweep."""
    def cl_static(alpha_rad: float) -> float:
        return without_rates(probe.sample(V_fps, h_ft, alpha_rad, 0.0, 0.0), rates, "CL")

    first, last, step = SWEEP_DEG
    alphas = np.radians(np.arange(first, last + step / 2, step))
    cl = np.array([cl_static(a) for a in alphas])
    peaks = np.nonzero((cl[1:-1] >= cl[:-2]) & (cl[1:-1] > cl[2:]))[0]
    if peaks.size == 0:
        raise ValueError(f"no lift peak between {first} and {last} deg at V = {V_fps:.0f} ft/s")
    i = int(peaks[0]) + 1
    cl_static(0.0)  # back on the attached-flow branch of an aircraft with stall hysteresis (c172p)
    peak = minimize_scalar(lambda a: -cl_static(a), bounds=(alphas[i - 1], alphas[i + 1]), method="bounded",
                           options={"xatol": 1e-7})
    a_s, cl_max = float(peak.x), -float(peak.fun)
    slope = static["alpha"]
    width = max(2.0 * (a_s - (cl_max - static["0"]) / slope), math.radians(step))
    # the model's drop below CLmax past the peak is CL_alpha r g(alpha) (stall_shape_rad):
    post = np.linspace(a_s, a_s + width + math.radians(POST_STALL_SPAN_DEG), 17)
    d2 = post - a_s
    drop = np.where(d2 <= width, d2 * d2 / (2 * width), width / 2 + (d2 - width))
    after = [cl_static(a) for a in post]
    ratio = fit_linear((-slope * drop)[:, None], [c - cl_max for c in after], ("ratio",))
    cl_static(0.0)
    if ratio["ratio"] < 0.0:  # the model's stall shape has the lift fall past its peak
        top = int(np.argmax(after))
        raise ParameterError(
            f"the static lift at {V_fps:.0f} ft/s, {h_ft:.0f} ft rises again past its first peak (CL {cl_max:.3f} at "
            f"{math.degrees(a_s):.1f} deg, {after[top]:.3f} at {math.degrees(post[top]):.1f} deg): the assumed "
            f"model's stall, its lift falling past alpha_stall (post_stall_slope_ratio >= 0), cannot express it "
            f"(least squares: {ratio['ratio']:.3g}); allowed: an aircraft whose lift falls past its peak")
    return StallFit(a_s, width, ratio["ratio"], cl_max, V_fps, h_ft, ratio.rms)


def fit_lift_arm(probe: AeroProbe, trims: list[TrimInfo], rates: tuple[Fit, Fit], alpha_max_rad: float,
                 cl0: float) -> tuple[Fit, str]:
    """``lift_arm_mac`` over the trims' static states below ``alpha_max_rad`` (module docstring),
    with the method's description; ``rates`` are the lift's and the pitching moment's rate fits."""
    states = [(t, t.alpha_rad + _PERTURBATIONS[i][0]) for t in trims for i in _STATIC]
    states = [(t, a) for t, a in states if a <= alpha_max_rad]
    if not probe.lift_failure:
        samples = [probe.sample(t.V_fps, t.h_ft, a, 0.0, t.elevator_rad, t.gamma_rad) for t, a in states]
        lift = [without_rates(r, rates[0], "CL") - cl0 for r in samples]
        fit = fit_linear([[c] for c in lift], [probe.lift_arm_mac(r.alpha_rad) * c for r, c in zip(samples, lift)],
                         ("arm",))
        return fit, ("the arm of a lift force at JSBSim's aerodynamic reference point about the CG "
                     "(metrics/aero-rp-*-in, inertia/cg-*-in) normal to the airflow at each static sample's alpha, "
                     "least squares weighted by the lift above CL0")
    rows, rhs = [], []
    for t, a in states:  # each pair flown back to back: alpha-dot settles from the evaluation before it
        clean, failed = (probe.sample(t.V_fps, t.h_ft, a, 0.0, t.elevator_rad, t.gamma_rad, scale)
                         for scale in (1.0, ARM_LIFT_SCALE))
        rows.append([without_rates(failed, rates[0], "CL") - without_rates(clean, rates[0], "CL")])
        rhs.append(without_rates(failed, rates[1], "Cm") - without_rates(clean, rates[1], "Cm"))
    return fit_linear(rows, rhs, ("arm",)), (
        f"the plant's lift-slope failure (fault/cl-alpha-scale {ARM_LIFT_SCALE:g}) at every trim and alpha +-"
        f"{math.degrees(ALPHA_STEP_RAD):.1f} deg: dCm = arm dCL, rate terms removed, least squares")


def fit_aero(probe: AeroProbe, trims: list[TrimInfo]) -> AeroFit:
    """Fit the lift, pitch and drag terms over the trims' samples, and the stall.

    The stall sweep is flown at the slowest trim; static samples above ``alpha_stall - w``
    are dropped and the static terms and the stall fitted again, until no more samples drop
    (at most ``_STALL_PASSES`` times: the stall shape takes over there).
    """
    groups = perturbation_samples(probe, trims)
    lift_rates, pitch_rates = _rate_fit(groups, "CL"), _rate_fit(groups, "Cm")
    static = [g[i] for g in groups for i in _STATIC]
    slowest = min(trims, key=lambda t: t.V_fps)
    lift = _static_fit(static, lift_rates, "CL")
    stall = fit_stall(probe, lift, lift_rates, slowest.V_fps, slowest.h_ft)
    linear = static
    for _ in range(_STALL_PASSES):
        kept = [s for s in static if s.alpha_rad <= stall.alpha_stall_rad - stall.rounding_rad]
        if len(kept) == len(linear) or len(kept) < _MIN_KEPT * len(static):
            break
        linear = kept
        lift = _static_fit(linear, lift_rates, "CL")
        stall = fit_stall(probe, lift, lift_rates, slowest.V_fps, slowest.h_ft)
    arm, arm_method = fit_lift_arm(probe, trims, (lift_rates, pitch_rates),
                                   stall.alpha_stall_rad - stall.rounding_rad, lift["0"])
    probe.release()
    cl = np.array([s.CL for s in linear])
    drag = fit_linear(np.column_stack([np.ones(cl.size), cl**2]), [s.CD for s in linear], ("0", "CL2"))
    return AeroFit(lift, lift_rates, _static_fit(linear, pitch_rates, "Cm"), pitch_rates, drag, arm, arm_method,
                   stall, tuple(linear))
