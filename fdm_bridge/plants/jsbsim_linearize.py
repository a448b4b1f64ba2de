"""Linear model of the trimmed JSBSim aircraft in the controller's state ``[V, gamma, q, theta]``.

JSBSim's own ``FGLinearization`` was tried first and is not used: on this aircraft (engine
governed at 2,700 rpm) one call took 220 s, left the time step at 0 (JSBSim issue 989), and
its throttle column is zero (the throttle acts through the manifold-pressure lag and the
governor, neither of which is a state of its linear model; its ``Rpm0`` row is zero too, so
the engine cannot be residualised out of it either). Instead the Jacobians are central
differences of the JSBSim aircraft's own equations of motion:

* **airframe** (all four state columns and the elevator): the full 6-DOF state is set through
  ``ic/*`` at the trimmed values plus one perturbation (``V``; ``gamma`` at fixed ``theta``,
  i.e. ``alpha - d``; ``q``; ``theta`` at fixed ``gamma``, i.e. ``alpha + d``), and JSBSim is
  re-initialised, which evaluates every force and moment at dt = 0. The evaluation is
  repeated until the alpha-dot terms settle (JSBSim takes alpha-dot from the previous
  evaluation's ``wdot``). The rates follow exactly from the body-axis derivatives:
  ``dV/dt = (u udot + v vdot + w wdot) / V``, ``dalpha/dt = (u wdot - w udot) / (u^2 + w^2)``,
  ``dtheta/dt = q cos(phi) - r sin(phi)`` and ``dgamma/dt = dtheta/dt - dalpha/dt``
  (wings level; the trimmed bank angle is below 0.1 deg). The elevator is perturbed through
  the FCS's stuck-elevator switch, which sets the deflection without the actuator's lag.
* **propeller** (quasi-steady, the 3-DOF view): at dt = 0 the blade angle and rpm are frozen,
  so the thrust's speed derivative would be the fixed-pitch one (about 4x the
  constant-power value). The governor holds the rpm within a second or two, far faster
  than the phugoid, so the rpm/blade-angle dynamics are residualised: the thrust's speed
  and throttle derivatives are measured with the aircraft held in place
  (``forces/hold-down``) in a head wind of ``V +- dV`` (throttle ``+- d``), the engine and
  governor settled, and the frozen-propeller thrust derivative is replaced by that
  quasi-steady one. Thrust acts along the body x axis through the CG (bonanza.xml), so it
  enters ``dV/dt`` as ``T cos(alpha)/m`` and ``dgamma/dt`` as ``T sin(alpha)/(m V)``.

The plant is left untrimmed (held in a wind tunnel): trim it again before flying it.
"""

from __future__ import annotations

import math

import numpy as np

from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE
from fdm_bridge.errors import PlantError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.engines import total
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

METHOD = (
    "central differences of JSBSim's equations of motion (ic/* + run_ic at dt = 0), propeller "
    "quasi-steady (thrust derivatives measured with the governor settled); FGLinearization not used"
)
#: Perturbations: 1 ft/s, 1e-3 rad, 1e-3 rad/s, 1e-3 rad (JSBSim's tables interpolate linearly).
STATE_STEPS = np.array([1.0, 1e-3, 1e-3, 1e-3])
ELEVATOR_STEP_RAD = 1e-3
THROTTLE_STEP = 0.02
WIND_SPEED_STEP_FPS = 2.0
# manifold lag 0.25 s; the governor then creeps the blade angle with a ~2 s time constant
# (rotating inertia 3.6 slug ft^2, prop_84in2v.xml): at least SETTLE_S, then more
# SETTLE_CHECK_S chunks until the thrust moves less than SETTLED_LBF over one, up to SETTLE_MAX_S
SETTLE_S, SETTLE_MAX_S = 6.0, 20.0
SETTLE_CHECK_S, SETTLED_LBF = 0.5, 0.05
#: Evaluations at dt = 0 before the alpha-dot terms settle (JSBSim takes alpha-dot from the
#: previous evaluation's ``wdot``).
ALPHADOT_PASSES = 3


def evaluate_at_rest(plant: JSBSimPlant, settings) -> None:
    """Write ``settings`` (``(property name, value)`` pairs: the state through ``ic/*``, any
    control) and re-initialise JSBSim :data:`ALPHADOT_PASSES` times, which evaluates every force,
    moment and acceleration at that state without advancing time."""
    for name, value in settings:
        plant.set_property(name, value)
    for _ in range(ALPHADOT_PASSES):
        plant.reinitialize()


class _Airframe:
    """The trimmed 6-DOF state of a JSBSim plant, re-evaluated with longitudinal perturbations."""

    def __init__(self, plant: JSBSimPlant):
        self.plant = plant
        g = plant.get_property
        self.V_fps, self.alpha_rad, self.theta_rad = plant.V_fps, plant.alpha_rad, plant.theta_rad
        self.q_radps, self.h_ft = plant.q_radps, plant.h_ft
        self.beta_rad, self.phi_rad, self.psi_rad = g(jp.SIDESLIP.name), g(jp.ROLL_ANGLE.name), g(jp.HEADING.name)
        self.p_radps, self.r_radps = g(jp.ROLL_RATE.name), g(jp.YAW_RATE.name)
        self.elevator_rad = plant.elevator_rad
        self.mass_slug = g(jp.MASS.name)

    def rates(self, dx=None, delevator_rad: float = 0.0):
        """``[dV/dt, dgamma/dt, dq/dt, dtheta/dt]`` and the thrust (lbf) at trim + ``dx``."""
        dx = np.zeros(N_STATE) if dx is None else dx
        p = self.plant
        V = self.V_fps + dx[IV]
        alpha = self.alpha_rad - dx[IGAMMA] + dx[ITHETA]
        evaluate_at_rest(p, ((prop.name, value) for prop, value in (
            (jp.IC_TERRAIN, TERRAIN_FT), (jp.IC_ALTITUDE, self.h_ft), (jp.IC_AIRSPEED, V), (jp.IC_ALPHA, alpha),
            (jp.IC_BETA, self.beta_rad), (jp.IC_PHI, self.phi_rad), (jp.IC_THETA, self.theta_rad + dx[ITHETA]),
            (jp.IC_PSI, self.psi_rad), (jp.IC_P, self.p_radps), (jp.IC_Q, self.q_radps + dx[IQ]), (jp.IC_R, self.r_radps),
            (jp.FAULT_ELEVATOR_STUCK_RAD, self.elevator_rad + delevator_rad), (jp.FAULT_ELEVATOR_STUCK, 1.0),
        )))
        g = p.get_property
        u, v, w = g(jp.BODY_U.name), g(jp.BODY_V.name), g(jp.BODY_W.name)
        ud, vd, wd = g(jp.U_DOT.name), g(jp.V_DOT.name), g(jp.W_DOT.name)
        q, r, phi = g(jp.PITCH_RATE.name), g(jp.YAW_RATE.name), g(jp.ROLL_ANGLE.name)
        vt = math.sqrt(u * u + v * v + w * w)
        alpha_dot = (u * wd - w * ud) / (u * u + w * w)
        theta_dot = q * math.cos(phi) - r * math.sin(phi)
        xdot = np.empty(N_STATE)
        xdot[IV] = (u * ud + v * vd + w * wd) / vt
        xdot[IGAMMA] = theta_dot - alpha_dot
        xdot[IQ] = g(jp.Q_DOT.name)
        xdot[ITHETA] = theta_dot
        return xdot, self.thrust_lbf()

    def thrust_lbf(self) -> float:
        """Net propeller thrust of all engines, with the thrust fault's external force included."""
        return total(self.plant, jp.PROP_THRUST.name) * self.plant.get_property(jp.FAULT_THRUST_SCALE.name)

    def thrust_direction(self) -> np.ndarray:
        """``d(xdot)/dT`` (per lbf) for a thrust change along the body x axis through the CG."""
        d = np.zeros(N_STATE)
        d[IV] = math.cos(self.alpha_rad) / self.mass_slug
        d[IGAMMA] = math.sin(self.alpha_rad) / (self.mass_slug * self.V_fps)
        return d


def _wind_tunnel_thrust(plant: JSBSimPlant, air: _Airframe, V_fps: float, throttle_norm: float) -> float:
    """Settled thrust (lbf) with the aircraft held in place in a head wind ``V_fps``."""
    plant.set_property(jp.WIND_NORTH.name, -V_fps * math.cos(air.psi_rad))
    for _ in range(int(round(SETTLE_S / plant.dt_s))):
        plant.step(throttle_norm, air.elevator_rad)
    settled, elapsed_s = air.thrust_lbf(), SETTLE_S
    while True:
        for _ in range(int(round(SETTLE_CHECK_S / plant.dt_s))):
            plant.step(throttle_norm, air.elevator_rad)
        elapsed_s += SETTLE_CHECK_S
        if abs(air.thrust_lbf() - settled) <= SETTLED_LBF or elapsed_s >= SETTLE_MAX_S:
            break
        settled = air.thrust_lbf()
    if abs(air.thrust_lbf() - settled) > SETTLED_LBF:
        raise PlantError(
            f"wind tunnel at {V_fps:.1f} ft/s, throttle {throttle_norm:.3f}: thrust still changing "
            f"({settled:.2f} -> {air.thrust_lbf():.2f} lbf in {SETTLE_CHECK_S} s)"
        )
    return air.thrust_lbf()


def linearize_jsbsim(plant: JSBSimPlant, throttle_norm: float):
    """Jacobians ``(F, G)`` of the trimmed JSBSim plant in ``[V, gamma, q, theta]``, ``[throttle, elevator_rad]``.

    Parameters
    ----------
    plant : JSBSimPlant
        Freshly trimmed (it is left held in place; trim again before flying it).
    throttle_norm : float
        The trim throttle.

    Returns
    -------
    F : ndarray, shape (4, 4)
        Per unit of ``[ft/s, rad, rad/s, rad]``.
    G : ndarray, shape (4, 2)
        Per unit throttle and per rad of elevator.
    """
    air = _Airframe(plant)
    F = np.empty((N_STATE, N_STATE))
    G = np.empty((N_STATE, N_CONTROL))
    frozen_dT_dV = 0.0
    for j, step in enumerate(STATE_STEPS):
        dx = np.zeros(N_STATE)
        dx[j] = step
        (up, t_up), (dn, t_dn) = air.rates(dx), air.rates(-dx)
        F[:, j] = (up - dn) / (2.0 * step)
        if j == IV:
            frozen_dT_dV = (t_up - t_dn) / (2.0 * step)
    (up, _), (dn, _) = air.rates(delevator_rad=ELEVATOR_STEP_RAD), air.rates(delevator_rad=-ELEVATOR_STEP_RAD)
    G[:, IELEVATOR] = (up - dn) / (2.0 * ELEVATOR_STEP_RAD)
    air.rates()  # back to the trimmed state before holding it in place
    plant.set_property(jp.FAULT_ELEVATOR_STUCK.name, 0.0)
    plant.set_property(jp.HOLD_DOWN.name, 1.0)
    V, dV, dthr = air.V_fps, WIND_SPEED_STEP_FPS, THROTTLE_STEP
    t_vp = _wind_tunnel_thrust(plant, air, V + dV, throttle_norm)
    t_vm = _wind_tunnel_thrust(plant, air, V - dV, throttle_norm)
    t_tp = _wind_tunnel_thrust(plant, air, V, min(throttle_norm + dthr, 1.0))
    t_tm = _wind_tunnel_thrust(plant, air, V, throttle_norm - dthr)
    quasi_steady_dT_dV = (t_vp - t_vm) / (2.0 * dV)
    direction = air.thrust_direction()
    F[:, IV] += (quasi_steady_dT_dV - frozen_dT_dV) * direction
    G[:, ITHROTTLE] = (t_tp - t_tm) / (min(throttle_norm + dthr, 1.0) - (throttle_norm - dthr)) * direction
    return F, G
