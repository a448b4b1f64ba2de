"""acfc controller: the assumed model, its linear design phase, the networks, the online phase
and the control laws (thesis chapters 2-5).

The subpackages form a chain, each importing only those before it (tests/test_layering.py):
``assumed`` (the 3-DOF model) -> ``design`` (operating points, PI-LQR) -> ``networks`` (the
PINN) -> ``online`` (DHP, identification) -> ``laws`` (what flies). ``errors``,
``compiled`` (numba options) and ``toml_input`` (reading an input file) serve all of them.
Built on numpy, scipy, pydantic (parameter files) and numba (the online phase's inner
loops); it reads the aircraft data of the ``aircraft`` package and never imports
``fdm_bridge`` or ``jsbsim``, so a law can be reused on another simulator or on a flight
computer.
"""
