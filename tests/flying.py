"""Helper for tests that need the law object after a flight (not a test module)."""

import numpy as np

from controller.cost import CostMeter
from controller.design import design_at
from controller.laws import build_law
from fdm_bridge.loop import fly, known_failures, make_plant, true_set_points


def fly_law(scenario, law_name, design, plant_kind="model"):
    """Fly ``scenario`` like ``run_scenario`` does; returns ``(flight, law, plant)``."""
    init = scenario.initial
    plant = make_plant(plant_kind)
    plant.trim(init.V_fps, init.h_ft, np.radians(init.gamma_deg))
    law = build_law(law_name, design, init.V_fps, init.h_ft, plant.dt_s, None, known_failures(scenario))
    meter = CostMeter(design_at(design, init.V_fps, init.h_ft), true_set_points(scenario, design.params, plant_kind),
                      plant.dt_s)
    return fly(scenario, law, plant, meter, design.params, plant.dt_s), law, plant
