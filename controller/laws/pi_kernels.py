"""The PI laws' control from the set point on, each one compiled call (issue 13).

``controller.laws.pi.PILaw`` computes ``u~ = f(x~, xi, a)``, saturates ``uc + u~`` and
integrates unless that would push a saturated control further into its limit, in a few numpy
statements and compiled calls. For the fixed-gain PI-LQR (``f = -CB x~ - CI xi``) and the
PINN (``f`` the initialised action network) the whole of it is one call here:
:func:`fixed_gain_control` and :func:`network_control`, each returning ``(u, xi_next,
integrate)``. They are those statements to the bit (numba's elementwise operations are
numpy's, its matrix-vector products call the BLAS routine numpy's ``@`` calls, the network is
``controller.networks.sigmoid.evaluate`` itself; ``tests/test_loop_fast_paths.py``).
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import IV
from controller.compiled import compiled
from controller.networks.sigmoid import evaluate


@compiled
def saturated(uc, u_tilde, u_min, u_max, xi, dt, x, outputs, yc):
    """``(u, xi_next, beyond)``: ``u_raw = uc + u~`` saturated (``np.minimum(np.maximum(u_raw,
    u_min), u_max)``, np.clip's values), the next integrals ``xi + dt (x[outputs] - yc)`` and
    whether a control is beyond a limit (``u_raw`` is not returned: each array a compiled
    call returns costs more than ``uc + u~`` where it is needed)."""
    u_raw = uc + u_tilde
    xi_next = xi + dt * (x[outputs] - yc)
    beyond = np.any(u_raw > u_max) or np.any(u_raw < u_min)
    return np.minimum(np.maximum(u_raw, u_min), u_max), xi_next, beyond


@compiled
def winds_up(u_raw, u_min, u_max, push) -> bool:
    """Whether the integrals' change ``push`` of the action drives a saturated control further
    into its limit (conditional integration)."""
    return np.any(((u_raw > u_max) & (push > 0)) | ((u_raw < u_min) & (push < 0)))


@compiled
def feedback(minus_CB, CI, x_tilde, xi):
    """The fixed-gain action ``-CB x~ - CI xi`` as ``minus_CB @ x~ - CI @ xi``."""
    return np.dot(minus_CB, x_tilde) - np.dot(CI, xi)


@compiled
def fixed_gain_control(minus_CB, CI, u_min, u_max, dt, outputs, x, h_ft, xc, uc, xi, yc):
    """``(u, xi_next, integrate)`` of the fixed-gain PI law at ``x`` (``h_ft`` unused: the
    gains are not scheduled) for the set point ``(xc, uc)`` and the command ``yc``."""
    x_tilde = x - xc
    u_tilde = feedback(minus_CB, CI, x_tilde, xi)
    u, xi_next, beyond = saturated(uc, u_tilde, u_min, u_max, xi, dt, x, outputs, yc)
    if beyond:
        push = feedback(minus_CB, CI, x_tilde, xi_next) - u_tilde
        return u, xi_next, not winds_up(uc + u_tilde, u_min, u_max, push)
    return u, xi_next, True


@compiled
def network_control(Wp, Wa, d, V, p_scale, offset, scale, u_min, u_max, dt, outputs, x, h_ft, xc, uc, xi, yc):
    """:func:`fixed_gain_control` with the action network ``(Wp, ..., scale)``
    (``MirroredNetwork.arrays``) on ``[x~, xi]``, scheduled on ``a = [V, h_ft]``."""
    x_tilde = x - xc
    a = np.empty(2)
    a[0], a[1] = x[IV], h_ft
    u_tilde = evaluate(Wp, Wa, d, V, p_scale, offset, scale, np.concatenate((x_tilde, xi)), a)
    u, xi_next, beyond = saturated(uc, u_tilde, u_min, u_max, xi, dt, x, outputs, yc)
    if beyond:
        push = evaluate(Wp, Wa, d, V, p_scale, offset, scale, np.concatenate((x_tilde, xi_next)), a) - u_tilde
        return u, xi_next, not winds_up(uc + u_tilde, u_min, u_max, push)
    return u, xi_next, True
