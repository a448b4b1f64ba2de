"""Flight envelope (eqs 72-75) and the design grid."""

import numpy as np
import pytest

from controller.assumed.envelope import (
    max_level_speed_fps,
    max_speed_textbook_fps,
    min_thrust_speed_fps,
    service_ceiling_ft,
    stall_speed_fps,
)


def test_stall_speed_matches_data_sheet(params):
    # eq 72 with CLmax 1.378 at 3,400 lb, sea level: sqrt(2*3400/(0.0023769*181*1.3782)) = 107.1 ft/s
    # = 63.4 kt; data sheet s5: Vs1 ~ 63-64 KCAS (recalled, consistent with CLmax 1.4)
    assert stall_speed_fps(0.0, params) == pytest.approx(107.1, rel=1e-3)


def test_min_thrust_speed_worked_by_hand(params):
    # eq 75: sqrt(2 W / (rho S) * sqrt(CDk / CD0)) = sqrt(15806 * 1.8166) = 169.45 ft/s at sea level
    assert min_thrust_speed_fps(0.0, params) == pytest.approx(169.45, rel=1e-3)
    # grows as 1/sqrt(sigma) with altitude
    assert min_thrust_speed_fps(10000.0, params) == pytest.approx(169.45 / np.sqrt(0.73860), rel=1e-3)


@pytest.mark.parametrize("h_ft", [0.0, 5000.0, 10000.0, 15000.0])
def test_max_speed_agrees_with_textbook_eq74(params, h_ft):
    # eq 74 neglects thrust inclination, the static-thrust cap and alpha; 4 % covers those
    model = max_level_speed_fps(h_ft, params)
    assert model == pytest.approx(max_speed_textbook_fps(h_ft, params), rel=0.04)


def test_max_level_speed_is_where_throttle_saturates(params):
    from controller.assumed.trim import trim

    v = max_level_speed_fps(3000.0, params)
    assert trim(v - 0.5, 3000.0, params).u0[0] == pytest.approx(1.0, abs=0.01)
    # data sheet s5: max level speed at sea level ~180-182 KTAS (recalled) = 304-307 ft/s; the
    # model with eta 0.80 gives ~171 kt. Bound it loosely to catch unit errors only.
    assert 250.0 < max_level_speed_fps(0.0, params) < 320.0


def test_service_ceiling_is_near_the_published_one(params):
    # data sheet s5/s8: ~17,500-18,000 ft published (recalled), ~19,000 ft in a model at eta 0.70;
    # the assumed model uses eta 0.80 everywhere, which puts it a little higher.
    assert 17000.0 < service_ceiling_ft(params) < 21500.0


def test_design_grid_lies_inside_the_envelope(design, params):
    pts = design.schedule_fps_ft
    assert len(pts) >= 36
    for V, h in pts:
        assert min_thrust_speed_fps(h, params) - 1e-6 <= V <= max_level_speed_fps(h, params)
        assert h < service_ceiling_ft(params)


def test_regions(design):
    regions = design.regions
    assert regions.classify(211.74, 5000.0) == "OP"  # the thesis's design point
    assert regions.classify(181.23, 3000.0) == "IR"  # thesis case 1-4 start
    assert regions.classify(209.0, 4000.0) == "IR"  # thesis interpolation point
    assert regions.classify(150.0, 0.0) == "ER"  # below the minimum-thrust speed
    assert regions.classify(230.0, 18000.0) == "ER"  # above the grid


def test_a_model_that_cannot_climb_or_never_stops_climbing_has_no_service_ceiling(params):
    # scipy's "f(a) and f(b) must have different signs" before
    from dataclasses import replace

    from controller.errors import EnvelopeError

    with pytest.raises(EnvelopeError, match="at sea level is .* it cannot climb"):
        service_ceiling_ft(replace(params, power_sl_ftlbfps=0.01 * params.power_sl_ftlbfps))
    with pytest.raises(EnvelopeError, match="still .* at 36000 ft"):
        service_ceiling_ft(replace(params, W_lbf=1.0))
