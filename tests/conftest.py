"""Shared fixtures: the shipped aircraft's parameters and its design (built once).

The on-disk design cache (``controller.design.design_cache``) of the session is a folder under
pytest's temporary root (``ACFC_CACHE_DIR``, inherited by the CLI run in subprocesses).

And a guard: a test that creates a JSBSim ``FGFDMExec`` (in its set-up, its body or a fixture
it is the first to use) without ``@pytest.mark.jsbsim`` fails, so that ``pytest -m "not
jsbsim"`` never flies JSBSim. JSBSim flown in a subprocess (the CLI) is not seen by it.

OpenBLAS runs on one thread, as under the ``acfc`` command (``fdm_bridge/__init__.py``): set
here, before numpy is loaded, and inherited by the xdist workers and the CLI's subprocesses
(two workers, each with OpenBLAS threads of its own, wait on each other's on two cores).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import shutil

import jsbsim
import pytest

from controller.assumed.params import aircraft_dir, load_params
from controller.design import aircraft
from controller.design.aircraft import DESIGN_FILES, aircraft_design
from controller.design.config import load_design_config
from controller.design.design_cache import CACHE_DIR_ENV

_FGFDMExec = jsbsim.FGFDMExec
_running: list[pytest.Item] = []


def _guarded_fdm_exec(*args, **kwargs):
    if _running and _running[-1].get_closest_marker("jsbsim") is None:
        pytest.fail(f"{_running[-1].nodeid} flies JSBSim (creates an FGFDMExec) but is not marked "
                    "@pytest.mark.jsbsim", pytrace=False)
    return _FGFDMExec(*args, **kwargs)


def pytest_configure(config):
    jsbsim.FGFDMExec = _guarded_fdm_exec


def pytest_unconfigure(config):
    jsbsim.FGFDMExec = _FGFDMExec


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    _running.append(item)
    try:
        yield
    finally:
        _running.pop()


@pytest.fixture(scope="session", autouse=True)
def design_cache_dir(tmp_path_factory):
    """The session's design cache folder (never the user's)."""
    with pytest.MonkeyPatch.context() as patch:
        folder = tmp_path_factory.mktemp("acfc-cache")
        patch.setenv(CACHE_DIR_ENV, str(folder))
        yield folder


@pytest.fixture
def copied(tmp_path, monkeypatch):
    """A copy of the shipped aircraft's design files, found under the name ``copy``."""
    folder = tmp_path / "copy"
    folder.mkdir()
    for name in DESIGN_FILES:
        shutil.copy(aircraft_dir() / name, folder / name)
    monkeypatch.setattr(aircraft, "aircraft_dir", lambda name: folder)
    return folder


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def design_config():
    return load_design_config()


@pytest.fixture(scope="session")
def design():
    return aircraft_design()


@pytest.fixture
def my_bonanza(tmp_path, monkeypatch):
    """A copy of the Bonanza's folder (an ``acfc`` definition, ``my-bonanza.xml``) on
    ``$ACFC_AIRCRAFT_PATH``, to be broken."""
    folder = tmp_path / "aircraft" / "my-bonanza"
    shutil.copytree(aircraft_dir("bonanza"), folder)
    (folder / "bonanza.xml").rename(folder / "my-bonanza.xml")
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    return folder
