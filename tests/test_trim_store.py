"""The JSBSim trim store (fdm_bridge.plants.trim_store): a stored trim is the computed one to
the bit, it is found again by another plant of the same aircraft and failures (another
process, another run) and by no other, and a store that cannot be used is no error."""

from __future__ import annotations

import math
import multiprocessing
import sqlite3

import numpy as np
import pytest

from controller.assumed.vectors import N_CONTROL, N_STATE
from fdm_bridge.plants import trim_store
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.reference import plant_equilibrium
from fdm_bridge.plants.trim_store import TrimStore, plant_fingerprint

CONDITION = (180.0, math.radians(1.0), 5000.0)  # V ft/s, gamma rad, h ft


def _counted(plant):
    """``plant`` with its trims counted in ``plant.trims``."""
    trim, plant.trims = plant.trim, 0

    def counting(*args):
        plant.trims += 1
        return trim(*args)

    plant.trim = counting
    return plant


def _failed(aircraft="bonanza", thrust=0.7):
    plant = _counted(JSBSimPlant(aircraft))
    plant.apply_fault("thrust", thrust)
    return plant


def _same(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.jsbsim
@pytest.mark.parametrize("aircraft", ["bonanza", "c182"])
def test_a_stored_trim_is_found_by_another_plant_of_the_same_identity_and_equals_a_fresh_trim(tmp_path, aircraft):
    first = _failed(aircraft)
    computed = plant_equilibrium(first, *CONDITION, store=TrimStore(tmp_path / "trims.sqlite3"))
    assert first.trims == 1 and computed is not None

    again = _failed(aircraft)  # another process's plant: a new store object on the same file
    stored = plant_equilibrium(again, *CONDITION, store=TrimStore(tmp_path / "trims.sqlite3"))
    assert again.trims == 0 and _same(stored, computed)

    fresh = _failed(aircraft)  # the premise: a trim depends on the identity and the condition only
    plant_equilibrium(fresh, 200.0, 0.0, 3000.0, store=TrimStore(None))  # another trim first
    assert _same(plant_equilibrium(fresh, *CONDITION, store=TrimStore(None)), computed)


@pytest.mark.jsbsim
def test_no_trim_is_kept_too_and_other_failures_or_aircraft_trim_anew(tmp_path):
    store = TrimStore(tmp_path / "trims.sqlite3")
    beyond = (600.0, 0.0, 5000.0)  # far beyond the power available
    assert plant_equilibrium(_failed(), *beyond, store=store) is None
    plant = _failed()
    assert plant_equilibrium(plant, *beyond, store=store) is None and plant.trims == 0

    plant_equilibrium(_failed(), *CONDITION, store=store)
    for other in (_failed(thrust=0.6), _failed("c182"), _counted(JSBSimPlant())):
        assert plant_equilibrium(other, *CONDITION, store=store) is not None
        assert other.trims == 1
    fingerprints = {p.trim_fingerprint() for p in (_failed(), _failed(thrust=0.6), _failed("c182"), JSBSimPlant())}
    assert len(fingerprints) == 4


def test_the_fingerprint_covers_the_settings_the_stall_angle_and_the_aircraft_files(tmp_path):
    folder = tmp_path / "plane"
    folder.mkdir()
    (folder / "plane.xml").write_text("<fdm_config/>")
    base = plant_fingerprint(folder, folder, {"fcs/thrust-scale": 0.7}, 0.25)
    assert plant_fingerprint(folder, folder, {"fcs/thrust-scale": 0.7}, 0.25) == base
    assert plant_fingerprint(folder, folder, {"fcs/thrust-scale": 0.6}, 0.25) != base
    assert plant_fingerprint(folder, folder, {}, 0.25) != base
    assert plant_fingerprint(folder, folder, {"fcs/thrust-scale": 0.7}, 0.2) != base
    other = tmp_path / "other"
    other.mkdir()
    (other / "plane.xml").write_text("<fdm_config name='other'/>")
    assert plant_fingerprint(other, other, {"fcs/thrust-scale": 0.7}, 0.25) != base


def _equilibrium(k: int):
    return np.full(N_STATE, float(k)), np.full(N_CONTROL, -float(k))


def _write_many(paths, first: int, count: int, start) -> None:
    for path in paths:  # each a new database, opened by every writer at once
        start.wait()
        store = TrimStore(path)
        for k in range(first, first + count):
            store.put("plant", 100.0 + k, 0.0, 1000.0, _equilibrium(k))


def test_concurrent_writers_keep_every_trim(tmp_path):
    paths = [tmp_path / f"trims-{n}.sqlite3" for n in range(5)]
    context = multiprocessing.get_context("spawn")
    start = context.Barrier(4)
    writers = [context.Process(target=_write_many, args=(paths, 50 * i, 50, start)) for i in range(4)]
    for w in writers:
        w.start()
    for w in writers:
        w.join(timeout=120)
        assert w.exitcode == 0
    for path in paths:
        store = TrimStore(path)
        for k in range(200):
            found, value = store.get("plant", 100.0 + k, 0.0, 1000.0)
            assert found and _same(value, _equilibrium(k)), (path.name, k)
        assert store.get("plant", 99.0, 0.0, 1000.0) == (False, None)


@pytest.mark.parametrize("held", ["at opening", "after opening"])
def test_a_store_held_locked_beyond_the_timeout_is_switched_off_for_the_process(tmp_path, monkeypatch, held):
    # each trim used to wait the timeout again: 10 s a trim for as long as another program held the lock
    monkeypatch.setattr(trim_store, "BUSY_TIMEOUT_S", 0.2)
    path = tmp_path / "trims.sqlite3"
    store = TrimStore(path)
    if held == "after opening":
        store.put("plant", 99.0, 0.0, 1000.0, _equilibrium(0))
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("BEGIN EXCLUSIVE")  # another program in the middle of a long write
    store.put("plant", 100.0, 0.0, 1000.0, _equilibrium(1))
    assert store.get("plant", 100.0, 0.0, 1000.0) == (False, None)
    assert store._connection() is None  # off: no later call waits
    holder.execute("ROLLBACK")
    holder.close()
    store.put("plant", 101.0, 0.0, 1000.0, _equilibrium(2))
    assert TrimStore(path).get("plant", 101.0, 0.0, 1000.0) == (False, None)  # kept nothing more
    fresh = TrimStore(path)  # the next process uses it again
    fresh.put("plant", 100.0, 0.0, 1000.0, _equilibrium(1))
    found, value = TrimStore(path).get("plant", 100.0, 0.0, 1000.0)
    assert found and _same(value, _equilibrium(1))


@pytest.mark.parametrize("make", ["unwritable", "corrupt"])
def test_a_store_that_cannot_be_used_keeps_nothing_and_is_no_error(tmp_path, make):
    if make == "unwritable":
        (tmp_path / "file").write_text("a file where the cache folder should be")
        path = tmp_path / "file" / "trims.sqlite3"
    else:
        path = tmp_path / "trims.sqlite3"
        path.write_bytes(b"not a database" * 100)
    store = TrimStore(path)
    store.put("plant", 100.0, 0.0, 1000.0, _equilibrium(1))
    assert store.get("plant", 100.0, 0.0, 1000.0) == (False, None)


@pytest.mark.parametrize("damage", ["text", "integer", "nan", "short"])
def test_a_damaged_row_is_a_miss_and_is_mended_by_the_next_trim(tmp_path, damage):
    # a text or integer value was exit 1 (TypeError in np.frombuffer); a NaN row ended the flight at t = 0
    path = tmp_path / "trims.sqlite3"
    store = TrimStore(path)
    store.put("plant", 100.0, 0.0, 1000.0, _equilibrium(1))
    bad = {"text": "abc", "integer": 42, "nan": np.full(N_STATE + N_CONTROL, np.nan).tobytes(),
           "short": b"\x00" * 8}[damage]
    with sqlite3.connect(path) as db:
        db.execute("UPDATE trims SET value = ?", (bad,))
    assert TrimStore(path).get("plant", 100.0, 0.0, 1000.0) == (False, None)
    TrimStore(path).put("plant", 100.0, 0.0, 1000.0, _equilibrium(1))
    found, value = TrimStore(path).get("plant", 100.0, 0.0, 1000.0)
    assert found and _same(value, _equilibrium(1))
