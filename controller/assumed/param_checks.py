"""Physical plausibility of an assumed model's numbers, checked once they are loaded
(``controller.assumed.params.load_params``): each refusal is one line naming the file, the key
and what is allowed."""

from __future__ import annotations

import math
from pathlib import Path

from controller.assumed.atmosphere import G0_FPS2
from controller.errors import ParameterError

#: Gravity within 1 % of standard gravity. Earth's, at any latitude from sea level to the
#: tropopause (the atmosphere model's top), is 31.97-32.26 ft/s^2 (WGS 84's normal gravity,
#: 9.780 m/s^2 at the equator and 9.832 at the poles, less the free-air 3.1e-6 /s^2 per m up
#: to 11 km), within 0.7 % of it. The ISA atmosphere (``controller.assumed.atmosphere``, its
#: own g0) and the JSBSim plant are Earth's: another g is a model of no aircraft flown here
#: (it divides the weight into the mass; g = 1e-3 was designed and, on JSBSim, stalled in 3.7 s).
G_RANGE_FPS2 = (0.99 * G0_FPS2, 1.01 * G0_FPS2)

#: Bound of the lift's moment arm about the CG, in mean chords (the shipped aircraft's largest is
#: the pa28's 0.22: its aerodynamic reference point 14 in behind the CG on a 63 in chord).
MAX_LIFT_ARM_MAC = 1.0


def check_values(path: Path, values: dict, data: dict) -> None:
    """Refuse numbers no aircraft of this class has: surfaces past 90 deg, a lapse, an
    efficiency or a stall angle out of range, a negative post-stall slope ratio, a lift arm
    beyond :data:`MAX_LIFT_ARM_MAC`, and the
    pitch derivatives and gravity of :func:`_check_pitch_and_gravity`.

    ``values`` are in internal units (``ModelParams``' fields), ``data`` is the file as read.
    """
    # a hinged surface turned past 90 deg faces the flow backwards (plant.toml's angles are bounded alike)
    if not -math.pi / 2.0 <= values["elevator_min_rad"] < 0:
        raise ParameterError(f"{path}: 'controls.elevator_min_deg' must be >= -90 and < 0 (trailing edge up), got "
                             f"{data['controls']['elevator_min_deg']['value']!r}")
    if not values["elevator_max_rad"] <= math.pi / 2.0:
        raise ParameterError(f"{path}: 'controls.elevator_max_deg' must be > 0 and <= 90 (trailing edge down), got "
                             f"{data['controls']['elevator_max_deg']['value']!r}")
    if not 0.0 <= values["lapse_offset"] < 1.0:
        raise ParameterError(f"{path}: 'propulsion.lapse_offset' must be >= 0 and < 1 (the Gagg-Ferrar lapse's "
                             f"c: the power left where the density ratio is c is none), got {values['lapse_offset']}")
    if not values["prop_efficiency"] <= 1.0:
        raise ParameterError(f"{path}: 'propulsion.prop_efficiency' must be > 0 and <= 1 (the share of the shaft "
                             f"power the propeller turns into thrust power), got {values['prop_efficiency']}")
    if not values["alpha_stall_rad"] < math.pi / 2.0:
        raise ParameterError(f"{path}: 'lift.alpha_stall_deg' must be < 90, got {data['lift']['alpha_stall_deg']['value']!r}")
    _check_pitch_and_gravity(path, values)
    if values["post_stall_slope_ratio"] < 0.0:
        raise ParameterError(f"{path}: 'lift.post_stall_slope_ratio' must be >= 0 (the lift falls past the stall, "
                             f"at this fraction of the lift slope), got {values['post_stall_slope_ratio']}")
    if not abs(values["lift_arm_mac"]) <= MAX_LIFT_ARM_MAC:
        raise ParameterError(f"{path}: 'pitch.lift_arm_mac' must be within +-{MAX_LIFT_ARM_MAC:g} (the lift acts "
                             f"within a chord of the CG on any aircraft of this class), got {values['lift_arm_mac']!r}")


def _check_pitch_and_gravity(path: Path, values: dict) -> None:
    """Refuse a gravity that is not Earth's and pitch derivatives of the wrong sign.

    * ``g_fps2`` within :data:`G_RANGE_FPS2`.
    * ``Cm_q < 0``: the pitch damping of a tail, a canard or a wing alone is negative
      (Nelson, *Flight Stability and Automatic Control*, 2nd ed., ch. 3, bonanza.md's M3: a
      surface's ``-2 eta V_H CL_alpha,h (l / c)`` holds its arm squared, so it has one sign on
      either side of the CG).
    * ``Cm_q + Cm_alphadot < 0``: ``Cm_alphadot`` alone may be of either sign (a tail's
      downwash lag gives ``deps/dalpha`` times the tail's ``Cm_q``, a fraction of it; a
      canard's downwash on the wing acts the other way; the shipped pa28's fit is +0.029), but
      the two add in the short period's damping (eq 149's q and alpha-dot terms), never positive.
    * ``Cm_de < 0``: positive elevator is the nose-down command in every part of acfc (the
      JSBSim FCS's trailing edge down on a tail, ``controls.elevator_min_deg < 0`` trailing
      edge up, TECS's pitch loop ``controller.laws.tecs``); a canard aircraft's surface is to
      be signed the same way (its trailing edge up positive). A model of the other sign
      designs, and its laws, flown on the JSBSim aircraft, push the nose the wrong way (left
      the envelope in 1.4 s); 0 is no pitch control.
    """
    low, high = G_RANGE_FPS2
    if not low <= values["g_fps2"] <= high:
        raise ParameterError(f"{path}: 'environment.g_fps2' must be {low:.2f}..{high:.2f} ft/s^2 (Earth's gravity, "
                             f"31.97-32.26 at any latitude up to the tropopause, within 1 %), got {values['g_fps2']!r}")
    if not values["Cm_q"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_q_per_rad' must be < 0 (pitch damping opposes the pitch rate on "
                             f"any aircraft), got {values['Cm_q']!r}")
    if not values["Cm_q"] + values["Cm_alphadot"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_alphadot_per_rad' must be < -Cm_q_per_rad = {-values['Cm_q']!r} "
                             f"(Cm_q + Cm_alphadot, the short period's pitch damping, is negative), got "
                             f"{values['Cm_alphadot']!r}")
    if not values["Cm_de"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_de_per_rad' must be < 0 (positive elevator pitches the nose down; "
                             f"a canard's surface is signed trailing edge up positive), got {values['Cm_de']!r}")
