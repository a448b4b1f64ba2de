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

import math

import numpy as np

from .atmosphere import density_ratio, density_slugft3
from .params import ModelParams
from .vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE


def stall_shape_rad(alpha_rad, p: ModelParams):
    """Effective angle ``phi(alpha)`` of the static lift curve ``CL0 + CL_alpha phi(alpha)``.

    Linear (``phi = alpha``) up to ``alpha_stall - w`` with ``w`` the rounding width; the
    slope then falls linearly to zero at ``alpha_stall`` (the lift peak,
    ``phi = alpha_stall - w/2``), keeps falling to ``-r`` over a further ``w``, and stays at
    ``-r`` beyond (``r`` the post-stall slope ratio). The curve is continuously
    differentiable, so trim and linearisation near the stall stay well posed.
    """
    a = np.asarray(alpha_rad, dtype=float)
    w, r = p.stall_rounding_rad, p.post_stall_slope_ratio
    a1, a_s = p.alpha_stall_rad - w, p.alpha_stall_rad
    if np.all(a <= a1):  # the linear range: most calls, so return early
        return a
    peak = a_s - 0.5 * w
    d1 = a - a1
    pre = a1 + d1 - d1**2 / (2.0 * w)
    d2 = a - a_s
    rounding = peak - r * d2**2 / (2.0 * w)
    post = peak - r * w / 2.0 - r * (d2 - w)
    return np.where(a <= a1, a, np.where(a <= a_s, pre, np.where(d2 <= w, rounding, post)))


def stall_shape_slope(alpha_rad, p: ModelParams):
    """``d phi / d alpha`` of :func:`stall_shape_rad`: 1, falling linearly to 0 at
    ``alpha_stall`` and on to ``-r`` one rounding width beyond, then ``-r``."""
    a = np.asarray(alpha_rad, dtype=float)
    w, r = p.stall_rounding_rad, p.post_stall_slope_ratio
    a1, a_s = p.alpha_stall_rad - w, p.alpha_stall_rad
    return np.where(a <= a1, 1.0, np.where(a <= a_s, 1.0 - (a - a1) / w, -r * np.minimum((a - a_s) / w, 1.0)))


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
    return p.thrust_scale * eta_p_ftlbfps / (V_fps**4 + _thrust_speed_fps(p) ** 4) ** 0.25


def _thrust_speed_fps(p: ModelParams) -> float:
    """``V0 = eta P_SL / T_static`` of :func:`thrust_lbf` (ft/s)."""
    return p.prop_efficiency * p.power_sl_ftlbfps / p.static_thrust_lbf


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
    """
    return derivatives_at(x, u, p, flight_factors(h_ft, p))


def derivatives_at(x, u, p: ModelParams, factors: tuple[float, float]) -> np.ndarray:
    """:func:`derivatives` with the altitude's :func:`flight_factors` precomputed.

    The same equations; for callers that evaluate many states at one altitude (the online
    phase's predictions).
    """
    return np.array(rates(x, u, p, factors))


def rates(x, u, p: ModelParams, factors: tuple[float, float]) -> list[float]:
    """:func:`derivatives_at` as a list of floats: the online phase's fast path (it calls
    the model a dozen times per control step, where numpy's overhead on 4-vectors would
    dominate)."""
    return _rates(x, u, p, factors, False)[0]


def rates_and_jacobian(x, u, p: ModelParams, factors: tuple[float, float]):
    """:func:`rates` and its exact Jacobian over ``[x, u]``, shape (4, 6).

    The analytic partial derivatives of eqs 143-149: the chain rule through every
    intermediate quantity of :func:`_rates`, including the closed-form alpha-dot solution
    and the stall shape's slope; no differences. What the online phase's Newton step and
    transition matrices need (eqs 138-141).
    """
    values, partials = _rates(x, u, p, factors, True)
    return values, np.array(partials)


def _rates(x, u, p: ModelParams, factors, with_partials: bool):
    """The equations of the module docstring in scalar arithmetic on Python floats.

    Returns the rates (list of 4) and, if asked, their partials (4 rows over ``[x, u]``);
    each partial of a quantity ``Q`` is written ``Q_<input>``.
    """
    half_rho_S, eta_p_full = factors
    V, gamma, q, theta = float(x[IV]), float(x[IGAMMA]), float(x[IQ]), float(x[ITHETA])
    throttle, de = float(u[ITHROTTLE]), float(u[IELEVATOR])
    alpha = theta - gamma
    m, ee, W = p.mass_slug, p.elevator_effectiveness, p.W_lbf
    CL_alpha, CL_q, CL_ad, CL_de = p.CL_alpha, p.CL_q, p.CL_alphadot, ee * p.CL_de
    Cm_alpha, Cm_q, Cm_ad, Cm_de = p.cm_alpha_scale * p.Cm_alpha, p.cm_q_scale * p.Cm_q, p.Cm_alphadot, ee * p.Cm_de
    k_drag = p.cdk_scale * p.CDk
    sin_a, cos_a, sin_g, cos_g = math.sin(alpha), math.cos(alpha), math.sin(gamma), math.cos(gamma)
    qbar_S = half_rho_S * V * V
    c_2v = p.c_ft / (2.0 * V)
    thrust_per_throttle = float(thrust_from_power(V, eta_p_full, p))
    thrust = throttle * thrust_per_throttle
    if alpha <= p.alpha_stall_rad - p.stall_rounding_rad:  # the linear range: most calls
        phi, phi_slope = alpha, 1.0
    else:
        phi, phi_slope = float(stall_shape_rad(alpha, p)), float(stall_shape_slope(alpha, p))

    cl_na = p.CL0 + CL_alpha * phi + CL_q * q * c_2v + CL_de * de  # CL without the alpha-dot term
    k_ad = qbar_S * CL_ad * c_2v  # lift per unit alphadot (lbf s / rad)
    num = thrust * sin_a + qbar_S * cl_na + k_ad * q - W * cos_g
    den = m * V + k_ad
    gamma_dot = num / den
    alpha_dot = q - gamma_dot
    cl = cl_na + CL_ad * alpha_dot * c_2v
    cd = p.CD0 + k_drag * cl * cl
    drag = qbar_S * cd
    V_dot = (thrust * cos_a - drag) / m - p.g_fps2 * sin_g
    cm = p.Cm0 + Cm_alpha * alpha + Cm_ad * alpha_dot * c_2v + Cm_q * q * c_2v + Cm_de * de
    moment_per_cm = qbar_S * p.c_ft / p.Iyy_slugft2
    values = _in_state_order(V_dot, gamma_dot, moment_per_cm * cm, q)
    if not with_partials:
        return values, None

    # inputs: V, gamma (g), q, theta (t), throttle (dt), elevator (de); alpha_g = -1, alpha_t = 1
    qbar_S_V = 2.0 * half_rho_S * V
    c_2v_V = -c_2v / V
    thrust_V = -thrust * V**3 / (V**4 + _thrust_speed_fps(p) ** 4)
    cl_na_V, cl_na_g, cl_na_q = CL_q * q * c_2v_V, -CL_alpha * phi_slope, CL_q * c_2v
    cl_na_t, cl_na_de = CL_alpha * phi_slope, CL_de
    k_ad_V = k_ad / V
    num_V = thrust_V * sin_a + qbar_S_V * cl_na + qbar_S * cl_na_V + k_ad_V * q
    num_g = -thrust * cos_a + qbar_S * cl_na_g + W * sin_g
    num_q = qbar_S * cl_na_q + k_ad
    num_t = thrust * cos_a + qbar_S * cl_na_t
    num_dt = thrust_per_throttle * sin_a
    num_de = qbar_S * cl_na_de
    gd_V = (num_V - gamma_dot * (m + k_ad_V)) / den
    gd_g, gd_q, gd_t, gd_dt, gd_de = num_g / den, num_q / den, num_t / den, num_dt / den, num_de / den
    ad_V, ad_g, ad_q, ad_t, ad_dt, ad_de = -gd_V, -gd_g, 1.0 - gd_q, -gd_t, -gd_dt, -gd_de
    cl_V = cl_na_V + CL_ad * (ad_V * c_2v + alpha_dot * c_2v_V)
    cl_g, cl_q = cl_na_g + CL_ad * ad_g * c_2v, cl_na_q + CL_ad * ad_q * c_2v
    cl_t, cl_dt, cl_de = cl_na_t + CL_ad * ad_t * c_2v, CL_ad * ad_dt * c_2v, cl_na_de + CL_ad * ad_de * c_2v
    drag_cl = 2.0 * qbar_S * k_drag * cl
    drag_V = qbar_S_V * cd + drag_cl * cl_V
    Vd = _in_input_order(
        (thrust_V * cos_a - drag_V) / m,
        (thrust * sin_a - drag_cl * cl_g) / m - p.g_fps2 * cos_g,
        -drag_cl * cl_q / m,
        (-thrust * sin_a - drag_cl * cl_t) / m,
        (thrust_per_throttle * cos_a - drag_cl * cl_dt) / m,
        -drag_cl * cl_de / m,
    )
    cm_V = Cm_ad * (ad_V * c_2v + alpha_dot * c_2v_V) + Cm_q * q * c_2v_V
    qd = _in_input_order(
        qbar_S_V * p.c_ft / p.Iyy_slugft2 * cm + moment_per_cm * cm_V,
        moment_per_cm * (-Cm_alpha + Cm_ad * ad_g * c_2v),
        moment_per_cm * (Cm_ad * ad_q * c_2v + Cm_q * c_2v),
        moment_per_cm * (Cm_alpha + Cm_ad * ad_t * c_2v),
        moment_per_cm * Cm_ad * ad_dt * c_2v,
        moment_per_cm * (Cm_ad * ad_de * c_2v + Cm_de),
    )
    gd = _in_input_order(gd_V, gd_g, gd_q, gd_t, gd_dt, gd_de)
    return values, _in_state_order(Vd, gd, qd, _D_Q)


def _in_state_order(V_part, gamma_part, q_part, theta_part) -> list:
    """The four rows of the state in the order of ``controller.vectors``."""
    out = [None] * N_STATE
    out[IV], out[IGAMMA], out[IQ], out[ITHETA] = V_part, gamma_part, q_part, theta_part
    return out


def _in_input_order(d_V, d_gamma, d_q, d_theta, d_throttle, d_elevator) -> list[float]:
    """Partials over ``[x, u]`` in the order of ``controller.vectors``."""
    out = [0.0] * (N_STATE + N_CONTROL)
    out[IV], out[IGAMMA], out[IQ], out[ITHETA] = d_V, d_gamma, d_q, d_theta
    out[N_STATE + ITHROTTLE], out[N_STATE + IELEVATOR] = d_throttle, d_elevator
    return out


_D_Q = _in_input_order(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)  # partials of dtheta/dt = q


def altitude_rate_fps(x) -> float:
    """Rate of climb ``dh/dt = V sin(gamma)`` (ft/s)."""
    return x[IV] * np.sin(x[IGAMMA])
