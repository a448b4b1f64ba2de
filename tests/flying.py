"""Helpers for tests that build step-command scenarios or need the law object after a flight
(not a test module)."""

from fdm_bridge.flight.loop import fly_scenario
from fdm_bridge.flight.scenario import parse_scenario


def fly_law(scenario, law_name, design, plant_kind="model"):
    """Fly ``scenario`` like ``run_scenario`` does; returns ``(flight, law, plant)``."""
    return fly_scenario(scenario, law_name, plant_kind, design)


def step_scenario(name, V_fps, h_ft, commands, faults=(), duration_s=15.0, turbulence="none", seed=3):
    """A scenario of step commands ``(channel, t_s, delta)`` and multiplier faults ``(kind, t_s, scale)``."""
    return parse_scenario(
        {"name": name, "duration_s": duration_s, "initial": {"V_fps": V_fps, "h_ft": h_ft},
         "plant": {"turbulence": turbulence, "seed": seed},
         "command": [{"channel": c, "shape": "step", "t_s": t, "delta": d} for c, t, d in commands],
         "fault": [{"kind": k, "t_s": t, "scale": s} for k, t, s in faults]},
        "<test>",
    )
