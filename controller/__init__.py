"""acfc controller: the assumed Bonanza model, its linear design phase and the control laws.

Pure numpy/scipy. This package never imports ``fdm_bridge`` or ``jsbsim``, so the control
law can be reused on another simulator or on a flight computer.
"""
