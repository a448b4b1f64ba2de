"""The design read from the on-disk cache equals the built one; a changed, corrupt or foreign
entry is built again (controller.design.design_cache)."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os

import numpy as np
import pytest

from controller.design import aircraft
from controller.design.aircraft import aircraft_design
from controller.design.design_cache import CACHE_DIR_ENV, cache_dir


def assert_same(a, b, where="design"):
    """Every field of two design values equal to the bit, with the same types and shapes."""
    assert type(a) is type(b), where
    if dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            assert_same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        assert np.array_equal(a, b) and a.tobytes() == b.tobytes(), where
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    else:
        assert a == b, where


def assert_same_design(a, b):
    assert_same(a.points, b.points, "points")
    assert_same(a.Fm, b.Fm, "Fm")
    assert_same(a.regions.points, b.regions.points, "regions.points")
    assert a.params == b.params and a.config == b.config
    V, h = 190.0, 4200.0  # the rebuilt regions classify as the built ones
    assert a.regions.classify(V, h) == b.regions.classify(V, h)


@pytest.fixture
def cache(copied, tmp_path, monkeypatch):
    """The aircraft's files copied as ``copy`` (conftest), an empty cache folder, no memo."""
    monkeypatch.setenv(CACHE_DIR_ENV, str(tmp_path / "cache"))
    aircraft._design.cache_clear()
    yield copied
    aircraft._design.cache_clear()


def entries():
    return sorted(cache_dir().glob("design-copy-*.json"))


def read_entry(entry):
    """The entry's header and design (two JSON lines)."""
    first, body = entry.read_text().split("\n", 1)
    return json.loads(first), json.loads(body)


def write_entry(entry, header, data, sign=True):
    """Write an entry; ``sign``: its header's digest made to match the design written."""
    body = json.dumps(data)
    if sign:
        header = {**header, "sha256": hashlib.sha256(body.encode()).hexdigest()}
    entry.write_text(f"{json.dumps(header)}\n{body}")


def load_again():
    """The design as a new process sees it: the in-process memo cleared."""
    aircraft._design.cache_clear()
    return aircraft_design("copy")


def test_the_cache_folder_is_the_environment_variables(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_DIR_ENV, str(tmp_path / "mine"))
    assert cache_dir() == tmp_path / "mine"
    monkeypatch.delenv(CACHE_DIR_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "acfc"


def test_a_second_load_reads_the_entry_and_equals_the_first(cache, design):
    first = aircraft_design("copy")
    (entry,) = entries()
    assert read_entry(entry)[1]["points"]
    second = load_again()
    assert second is not first
    assert_same_design(second, first)
    assert_same_design(second, design)  # the session's design, built or read elsewhere
    assert entries() == [entry]


def test_a_changed_file_is_designed_again_into_a_new_entry(cache):
    first = aircraft_design("copy")
    text = (cache / "design.toml").read_text()
    lines = [line if not line.strip().startswith("zeta_phugoid") else "zeta_phugoid = 0.9" for line in text.splitlines()]
    (cache / "design.toml").write_text("\n".join(lines) + "\n")
    second = load_again()
    assert len(entries()) == 2
    assert second.config.ideal_model.zeta_phugoid == 0.9 and not (second.Fm == first.Fm).all()
    assert_same_design(load_again(), second)


@pytest.mark.parametrize("damage", ["garbage", "truncated", "foreign class", "other key", "wrong grid", "edited",
                                    "named pipe", "device"])
def test_a_corrupt_entry_is_built_again_and_rewritten(cache, damage):
    # an edited number was used (a flight's cost changed silently); a named pipe or /dev/zero hung the read
    first = aircraft_design("copy")
    (entry,) = entries()
    text = entry.read_text()
    header, data = read_entry(entry)
    if damage == "garbage":
        entry.write_bytes(b"\x00\xffnot json")
    elif damage == "truncated":
        entry.write_text(text[: len(text) // 2])
    elif damage == "foreign class":
        data["points"][0]["class"] = "Popen"
        write_entry(entry, header, data)
    elif damage == "other key":
        data["Fm"]["array"][0][0] += 1.0  # a stale entry's numbers are never used
        write_entry(entry, {**header, "key": "0" * 64}, data)
    elif damage == "wrong grid":
        data["grid"]["shape"] = [1, 2]
        data["grid"]["array"] = data["grid"]["array"][:1]
        write_entry(entry, header, data)
    elif damage == "edited":
        data["Fm"]["array"][0][0] += 1.0
        write_entry(entry, header, data, sign=False)
    elif damage == "named pipe":
        entry.unlink()
        os.mkfifo(entry)
    else:
        entry.unlink()
        entry.symlink_to("/dev/zero")
    rebuilt = load_again()
    assert_same_design(rebuilt, first)
    assert entry.read_text() == text  # rewritten whole (the pipe and the link replaced by the file)
    assert_same_design(load_again(), first)


def test_an_unwritable_cache_folder_still_gives_the_design(cache, tmp_path, monkeypatch, design):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv(CACHE_DIR_ENV, str(blocker / "cache"))  # under a file: cannot be made
    assert_same_design(aircraft_design("copy"), design)
