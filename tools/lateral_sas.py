"""Derive the lateral SAS gains of an aircraft for its ``plant.toml`` ``[lateral]``.

    python tools/lateral_sas.py NAME [--V-fps V] [--h-ft H]

The roll and yaw derivatives of ``aircraft/NAME`` are measured at a cruise trim (default: the
first of its ``design.toml`` ``extra_points``; with both options no ``design.toml`` is read, so a
new aircraft's gains can be derived before its design) by ``fdm_bridge.derive.lateral``. The gains follow from
``fdm_bridge.plants.lateral_sas.bank_gains`` and ``yaw_damper_gain`` (the Bonanza's bank-loop
poles and share of yaw damping) and are printed as the ``[lateral]`` section, with its source.

On the Bonanza (whose ``bonanza.xml`` gains were derived by hand from its coefficients at
181 ft/s, 3,000 ft) the tool gives the same method's gains from the flying aircraft: a check.
"""

from __future__ import annotations

import argparse

import jsbsim
import numpy as np

import bad_input
from controller.design.config import load_design_config
from fdm_bridge.derive.lateral import roll_yaw_derivatives
from fdm_bridge.plants.lateral_sas import (BANK_LOOP_DAMPING_PER_S, BANK_LOOP_STIFFNESS_PER_S2,
                                          YAW_DAMPING_ADDED_RATIO, bank_gains, yaw_damper_gain)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("name")
    parser.add_argument("--V-fps", type=float)
    parser.add_argument("--h-ft", type=float)
    args = parser.parse_args()
    if args.V_fps is None or args.h_ft is None:  # the design.toml is needed only for the default
        extra = load_design_config(aircraft=args.name).grid.extra_points
    V_fps = args.V_fps if args.V_fps is not None else extra[0][0]
    h_ft = args.h_ft if args.h_ft is not None else extra[0][1]
    d = roll_yaw_derivatives(args.name, V_fps, h_ft)
    K_phi, K_p = bank_gains(d["L_da"], d["L_p"])
    K_r = yaw_damper_gain(d["N_dr"], d["N_r"])
    where = f"{V_fps:g} ft/s, {h_ft:g} ft"
    print(f"# measured at {where} (jsbsim {jsbsim.__version__}): L_p {d['L_p']:.3f} /s, L_da {d['L_da']:.3f} /s^2 "
          f"per command, N_r {d['N_r']:.3f} /s, N_dr {d['N_dr']:.3f} /s^2 per command")
    print("[lateral]")
    print(f"bank_gain_per_rad = {K_phi:.4g}")
    print(f"roll_rate_gain_per_radps = {K_p:.4g}")
    print(f"yaw_rate_gain_per_radps = {K_r:.4g}")
    print(f'source = "tools/lateral_sas.py {args.name}: trimmed at {where}, L_p {d["L_p"]:.3f} /s, L_da '
          f'{d["L_da"]:.3f} /s^2, N_r {d["N_r"]:.3f} /s, N_dr {d["N_dr"]:.3f} /s^2 (dt = 0 central differences); '
          f'bank loop s^2 + {BANK_LOOP_DAMPING_PER_S:g} s + {BANK_LOOP_STIFFNESS_PER_S2:g} and '
          f'{YAW_DAMPING_ADDED_RATIO:g} x the bare yaw damping added, the Bonanza\'s (bonanza.xml)"')
    poles = np.roots([1.0, d["L_da"] * K_p - d["L_p"], d["L_da"] * K_phi])
    shown = ", ".join(f"{z.real:.2f}" if abs(z.imag) < 1e-9 else f"{z:.2f}" for z in np.sort_complex(poles))
    print(f"# bank loop poles: {shown} /s; "
          f"yaw damping {d['N_r']:.3f} -> {d['N_r'] + d['N_dr'] * K_r:.3f} /s")


if __name__ == "__main__":
    bad_input.run(main, __file__)
