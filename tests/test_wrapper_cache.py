"""A stock aircraft's wrapper (``stock_wrapper.wrapped_definition``) whatever its cache folder
holds: found whole, rebuilt where a cleaner or a full disk damaged it, and written to a
folder of the process's own where the cache folder cannot hold it (each was exit 1, "internal
error", with an empty output folder left, found by fuzzing the cache folder)."""

from __future__ import annotations

import pytest

from controller.design.design_cache import CACHE_DIR_ENV
from fdm_bridge.plants import stock_wrapper
from fdm_bridge.plants.plant_config import load_plant_config


@pytest.fixture
def built(tmp_path, monkeypatch):
    """The c182's wrapper built in an empty cache folder, and its definition's bytes."""
    monkeypatch.setenv(CACHE_DIR_ENV, str(tmp_path / "cache"))
    paths = stock_wrapper.wrapped_definition(load_plant_config("c182"))
    assert paths.xml.is_relative_to(tmp_path / "cache")
    return paths, paths.xml.read_bytes()


@pytest.mark.parametrize("damage", ["definition removed", "definition cut short", "definition a folder"])
def test_a_damaged_wrapper_is_built_again(built, damage):
    paths, whole = built
    paths.xml.unlink()
    if damage == "definition cut short":
        paths.xml.write_bytes(whole[: len(whole) // 3])
    elif damage == "definition a folder":
        paths.xml.mkdir()
    again = stock_wrapper.wrapped_definition(load_plant_config("c182"))
    assert again == paths and paths.xml.read_bytes() == whole


@pytest.mark.parametrize("cache", ["a file", "below a file"])
def test_a_cache_folder_that_cannot_hold_the_wrapper_gives_one_of_the_process(built, tmp_path, monkeypatch, cache):
    _, whole = built
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    monkeypatch.setenv(CACHE_DIR_ENV, str(blocker if cache == "a file" else blocker / "cache"))
    paths = stock_wrapper.wrapped_definition(load_plant_config("c182"))
    assert not paths.xml.is_relative_to(tmp_path) and paths.xml.read_bytes() == whole
