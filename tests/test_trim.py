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
