"""The roll and yaw derivatives of a JSBSim aircraft, measured for its lateral SAS gains.

The aircraft (its SAS switched off: ``fcs/lateral-sas-on = 0`` where it has one) is trimmed
by the bridge at a cruise condition and its roll and yaw derivatives measured at dt = 0, as
``fdm_bridge.plants.jsbsim_linearize`` measures the longitudinal ones: the trimmed 6-DOF state
is set through ``ic/*`` with one perturbation (roll rate or yaw rate +-0.02 rad/s, aileron or
rudder command +-0.05) and JSBSim re-initialised, which evaluates the forces and moments
without moving; ``accelerations/pdot-rad_sec2`` and ``rdot-rad_sec2`` give ``L_p``, ``L_da``
(roll) and ``N_r``, ``N_dr`` (yaw) by central differences. ``tools/lateral_sas.py`` turns them
into the ``[lateral]`` gains of ``fdm_bridge.plants.lateral_sas``.
"""

from __future__ import annotations

from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT
from fdm_bridge.plants.jsbsim_linearize import evaluate_at_rest
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.lateral_sas import AILERON_CMD, RUDDER_CMD, SAS_ON

RATE_STEP_RADPS = 0.02
COMMAND_STEP = 0.05


def roll_yaw_derivatives(name: str, V_fps: float, h_ft: float, sas_on: bool = False) -> dict[str, float]:
    """``L_p`` (1/s), ``L_da`` (rad/s^2 per unit command), ``N_r`` (1/s) and ``N_dr`` (rad/s^2 per
    unit command) of aircraft ``name`` trimmed at ``(V_fps, h_ft)`` (module docstring); with
    ``sas_on``, of the augmented aircraft (its SAS's rate feedback in ``L_p`` and ``N_r``)."""
    plant = JSBSimPlant(name)
    plant.trim(V_fps, h_ft)
    if plant.has_property(SAS_ON):
        plant.set_property(SAS_ON, float(sas_on))
    g = plant.get_property
    trimmed = {jp.IC_TERRAIN.name: TERRAIN_FT, jp.IC_ALTITUDE.name: g(jp.ALTITUDE.name),
               jp.IC_AIRSPEED.name: g(jp.TRUE_AIRSPEED.name), jp.IC_ALPHA.name: g(jp.ANGLE_OF_ATTACK.name),
               jp.IC_BETA.name: g(jp.SIDESLIP.name), jp.IC_PHI.name: g(jp.ROLL_ANGLE.name),
               jp.IC_THETA.name: g(jp.PITCH_ANGLE.name), jp.IC_PSI.name: g(jp.HEADING.name),
               jp.IC_P.name: g(jp.ROLL_RATE.name), jp.IC_Q.name: g(jp.PITCH_RATE.name), jp.IC_R.name: g(jp.YAW_RATE.name),
               AILERON_CMD: g(AILERON_CMD), RUDDER_CMD: g(RUDDER_CMD)}

    def slope(name: str, step: float) -> tuple[float, float]:
        """Central differences of ``(pdot, rdot)`` in ``name`` about the trim."""
        rates = []
        for sign in (1.0, -1.0):
            evaluate_at_rest(plant, {**trimmed, name: trimmed[name] + sign * step}.items())
            rates.append((g("accelerations/pdot-rad_sec2"), g("accelerations/rdot-rad_sec2")))
        (p1, r1), (p0, r0) = rates
        return (p1 - p0) / (2.0 * step), (r1 - r0) / (2.0 * step)

    return {"L_p": slope(jp.IC_P.name, RATE_STEP_RADPS)[0], "L_da": slope(AILERON_CMD, COMMAND_STEP)[0],
            "N_r": slope(jp.IC_R.name, RATE_STEP_RADPS)[1], "N_dr": slope(RUDDER_CMD, COMMAND_STEP)[1]}
