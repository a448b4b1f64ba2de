"""The design phase (thesis ch. 4, eqs 79-107): PI-LQR by implicit model following at every
operating point of the envelope.

The designer's choices (``config``, read from ``design.toml``), the ideal model, weights,
integral augmentation and Riccati solutions at the 37 design points (``phase``), the closed
linear loop used to check them (``linear_loop``) and the interpolation of the design matrices
over the scheduling variables (``schedule``), and the design of a shipped aircraft from its
files, made once (``aircraft``). Built on ``controller.assumed``.
"""
