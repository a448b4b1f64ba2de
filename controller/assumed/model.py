"""The assumed 3-DOF longitudinal model of the thesis (eqs 143-149), as pure functions.

The thesis writes the equations in body axes (eqs 143-146) with the aerodynamic forces of
eqs 147-149. Here the same rigid-body equations are written in wind axes, which is exact
(``V = sqrt(U^2 + W^2)``, ``alpha = atan(W / U)``) and gives the controller's state
``x = [V, gamma, q, theta]`` directly:

    m dV/dt       = T cos(alpha) - D - m g sin(gamma)
    m V dgamma/dt = T sin(alpha) + L - m g cos(gamma)
    Iyy dq/dt     = qbar S c Cm
    dtheta/dt     = q

plus, for a model learnt online, constant offsets ``ModelParams.rate_offsets`` of the first
three rates (exactly 0 for the aircraft as designed, so they change nothing there)

with ``alpha = theta - gamma`` (eq 92), lift and drag in stability axes (``CZ = -CL``,
``CX = -CD``, eqs 147-148), drag polar ``CD = CD0 + CDk CL^2`` and

    CL = CL_static(alpha) + CL_alphadot alphadot_hat + CL_q q_hat + CL_de de
    Cm = Cm0 + Cm_alpha alpha + Cm_alphadot alphadot_hat + Cm_q q_hat + Cm_de de

where ``q_hat = q c / (2V)`` and ``alphadot_hat = alphadot c / (2V)``. The alpha-dot term
makes the lift equation implicit in ``dgamma/dt``; since ``alphadot = q - dgamma/dt`` it is
linear and is solved in closed form. Thrust acts along the body x axis through the centre of
gravity (the data sheet gives a thrust line within 0.3 ft of the CG, bonanza.md s3).

The rates are written once, in :func:`model_kernel`, compiled (numba) with their analytic
Jacobian: the online phase evaluates the model and its Jacobian several times per 20 Hz
control step (``controller.online.prediction``). The stall shape (here) and the thrust law
(``controller.assumed.propulsion``) are shared by the kernel and the array functions (one
source each).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from controller.assumed.atmosphere import density_slugft3
from controller.assumed.params import ModelParams
from controller.assumed.propulsion import power_available_ftlbfps, thrust_per_power, thrust_speed_fps
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE
from controller.compiled import compiled


def stall_shape_rad(alpha_rad, p: ModelParams):
    """Effective angle ``phi(alpha)`` of the static lift curve ``CL0 + CL_alpha phi(alpha)``.

    Linear (``phi = alpha``) up to ``alpha_stall - w`` with ``w`` the rounding width; the
    slope then falls linearly to zero at ``alpha_stall`` (the lift peak,
    ``phi = alpha_stall - w/2``), keeps falling to ``-r`` over a further ``w``, and stays at
    ``-r`` beyond (``r`` the post-stall slope ratio). The curve is continuously
    differentiable, so trim and linearisation near the stall stay well posed.
    """
    return _stall_shape_of(alpha_rad, p)[0]


def stall_shape_slope(alpha_rad, p: ModelParams):
    """``d phi / d alpha`` of :func:`stall_shape_rad`: 1, falling linearly to 0 at
    ``alpha_stall`` and on to ``-r`` one rounding width beyond, then ``-r``."""
    return _stall_shape_of(alpha_rad, p)[1]


def _stall_shape_of(alpha_rad, p: ModelParams):
    """``(phi, slope)`` arrays of :func:`stall_shape_rad` for any array of angles."""
    a = np.asarray(alpha_rad, dtype=float)
    args = (p.alpha_stall_rad, p.stall_rounding_rad, p.post_stall_slope_ratio)
    pairs = np.array([_stall_shape_py(v, *args) for v in a.ravel().tolist()], dtype=float).reshape(a.shape + (2,))
    return pairs[..., 0], pairs[..., 1]


def _stall_shape_py(alpha, alpha_stall, w, r):
    """``(phi, d phi / d alpha)`` of :func:`stall_shape_rad` at one angle."""
    a1 = alpha_stall - w
    if alpha <= a1:
        return alpha, 1.0
    if alpha <= alpha_stall:
        d1 = alpha - a1
        return a1 + d1 - d1 * d1 / (2.0 * w), 1.0 - d1 / w
    peak, d2 = alpha_stall - 0.5 * w, alpha - alpha_stall
    if d2 <= w:
        return peak - r * d2 * d2 / (2.0 * w), -r * d2 / w
    return peak - r * w / 2.0 - r * (d2 - w), -r


_stall_shape = compiled(_stall_shape_py)  # the kernel's copy of the same source
_thrust_per_power = compiled(thrust_per_power)  # the kernel's copy of the propulsion's source


def failed_terms(p: ModelParams) -> dict[str, float]:
    """The model's coefficients that failure multipliers act on, with the multipliers applied.

    The one place where each multiplier of ``p.failures`` (``controller.assumed.failures``)
    enters the model: the kernel, the static lift curve and the trim's first guess read
    these. ``cl_alpha_scale`` multiplies the whole lift curve about ``CL0`` (post-stall too;
    the stall angle stays, so CLmax falls) and the lift's moment ``a CL_alpha`` (``a`` =
    ``lift_arm_mac``) in ``Cm_alpha`` (eq 149, about the CG); ``cm_alpha_scale`` the rest, the
    moment about the point the lift acts at (a JSBSim aircraft's own ``Cm_alpha`` terms, which
    its ``cm_alpha`` failure scales). ``a = 0`` (the Bonanza): ``s_cm Cm_alpha``.
    """
    m = p.failures
    lift_moment = p.lift_arm_mac * p.CL_alpha
    return {
        "CL_alpha": m.cl_alpha_scale * p.CL_alpha,
        "CL_de": m.elevator_effectiveness * p.CL_de,
        # s_cm (Cm_alpha - L) + s_cl L, written so that it is exactly Cm_alpha unfailed and s_cm Cm_alpha for L = 0
        "Cm_alpha": m.cm_alpha_scale * p.Cm_alpha + (m.cl_alpha_scale - m.cm_alpha_scale) * lift_moment,
        "Cm_q": m.cm_q_scale * p.Cm_q,
        "Cm_de": m.elevator_effectiveness * p.Cm_de,
        "CDk": m.cdk_scale * p.CDk,
        "thrust_scale": m.thrust_scale,
    }


def lift_static(alpha_rad, p: ModelParams):
    """Static lift coefficient ``CL0 + CL_alpha phi(alpha)`` (no rate or elevator terms)."""
    return p.CL0 + failed_terms(p)["CL_alpha"] * stall_shape_rad(alpha_rad, p)


def cl_max(p: ModelParams) -> float:
    """Maximum static lift coefficient, at ``alpha_stall`` (used in eq 72)."""
    return float(lift_static(p.alpha_stall_rad, p))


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

    The same equations; for callers that evaluate many states at one altitude (the
    identification's predictions).
    """
    out = np.empty(N_STATE)
    model_kernel(_as_vector(x), _as_vector(u), packed_params(p), factors[0], factors[1], out, _NO_JACOBIAN)
    return out


def rates_and_jacobian(x, u, p: ModelParams, factors: tuple[float, float]):
    """:func:`derivatives_at` and its exact Jacobian over ``[x, u]``, shape (4, 6).

    The analytic partial derivatives of eqs 143-149 (:func:`model_kernel`); no differences.
    """
    out, jac = np.empty(N_STATE), np.empty((N_STATE, N_STATE + N_CONTROL))
    model_kernel(_as_vector(x), _as_vector(u), packed_params(p), factors[0], factors[1], out, jac)
    return out, jac


def _as_vector(v) -> np.ndarray:
    return np.ascontiguousarray(v, dtype=np.float64)


#: Fields of :class:`ModelParams` in the order :func:`packed_params` lays them out for the
#: compiled kernel (those of :func:`failed_terms` with their failures applied), then the
#: derived thrust speed ``V0`` (``controller.assumed.propulsion.thrust_lbf``), the mass and
#: the three additive rate offsets ``ModelParams.rate_offsets`` (0 unless learnt).
_PACKED = (
    "CL0", "CL_alpha", "CL_q", "CL_alphadot", "CL_de", "Cm0", "Cm_alpha", "Cm_q", "Cm_alphadot", "Cm_de",
    "CD0", "CDk", "c_ft", "Iyy_slugft2", "W_lbf", "g_fps2", "alpha_stall_rad", "stall_rounding_rad",
    "post_stall_slope_ratio", "thrust_scale",
)
(_CL0, _CLA, _CLQ, _CLAD, _CLDE, _CM0, _CMA, _CMQ, _CMAD, _CMDE, _CD0, _CDK, _C, _IYY, _W, _G, _ASTALL, _WSTALL,
 _RSTALL, _TS) = range(len(_PACKED))
_V0, _MASS = len(_PACKED), len(_PACKED) + 1
_OFFSET_V, _OFFSET_GAMMA, _OFFSET_Q = len(_PACKED) + 2, len(_PACKED) + 3, len(_PACKED) + 4
#: Index of each packed entry the online identification varies (``controller.online.identification``).
PACKED_INDEX = {**{name: i for i, name in enumerate(_PACKED)},
                "offset_V": _OFFSET_V, "offset_gamma": _OFFSET_GAMMA, "offset_q": _OFFSET_Q}
_NO_JACOBIAN = np.empty((0, N_STATE + N_CONTROL))


@lru_cache(maxsize=256)
def packed_params(p: ModelParams) -> np.ndarray:
    """The parameters :func:`model_kernel` reads, as one float vector (cached per model)."""
    failed = failed_terms(p)
    values = [failed[name] if name in failed else getattr(p, name) for name in _PACKED]
    values += [thrust_speed_fps(p), p.mass_slug, *p.rate_offsets]
    packed = np.array(values, dtype=np.float64)
    packed.setflags(write=False)
    return packed


@compiled
def model_kernel(x, u, pv, half_rho_S, eta_p_full, out, jac):
    """The equations of the module docstring, compiled: rates into ``out`` (4) and, unless
    ``jac`` has no rows, their analytic Jacobian over ``[x, u]`` into ``jac`` (4x6).

    ``pv`` is :func:`packed_params`; ``half_rho_S, eta_p_full`` are :func:`flight_factors`.
    The Jacobian is the chain rule through every intermediate quantity below (the partial
    of a quantity ``Q`` is written ``Q_<input>``), including the closed-form alpha-dot
    solution and the stall shape's slope; no differences. The online phase's Newton step and
    transition matrices need it (eqs 138-141).
    """
    V, gamma, q, theta = x[IV], x[IGAMMA], x[IQ], x[ITHETA]
    throttle, de = u[ITHROTTLE], u[IELEVATOR]
    alpha = theta - gamma
    m, W = pv[_MASS], pv[_W]
    CL_alpha, CL_q, CL_ad, CL_de = pv[_CLA], pv[_CLQ], pv[_CLAD], pv[_CLDE]
    Cm_alpha, Cm_q, Cm_ad, Cm_de = pv[_CMA], pv[_CMQ], pv[_CMAD], pv[_CMDE]
    k_drag = pv[_CDK]
    sin_a, cos_a, sin_g, cos_g = math.sin(alpha), math.cos(alpha), math.sin(gamma), math.cos(gamma)
    qbar_S = half_rho_S * V * V
    c_2v = pv[_C] / (2.0 * V)
    thrust_per_throttle = pv[_TS] * eta_p_full * _thrust_per_power(V, pv[_V0])
    thrust = throttle * thrust_per_throttle
    phi, phi_slope = _stall_shape(alpha, pv[_ASTALL], pv[_WSTALL], pv[_RSTALL])

    cl_na = pv[_CL0] + CL_alpha * phi + CL_q * q * c_2v + CL_de * de  # CL without the alpha-dot term
    k_ad = qbar_S * CL_ad * c_2v  # lift per unit alphadot (lbf s / rad)
    num = thrust * sin_a + qbar_S * cl_na + k_ad * q - W * cos_g
    den = m * V + k_ad
    gamma_dot = num / den
    alpha_dot = q - gamma_dot
    cl = cl_na + CL_ad * alpha_dot * c_2v
    cd = pv[_CD0] + k_drag * cl * cl
    drag = qbar_S * cd
    moment_per_cm = qbar_S * pv[_C] / pv[_IYY]
    cm = pv[_CM0] + Cm_alpha * alpha + Cm_ad * alpha_dot * c_2v + Cm_q * q * c_2v + Cm_de * de
    out[IV] = (thrust * cos_a - drag) / m - pv[_G] * sin_g + pv[_OFFSET_V]
    out[IGAMMA] = gamma_dot + pv[_OFFSET_GAMMA]
    out[IQ] = moment_per_cm * cm + pv[_OFFSET_Q]
    out[ITHETA] = q
    if jac.shape[0] == 0:
        return

    # inputs: V, gamma (g), q, theta (t), throttle (dt), elevator (de); alpha_g = -1, alpha_t = 1
    qbar_S_V = 2.0 * half_rho_S * V
    c_2v_V = -c_2v / V
    thrust_V = -thrust * V * V * V * _thrust_per_power(V, pv[_V0]) ** 4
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
    _set_row(jac, IV, (thrust_V * cos_a - (qbar_S_V * cd + drag_cl * cl_V)) / m,
             (thrust * sin_a - drag_cl * cl_g) / m - pv[_G] * cos_g, -drag_cl * cl_q / m,
             (-thrust * sin_a - drag_cl * cl_t) / m, (thrust_per_throttle * cos_a - drag_cl * cl_dt) / m,
             -drag_cl * cl_de / m)
    _set_row(jac, IGAMMA, gd_V, gd_g, gd_q, gd_t, gd_dt, gd_de)
    cm_V = Cm_ad * (ad_V * c_2v + alpha_dot * c_2v_V) + Cm_q * q * c_2v_V
    _set_row(jac, IQ, qbar_S_V * pv[_C] / pv[_IYY] * cm + moment_per_cm * cm_V,
             moment_per_cm * (-Cm_alpha + Cm_ad * ad_g * c_2v), moment_per_cm * (Cm_ad * ad_q * c_2v + Cm_q * c_2v),
             moment_per_cm * (Cm_alpha + Cm_ad * ad_t * c_2v), moment_per_cm * Cm_ad * ad_dt * c_2v,
             moment_per_cm * (Cm_ad * ad_de * c_2v + Cm_de))
    _set_row(jac, ITHETA, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


@compiled
def _set_row(jac, row, d_V, d_gamma, d_q, d_theta, d_throttle, d_elevator):
    """One row of the Jacobian over ``[x, u]``, in the order of ``controller.assumed.vectors``."""
    jac[row, IV], jac[row, IGAMMA], jac[row, IQ], jac[row, ITHETA] = d_V, d_gamma, d_q, d_theta
    jac[row, N_STATE + ITHROTTLE], jac[row, N_STATE + IELEVATOR] = d_throttle, d_elevator


def altitude_rate_fps(x) -> float:
    """Rate of climb ``dh/dt = V sin(gamma)`` (ft/s)."""
    return x[IV] * np.sin(x[IGAMMA])
