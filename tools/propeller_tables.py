"""Generate the C_THRUST / C_POWER tables of ``aircraft/bonanza/Engines/prop_84in2v.xml``.

Blade-element momentum theory (Glauert, with Prandtl's tip loss) for a 2-blade, 84 in
constant-pitch-distribution blade: chord 0.48 ft at 0.75 R, tapering 0.55 ft (root) to 0.30 ft
(tip); a Clark-Y-like section (lift slope 5.7 /rad, zero-lift angle -3.5 deg, CLmax 1.25,
drag 0.009 + 0.012 (CL - 0.35)^2, flat-plate beyond the stall). The blade angle is the pitch
at 0.75 R, tabulated over the Bonanza's range 13.3-29.2 deg (bonanza.md s4, TCDS 3A15 via S1)
with one margin column each side. Run ``python tools/propeller_tables.py`` and paste the
output into the propeller file; the numbers are a physics estimate, not manufacturer data.
"""

from __future__ import annotations

import numpy as np

N_BLADES = 2
RADIUS_FT = 3.5
HUB_RATIO = 0.2
LIFT_SLOPE_PER_RAD = 5.7
ALPHA0_RAD = np.radians(-3.5)
CL_MAX = 1.25
BLADE_ANGLES_DEG = (12.0, 15.0, 18.0, 21.0, 24.0, 27.0, 30.0)
ADVANCE_RATIOS = tuple(np.round(np.concatenate([np.arange(0.0, 1.6001, 0.1), [1.8, 2.0, 2.5]]), 3))


def _section(alpha_rad):
    """Section lift and drag coefficients; lift held at +-CLmax and drag rising past the stall."""
    cl_lin = LIFT_SLOPE_PER_RAD * (alpha_rad - ALPHA0_RAD)
    cl = np.clip(cl_lin, -CL_MAX, CL_MAX)
    cd = 0.009 + 0.012 * (cl - 0.35) ** 2 + np.where(np.abs(cl_lin) > CL_MAX, 1.2 * np.sin(alpha_rad) ** 2, 0.0)
    return cl, cd


def coefficients(J: float, beta75_deg: float, n_stations: int = 40):
    """Thrust and power coefficients ``(CT, CP)`` at advance ratio ``J`` and blade angle."""
    r = np.linspace(HUB_RATIO, 0.995, n_stations) * RADIUS_FT
    x = r / RADIUS_FT
    chord = np.interp(x, [HUB_RATIO, 0.75, 1.0], [0.55, 0.48, 0.30])
    pitch_ft = 2.0 * np.pi * 0.75 * RADIUS_FT * np.tan(np.radians(beta75_deg))
    beta = np.arctan(pitch_ft / (2.0 * np.pi * r))
    omega, V = 2.0 * np.pi, max(J, 0.01) * 2.0 * RADIUS_FT  # per unit rps, D = 2R; J = 0 as J = 0.01
    sigma = N_BLADES * chord / (2.0 * np.pi * r)
    a, a2 = np.full_like(r, 0.1), np.zeros_like(r)
    for _ in range(300):
        phi = np.arctan2(V * (1 + a), omega * r * (1 - a2))
        phi = np.where(np.abs(phi) < 1e-6, 1e-6, phi)
        f = N_BLADES / 2.0 * (RADIUS_FT - r) / (r * np.abs(np.sin(phi)))
        F = np.clip(2.0 / np.pi * np.arccos(np.clip(np.exp(-f), 0, 1)), 1e-3, 1.0)
        cl, cd = _section(beta - phi)
        cn = cl * np.cos(phi) - cd * np.sin(phi)
        ct = cl * np.sin(phi) + cd * np.cos(phi)
        k = sigma * cn / (4.0 * F * np.sin(phi) ** 2)
        k2 = sigma * ct / (4.0 * F * np.sin(phi) * np.cos(phi))
        a_new = np.clip(k / np.maximum(1.0 - k, 0.3), -0.5, 3.0)
        a2_new = np.clip(k2 / (1.0 + k2), -0.5, 0.5)
        a, a2 = 0.7 * a + 0.3 * a_new, 0.7 * a2 + 0.3 * a2_new
    W2 = (V * (1 + a)) ** 2 + (omega * r * (1 - a2)) ** 2
    dT = 0.5 * W2 * N_BLADES * chord * cn  # per unit density
    dQ = 0.5 * W2 * N_BLADES * chord * ct * r
    T, Q = np.trapezoid(dT, r), np.trapezoid(dQ, r)
    D = 2.0 * RADIUS_FT
    return T / D**4, 2.0 * np.pi * Q / D**5


def main() -> None:
    for name, idx in (("C_THRUST", 0), ("C_POWER", 1)):
        print(f'  <table name="{name}" type="internal">\n    <tableData>')
        print("              " + "".join(f"{b:9.1f}" for b in BLADE_ANGLES_DEG))
        for J in ADVANCE_RATIOS:
            row = [coefficients(J, b)[idx] for b in BLADE_ANGLES_DEG]
            print(f"      {J:6.3f}  " + "".join(f"{v:9.4f}" for v in row))
        print("    </tableData>\n  </table>")


if __name__ == "__main__":
    main()
