"""The online phase's one-step prediction: RK4 of the assumed model and its exact Jacobians."""

import numpy as np
import pytest

from controller.assumed.model import derivatives
from controller.online.prediction import AssumedModelPrediction


def _state(op, rng):
    x = op.x0 + rng.normal(size=4) * np.array([6.0, 0.04, 0.06, 0.06])
    xi = rng.normal(size=2) * np.array([8.0, 0.05])
    u = op.u0 + rng.normal(size=2) * np.array([0.1, 0.03])
    yc = op.x0[:2] + np.array([3.0, 0.02])
    return x, xi, u, yc


def test_prediction_is_one_rk4_step_of_the_model(design, params):
    # RK4 written out by hand over the model and the output-error integral
    op = design.points[20].linear.op
    x, xi, u, yc = _state(op, np.random.default_rng(1))
    dt = 0.05

    def f(z):
        return np.concatenate([derivatives(z[:4], u, params, op.h_ft), z[:2] - yc])

    z = np.concatenate([x, xi])
    k1 = f(z)
    k2 = f(z + 0.5 * dt * k1)
    k3 = f(z + 0.5 * dt * k2)
    k4 = f(z + dt * k3)
    expected = z + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    xn, xin = AssumedModelPrediction(params, dt).step(x, xi, u, yc, op.h_ft)
    assert np.allclose(np.concatenate([xn, xin]), expected, rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("index", [0, 17, 36])
def test_jacobians_equal_differences_of_the_step(design, params, index):
    op = design.points[index].linear.op
    pred = AssumedModelPrediction(params.with_faults(alpha_stall_rad=np.radians(9.0)), 0.05)
    rng = np.random.default_rng(index)
    x, xi, u, yc = _state(op, rng)
    xn, xin, Phi, Gam = pred.step_with_jacobians(x, xi, u, yc, op.h_ft)
    assert np.array_equal(np.concatenate([xn, xin]), np.concatenate(pred.step(x, xi, u, yc, op.h_ft)))
    w = np.concatenate([x, xi, u])
    numeric = np.zeros((6, 8))
    for j in range(8):
        h = 1e-5 * max(1.0, abs(w[j]))

        def step(shift):
            ws = w.copy()
            ws[j] += shift
            return np.concatenate(pred.step(ws[:4], ws[4:6], ws[6:], yc, op.h_ft))

        numeric[:, j] = (8 * (step(h) - step(-h)) - (step(2 * h) - step(-2 * h))) / (12 * h)
    analytic = np.hstack([Phi, Gam])
    assert np.allclose(analytic, numeric, rtol=1e-7, atol=1e-9 * np.abs(numeric).max())
    assert np.array_equal(Phi[4:, 4:], np.eye(2))  # the integrals carry over
