"""The JSBSim aircraft's aerodynamic coefficients at a chosen longitudinal state (dt = 0).

The state is written through ``ic/*`` (airspeed, altitude, angle of attack, pitch attitude,
pitch rate; wings level, no sideslip) and JSBSim is re-initialised, which evaluates every
force and moment without advancing time (as ``fdm_bridge.plants.jsbsim_linearize`` does).
The evaluation is repeated so that the angle-of-attack rate settles (JSBSim takes it from
the previous evaluation's ``wdot``). The elevator is set through the plant's stuck-elevator
switch when it has one (no actuator lag) or else through the command; either way the
deflection JSBSim actually used is read back, so the regressors are what the forces saw.

Lift and drag are the aerodynamic body-axis forces resolved in stability axes
(``L = X sin(alpha) - Z cos(alpha)``, ``D = -X cos(alpha) - Z sin(alpha)``); ``Cm`` is the
aerodynamic pitching moment about the centre of gravity (``moments/m-aero-lbsft``), all
divided by ``qbar S`` (and ``c``) with JSBSim's own ``qbar``, ``S`` and ``c``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fdm_bridge.errors import PlantError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT
from fdm_bridge.plants.jsbsim_linearize import ALPHADOT_PASSES
_STUCK, _STUCK_RAD = jp.FAULT_ELEVATOR_STUCK.name, jp.FAULT_ELEVATOR_STUCK_RAD.name
_LIFT_SCALE = jp.FAULT_MULTIPLIERS["cl_alpha_scale"].name


@dataclass(frozen=True)
class AeroSample:
    """Aerodynamic coefficients at one state, with the regressors of thesis eqs 147-149.

    ``adot_hat = alphadot c / (2V)`` and ``q_hat = q c / (2V)`` are non-dimensional; the
    elevator is the deflection JSBSim used (rad, TED +).
    """

    V_fps: float
    h_ft: float
    alpha_rad: float
    adot_hat: float
    q_hat: float
    elevator_rad: float
    CL: float
    CD: float
    Cm: float


class AeroProbe:
    """Evaluates :class:`AeroSample` on a JSBSim plant (``get_property``, ``set_property``,
    ``has_property``, ``reinitialize``: ``JSBSimPlant`` or ``fdm_bridge.derive.stock``)."""

    def __init__(self, plant, elevator_cmd_per_rad: tuple[float, float]):
        self.plant = plant
        self._stuck = plant.has_property(_STUCK)
        #: Whether the plant has the lift-slope failure (``fault/cl-alpha-scale``: an acfc plant).
        self.lift_failure = plant.has_property(_LIFT_SCALE)
        self._cmd_per_rad = elevator_cmd_per_rad  # (TEU side, TED side): command norm per rad

    def sample(self, V_fps: float, h_ft: float, alpha_rad: float, q_radps: float, elevator_rad: float,
               gamma_rad: float = 0.0, lift_scale: float = 1.0) -> AeroSample:
        """Coefficients at ``(V, h, alpha, q, elevator)`` and pitch attitude ``gamma + alpha``,
        with the lift-slope failure at ``lift_scale`` (only where :attr:`lift_failure`)."""
        s, g = self.plant.set_property, self.plant.get_property
        if self.lift_failure:
            s(_LIFT_SCALE, lift_scale)
        for name, value in (
            (jp.IC_TERRAIN.name, TERRAIN_FT), (jp.IC_ALTITUDE.name, h_ft), (jp.IC_AIRSPEED.name, V_fps),
            (jp.IC_ALPHA.name, alpha_rad), (jp.IC_BETA.name, 0.0), (jp.IC_PHI.name, 0.0),
            (jp.IC_THETA.name, gamma_rad + alpha_rad), (jp.IC_P.name, 0.0), (jp.IC_Q.name, q_radps),
            (jp.IC_R.name, 0.0),
        ):
            s(name, value)
        self._set_elevator(elevator_rad)
        for _ in range(ALPHADOT_PASSES):
            self.plant.reinitialize()
        if self.lift_failure:
            s(_LIFT_SCALE, 1.0)  # the forces read below are those of the evaluation above
        alpha = g(jp.ANGLE_OF_ATTACK.name)
        qbar_S = g("aero/qbar-psf") * g("metrics/Sw-sqft")
        if qbar_S <= 0:
            raise PlantError(f"aerodynamic probe at V = {V_fps:.1f} ft/s: dynamic pressure {qbar_S:.3g}")
        X, Z = g("forces/fbx-aero-lbs"), g("forces/fbz-aero-lbs")
        ci2vel = g("aero/ci2vel")
        return AeroSample(
            V_fps=g(jp.TRUE_AIRSPEED.name), h_ft=g(jp.ALTITUDE.name), alpha_rad=alpha,
            adot_hat=g("aero/alphadot-rad_sec") * ci2vel, q_hat=g("velocities/q-aero-rad_sec") * ci2vel,
            elevator_rad=g(jp.ELEVATOR_POS.name),
            CL=(X * math.sin(alpha) - Z * math.cos(alpha)) / qbar_S,
            CD=(-X * math.cos(alpha) - Z * math.sin(alpha)) / qbar_S,
            Cm=g("moments/m-aero-lbsft") / (qbar_S * g("metrics/cbarw-ft")),
        )

    def lift_arm_mac(self, alpha_rad: float) -> float:
        """``dCm / dCL`` of a lift force at JSBSim's aerodynamic reference point, by geometry:
        the arm of ``metrics/aero-rp-*-in`` about ``inertia/cg-*-in`` (structural frame, x aft,
        z up) along the normal to the airflow at ``alpha_rad``, in mean chords."""
        g = self.plant.get_property
        dx = g("inertia/cg-x-in") - g("metrics/aero-rp-x-in")
        dz = g("inertia/cg-z-in") - g("metrics/aero-rp-z-in")
        return (dx * math.cos(alpha_rad) + dz * math.sin(alpha_rad)) / (12.0 * g("metrics/cbarw-ft"))

    def release(self) -> None:
        """Give the elevator back to its command (the stuck switch off)."""
        if self._stuck:
            self.plant.set_property(_STUCK, 0.0)

    def _set_elevator(self, elevator_rad: float) -> None:
        if self._stuck:
            self.plant.set_property(_STUCK_RAD, elevator_rad)
            self.plant.set_property(_STUCK, 1.0)
            return
        per_rad = self._cmd_per_rad[0] if elevator_rad < 0 else self._cmd_per_rad[1]
        self.plant.set_property(jp.PITCH_TRIM_CMD.name, 0.0)
        self.plant.set_property(jp.ELEVATOR_CMD.name, max(-1.0, min(1.0, elevator_rad * per_rad)))
