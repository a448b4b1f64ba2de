"""The bridge runs OpenBLAS on one thread unless the environment names a count (``fdm_bridge``)."""

import os
import subprocess
import sys

_SHOW = "import fdm_bridge, os, numpy; print(os.environ['OPENBLAS_NUM_THREADS'])"


def _count(environ: dict[str, str]) -> str:
    done = subprocess.run([sys.executable, "-c", _SHOW], env=environ, capture_output=True, text=True, check=True)
    return done.stdout.strip()


def test_one_thread_by_default():
    environ = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    assert _count(environ) == "1"


def test_the_users_count_is_kept():
    assert _count({**os.environ, "OPENBLAS_NUM_THREADS": "2"}) == "2"
