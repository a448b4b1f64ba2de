"""The assumed 3-DOF longitudinal model of the thesis (eqs 143-149), as pure functions.

The thesis writes the equations in body axes (eqs 143-146) with the aerodynamic forces of
eqs 147-149. Here the same rigid-body equations are written in wind axes, which is exact
(``V = sqrt(U^2 + W^2)``, ``alpha = atan(W / U)``) and gives the controller's state
``x = [V, gamma, q, theta]`` directly:

    m dV/dt       = T cos(alpha) - D - m g sin(gamma)
    m V dgamma/dt = T sin(alpha) + L - m g cos(gamma)
    Iyy dq/dt     = qbar S c Cm
    dtheta/dt     = q

with ``alpha = theta - gamma`` (eq 92), lift and drag in stability axes (``CZ = -CL``,
``CX = -CD``, eqs 147-148), drag polar ``CD = CD0 + CDk CL^2`` and

    CL = CL_static(alpha) + CL_alphadot alphadot_hat + CL_q q_hat + CL_de de
    Cm = Cm0 + Cm_alpha alpha + Cm_alphadot alphadot_hat + Cm_q q_hat + Cm_de de

where ``q_hat = q c / (2V)`` and ``alphadot_hat = alphadot c / (2V)``. The alpha-dot term
makes the lift equation implicit in ``dgamma/dt``; since ``alphadot = q - dgamma/dt`` it is
linear and is solved in closed form. Thrust acts along the body x axis through the centre of
gravity (the data sheet gives a thrust line within 0.3 ft of the CG, bonanza.md s3).
"""

from __future__ import annotations

import numpy as np

from .atmosphere import density_ratio, density_slugft3
from .params import ModelParams
from .vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_STATE


def stall_shape_rad(alpha_rad, p: ModelParams):
    """Effective angle ``phi(alpha)`` of the static lift curve ``CL0 + CL_alpha phi(alpha)``.

    Linear (``phi = alpha``) up to ``alpha_stall - w`` with ``w`` the rounding width; the
    slope then falls linearly to zero at ``alpha_stall`` (the lift peak,
    ``phi = alpha_stall - w/2``), keeps falling to ``-r`` over a further ``w``, and stays at
    ``-r`` beyond (``r`` the post-stall slope ratio). The curve is continuously
    differentiable, so trim and linearisation near the stall stay well posed.
    """
    a = np.asarray(alpha_rad)
    branch = np.real(a)  # branches chosen on the real part, so complex-step derivatives are exact
    w, r = p.stall_rounding_rad, p.post_stall_slope_ratio
    a1, a_s = p.alpha_stall_rad - w, p.alpha_stall_rad
    if np.all(branch <= a1):  # the linear range: most calls, so return early
        return a
    peak = a_s - 0.5 * w
    d1 = a - a1
    pre = a1 + d1 - d1**2 / (2.0 * w)
    d2 = a - a_s
    rounding = peak - r * d2**2 / (2.0 * w)
    post = peak - r * w / 2.0 - r * (d2 - w)
    return np.where(branch <= a1, a, np.where(branch <= a_s, pre, np.where(np.real(d2) <= w, rounding, post)))


def lift_static(alpha_rad, p: ModelParams):
    """Static lift coefficient ``CL0 + CL_alpha phi(alpha)`` (no rate or elevator terms)."""
    return p.CL0 + p.CL_alpha * stall_shape_rad(alpha_rad, p)


def cl_max(p: ModelParams) -> float:
    """Maximum static lift coefficient, at ``alpha_stall`` (used in eq 72)."""
    return float(lift_static(p.alpha_stall_rad, p))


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
    v0 = p.prop_efficiency * p.power_sl_ftlbfps / p.static_thrust_lbf
    return p.thrust_scale * eta_p_ftlbfps / (V_fps**4 + v0**4) ** 0.25


def flight_factors(h_ft: float, p: ModelParams) -> tuple[float, float]:
    """Altitude-dependent factors of :func:`derivatives_at`: ``(rho S / 2, eta P_full)``.

    ``rho S / 2`` in slug/ft and the full-throttle thrust power ``eta P(h)`` in ft lbf/s.
    """
    return (
        0.5 * float(density_slugft3(h_ft)) * p.S_ft2,
        p.prop_efficiency * float(power_available_ftlbfps(h_ft, 1.0, p)),
    )


def derivatives(x, u, p: ModelParams, h_ft: float) -> np.ndarray:
    """State derivative ``dx/dt`` of the assumed model (eqs 143-149 in wind axes).

    Parameters
    ----------
    x : array_like, shape (4,)
        ``[V_fps, gamma_rad, q_radps, theta_rad]``.
    u : array_like, shape (2,)
        ``[throttle_norm, elevator_rad]`` (elevator positive trailing edge down).
    p : ModelParams
        Aircraft parameters with any failures applied.
    h_ft : float
        Altitude, for density and power lapse.

    Returns
    -------
    ndarray, shape (4,)
        ``[dV/dt (ft/s^2), dgamma/dt (rad/s), dq/dt (rad/s^2), dtheta/dt (rad/s)]``.

    Notes
    -----
    Also evaluates columns of inputs at once (``x`` of shape (4, n), ``u`` of (2, n) ->
    (4, n)) and complex inputs (complex-step differentiation).
    """
    return derivatives_at(x, u, p, flight_factors(h_ft, p))


def derivatives_at(x, u, p: ModelParams, factors: tuple[float, float]) -> np.ndarray:
    """:func:`derivatives` with the altitude's :func:`flight_factors` precomputed.

    The same equations; for callers that evaluate many states at one altitude (the online
    phase's predictions).
    """
    half_rho_S, eta_p_full = factors
    V, gamma, q, theta = x[IV], x[IGAMMA], x[IQ], x[ITHETA]
    throttle, de = u[ITHROTTLE], u[IELEVATOR]
    alpha = theta - gamma
    m = p.mass_slug
    qbar_S = half_rho_S * V**2
    c_2v = p.c_ft / (2.0 * V)
    thrust = thrust_from_power(V, throttle * eta_p_full, p)

    cl_no_alphadot = lift_static(alpha, p) + p.CL_q * q * c_2v + p.elevator_effectiveness * p.CL_de * de
    k_alphadot = qbar_S * p.CL_alphadot * c_2v  # lift per unit alphadot (lbf s / rad)
    gamma_dot = (thrust * np.sin(alpha) + qbar_S * cl_no_alphadot + k_alphadot * q - p.W_lbf * np.cos(gamma)) / (
        m * V + k_alphadot
    )
    alpha_dot = q - gamma_dot
    cl = cl_no_alphadot + p.CL_alphadot * alpha_dot * c_2v
    drag = qbar_S * (p.CD0 + p.cdk_scale * p.CDk * cl**2)
    V_dot = (thrust * np.cos(alpha) - drag) / m - p.g_fps2 * np.sin(gamma)
    cm = (
        p.Cm0
        + p.cm_alpha_scale * p.Cm_alpha * alpha
        + p.Cm_alphadot * alpha_dot * c_2v
        + p.cm_q_scale * p.Cm_q * q * c_2v
        + p.elevator_effectiveness * p.Cm_de * de
    )
    q_dot = qbar_S * p.c_ft * cm / p.Iyy_slugft2
    rows = [None] * N_STATE
    rows[IV], rows[IGAMMA], rows[IQ], rows[ITHETA] = V_dot, gamma_dot, q_dot, q + 0.0 * V_dot
    return np.array(rows)


def altitude_rate_fps(x) -> float:
    """Rate of climb ``dh/dt = V sin(gamma)`` (ft/s)."""
    return x[IV] * np.sin(x[IGAMMA])
