"""The control laws that fly (thesis ch. 4-6): what the loop calls every 20 Hz step.

The set point (trim of the assumed model at the command, ``setpoint``), the pilot's command
rate limits (``shaping``), the PI laws, the adaptive laws and the oracle (``registry``), and
the TECS baseline (``tecs``). Built on every other part of ``controller``.
"""
