"""Trim maps (controller.laws.trim_map, fdm_bridge.plants.reference.PlantTrimMap): the
interpolated equilibria against exact trims, growth by trimming new nodes, and the rules
where the trim has no solution."""

import math

import numpy as np
import pytest

from controller.assumed.envelope import stall_speed_fps
from controller.assumed.params import load_params
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV
from controller.errors import TrimError
from controller.laws.setpoint import TrimSetPoint, model_equilibrium
from controller.laws.trim_map import TrimGrid, TrimMapSetPoint

#: The README's bounds ("Trim maps"), V >= 140 ft/s, |gamma| <= 4 deg, 0..12,000 ft.
MODEL_ANGLE_BOUND_DEG = 1e-4
MODEL_THROTTLE_BOUND = 1e-5
#: JSBSim: the throttle error is the scatter of JSBSim's own trims (rpm tolerance of the
#: propeller's blade-angle iteration), the angles are smooth.
JSBSIM_ANGLE_BOUND_DEG = 1e-4
JSBSIM_THROTTLE_BOUND = 2e-3

P = load_params()


def _model_grid(params=P) -> TrimGrid:
    return TrimGrid(lambda V, g, h: model_equilibrium(params, V, g, h)[0])


def _errors(grid: TrimGrid, exact, points):
    """Largest |map - exact| of theta, elevator (deg) and throttle over ``points``."""
    worst = np.zeros(3)
    for V, g, h in points:
        kind, value = grid.lookup(V, g, h)
        assert kind == "inside"
        x, u = exact(V, g, h)
        np.testing.assert_allclose(value[[IV, IGAMMA]], x[[IV, IGAMMA]], rtol=0, atol=1e-6)
        assert abs(value[IQ]) < 1e-12
        e = np.abs(value[4:] - u)
        worst = np.maximum(worst, [math.degrees(abs(value[ITHETA] - x[ITHETA])),
                                   math.degrees(e[IELEVATOR]), e[ITHROTTLE]])
    return worst


def test_model_map_matches_exact_trims_within_the_stated_bound():
    rng = np.random.default_rng(7)
    points = [(rng.uniform(140.0, 280.0), math.radians(rng.uniform(-4.0, 4.0)), rng.uniform(0.0, 12000.0))
              for _ in range(60)]
    theta, elevator, throttle = _errors(_model_grid(), lambda V, g, h: model_equilibrium(P, V, g, h)[0], points)
    assert theta < MODEL_ANGLE_BOUND_DEG and elevator < MODEL_ANGLE_BOUND_DEG
    assert throttle < MODEL_THROTTLE_BOUND
    assert theta > 0.0  # interpolated, not looked up


def test_map_reproduces_the_nodes_and_is_smooth_between_them():
    grid = _model_grid()
    sp = grid.spacing
    V, g, h = 36 * sp.V_fps, 1 * sp.gamma_rad, 3 * sp.h_ft
    kind, value = grid.lookup(V, g, h)
    x, u = model_equilibrium(P, V, g, h)[0]
    np.testing.assert_allclose(value, np.concatenate([x, u]), rtol=0, atol=1e-12)
    # across a cell boundary the interpolant is continuous
    below, above = grid.lookup(V - 1e-9, g, h)[1], grid.lookup(V + 1e-9, g, h)[1]
    np.testing.assert_allclose(below, above, rtol=0, atol=1e-8)


def test_map_grows_by_trimming_new_nodes_only_where_needed():
    grid = _model_grid()
    sp = grid.spacing
    grid.lookup(182.0, 0.3 * sp.gamma_rad, 3100.0)
    assert grid.trims == 64
    grid.lookup(183.0, 0.7 * sp.gamma_rad, 3400.0)  # same cell
    assert grid.trims == 64
    grid.lookup(182.0 + sp.V_fps, 0.3 * sp.gamma_rad, 3100.0)  # next cell in V: one new plane of 4 x 4 nodes
    assert grid.trims == 80
    grid.lookup(250.0, 0.3 * sp.gamma_rad, 9100.0)  # far outside the nodes so far: a new stencil
    assert grid.trims == 144


def test_set_point_from_the_map_is_the_exact_one_to_the_bound():
    exact, mapped = TrimSetPoint(P), TrimMapSetPoint(P, grid=_model_grid())
    for t in np.linspace(0.0, 6.0, 25):  # a sine in gamma at the thesis's design point
        yc = np.array([181.23, math.radians(1.0) * math.sin(2 * math.pi * t / 6.0)])
        (x0, u0), (x1, u1) = exact(yc, 3000.0 + 10 * t), mapped(yc, 3000.0 + 10 * t)
        np.testing.assert_array_equal(x1[[IV, IGAMMA, IQ]], x0[[IV, IGAMMA, IQ]])
        assert math.degrees(abs(x1[ITHETA] - x0[ITHETA])) < MODEL_ANGLE_BOUND_DEG
        assert math.degrees(abs(u1[IELEVATOR] - u0[IELEVATOR])) < MODEL_ANGLE_BOUND_DEG
        assert abs(u1[ITHROTTLE] - u0[ITHROTTLE]) < MODEL_THROTTLE_BOUND


def test_no_solution_keeps_the_last_equilibrium_with_the_commanded_outputs():
    V_stall = float(stall_speed_fps(3000.0, P))
    mapped, exact = TrimMapSetPoint(P, grid=_model_grid()), TrimSetPoint(P)
    # below the stall speed (no equilibrium from 95 ft/s to the stall) no node of the cell
    # trims: the last set point is kept
    x_ok, u_ok = (v.copy() for v in mapped(np.array([180.0, 0.0]), 3000.0))
    kind, _ = mapped.grid.lookup(0.9 * V_stall, 0.0, 3000.0)
    assert kind == "none"
    x, u = mapped(np.array([0.9 * V_stall, 0.01]), 3000.0)
    assert (x[IV], x[IGAMMA]) == (0.9 * V_stall, 0.01)
    assert x[ITHETA] == x_ok[ITHETA] and np.array_equal(u, u_ok)
    # with no equilibrium ever found, the same typed error as the exact set point
    with pytest.raises(TrimError):
        TrimMapSetPoint(P, grid=_model_grid())(np.array([0.9 * V_stall, 0.0]), 3000.0)
    with pytest.raises(TrimError):
        exact(np.array([0.9 * V_stall, 0.0]), 3000.0)


def test_cell_on_the_boundary_of_the_trimmable_region_is_trimmed_exactly():
    V_stall = float(stall_speed_fps(3000.0, P))
    grid = _model_grid()
    V = V_stall + 4.0  # trims, but the stencil's nodes below the stall speed do not
    assert grid.lookup(V, 0.0, 3000.0)[0] == "boundary"
    mapped, exact = TrimMapSetPoint(P, grid=grid), TrimSetPoint(P)
    x1, u1 = mapped(np.array([V, 0.0]), 3000.0)
    x0, u0 = exact(np.array([V, 0.0]), 3000.0)
    np.testing.assert_array_equal(x1, x0)
    np.testing.assert_array_equal(u1, u0)


@pytest.mark.jsbsim
def test_jsbsim_map_matches_jsbsim_trims_within_the_stated_bound():
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
    from fdm_bridge.plants.reference import plant_equilibrium

    plant = JSBSimPlant()
    grid = TrimGrid(lambda V, g, h: plant_equilibrium(plant, V, g, h))
    rng = np.random.default_rng(3)
    points = [(rng.uniform(176.0, 194.0), math.radians(rng.uniform(-0.9, 1.9)), rng.uniform(2600.0, 3400.0))
              for _ in range(8)]
    theta, elevator, throttle = _errors(grid, lambda V, g, h: plant_equilibrium(plant, V, g, h), points)
    assert theta < JSBSIM_ANGLE_BOUND_DEG and elevator < JSBSIM_ANGLE_BOUND_DEG
    assert throttle < JSBSIM_THROTTLE_BOUND


@pytest.mark.jsbsim
def test_jsbsim_yardstick_trims_held_commands_exactly_and_falls_back_where_jsbsim_has_no_trim():
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
    from fdm_bridge.plants.reference import (
        PlantEquilibrium,
        PlantTrimMap,
        plant_equilibrium,
    )

    plant = JSBSimPlant()
    grid = TrimGrid(lambda V, g, h: plant_equilibrium(plant, V, g, h))
    model = TrimSetPoint(P)
    mapped, exact = PlantTrimMap(plant, model, ("jsbsim", ()), grid=grid), PlantEquilibrium(plant, TrimSetPoint(P))
    yc = np.array([181.23, 0.0])
    for h in (3000.0, 3000.0, 3040.0):  # held: JSBSim's exact trim, band by band
        for a, b in zip(mapped(yc, h), exact(yc, h)):
            np.testing.assert_array_equal(a, b)
    assert grid.trims == 0
    edge = mapped(np.array([181.23, 0.002]), 3040.0)  # a step's edge: exact
    for a, b in zip(edge, exact(np.array([181.23, 0.002]), 3040.0)):
        np.testing.assert_array_equal(a, b)
    assert grid.trims == 0
    moving = mapped(np.array([181.23, 0.004]), 3040.0)  # changed twice in a row: read from the map
    assert grid.trims == 64
    held_exact = exact(np.array([181.23, 0.004]), 3040.0)
    assert abs(moving[1][ITHROTTLE] - held_exact[1][ITHROTTLE]) < JSBSIM_THROTTLE_BOUND
    assert moving[1][ITHROTTLE] != held_exact[1][ITHROTTLE]
    held = mapped(np.array([181.23, 0.004]), 3040.0)  # held from the next step: exact, same band
    for a, b in zip(held, held_exact):
        np.testing.assert_array_equal(a, b)
    # a steep descent JSBSim cannot trim (throttle < 0): the assumed model's equilibrium stands in
    mapped(np.array([181.23, math.radians(-5.9)]), 3040.0)
    steep = np.array([181.23, math.radians(-6.0)])
    x, u = mapped(steep, 3040.0)
    assert mapped.grid.lookup(181.23, math.radians(-6.0), 3040.0)[0] == "none"
    x_model, u_model = TrimSetPoint(P)(steep, 3040.0)
    # the yardstick's model set point solved from its last trim (Newton), the fresh one from scratch
    np.testing.assert_allclose(x, x_model, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(u, u_model, rtol=1e-12, atol=1e-15)


@pytest.mark.jsbsim
def test_yardsticks_of_one_plant_identity_share_their_exact_trims_which_equal_a_fresh_plants():
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
    from fdm_bridge.plants.reference import PlantEquilibrium, PlantTrimMap

    identity = ("jsbsim", (("test-shared-exact-trims", 1.0),))
    first = PlantTrimMap(JSBSimPlant(), TrimSetPoint(P), identity)
    second = PlantTrimMap(JSBSimPlant(), TrimSetPoint(P), identity)
    other = PlantTrimMap(JSBSimPlant(), TrimSetPoint(P), ("jsbsim", (("test-other-identity", 1.0),)))
    yc = np.array([183.0, math.radians(0.5)])
    x1, u1 = first(yc, 3010.0)
    x2, u2 = second(yc, 3010.0)
    assert x2 is x1 and u2 is u1  # the second yardstick did not trim again
    x3, u3 = other(yc, 3010.0)
    assert x3 is not x1
    x0, u0 = PlantEquilibrium(JSBSimPlant(), TrimSetPoint(P))(yc, 3010.0)  # each trim loads a fresh FDM
    for shared, own, fresh in ((x1, x3, x0), (u1, u3, u0)):
        np.testing.assert_array_equal(shared, fresh)
        np.testing.assert_array_equal(own, fresh)
