"""The design of an aircraft is made once per content of its files, and again when they change."""

from __future__ import annotations

import pytest

from controller.design.aircraft import aircraft_design
from controller.errors import ParameterError


def test_the_shipped_design_is_made_once():
    assert aircraft_design() is aircraft_design()


def test_an_edited_file_is_designed_again(copied, design):
    first = aircraft_design("copy")
    assert first is aircraft_design("copy")
    assert first.config == design.config and first.params == design.params
    text = (copied / "design.toml").read_text()
    assert "zeta_phugoid" in text
    lines = [line if not line.strip().startswith("zeta_phugoid") else "zeta_phugoid = 0.9" for line in text.splitlines()]
    (copied / "design.toml").write_text("\n".join(lines) + "\n")
    second = aircraft_design("copy")
    assert second is not first and second.config.ideal_model.zeta_phugoid == 0.9
    assert not (second.Fm == first.Fm).all()  # another ideal model


def test_a_bad_file_names_itself(copied):
    (copied / "design.toml").write_text("[grid]\n")
    with pytest.raises(ParameterError, match="design.toml"):
        aircraft_design("copy")
