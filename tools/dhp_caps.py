"""Can any Rprop step cap make thesis-style DHP beat the PINN? The README's sweep.

``python tools/dhp_caps.py [--plant jsbsim|model]`` flies the four thesis failure cases with
``pinn`` and with ``adaptive`` at every pair of maximum steps in ``ACTION_CAPS`` x
``CRITIC_CAPS`` (fractions of each weight's initial magnitude, ``controller.online.rprop``; the
other settings at their defaults, the initial and minimum steps lowered to the cap where
they would exceed it), set through the scenario's ``[law.dhp]`` as a user would, and prints
the cost change against the PINN per case. method.md's prototype reported caps near 1e-6 to
1e-5 lowering the cost in every case. Run from the repository root; about a minute.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from controller.design.aircraft import aircraft_design
from controller.online.dhp import DHPConfig
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import load_scenario
from fdm_bridge.flight.scenario_schema import DHPSettings, LawSection

ROOT = Path(__file__).resolve().parent.parent
CASES = ("case1_elevator", "case2_thrust", "case3_cm", "case3_cdk")
ACTION_CAPS = (1e-6, 1e-5, 1e-4, 1e-3)
CRITIC_CAPS = (1e-6, 1e-5, 1e-4)


def _settings(action_max: float, critic_max: float) -> DHPSettings:
    d = DHPConfig()
    return DHPSettings(
        action_step_init=min(d.action_step_init, action_max), action_step_min=min(d.action_step_min, action_max),
        action_step_max=action_max, critic_step_init=min(d.critic_step_init, critic_max),
        critic_step_min=min(d.critic_step_min, critic_max), critic_step_max=critic_max,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plant", default="jsbsim", choices=("jsbsim", "model"))
    args = parser.parse_args()
    design = aircraft_design()
    scenarios = {c: load_scenario(ROOT / "scenarios" / "thesis" / f"{c}.toml", design.params) for c in CASES}
    pinn = {c: run_scenario(s, "pinn", args.plant, design).log["cost"].iloc[-1] for c, s in scenarios.items()}
    print(f"`adaptive` against `pinn` on `{args.plant}`, cost change per case\n")
    print("| action cap | critic cap | " + " | ".join(CASES) + " | all below |")
    print("|---|---|" + "---|" * (len(CASES) + 1))
    for action_max in ACTION_CAPS:
        for critic_max in CRITIC_CAPS:
            law = LawSection(kind="adaptive", dhp=_settings(action_max, critic_max))
            change = [100.0 * (run_scenario(s.model_copy(update={"law": law}), "adaptive", args.plant, design)
                               .log["cost"].iloc[-1] / pinn[c] - 1.0) for c, s in scenarios.items()]
            cells = " | ".join(f"{v:+.3f} %" for v in change)
            print(f"| {action_max:g} | {critic_max:g} | {cells} | {'yes' if all(v < 0 for v in change) else 'no'} |")


if __name__ == "__main__":
    main()
