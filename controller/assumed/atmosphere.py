"""ISA troposphere (ICAO Doc 7488 / U.S. Standard Atmosphere 1976) in English units.

Valid from sea level to the tropopause (36,089 ft), which covers this aircraft's envelope.
Altitudes are geometric (as JSBSim's ``position/h-sl-ft``); the standard's formulas are in
geopotential altitude ``H = r h / (r + h)``, converted here.
"""

from __future__ import annotations

import math

import numpy as np

T0_R = 518.67  # sea-level temperature, 288.15 K in Rankine
P0_PSF = 2116.22  # sea-level pressure, 101,325 Pa in lbf/ft^2
RHO0_SLUGFT3 = 0.0023769  # sea-level density, 1.225 kg/m^3 in slug/ft^3
LAPSE_R_PER_FT = 0.00356616  # 6.5 K/km in Rankine per foot
GAS_CONSTANT_FTLBF_PER_SLUG_R = 1716.49  # 287.053 J/(kg K)
G0_FPS2 = 32.174  # 9.80665 m/s^2
TROPOPAUSE_FT = 36089.24  # 11 km
EARTH_RADIUS_FT = 20855531.5  # 6,356.766 km, the 1976 standard's radius for geopotential
_EXPONENT = G0_FPS2 / (GAS_CONSTANT_FTLBF_PER_SLUG_R * LAPSE_R_PER_FT)  # 5.2559
#: Altitudes (ft) where :func:`density_float` is :func:`density_slugft3` in float arithmetic:
#: no floating-point error can occur there in either.
FLOAT_RANGE_FT = (0.0, 100_000.0)


def geopotential_ft(h_ft):
    """Geopotential altitude (ft) of the geometric altitude ``h_ft``.

    A float is taken as a numpy scalar (the values and floating-point errors of a 0-d array's
    arithmetic, at a fifth of the cost: the closed loop evaluates the atmosphere a few times a
    step), anything else as an array.
    """
    h = np.float64(h_ft) if isinstance(h_ft, float) else np.asarray(h_ft, dtype=float)
    return EARTH_RADIUS_FT * h / (EARTH_RADIUS_FT + h)


def temperature_R(h_ft):
    """ISA temperature (Rankine) at geometric altitude ``h_ft`` (troposphere)."""
    return T0_R - LAPSE_R_PER_FT * geopotential_ft(h_ft)


def density_ratio(h_ft):
    """ISA density ratio sigma = rho / rho_0 (troposphere), theta^(g/(R L) - 1)."""
    theta = temperature_R(h_ft) / T0_R
    return theta ** (_EXPONENT - 1.0)


def density_slugft3(h_ft):
    """ISA air density (slug/ft^3) at ``h_ft``; used in eqs 72-75 and 147-149."""
    return RHO0_SLUGFT3 * density_ratio(h_ft)


def pressure_psf(h_ft):
    """ISA static pressure (lbf/ft^2) at ``h_ft`` (troposphere)."""
    theta = temperature_R(h_ft) / T0_R
    return P0_PSF * theta**_EXPONENT


def density_float(h_ft: float) -> float:
    """:func:`density_slugft3` of one altitude in ``FLOAT_RANGE_FT``, in Python's float
    arithmetic: the same operations in the same order (``**`` is C's ``pow`` in both), so the
    same value to the bit, at a fraction of the cost (the stop rules ask it every step)."""
    theta = (T0_R - LAPSE_R_PER_FT * (EARTH_RADIUS_FT * h_ft / (EARTH_RADIUS_FT + h_ft))) / T0_R
    return RHO0_SLUGFT3 * theta ** (_EXPONENT - 1.0)


def stall_speed_float(h_ft: float, W_lbf: float, S_ft2: float, CL_max: float) -> float:
    """``sqrt(2 W / (rho S CL_max))`` at one altitude in ``FLOAT_RANGE_FT`` (eq 72; the value of
    ``controller.assumed.envelope.stall_speed_fps``, to the bit, as :func:`density_float`)."""
    return math.sqrt(2.0 * W_lbf / (density_float(h_ft) * S_ft2 * CL_max))
