"""acfc bridge: the plants and everything that connects the controller to a simulator.

The subpackages form a chain, each importing only those before it (tests/test_layering.py):
``plants`` (the JSBSim aircraft and the assumed model as a plant, failures, turbulence, the
cost yardstick's trim) -> ``flight`` (one flight: scenario file, commands, the loop, stop
rules, metrics, logs, figures) -> ``campaigns`` (many flights, locally or on Dask) and
``reports`` (design and plant-vs-model outputs) -> ``cli`` (the ``acfc`` command).
Depends on ``controller``, never the other way round. Units are converted here, once;
inside, everything is ft, s, slug, lbf, rad.
"""
