"""Helper for tests that need the law object after a flight (not a test module)."""

from fdm_bridge.flight.loop import fly_scenario


def fly_law(scenario, law_name, design, plant_kind="model"):
    """Fly ``scenario`` like ``run_scenario`` does; returns ``(flight, law, plant)``."""
    return fly_scenario(scenario, law_name, plant_kind, design)
