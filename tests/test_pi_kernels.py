"""The PI laws' compiled control (``controller.laws.pi_kernels``) gives ``PILaw``'s to the bit.

The fixed-gain and PINN laws fly :class:`~controller.laws.pi.KernelPILaw`; each kernel is
compared, for exact equality of the control and the next integrals, with the numpy path it
replaced (``PILaw._control``), saturated controls and frozen integrals included (issue 13).
"""

import numpy as np
import pytest

from controller.assumed.vectors import IV
from controller.laws.pi import KernelPILaw, PILaw, lqr_law, pinn_law


def _same(a, b) -> bool:
    """Equal to the bit (signed zeros included)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


def _numpy_path(law: PILaw, x, h_ft, xc, uc, xi, yc):
    """``(u, next xi)`` of the generic ``PILaw._control`` with ``law``'s action and limits."""
    reference = PILaw(law.name, None, law.action, law.u_min, law.u_max, law.dt_s, None)
    reference.xi = xi.copy()
    u = reference._control(x, h_ft, yc, xc, uc, np.array([x[IV], h_ft]))
    return u, reference.xi


@pytest.mark.parametrize("make", [lambda d: lqr_law(d, 200.0, 5000.0, 0.05)[0], lambda d: pinn_law(d, 0.05)])
def test_kernel_control_equals_the_numpy_path(design, make):
    law = make(design)
    assert isinstance(law, KernelPILaw)
    rng = np.random.default_rng(21)
    x0, u0 = np.array([200.0, 0.0, 0.0, 0.05]), np.array([0.5, -0.02])
    saturated = frozen = 0
    for _ in range(400):
        x = x0 + rng.normal(size=4) * np.array([5.0, 0.02, 0.02, 0.02]) * rng.choice([0.1, 1.0, 10.0])
        xc = x0 + rng.normal(size=4) * np.array([1.0, 0.005, 0.0, 0.005])
        uc = u0 + rng.normal(size=2) * np.array([0.3, 0.05])
        xi, yc = rng.normal(size=2) * np.array([20.0, 0.05]), xc[[0, 1]] + rng.normal(size=2) * 0.01
        h_ft = float(rng.uniform(2000.0, 8000.0))
        u, xi_next, integrate = law._kernel(x, h_ft, xc, uc, xi, yc)
        expected_u, expected_xi = _numpy_path(law, x, h_ft, xc, uc, xi, yc)
        assert _same(u, expected_u)
        assert _same(xi_next if integrate else xi, expected_xi)
        saturated += bool(np.any((u == law.u_min) | (u == law.u_max)))
        frozen += not integrate
    assert saturated > 50 and frozen > 10  # both branches of the conditional integration were compared
