"""ISA against the published table (U.S. Standard Atmosphere 1976, English units)."""

import numpy as np
import pytest

from controller.assumed.atmosphere import density_slugft3, pressure_psf, temperature_R

# (h_ft geometric, rho slug/ft^3, p lbf/ft^2, T Rankine) from the 1976 standard's table
# (pressure as p/p0 = 1, 0.83205, 0.68783, 0.45991 times 2116.2 lbf/ft^2).
ISA_TABLE = [
    (0.0, 0.0023769, 2116.2, 518.67),
    (5000.0, 0.0020482, 1760.8, 500.84),
    (10000.0, 0.0017556, 1455.6, 483.03),
    (20000.0, 0.0012673, 973.3, 447.42),
]


@pytest.mark.parametrize("h_ft, rho, p, T", ISA_TABLE)
def test_isa_matches_published_table(h_ft, rho, p, T):
    # The table is printed to 5 significant figures: a relative tolerance of 2e-4 covers it.
    assert density_slugft3(h_ft) == pytest.approx(rho, rel=2e-4)
    assert pressure_psf(h_ft) == pytest.approx(p, rel=2e-4)
    assert temperature_R(h_ft) == pytest.approx(T, abs=0.02)


def test_density_falls_monotonically():
    rho = density_slugft3(np.linspace(0, 30000, 31))
    assert np.all(np.diff(rho) < 0)
