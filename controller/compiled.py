"""The package's compiled functions: numba's ``njit`` with one set of options.

Compiled code is kept to the few loops of the online phase that run many times per 20 Hz
control step (the model and its Jacobian through RK4, the Rprop update of ~8,600 weights),
where numpy's per-call overhead would dominate. Options:

* ``cache=True``: compiled once per installation (in the package's ``__pycache__``), so only
  the first run after installing pays the compilation (some seconds).
* ``error_model="numpy"``: a division by zero gives inf or NaN, as numpy does, instead of
  raising; the flight loop ends a run cleanly on any non-finite state or control
  (``fdm_bridge.flight.loop``).
"""

from __future__ import annotations

from numba import njit

compiled = njit(cache=True, error_model="numpy")
