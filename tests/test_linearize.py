"""Central-difference Jacobians against an analytic Jacobian of the same equations.

The analytic Jacobian is built here with sympy from the model's equations written out
independently (wind-axis form of eqs 143-149, controller/assumed/model.py docstring).
"""

import numpy as np
import pytest
import sympy as sp

from controller.assumed.atmosphere import density_ratio, density_slugft3
from controller.assumed.linearize import jacobians, linearize
from controller.assumed.trim import trim


def analytic_jacobians(p, h_ft, x0, u0):
    V, gam, q, th, dT, de = sp.symbols("V gamma q theta dT de", real=True)
    rho = sp.Float(float(density_slugft3(h_ft)))
    lapse = (sp.Float(float(density_ratio(h_ft))) - p.lapse_offset) / (1 - p.lapse_offset)
    alpha = th - gam
    m = p.W_lbf / p.g_fps2
    qS = rho * V**2 / 2 * p.S_ft2
    c2v = p.c_ft / (2 * V)
    etaP = p.prop_efficiency * dT * p.power_sl_ftlbfps * lapse
    v0 = p.prop_efficiency * p.power_sl_ftlbfps / p.static_thrust_lbf
    T = etaP / (V**4 + v0**4) ** sp.Rational(1, 4)
    a_deg = float(np.degrees(x0[3] - x0[1]))
    if a_deg <= np.degrees(p.alpha_stall_rad - p.stall_rounding_rad):
        phi = alpha
    else:  # parabolic rounding just below the stall
        a1 = p.alpha_stall_rad - p.stall_rounding_rad
        phi = alpha - (alpha - a1) ** 2 / (2 * p.stall_rounding_rad)
    cl_part = p.CL0 + p.CL_alpha * phi + p.CL_q * q * c2v + p.CL_de * de
    # m V gammadot = T sin(alpha) + qS (cl_part + CL_alphadot c/(2V) (q - gammadot)) - W cos(gamma)
    # solved for gammadot (linear in it)
    k = qS * p.CL_alphadot * c2v
    gdot = (T * sp.sin(alpha) + qS * cl_part + k * q - p.W_lbf * sp.cos(gam)) / (m * V + k)
    adot = q - gdot
    CL = cl_part + p.CL_alphadot * c2v * adot
    Vdot = (T * sp.cos(alpha) - qS * (p.CD0 + p.CDk * CL**2)) / m - p.g_fps2 * sp.sin(gam)
    Cm = p.Cm0 + p.Cm_alpha * alpha + p.Cm_alphadot * adot * c2v + p.Cm_q * q * c2v + p.Cm_de * de
    qdot = qS * p.c_ft * Cm / p.Iyy_slugft2
    f = sp.Matrix([Vdot, gdot, qdot, q])
    subs = dict(zip((V, gam, q, th, dT, de), [*map(float, x0), *map(float, u0)]))
    args = (V, gam, q, th, dT, de)
    values = [subs[a] for a in args]
    F = np.array(sp.lambdify(args, f.jacobian([V, gam, q, th]))(*values), dtype=float)
    G = np.array(sp.lambdify(args, f.jacobian([dT, de]))(*values), dtype=float)
    return F, G


def _relative_error(numeric, exact):
    # relative to each matrix's scale per row, so that exact zeros do not divide
    scale = np.maximum(np.abs(exact).max(axis=1, keepdims=True), 1e-300)
    return np.max(np.abs(numeric - exact) / scale)


@pytest.mark.parametrize("V_fps, h_ft", [(181.23, 3000.0), (211.74, 5000.0), (270.0, 0.0), (210.0, 14000.0)])
def test_central_differences_match_analytic_jacobian_at_trim(params, V_fps, h_ft):
    lm = linearize(trim(V_fps, h_ft, params), params)
    F, G = analytic_jacobians(params, h_ft, lm.op.x0, lm.op.u0)
    assert _relative_error(lm.F, F) < 1e-6
    assert _relative_error(lm.G, G) < 1e-6


def test_jacobian_off_trim_and_near_stall(params):
    x0 = np.array([150.0, 0.03, 0.02, np.radians(13.0)])  # alpha in the stall rounding
    u0 = np.array([0.7, np.radians(-4.0)])
    Fn, Gn = jacobians(x0, u0, params, 2000.0)
    F, G = analytic_jacobians(params, 2000.0, x0, u0)
    assert _relative_error(Fn, F) < 1e-6
    assert _relative_error(Gn, G) < 1e-6


def test_names_and_units_kept_beside_the_matrices(params):
    lm = linearize(trim(181.23, 3000.0, params), params)
    assert lm.state_names == ("V_fps", "gamma_rad", "q_radps", "theta_rad")
    assert lm.state_units == ("ft/s", "rad", "rad/s", "rad")
    assert lm.control_names == ("throttle_norm", "elevator_rad")
    assert lm.F.shape == (4, 4) and lm.G.shape == (4, 2)
