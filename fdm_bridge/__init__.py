"""acfc bridge: the plants (JSBSim Bonanza, assumed model), failures, and everything that
connects the controller to a simulator.

Depends on ``controller``, never the other way round. Units are converted here, once;
inside, everything is ft, s, slug, lbf, rad.
"""
