"""The engine's response to the throttle on the JSBSim plant: how fast the thrust follows a step.

    python tools/engine_response.py [AIRCRAFT ...] [--h-ft H] [--speeds V,V] [--step D]

For each aircraft (default the Bonanza and the stock c182, c172p, pa28) and speed, the plant is
trimmed in level flight at ``--h-ft``, the throttle stepped by ``--step`` (both signs) at the
first frame and held for 3 s with the elevator at trim; printed is the time after which the
thrust (``propulsion/engine/thrust-lbs``) has made 63 % and 90 % of its change over the 3 s.
This is the source of the identification's engine response
(``controller.online.engine_response``: two first-order lags of ``engine_lag_s`` in series,
and the fractions of the way to them that each direction's throttle is regressed at): the
assumed model has no engine dynamics.
"""

from __future__ import annotations

import argparse

import numpy as np

from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

HOLD_S = 3.0
THRUST = "propulsion/engine/thrust-lbs"


def response_times(aircraft: str, V_fps: float, h_ft: float, step: float) -> tuple[float, float, float, float]:
    """Thrust before and after a throttle step of ``step`` and the times (s) of 63 % and 90 % of the change."""
    plant = JSBSimPlant(aircraft)
    trim = plant.trim(V_fps, h_ft)
    n = round(HOLD_S / plant.dt_s)
    thrust = np.empty(n + 1)
    thrust[0] = plant.get_property(THRUST)
    for k in range(n):
        plant.step(trim.throttle_norm + step, trim.elevator_rad)
        thrust[k + 1] = plant.get_property(THRUST)
    fraction = (thrust - thrust[0]) / (thrust[-1] - thrust[0])
    t_s = plant.dt_s * np.arange(n + 1)
    return thrust[0], thrust[-1], float(t_s[np.argmax(fraction >= 0.632)]), float(t_s[np.argmax(fraction >= 0.9)])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("aircraft", nargs="*", default=["bonanza", "c182", "c172p", "pa28"])
    parser.add_argument("--h-ft", type=float, default=5000.0)
    parser.add_argument("--speeds", default="150,170", help="trim speeds, ft/s (default 150,170)")
    parser.add_argument("--step", type=float, default=0.1, help="throttle step (default 0.1)")
    args = parser.parse_args()
    for aircraft in args.aircraft:
        for V_fps in map(float, args.speeds.split(",")):
            for step in (args.step, -args.step):
                before, after, t63, t90 = response_times(aircraft, V_fps, args.h_ft, step)
                print(f"{aircraft:8s} {V_fps:5.0f} ft/s  throttle {step:+.2f}: thrust {before:5.0f} -> {after:5.0f} lbf, "
                      f"63 % after {t63:.2f} s, 90 % after {t90:.2f} s")


if __name__ == "__main__":
    main()
