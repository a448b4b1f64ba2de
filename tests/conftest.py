"""Shared fixtures: the shipped aircraft's parameters and its design (built once)."""

from __future__ import annotations

import pytest

from controller.assumed.params import load_params
from controller.design.config import load_design_config
from controller.design.phase import run_design


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def design_config():
    return load_design_config()


@pytest.fixture(scope="session")
def design(params, design_config):
    return run_design(params, design_config)
