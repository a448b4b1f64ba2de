"""PI-LQR by implicit model following: independent oracles and the thesis's requirements."""

import control
import numpy as np
import pytest

from controller.assumed.modes import ZETA_PHUGOID_MIN, ZETA_SHORT_PERIOD_MAX, ZETA_SHORT_PERIOD_MIN, mode_of
from controller.design.linear_loop import output_error, step_response
from controller.design.phase import ideal_model, run_design, set_point_matrices


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_gains_equal_python_control_dlqr_at_every_point(design):
    assert design.points[0].dt_s == 0.05
    for pt in design.points:
        K, S, _ = control.dlqr(pt.Aa, pt.Ba, pt.Qa, pt.Ra, pt.Ma)
        assert _rel(pt.gains, K) < 1e-8
        assert _rel(pt.Pa, S) < 1e-8


def test_continuous_design_equals_python_control_lqr(params, design_config):
    cfg = design_config.model_copy(update={"lqr": design_config.lqr.model_copy(update={"time": "continuous"})})
    cont = run_design(params, cfg)
    for pt in cont.points:
        assert pt.dt_s is None
        K, S, _ = control.lqr(pt.Aa, pt.Ba, pt.Qa, pt.Ra, pt.Ma)
        assert _rel(pt.gains, K) < 1e-8
        assert _rel(pt.Pa, S) < 1e-8


def test_discrete_design_tends_to_continuous_one(params, design, design_config):
    cfg = design_config.model_copy(update={"lqr": design_config.lqr.model_copy(update={"time": "continuous"})})
    cont = run_design(params, cfg)
    for pd_, pc in zip(design.points, cont.points):
        # sampling at 20 Hz changes the gains by O(dt * closed-loop bandwidth) ~ 25 %
        assert _rel(pd_.gains, pc.gains) < 0.25


def test_every_point_meets_table1(design):
    failing = [
        (pt.linear.op.V_fps, pt.linear.op.h_ft, pt.short_closed.zeta, pt.phugoid_closed.zeta)
        for pt in design.points
        if not pt.meets_handling_qualities
    ]
    assert not failing, f"closed loop outside MIL-F-8785C Class I terminal: {failing}"
    for pt in design.points:
        assert pt.phugoid_closed.zeta > ZETA_PHUGOID_MIN
        assert ZETA_SHORT_PERIOD_MIN <= pt.short_closed.zeta <= ZETA_SHORT_PERIOD_MAX


def test_open_loop_modes_are_those_of_the_eigenvalues(design):
    for pt in design.points:
        lam = np.linalg.eigvals(pt.linear.F)
        fast = sorted(lam, key=abs)[-2:]
        slow = sorted(lam, key=abs)[:2]
        assert pt.short_open.wn_radps == pytest.approx(mode_of(fast).wn_radps, rel=1e-9)
        assert pt.phugoid_open.wn_radps == pytest.approx(mode_of(slow).wn_radps, rel=1e-9)


def test_ideal_model_has_the_requested_dampings(design):
    from controller.design.phase import T_ALPHA_TO_THETA

    fm_alpha = np.linalg.inv(T_ALPHA_TO_THETA) @ design.Fm @ T_ALPHA_TO_THETA
    la, lq, ma, mq, lv, tdv = fm_alpha[1, 3], fm_alpha[1, 2], fm_alpha[2, 3], fm_alpha[2, 2], fm_alpha[1, 0], fm_alpha[0, 0]
    wn_sp = np.sqrt(-ma * (1 - lq) - mq * la)  # eq 90
    wn_p = np.sqrt(32.174 * lv)  # eq 88
    assert (la - mq) / (2 * wn_sp) == pytest.approx(1.0, rel=1e-9)  # eq 91
    assert -tdv / (2 * wn_p) == pytest.approx(0.1, rel=1e-9)  # eq 89


def test_ideal_model_uses_medians_of_the_design_models(design):
    fm = ideal_model([pt.linear for pt in design.points], 32.174, 0.1, 1.0)
    assert np.allclose(fm, design.Fm)


@pytest.mark.parametrize("dyc", [(3.0, 0.0), (0.0, np.radians(2.0))], ids=["V+3fps", "gamma+2deg"])
def test_closed_linear_loop_is_type1_at_every_point(design, dyc):
    dyc = np.array(dyc)
    for pt in design.points:
        # after 120 s the sampled closed loop sits at the set point of eq 86, output = command
        B12, B22 = set_point_matrices(pt.linear.F, pt.linear.G)
        t, dx, du = step_response(pt, dyc, 120.0)
        err = output_error(dx, dyc)
        assert np.max(np.abs(err[-1])) < 1e-3 * np.max(np.abs(dyc))
        assert np.allclose(dx[-1], B12 @ dyc, atol=1e-3 * np.max(np.abs(dyc)))
        assert np.allclose(du[-1], B22 @ dyc, atol=1e-3 * np.max(np.abs(dyc)))
