"""The closed loop's fast paths of stop 22 give numpy's values to the bit (issue 13).

Each compiled or scalar path is compared, for exact equality, with the numpy statement it
replaced (as ``tests/test_lean_step.py`` does for the DHP step's): the flown numbers must not
change when the loop is made faster.
"""

import numpy as np
import pytest

from controller.assumed import atmosphere
from controller.design.schedule import _blend
from controller.laws.pi import saturated
from controller.laws.shaping import rate_limited
from controller.online.idhp import IDHPConfig, IncrementalModel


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
        u_raw_c, u, xi_next, beyond = saturated(uc, u_tilde, u_min, u_max, xi, 0.05, x, outputs, yc)
        assert _same(u_raw_c, u_raw)
        assert _same(u, np.minimum(np.maximum(u_raw, u_min), u_max))
        assert _same(xi_next, xi + 0.05 * (x[outputs] - yc))
        assert beyond == bool(((u_raw > u_max) | (u_raw < u_min)).any())


def test_rate_limit_equals_the_numpy_statement():
    rng = np.random.default_rng(5)
    max_step = np.array([0.2, 0.003])
    for _ in range(500):
        value, target = rng.normal(size=2), rng.normal(size=2) * rng.choice([1e-3, 1.0])
        expected = value + np.minimum(np.maximum(target - value, -max_step), max_step)
        assert _same(rate_limited(value, target, -max_step, max_step), expected)


def test_schedule_blend_equals_the_numpy_expression():
    rng = np.random.default_rng(9)
    table = rng.normal(size=(37, 100))
    for _ in range(200):
        i, j, k = rng.integers(0, 37, 3)
        w = rng.random(3)
        w = (float(w[0]), float(w[1]), float(1.0 - w[0] - w[1]))
        assert _same(_blend(table, i, j, k, *w), w[0] * table[i] + w[1] * table[j] + w[2] * table[k])


def _numpy_rls_update(model, dx, du, dx_next):
    """The RLS update as numpy statements (``IncrementalModel.update`` before stop 22)."""
    phi = np.concatenate([dx, du]) / model._s_in
    target = np.asarray(dx_next, float) / model._s_out
    lam = model.config.forgetting
    e = target - phi @ model.theta_n
    Pphi = model.P @ phi
    gain = Pphi / (lam + phi @ Pphi)
    theta = np.clip(model.theta_n + np.outer(gain, e), model._lo, model._hi)
    P = (model.P - np.outer(gain, Pphi)) / lam
    P = 0.5 * (P + P.T)
    trace = float(np.trace(P))
    if trace > model.config.covariance_max:
        P *= model.config.covariance_max / trace
    return theta, P, float(np.sqrt(e @ e))


@pytest.mark.parametrize("forgetting, covariance_max", [(0.995, 100.0), (0.99, 6.0), (1.0, 100.0)])
def test_compiled_rls_step_equals_the_numpy_statements(forgetting, covariance_max):
    rng = np.random.default_rng(17)
    F0 = np.eye(4) + 0.05 * rng.normal(size=(4, 4))
    F0[0, 3] = 0.0  # an entry the prior has at 0: its bounds are both 0
    G0 = 0.05 * rng.normal(size=(4, 2))
    model = IncrementalModel(F0, G0, IDHPConfig(forgetting=forgetting, covariance_max=covariance_max))
    for k in range(400):
        size = 10 ** rng.uniform(-4, 0)
        dx, du = rng.normal(size=4) * size * 0.01, rng.normal(size=2) * size * 0.01
        dx_next = rng.normal(size=4) * size * 0.01
        if k % 29 == 0:  # no excitation
            dx, du = np.zeros(4), np.zeros(2)
        theta, P, residual = _numpy_rls_update(model, dx, du, dx_next)
        model.update(dx, du, dx_next)
        assert _same(model.theta_n, theta) and _same(model.P, P) and model.residual == residual


def test_the_atmosphere_of_a_float_equals_that_of_a_0d_array():
    heights = np.random.default_rng(19).uniform(-1000.0, 36000.0, 2000).tolist()
    for f in (atmosphere.geopotential_ft, atmosphere.temperature_R, atmosphere.density_ratio,
              atmosphere.density_slugft3, atmosphere.pressure_psf):
        assert all(_same(f(h), f(np.asarray(h))) for h in heights)
    with np.errstate(all="raise"), pytest.raises(FloatingPointError):  # as the array's, past the troposphere's use
        atmosphere.density_ratio(2.0e5)
