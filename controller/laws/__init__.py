"""The control laws that fly (thesis ch. 4-6): what the loop calls every 20 Hz step.

The set point (trim of the assumed model at the command, ``setpoint``), the pilot's command
rate limits (``shaping``), the PI laws (``pi``), the adaptive laws (``adaptive``), the oracle (``oracle``),
the TECS baseline (``tecs``) and the laws by name (``registry``). Built on every other
part of ``controller``.
"""
