"""Both plants implement every member of the ``Plant`` protocol with its exact signature, and
the plant factory builds the assumed-model plant on the design's parameters."""

from __future__ import annotations

import inspect
from dataclasses import replace

import pytest

from controller.assumed.trim import trim as trim_model
from controller.assumed.vectors import ITHROTTLE
from fdm_bridge.plants.factory import make_plant
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.model_plant import ModelPlant
from fdm_bridge.plants.plant import Plant

PLANTS = (JSBSimPlant, ModelPlant)
MEMBERS = sorted(name for name in vars(Plant) if not name.startswith("_"))


def test_the_protocol_has_the_members_the_loop_calls():
    assert {"trim", "step", "apply_fault", "set_turbulence", "state", "elevator_rad", "alpha_rad", "h_ft"} <= set(MEMBERS)
    assert "dt_s" in Plant.__annotations__


@pytest.mark.parametrize("plant", PLANTS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("name", MEMBERS)
def test_each_plant_has_the_protocols_signature(plant, name):
    expected, actual = inspect.getattr_static(Plant, name), inspect.getattr_static(plant, name, None)
    assert actual is not None, f"{plant.__name__} lacks {name}"
    if isinstance(expected, property):
        assert isinstance(actual, property), f"{plant.__name__}.{name} is not a property"
        expected, actual = expected.fget, actual.fget
    assert inspect.signature(actual) == inspect.signature(expected), f"{plant.__name__}.{name}"


def test_the_model_plant_flies_the_designs_parameters(params):
    heavier = replace(params, W_lbf=1.1 * params.W_lbf)
    plant = make_plant("model", heavier)
    V_fps, h_ft = 181.23, 3000.0
    info = plant.trim(V_fps, h_ft)
    assert info.throttle_norm == trim_model(V_fps, h_ft, heavier).u0[ITHROTTLE]
    assert info.throttle_norm > trim_model(V_fps, h_ft, params).u0[ITHROTTLE]  # more weight, more drag


def test_an_unknown_plant_is_refused(params):
    with pytest.raises(ValueError, match="allowed: jsbsim, model"):
        make_plant("xplane", params)
