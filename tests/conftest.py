"""Shared fixtures: the shipped aircraft's parameters and its design (built once)."""

from __future__ import annotations

import pytest

from controller.assumed.params import load_params
from controller.design.aircraft import aircraft_design
from controller.design.config import load_design_config


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def design_config():
    return load_design_config()


@pytest.fixture(scope="session")
def design():
    return aircraft_design()
