"""The assumed model (thesis ch. 2, eqs 143-149): the 3-DOF longitudinal stability-derivative
model the controller is designed on and predicts with.

Its parameters (``params``, read from an aircraft's ``assumed_model.toml``), the ISA
(``atmosphere``), the equations of motion with their analytic Jacobian (``model``), the
engine power and propeller thrust (``propulsion``), trim (``trim``), linearisation
(``linearize``), the flight envelope and design grid (``envelope``, eqs 72-75), the
longitudinal modes and MIL-F-8785C check (``modes``), the state/control vector layout and
typical amplitudes (``vectors``) and the RK4 step (``integrate``). Imports nothing of acfc
but ``controller.errors`` and ``controller.compiled``.
"""
