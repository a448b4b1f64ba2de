"""Total Energy Control System (TECS): the production-autopilot baseline law.

The structure is the one published for ArduPilot's ``AP_TECS`` (ArduPlane "TECS (Total
Energy Control System) for Speed and Height Tuning Guide", parameters ``TECS_SPDWEIGHT``,
``TECS_PTCH_DAMP``, ``TECS_THR_DAMP``, ``TECS_INTEG_GAIN``, ``TECS_TIME_CONST``) and PX4's
``TECS`` library (PX4 user guide, "Controller Diagrams: Total Energy Control System" and
"Fixed-wing TECS tuning"; parameters ``FW_T_SPDWEIGHT``, ``FW_T_THR_DAMP``,
``FW_T_I_GAIN_THR``, ``FW_T_PTCH_DAMP``, ``FW_T_I_GAIN_PIT``, ``FW_T_TAS_TC``; the
``tecs_status`` message: rate set points and estimates, integrators, underspeed mode),
after Lambregts's total energy control concept. Written from those descriptions, not from
their code. Per unit mass, in ft^2/s^3:

    specific total energy rate     STE' = g hdot + V Vdot
    specific energy balance rate   SEB' = w_p g hdot - w_k V Vdot
    w_k = clip(w, 0, 1),  w_p = clip(2 - w, 0, 1),  w the speed weight (0..2: 0 pitch
    controls height rate only, 1 both equally, 2 pitch controls speed only)

Demands: our commands are ``[V, gamma]`` (shaped by ``controller.laws.shaping``, as for every
law), so the flight-path command becomes the climb-rate demand ``hdot_c = Vc sin(gammac)``
(PX4's direct height-rate set point) and the speed demand ``Vdot_c = (Vc - V) / tau_V +
dVc/dt``. Estimates: ``hdot = V sin(gamma)`` from the measured state, ``Vdot`` a low-passed
difference of the measured speed (the autopilots use a complementary filter on the
accelerometer, which these plants do not expose).

Throttle (the total energy loop, PX4 ``FW_T_THR_DAMP`` / ``FW_T_I_GAIN_THR``)::

    throttle = thr_trim(Vc, gammac) + k_STE (V Vdot_c + K_thr e_STE + I_thr),
    dI_thr/dt = K_I,thr e_STE,       e_STE = STE'_c - STE'

with ``k_STE = m / (eta P_full(h))`` the throttle per unit specific energy rate of the
assumed model (a throttle change dT moves (T - D) V / m by eta P_full dT / m), which is the
role of ``1 / (STE'_max - STE'_min)`` in the published equations.

Pitch (the energy balance loop, ``TECS_PTCH_DAMP`` / ``FW_T_I_GAIN_PIT``)::

    theta_c = alpha_trim(Vc, gammac) + (SEB'_c + K_pitch e_SEB) / (V g) + I_pitch,
    dI_pitch/dt = K_I,pitch e_SEB / (V g),     e_SEB = SEB'_c - SEB'

``alpha_trim`` plays the pitch-trim offset of the autopilots. The inner pitch-attitude loop
(the autopilots' separate pitch attitude controller) gives a pitch-rate demand ``q_c =
(theta_c - theta) / tau_theta`` (limited) and the elevator from a PI pitch-rate loop,
``de = de_trim - K_q ((q_c - q) + K_I,q int (q_c - q) dt)`` (pitch-rate damping; the integral,
PX4's ``FW_PR_I``, removes the elevator the trim feed-forward gets wrong, so the attitude
follows its demand without a standing error; positive elevator is trailing edge down).

Integrators are clipped to their limits and frozen while the control they feed is saturated
in the direction they push (anti-windup). Pitch demand is limited to the pitch limits.

Underspeed protection (PX4's underspeed ratio; ArduPilot's underspeed flag): as the airspeed
falls from the minimum airspeed ``V_min = k_min V_stall(h)`` (clean stall speed of the
assumed model, the ``ARSPD_FBW_MIN`` / ``FW_AIRSPD_MIN`` role) to ``k_full V_min``, the
ratio ``r`` goes 0 -> 1; the speed weight is blended toward 2 (pitch controls speed only)
and the throttle floor toward full throttle. The speed demand is never below ``V_min``.
Because it watches the airspeed against a fixed minimum, it does not see a lowered stall
angle of attack (thesis case 4) until the aircraft is already slow: the late action the
near-stall comparison measures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from controller.assumed.envelope import stall_speed_fps
from controller.assumed.model import flight_factors
from controller.assumed.params import ModelParams
from controller.assumed.vectors import (
    IELEVATOR,
    IGAMMA,
    IQ,
    ITHETA,
    ITHROTTLE,
    IV,
    IY_GAMMA,
    IY_V,
    N_CONTROL,
    OUTPUT_STATE_INDEX,
)
from controller.errors import ParameterError
from controller.laws.shaping import CommandShaper
from controller.laws.trim_map import TrimMapSetPoint


@dataclass(frozen=True)
class TECSConfig:
    """TECS gains and limits for the Bonanza (defaults tuned once, see below).

    Tuned on the assumed-model plant at the thesis's two design conditions (181.23 ft/s,
    3,000 ft and 211.74 ft/s, 5,000 ft) with +5 ft/s and +2 deg steps, as the tuning guides
    prescribe: first the inner pitch loop (fastest well-damped pitch-attitude response
    without elevator saturation), then the throttle and pitch damping for a well-damped,
    non-oscillating energy response, then the integrators for the steady-state error, then
    checked unchanged on JSBSim. The speed weight is the autopilots' default (1).

    Attributes
    ----------
    speed_weight : float
        ``w``, 0..2 (``TECS_SPDWEIGHT`` / ``FW_T_SPDWEIGHT``).
    speed_time_const_s : float
        ``tau_V``: speed error to speed-rate demand (``FW_T_TAS_TC`` role).
    throttle_damping : float
        ``K_thr``, on the total energy rate error (``FW_T_THR_DAMP``).
    throttle_integ_gain_ps : float
        ``K_I,thr`` (1/s) (``FW_T_I_GAIN_THR``).
    throttle_integ_limit_norm : float
        Limit of ``k_STE I_thr`` (fraction of full throttle).
    pitch_damping : float
        ``K_pitch``, on the energy balance rate error (``FW_T_PTCH_DAMP``).
    pitch_integ_gain_ps : float
        ``K_I,pitch`` (1/s) (``FW_T_I_GAIN_PIT``).
    pitch_integ_limit_rad : float
        Limit of ``I_pitch``.
    pitch_min_rad, pitch_max_rad : float
        Pitch demand limits (``FW_P_LIM_MIN`` / ``FW_P_LIM_MAX``).
    pitch_time_const_s : float
        ``tau_theta``, pitch error to pitch-rate demand (``FW_P_TC``).
    pitch_rate_max_radps : float
        Pitch-rate demand limit.
    elevator_per_pitch_rate_s : float
        ``K_q``, elevator (rad) per pitch-rate error (rad/s) (``FW_PR_P``).
    pitch_rate_integ_gain_ps : float
        ``K_I,q`` (1/s), the pitch-rate loop's integral relative to ``K_q`` (``FW_PR_I``).
    elevator_integ_limit_rad : float
        Limit of the pitch-rate integral's elevator (``FW_PR_IMAX``).
    vdot_filter_s : float
        Time constant of the speed-rate estimate's low-pass filter.
    min_speed_factor : float
        ``k_min``: minimum airspeed over the clean stall speed (``ARSPD_FBW_MIN`` role).
    underspeed_full_factor : float
        ``k_full``: fully undersped at this fraction of the minimum airspeed (ArduPilot's 0.9).
    """

    speed_weight: float = 1.0
    speed_time_const_s: float = 1.0
    throttle_damping: float = 0.5
    throttle_integ_gain_ps: float = 0.3
    throttle_integ_limit_norm: float = 0.3
    pitch_damping: float = 1.0
    pitch_integ_gain_ps: float = 0.6
    pitch_integ_limit_rad: float = math.radians(8.0)
    pitch_min_rad: float = math.radians(-15.0)
    pitch_max_rad: float = math.radians(20.0)
    pitch_time_const_s: float = 0.4
    pitch_rate_max_radps: float = math.radians(10.0)
    elevator_per_pitch_rate_s: float = 0.25
    pitch_rate_integ_gain_ps: float = 1.0
    elevator_integ_limit_rad: float = math.radians(5.0)
    vdot_filter_s: float = 0.2
    min_speed_factor: float = 1.2
    underspeed_full_factor: float = 0.9

    def __post_init__(self):
        if not 0.0 <= self.speed_weight <= 2.0:
            raise ParameterError(f"TECSConfig.speed_weight {self.speed_weight}: allowed 0..2")
        if not 0.0 < self.underspeed_full_factor < 1.0:
            raise ParameterError(f"TECSConfig.underspeed_full_factor {self.underspeed_full_factor}: allowed (0, 1)")
        if self.pitch_min_rad >= self.pitch_max_rad:
            raise ParameterError("TECSConfig: pitch_min_rad must be below pitch_max_rad")
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value):
                raise ParameterError(f"TECSConfig.{f.name} {value}: must be finite")
            if f.name in _POSITIVE and value <= 0.0:
                raise ParameterError(f"TECSConfig.{f.name} {value}: must be > 0")
            if value < 0.0 and f.name not in ("pitch_min_rad",):
                raise ParameterError(f"TECSConfig.{f.name} {value}: must be >= 0")


_POSITIVE = ("speed_time_const_s", "pitch_time_const_s", "pitch_rate_max_radps", "elevator_per_pitch_rate_s",
             "vdot_filter_s", "min_speed_factor")


def energy_weights(speed_weight: float) -> tuple[float, float]:
    """``(w_p, w_k)``: potential and kinetic energy weights of the balance for a speed weight 0..2."""
    return min(max(2.0 - speed_weight, 0.0), 1.0), min(max(speed_weight, 0.0), 1.0)


def underspeed_ratio(V_fps: float, V_min_fps: float, full_factor: float) -> float:
    """0 at or above ``V_min``, rising linearly to 1 at ``full_factor V_min`` and below."""
    return min(max((V_min_fps - V_fps) / ((1.0 - full_factor) * V_min_fps), 0.0), 1.0)


class TECSLaw:
    """TECS law behind the ``ControlLaw`` interface (module docstring for the equations).

    Parameters
    ----------
    params : ModelParams
        The assumed model: trim feed-forward, throttle per energy rate, clean stall speed.
    u_min, u_max : array_like
        Control limits ``[throttle, elevator_rad]``.
    dt_s : float
        Control step (s).
    shaper : CommandShaper
        The pilot's command reaches the law through it, as for every law.
    config : TECSConfig
        Gains and limits.
    """

    name = "tecs"

    def __init__(self, params: ModelParams, u_min, u_max, dt_s: float, shaper: CommandShaper,
                 config: TECSConfig = TECSConfig()):
        self.params = params
        self.u_min, self.u_max = np.asarray(u_min, float), np.asarray(u_max, float)
        self.dt_s = dt_s
        self.shaper = shaper
        self.config = config
        self.set_point = TrimMapSetPoint(params)
        self.reset()

    def reset(self) -> None:
        """Clear the integrators, filters and the shaped command before a flight."""
        self.shaper.reset()
        self.integ_thr = 0.0  # ft^2/s^3 (specific energy rate units)
        self.integ_pitch_rad = 0.0
        self.integ_elevator_rad = 0.0
        self._V_prev_fps = None
        self._Vdot_fps2 = 0.0
        self._diag = {"tecs_underspeed_ratio": 0.0, "tecs_pitch_sp_deg": 0.0, "tecs_throttle_integ_norm": 0.0,
                      "tecs_pitch_integ_deg": 0.0}

    def diagnostics(self) -> dict[str, float]:
        """The last step's underspeed ratio, pitch demand and integrators (logged by the loop)."""
        return dict(self._diag)

    def _speed_rate_fps2(self, V_fps: float) -> float:
        """Low-passed backward difference of the measured speed."""
        if self._V_prev_fps is not None:
            a = self.dt_s / (self.config.vdot_filter_s + self.dt_s)
            self._Vdot_fps2 += a * ((V_fps - self._V_prev_fps) / self.dt_s - self._Vdot_fps2)
        self._V_prev_fps = V_fps
        return self._Vdot_fps2

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        """Controls ``[throttle, elevator_rad]`` (saturated) for measured ``x`` and command ``yc``."""
        c, p = self.config, self.params
        x = np.asarray(x, float)
        V, gamma, q, theta = x[IV], x[IGAMMA], x[IQ], x[ITHETA]
        g = p.g_fps2
        V_min = c.min_speed_factor * float(stall_speed_fps(max(h_ft, 0.0), p))
        yc = self.shaper(yc, x[list(OUTPUT_STATE_INDEX)])
        Vc = max(float(yc[IY_V]), V_min)
        gc = float(yc[IY_GAMMA])
        xc, uc = self.set_point(np.array([Vc, gc]), h_ft)
        alpha_trim = xc[ITHETA] - xc[IGAMMA]

        # demands and estimates (specific energy rates, ft^2/s^3)
        hdot_c, hdot = Vc * math.sin(gc), V * math.sin(gamma)
        Vdot_c = (Vc - V) / c.speed_time_const_s
        Vdot = self._speed_rate_fps2(V)
        ratio = underspeed_ratio(V, V_min, c.underspeed_full_factor)
        w_p, w_k = energy_weights(c.speed_weight + ratio * (2.0 - c.speed_weight))

        # total energy -> throttle
        e_ste = (g * hdot_c + V * Vdot_c) - (g * hdot + V * Vdot)
        k_ste = p.mass_slug / flight_factors(h_ft, p)[1]
        thr_raw = uc[ITHROTTLE] + k_ste * (V * Vdot_c + c.throttle_damping * e_ste + self.integ_thr)
        thr_floor = max(self.u_min[ITHROTTLE], ratio * self.u_max[ITHROTTLE])
        throttle = min(max(thr_raw, thr_floor), self.u_max[ITHROTTLE])
        push = c.throttle_integ_gain_ps * e_ste
        if not ((thr_raw >= self.u_max[ITHROTTLE] and push > 0) or (thr_raw <= self.u_min[ITHROTTLE] and push < 0)):
            limit = c.throttle_integ_limit_norm / k_ste
            self.integ_thr = min(max(self.integ_thr + push * self.dt_s, -limit), limit)

        # energy balance -> pitch demand
        seb_c = w_p * g * hdot_c - w_k * V * Vdot_c
        e_seb = seb_c - (w_p * g * hdot - w_k * V * Vdot)
        pitch_raw = alpha_trim + (seb_c + c.pitch_damping * e_seb) / (V * g) + self.integ_pitch_rad
        pitch_sp = min(max(pitch_raw, c.pitch_min_rad), c.pitch_max_rad)

        # inner pitch-attitude loop -> elevator, with pitch-rate damping
        q_c = min(max((pitch_sp - theta) / c.pitch_time_const_s, -c.pitch_rate_max_radps), c.pitch_rate_max_radps)
        de_raw = uc[IELEVATOR] - c.elevator_per_pitch_rate_s * (q_c - q) + self.integ_elevator_rad
        de = min(max(de_raw, self.u_min[IELEVATOR]), self.u_max[IELEVATOR])
        push_de = -c.elevator_per_pitch_rate_s * c.pitch_rate_integ_gain_ps * (q_c - q)
        if not ((de_raw >= self.u_max[IELEVATOR] and push_de > 0) or (de_raw <= self.u_min[IELEVATOR] and push_de < 0)):
            self.integ_elevator_rad = min(max(self.integ_elevator_rad + push_de * self.dt_s, -c.elevator_integ_limit_rad),
                                          c.elevator_integ_limit_rad)
        push = c.pitch_integ_gain_ps * e_seb / (V * g)  # > 0 asks for more pitch, i.e. less elevator
        pitch_limited = (pitch_raw >= c.pitch_max_rad and push > 0) or (pitch_raw <= c.pitch_min_rad and push < 0)
        elevator_limited = (de_raw <= self.u_min[IELEVATOR] and push > 0) or (de_raw >= self.u_max[IELEVATOR] and push < 0)
        if not (pitch_limited or elevator_limited):
            self.integ_pitch_rad = min(max(self.integ_pitch_rad + push * self.dt_s, -c.pitch_integ_limit_rad),
                                       c.pitch_integ_limit_rad)

        self._diag = {"tecs_underspeed_ratio": ratio, "tecs_pitch_sp_deg": math.degrees(pitch_sp),
                      "tecs_throttle_integ_norm": k_ste * self.integ_thr,
                      "tecs_pitch_integ_deg": math.degrees(self.integ_pitch_rad)}
        u = np.zeros(N_CONTROL)
        u[ITHROTTLE], u[IELEVATOR] = throttle, de
        return u
