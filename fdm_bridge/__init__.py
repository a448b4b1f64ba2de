"""acfc bridge: the plants and everything that connects the controller to a simulator.

The subpackages form a chain, each importing only those before it (tests/test_layering.py):
``plants`` (the JSBSim aircraft and the assumed model as a plant, failures, turbulence, the
cost yardstick's trim) -> ``flight`` (one flight: scenario file, commands, the loop, stop
rules, metrics, logs, figures) -> ``campaigns`` (many flights, locally or on Dask) and
``reports`` (design and plant-vs-model outputs) -> ``cli`` (the ``acfc`` command).
Depends on ``controller``, never the other way round. Units are converted here, once;
inside, everything is ft, s, slug, lbf, rad.
"""

import os

#: OpenBLAS (numpy's and scipy's) on one thread unless the environment says otherwise, set
#: before either is loaded (by the ``acfc`` command, which imports this package first; a
#: campaign's workers inherit it). The matrices here are small (the model's 4 x 4 and 6 x 6,
#: triangulations of some 40 points): OpenBLAS's worker threads give nothing there, and on a
#: busy machine each LAPACK call waits for them (up to ~5 ms a call on two shared cores; a
#: gain schedule's triangle transforms took ~0.4 s). Flights are the same to the bit
#: (``tools/behaviour_check.py``: every shipped scenario, law and plant). A process that
#: loaded numpy before importing the bridge keeps its thread count.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
