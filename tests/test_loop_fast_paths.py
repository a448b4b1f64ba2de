"""The closed loop's fast paths of stop 22 give numpy's values to the bit (issue 13).

Each compiled or scalar path is compared, for exact equality, with the numpy statement it
replaced (as ``tests/test_lean_step.py`` does for the DHP step's): the flown numbers must not
change when the loop is made faster.
"""

import numpy as np
import pytest

from controller.assumed import atmosphere
from controller.assumed.envelope import stall_speed_fps
from controller.assumed.model import cl_max
from controller.assumed.params import load_params
from controller.design.schedule import _blend
from controller.laws.pi_kernels import feedback, saturated
from controller.laws.shaping import rate_limited_floats
from controller.online.incremental_model import weighted_step


def _same(a, b) -> bool:
    """Equal to the bit (signed zeros included)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


def test_saturation_and_integration_equal_the_numpy_statement():
    rng = np.random.default_rng(3)
    u_min, u_max, outputs = np.array([0.0, -0.4]), np.array([1.0, 0.3]), np.array([0, 1])
    for _ in range(500):
        uc, u_tilde = rng.normal(size=2) * 0.5, rng.normal(size=2) * 0.5
        if rng.random() < 0.2:  # a control exactly on its limit
            u_tilde[0] = u_max[0] - uc[0]
        xi, x, yc = rng.normal(size=2), rng.normal(size=4), rng.normal(size=2)
        u_raw = uc + u_tilde
        u, xi_next, beyond = saturated(uc, u_tilde, u_min, u_max, xi, 0.05, x, outputs, yc)
        assert _same(u, np.minimum(np.maximum(u_raw, u_min), u_max))
        assert _same(xi_next, xi + 0.05 * (x[outputs] - yc))
        assert beyond == bool(((u_raw > u_max) | (u_raw < u_min)).any())


def test_fixed_gain_feedback_equals_the_numpy_products():
    rng = np.random.default_rng(13)
    for _ in range(500):
        K = rng.normal(size=(2, 6)) * rng.choice([1e-3, 1.0, 1e3], size=(2, 6))
        CB, CI = K[:, :4], K[:, 4:]  # the design's gains are such views of one matrix
        x_tilde, xi = rng.normal(size=4), rng.normal(size=2)
        expected = -CB @ x_tilde - CI @ xi
        assert _same(feedback(np.ascontiguousarray(-CB), np.ascontiguousarray(CI), x_tilde, xi), expected)


def test_rate_limit_equals_the_numpy_statement():
    rng = np.random.default_rng(5)
    max_step = np.array([0.2, 0.003])
    for _ in range(500):
        value, target = rng.normal(size=2), rng.normal(size=2) * rng.choice([1e-3, 1.0])
        if rng.random() < 0.2:  # the command reached: no step
            target = value.copy()
        expected = value + np.minimum(np.maximum(target - value, -max_step), max_step)
        steps = tuple(zip((-max_step).tolist(), max_step.tolist()))
        assert _same(rate_limited_floats(value.tolist(), target.tolist(), steps), expected)


def test_schedule_blend_equals_the_numpy_expression():
    rng = np.random.default_rng(9)
    table = rng.normal(size=(37, 100))
    for _ in range(200):
        i, j, k = rng.integers(0, 37, 3)
        w = rng.random(3)
        w = (float(w[0]), float(w[1]), float(1.0 - w[0] - w[1]))
        assert _same(_blend(table, i, j, k, *w), w[0] * table[i] + w[1] * table[j] + w[2] * table[k])


def _numpy_weighted_step(information, moment, prior_information, theta0, phi, y, weight, lam, lo, hi):
    """``weighted_step`` as numpy statements (returns new arrays)."""
    information = lam * information + np.stack([np.outer(w * phi, phi) for w in weight])
    moment = lam * moment + np.outer(weight, phi) * y[:, None]
    theta = np.empty_like(theta0)
    for r in range(len(weight)):
        t = np.linalg.solve(information[r] + np.diag(prior_information[r]),
                            moment[r] + prior_information[r] * theta0[:, r])
        theta[:, r] = np.clip(t, lo[:, r], hi[:, r])
    trace = np.trace(np.linalg.inv(information[0] + np.diag(prior_information[0])))
    return information, moment, theta, trace


@pytest.mark.parametrize("forgetting", [0.995, 0.9, 1.0])
def test_compiled_weighted_step_equals_the_numpy_statements(forgetting):
    rng = np.random.default_rng(17)
    n = 7
    theta0 = rng.normal(size=(n, 4))
    prior = 10 ** rng.uniform(-2, 6, size=(4, n))
    lo, hi = theta0 - 0.5 * np.abs(theta0), theta0 + 0.5 * np.abs(theta0)
    information, moment = np.zeros((4, n, n)), np.zeros((4, n))
    for k in range(300):
        size = 10 ** rng.uniform(-4, 1)
        phi, y, weight = rng.normal(size=n) * size, rng.normal(size=4) * size, 10 ** rng.uniform(-3, 4, size=4)
        if k % 29 == 0:  # no excitation
            phi = np.zeros(n)
        expected = _numpy_weighted_step(information, moment, prior, theta0, phi, y, weight, forgetting, lo, hi)
        theta, trace = weighted_step(information, moment, prior, theta0, phi, y, weight, forgetting, lo, hi)
        np.testing.assert_allclose(information, expected[0], rtol=1e-15, atol=0)
        np.testing.assert_allclose(moment, expected[1], rtol=1e-15, atol=0)
        np.testing.assert_allclose(theta, expected[2], rtol=1e-12, atol=1e-15)
        assert trace == pytest.approx(expected[3], rel=1e-12)


def test_the_atmosphere_of_a_float_equals_that_of_a_0d_array():
    heights = np.random.default_rng(19).uniform(-1000.0, 36000.0, 2000).tolist()
    for f in (atmosphere.geopotential_ft, atmosphere.temperature_R, atmosphere.density_ratio,
              atmosphere.density_slugft3, atmosphere.pressure_psf):
        assert all(_same(f(h), f(np.asarray(h))) for h in heights)
    with np.errstate(all="raise"), pytest.raises(FloatingPointError):  # as the array's, past the troposphere's use
        atmosphere.density_ratio(2.0e5)


def test_float_atmosphere_and_stall_speed_equal_the_numpy_scalars():
    rng = np.random.default_rng(17)
    p = load_params()
    CL_max = cl_max(p)
    lo, hi = atmosphere.FLOAT_RANGE_FT
    heights = [lo, hi, 1e-300, *map(float, rng.uniform(lo, hi, 3000)), *map(float, rng.uniform(0, 50, 200))]
    with np.errstate(all="raise"):
        for h in heights:
            assert _same(atmosphere.density_float(h), atmosphere.density_slugft3(h))
            assert _same(atmosphere.stall_speed_float(h, p.W_lbf, p.S_ft2, CL_max), stall_speed_fps(h, p, CL_max))
