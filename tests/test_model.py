"""The assumed model's pure functions against values worked by hand."""

import numpy as np
import pytest

from controller.assumed.model import (
    cl_max,
    derivatives,
    derivatives_at,
    flight_factors,
    lift_static,
    rates_and_jacobian,
    stall_shape_rad,
    stall_shape_slope,
)
from controller.assumed.params import ParameterError
from controller.assumed.propulsion import thrust_lbf


def test_gliding_state_worked_by_hand(params):
    # V = 200 ft/s, sea level, alpha = gamma = q = 0, throttle 0, elevator 0. By hand:
    # qbar S = 0.5 * 0.0023769 * 200^2 * 181 = 8604.4 lbf; m = 3400 / 32.174 = 105.676 slug
    # lift per unit alphadot k = qbar S * CL_alphadot * c/(2V) = 8604.4 * 1.5 * 0.014 = 180.69
    # dgamma/dt = (qbar S CL0 - W) / (m V + k) = (2409.2 - 3400) / 21315.9 = -0.046482 rad/s
    # alphadot = +0.046482; CL = 0.28 + 1.5 * 0.046482 * 0.014 = 0.280976
    # CD = 0.020 + 0.066 * 0.280976^2 = 0.025211; D = 216.93 lbf; dV/dt = -D / m = -2.0528
    # Cm = 0.04 - 4.0 * 0.046482 * 0.014 = 0.037397; dq/dt = 8604.4 * 5.6 * Cm / 3000 = 0.60066
    xdot = derivatives(np.array([200.0, 0.0, 0.0, 0.0]), np.array([0.0, 0.0]), params, 0.0)
    assert xdot == pytest.approx([-2.0528, -0.046482, 0.60066, 0.0], rel=2e-4, abs=1e-12)


def test_pitch_rate_is_theta_rate(params):
    xdot = derivatives(np.array([180.0, 0.01, 0.07, 0.05]), np.array([0.4, -0.02]), params, 3000.0)
    assert xdot[3] == 0.07


def test_elevator_moment_sign_and_size(params):
    # +1 deg of elevator (trailing edge down) at the gliding state above, by hand:
    # extra lift qbar S CL_de de = 8604.4 * 0.38 * 0.0174533 = 57.07 lbf raises dgamma/dt by
    # 57.07 / 21315.9 = 0.0026773, so alphadot falls by as much: dCm = -1.03 * 0.0174533
    # - 4.0 * (-0.0026773) * 0.014 = -0.017827; d(dq/dt) = 8604.4 * 5.6 * dCm / 3000 = -0.28633
    x = np.array([200.0, 0.0, 0.0, 0.0])
    base = derivatives(x, np.array([0.0, 0.0]), params, 0.0)
    pushed = derivatives(x, np.array([0.0, np.radians(1.0)]), params, 0.0)
    assert pushed[2] - base[2] == pytest.approx(-0.28633, rel=2e-4)


def test_thrust_worked_by_hand(params):
    # Full throttle at sea level: eta P = 0.8 * 285 * 550 = 125,400 ft lbf/s, V0 = 125400/1100 = 114 ft/s
    # T(200) = 125400 / (200^4 + 114^4)^(1/4) = 125400 / 205.08 = 611.47 lbf
    assert thrust_lbf(200.0, 0.0, 1.0, params) == pytest.approx(611.47, rel=1e-4)
    # static thrust is the cap, and thrust is linear in throttle
    assert thrust_lbf(0.0, 0.0, 1.0, params) == pytest.approx(1100.0)
    assert thrust_lbf(150.0, 2000.0, 0.3, params) == pytest.approx(0.3 * thrust_lbf(150.0, 2000.0, 1.0, params))
    # Gagg-Ferrar lapse at 3,000 ft: sigma = 0.91512, (sigma - 0.117)/0.883 = 0.90388
    ratio = thrust_lbf(300.0, 3000.0, 1.0, params) / thrust_lbf(300.0, 0.0, 0.90388, params)
    assert ratio == pytest.approx(1.0, rel=1e-4)
    assert thrust_lbf(200.0, 0.0, 0.0, params) == 0.0


def test_thrust_fault_scales_thrust(params):
    failed = params.with_faults(thrust_scale=0.9)
    assert thrust_lbf(190.0, 3000.0, 0.5, failed) == pytest.approx(0.9 * thrust_lbf(190.0, 3000.0, 0.5, params))


def test_lift_curve_peaks_at_alpha_stall(params):
    alpha = np.radians(np.linspace(0.0, 25.0, 2501))
    cl = lift_static(alpha, params)
    assert np.degrees(alpha[np.argmax(cl)]) == pytest.approx(14.0, abs=0.01)
    # CLmax = CL0 + CL_alpha (alpha_stall - w/2) = 0.28 + 4.84 * radians(13) = 1.3782 (data sheet ~1.4)
    assert cl_max(params) == pytest.approx(1.3782, rel=1e-4)
    # linear below alpha_stall - w, falling beyond the stall, continuous slope everywhere
    low = alpha < np.radians(12.0)
    assert np.allclose(cl[low], 0.28 + 4.84 * alpha[low])
    slope = np.diff(cl) / np.diff(alpha)
    assert np.max(np.abs(np.diff(slope))) < 0.01 * 4.84
    # 11 deg past the stall: drop = CL_alpha r (w/2 + 11 deg - w) = 4.84 * 0.3 * radians(10) = 0.2534
    assert cl.max() - cl[-1] == pytest.approx(0.2534, rel=1e-3)


def test_stall_angle_is_a_fault_parameter(params):
    stalled = params.with_faults(alpha_stall_rad=np.radians(9.0))
    alpha = np.radians(np.linspace(0, 20, 2001))
    assert np.degrees(alpha[np.argmax(stall_shape_rad(alpha, stalled))]) == pytest.approx(9.0, abs=0.01)


@pytest.mark.parametrize("bad", [{"thrust_scale": -0.1}, {"cm_q_scale": float("nan")}, {"gear": 1.0}])
def test_bad_fault_parameters_are_refused(params, bad):
    with pytest.raises(ParameterError):
        params.with_faults(**bad)


def _fourth_order_jacobian(x, u, p, factors, rel_step=1e-5):
    """Central differences of order 4 of the rates over ``[x, u]``."""
    w = np.concatenate([x, u])
    jac = np.zeros((4, 6))
    for j in range(6):
        h = rel_step * max(1.0, abs(w[j]))

        def f(shift):
            ws = w.copy()
            ws[j] += shift
            return derivatives_at(ws[:4], ws[4:], p, factors)

        jac[:, j] = (8.0 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12.0 * h)
    return jac


@pytest.mark.parametrize("seed", range(4))
def test_analytic_jacobian_equals_differences(params, seed):
    # random states, controls, altitudes and failures, alpha from -6 to +14 deg with the stall
    # moved to 9-16 deg, so that every branch of the stall shape is crossed
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(50):
        p = params.with_faults(
            elevator_effectiveness=rng.uniform(0.5, 1.2), thrust_scale=rng.uniform(0.5, 1.2),
            cm_alpha_scale=rng.uniform(0.5, 1.5), cm_q_scale=rng.uniform(0.5, 1.5), cdk_scale=rng.uniform(0.5, 1.5),
            cl_alpha_scale=rng.uniform(0.5, 1.2), alpha_stall_rad=np.radians(rng.uniform(9.0, 16.0)),
        )
        factors = flight_factors(rng.uniform(0.0, 15000.0), p)
        gamma = rng.uniform(-0.2, 0.2)
        x = np.array([rng.uniform(100.0, 280.0), gamma, rng.uniform(-0.3, 0.3), gamma + np.radians(rng.uniform(-6, 14))])
        u = np.array([rng.uniform(0.0, 1.0), rng.uniform(-0.4, 0.3)])
        alpha = x[3] - x[1]
        kinks = p.alpha_stall_rad + p.stall_rounding_rad * np.array([-1.0, 0.0, 1.0])
        if np.min(np.abs(alpha - kinks)) < 1e-3:  # the slope of the stall shape has kinks there
            continue
        rates, jac = rates_and_jacobian(x, u, p, factors)
        assert np.array_equal(rates, derivatives_at(x, u, p, factors))
        numeric = _fourth_order_jacobian(x, u, p, factors)
        scale = np.abs(numeric).max(axis=1, keepdims=True)
        worst = max(worst, float(np.max(np.abs(jac - numeric) / scale)))
    assert worst < 1e-7


def test_stall_shape_slope_is_the_derivative(params):
    p = params.with_faults(alpha_stall_rad=np.radians(10.0))
    alpha = np.radians(np.linspace(-5.0, 25.0, 30001))
    numeric = np.gradient(stall_shape_rad(alpha, p), alpha)
    assert np.allclose(stall_shape_slope(alpha, p)[1:-1], numeric[1:-1], atol=2e-3)
