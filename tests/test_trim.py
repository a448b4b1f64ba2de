"""Trim of the assumed model: residuals over the whole design grid, sensible thesis points."""

import numpy as np
import pytest

from controller.assumed.trim import trim
from controller.errors import TrimError


def test_trim_residual_below_1e8_at_every_design_point(design):
    worst = max(float(np.max(np.abs(pt.linear.op.residual))) for pt in design.points)
    assert len(design.points) >= 36
    assert worst < 1e-8


@pytest.mark.parametrize("V_fps, h_ft", [(181.23, 3000.0), (211.74, 5000.0)])
def test_thesis_trim_points_are_physically_sensible(params, V_fps, h_ft):
    op = trim(V_fps, h_ft, params)
    # data sheet s8 (same derivatives, 3,400 lb): alpha 2.9 and 1.4 deg, 100-125 bhp of 285
    assert 1.0 < np.degrees(op.alpha_rad) < 4.0
    assert 0.2 < op.u0[0] < 0.8
    assert abs(np.degrees(op.u0[1])) < 3.0
    # lift balances weight to within the thrust's share: CL qbar S ~ W - T sin(alpha)
    assert op.x0[2] == 0.0 and op.x0[3] == pytest.approx(op.alpha_rad)


def test_climbing_trim_needs_more_throttle(params):
    level = trim(190.0, 3000.0, params)
    climb = trim(190.0, 3000.0, params, gamma_rad=np.radians(3.0))
    assert climb.u0[0] > level.u0[0] + 0.1
    assert np.max(np.abs(climb.residual)) < 1e-8


@pytest.mark.parametrize(
    "V_fps, h_ft, why",
    [(330.0, 0.0, "throttle"), (240.0, 20000.0, "throttle"), (95.0, 0.0, "stall"), (-5.0, 0.0, "V > 0")],
)
def test_no_trim_raises_typed_error(params, V_fps, h_ft, why):
    with pytest.raises(TrimError, match=why):
        trim(V_fps, h_ft, params)


def test_trim_error_is_a_runtime_error():
    assert issubclass(TrimError, RuntimeError)


@pytest.mark.parametrize("faults", [{}, {"cdk_scale": 1.6, "thrust_scale": 0.7}, {"cm_alpha_scale": 0.5}])
def test_newton_from_a_nearby_trim_finds_the_trim_from_scratch(params, faults):
    """The set point's fast path (``trim_newton``) lands on the root the full solver finds, over
    the envelope's speeds, flight paths and altitudes, started from the trim one step of a
    ramp away; and gives up (None) rather than jump far."""
    from controller.assumed.trim_newton import newton_equilibrium
    from controller.laws.setpoint import model_equilibrium

    p = params.with_faults(**faults)
    for V, g_deg, h in [(150.0, -3.0, 0.0), (190.0, 0.0, 4000.0), (230.0, 2.5, 9000.0), (260.0, 1.0, 12000.0)]:
        g = np.radians(g_deg)
        start, _ = model_equilibrium(p, V - 0.05, g - 1e-4, h)
        fast = newton_equilibrium(p, V, g, h, start)
        exact, _ = model_equilibrium(p, V, g, h)
        assert fast is not None
        for a, b in zip(fast, exact):
            assert np.allclose(a, b, rtol=1e-12, atol=1e-13)
        far = (start[0] + np.array([0.0, 0.0, 0.0, 0.5]), start[1])  # alpha 29 deg off
        assert newton_equilibrium(p, V, g, h, far) is None


def test_newton_from_a_nearby_trim_stays_on_the_lifts_branch(params):
    """Near the stall the trim equations have a second root past the stall angle (the lift
    falls again there). Started at the stall angle (at 113 ft/s, 3,000 ft: trims at 13.4 deg and,
    past the stall, 14.7 deg) Newton's iteration converges to the root past it within the
    0.02 rad it may move; the set point's fast path gives that up, and solved from scratch the
    trim is the one before the stall."""
    from controller.assumed.model import flight_factors, packed_params
    from controller.assumed.trim import RESIDUAL_TOL
    from controller.assumed.trim_newton import MAX_ALPHA_MOVE_RAD, MAX_ITERATIONS, _newton, newton_equilibrium
    from controller.laws.setpoint import model_equilibrium

    V, g, h = 113.0, 0.0, 3000.0
    (x0, u0), _ = model_equilibrium(params, V, g, h)
    assert x0[3] - x0[1] < params.alpha_stall_rad
    z0 = np.array([params.alpha_stall_rad, u0[0], u0[1]])
    converged, z = _newton(z0, V, g, packed_params(params), *flight_factors(h, params), RESIDUAL_TOL * 1e-2,
                           MAX_ITERATIONS)
    assert converged and params.alpha_stall_rad < z[0] < z0[0] + MAX_ALPHA_MOVE_RAD  # the other branch, close by
    start = (np.array([V, g, 0.0, g + params.alpha_stall_rad]), u0)
    assert newton_equilibrium(params, V, g, h, start) is None
