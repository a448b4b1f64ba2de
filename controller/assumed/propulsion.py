"""The assumed model's propulsion: shaft power with its altitude lapse and the propeller thrust.

``P = throttle P_SL (sigma - c) / (1 - c)`` (Gagg-Ferrar lapse) and
``T = thrust_scale eta P / (V^4 + V0^4)^(1/4)`` with ``V0 = eta P_SL / T_static`` (the thrust
``T`` of eqs 143-144, bonanza.md s4 and s9). ``controller.assumed.model`` compiles
:func:`thrust_per_power` for its kernel (one source for the kernel and the array functions
here).
"""

from __future__ import annotations

from controller.assumed.atmosphere import density_ratio
from controller.assumed.params import ModelParams


def power_available_ftlbfps(h_ft, throttle_norm, p: ModelParams):
    """Shaft power (ft lbf/s): throttle times rated power with the Gagg-Ferrar lapse.

    ``P = throttle P_SL (sigma - c) / (1 - c)`` with ``c = 0.117`` (bonanza.md s4, M5).
    """
    sigma = density_ratio(h_ft)
    lapse = (sigma - p.lapse_offset) / (1.0 - p.lapse_offset)
    return throttle_norm * p.power_sl_ftlbfps * lapse


def thrust_lbf(V_fps, h_ft, throttle_norm, p: ModelParams):
    """Propeller thrust (lbf) from engine power, efficiency and a static-thrust cap.

    ``T = eta P / (V^4 + V0^4)^(1/4)`` with ``V0 = eta P_SL / T_static``: ``eta P / V``
    (a constant-speed propeller at constant efficiency) at flight speeds, within 2 % above
    1.6 V0 = 180 ft/s, and the static thrust at ``V = 0`` and full sea-level power
    (bonanza.md s9). Linear in throttle. Multiplied by ``thrust_scale`` (fault).
    """
    return thrust_from_power(V_fps, p.prop_efficiency * power_available_ftlbfps(h_ft, throttle_norm, p), p)


def thrust_from_power(V_fps, eta_p_ftlbfps, p: ModelParams):
    """:func:`thrust_lbf` for a given thrust power ``eta P`` (ft lbf/s)."""
    return p.failures.thrust_scale * eta_p_ftlbfps * thrust_per_power(V_fps, thrust_speed_fps(p))


def thrust_per_power(V_fps, v0_fps):
    """``1 / (V^4 + V0^4)^(1/4)`` (s/ft): thrust per unit thrust power, :func:`thrust_lbf`;
    for floats and arrays alike."""
    v2, w2 = V_fps * V_fps, v0_fps * v0_fps
    return 1.0 / (v2 * v2 + w2 * w2) ** 0.25


def thrust_speed_fps(p: ModelParams) -> float:
    """``V0 = eta P_SL / T_static`` of :func:`thrust_lbf` (ft/s)."""
    return p.prop_efficiency * p.power_sl_ftlbfps / p.static_thrust_lbf
