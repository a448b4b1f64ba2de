"""JSBSim's trims kept on disk between processes, keyed by everything a trim depends on.

A JSBSim trim (``fdm_bridge.plants.jsbsim_trim``) loads a fresh FDM and runs a deterministic
search, so its result is a function of the aircraft's files (its ``aircraft/<name>/`` folder
and the definition JSBSim loads), the code that trims and writes the failures (the
``fdm_bridge.plants`` package), the JSBSim version, the failure settings written into the FDM,
the stall angle in force and the condition (V, gamma, h): :func:`plant_fingerprint` digests
all but the condition. The cost's yardstick (``fdm_bridge.plants.reference``) trims JSBSim
hundreds of times a run (a stock c182 benchmark run ~800 trims at ~0.1 s each, 95-99 % of its
time), and the same trims recur in every law's flight of the run, in every worker of a
campaign that flies them and in every re-run: the store lets them be computed once.

The store is one SQLite database, ``jsbsim-trims.sqlite3`` in the acfc cache folder
(``controller.design.design_cache.cache_dir``), a row per plant fingerprint and condition
holding ``[x0, u0]`` as float64 bytes (a stored trim equals the computed one to the bit; a
read runs no code) or NULL where the plant has no trim (``PlantTrimError``). SQLite's locking
serialises the writers of concurrent processes (each holds its lock for a row's write); an
opening, a read or a write that would wait more than ``BUSY_TIMEOUT_S`` (another program holding
the database), a folder that cannot be written or a database that cannot be read switches the
store off for the process: it is a cache, so trims are then computed as without it (a store
held locked used to cost each of a run's trims the 10 s wait, found by fuzzing the cache folder). Remove the file to empty it; keep the cache folder on a local disk (SQLite's
locks are unreliable on network file systems).
"""

from __future__ import annotations

import functools
import hashlib
import os
import sqlite3
import time
from pathlib import Path

import jsbsim
import numpy as np

from controller.assumed.vectors import N_CONTROL, N_STATE
from controller.design.design_cache import cache_dir

STORE_FILE = "jsbsim-trims.sqlite3"
BUSY_TIMEOUT_S = 10.0
_RETRY_S = 0.01
_SCHEMA = ("CREATE TABLE IF NOT EXISTS trims (plant TEXT NOT NULL, V_fps REAL NOT NULL, gamma_rad REAL NOT NULL, "
           "h_ft REAL NOT NULL, value BLOB, PRIMARY KEY (plant, V_fps, gamma_rad, h_ft)) WITHOUT ROWID")
_VALUE = np.dtype("<f8")

#: ``(x0, u0)`` of a trim, or None where the plant has none.
Equilibrium = tuple[np.ndarray, np.ndarray] | None


@functools.cache
def _files_digest(folders: tuple[Path, ...]) -> str:
    """SHA-256 of the JSBSim version, the trimming code and the XML and TOML files of
    ``folders`` (each file's name and bytes; computed once a process)."""
    digest = hashlib.sha256(f"jsbsim {jsbsim.__version__}".encode())
    code = sorted(Path(__file__).parent.glob("*.py"))
    data = (p for folder in dict.fromkeys(f.resolve() for f in folders) for p in sorted(folder.rglob("*"))
            if p.suffix in {".xml", ".toml"})
    for path in (*code, *data):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def plant_fingerprint(acfc_folder: Path, definition_folder: Path, faults: dict[str, float],
                      alpha_stall_rad: float) -> str:
    """SHA-256 of what a JSBSim plant's trims depend on, but the condition (module docstring).

    Parameters
    ----------
    acfc_folder : Path
        The aircraft's ``aircraft/<name>/`` folder (``plant.toml``, and for an acfc aircraft its
        JSBSim files).
    definition_folder : Path
        The folder of the definition JSBSim loads (the same folder, or a stock aircraft's
        generated wrapper; the stock engines are the JSBSim version's).
    faults : dict
        Property -> value written into every freshly loaded FDM (the failures).
    alpha_stall_rad : float
        The stall angle in force (a trim past it is refused).
    """
    settings = ";".join(f"{name}={value!r}" for name, value in sorted(faults.items()))
    text = f"{_files_digest((acfc_folder, definition_folder))} {settings} alpha_stall_rad={alpha_stall_rad!r}"
    return hashlib.sha256(text.encode()).hexdigest()


def _busy(error: sqlite3.OperationalError) -> bool:
    """Whether ``error`` is another connection's lock (SQLITE_BUSY or SQLITE_LOCKED, any variant)."""
    return getattr(error, "sqlite_errorcode", 0) & 0xFF in (sqlite3.SQLITE_BUSY, sqlite3.SQLITE_LOCKED)


def _prepare(db: sqlite3.Connection) -> None:
    """Switch ``db`` to write-ahead logging (readers never wait for a writer) and make the table.

    Changing the journal mode while another process opens the same new file fails at once
    with SQLITE_BUSY, without SQLite's busy handler, so it is retried here until
    ``BUSY_TIMEOUT_S``; then the error is raised.
    """
    deadline = time.monotonic() + BUSY_TIMEOUT_S
    while True:
        try:
            db.execute("PRAGMA journal_mode=WAL")
            db.execute(_SCHEMA)
            return
        except sqlite3.OperationalError as error:
            if not _busy(error) or time.monotonic() > deadline:
                raise
            time.sleep(_RETRY_S)


class TrimStore:
    """The trims of every plant fingerprint, on disk (module docstring).

    Parameters
    ----------
    path : Path or None
        The database file (made on first use); None: a store that keeps nothing.
    """

    def __init__(self, path: Path | None):
        self.path = path
        self._db: sqlite3.Connection | None = None
        self._pid: int | None = None
        self._off = path is None

    def _connection(self) -> sqlite3.Connection | None:
        if self._off:
            return None
        if self._db is None or self._pid != os.getpid():  # a forked worker opens its own
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                db = sqlite3.connect(self.path, timeout=BUSY_TIMEOUT_S, isolation_level=None)
                _prepare(db)
            except (OSError, sqlite3.Error):  # busy beyond the timeout too
                self._off = True
                return None
            self._db, self._pid = db, os.getpid()
        return self._db

    def get(self, plant: str, V_fps: float, gamma_rad: float, h_ft: float) -> tuple[bool, Equilibrium]:
        """``(found, equilibrium)``: whether the store has the trim, and the trim (None: no trim)."""
        db = self._connection()
        if db is None:
            return False, None
        try:
            row = db.execute("SELECT value FROM trims WHERE plant = ? AND V_fps = ? AND gamma_rad = ? AND h_ft = ?",
                             (plant, V_fps, gamma_rad, h_ft)).fetchone()
        except sqlite3.Error:  # busy beyond the timeout too
            self._off = True
            return False, None
        if row is None:
            return False, None
        if row[0] is None:
            return True, None
        if not isinstance(row[0], bytes) or len(row[0]) != (N_STATE + N_CONTROL) * _VALUE.itemsize:
            return False, None  # another layout of the state, or a value not written here: computed again
        value = np.frombuffer(row[0], dtype=_VALUE)
        if not np.isfinite(value).all():  # damaged: no trim JSBSim returns holds a NaN
            return False, None
        return True, (value[:N_STATE].astype(float), value[N_STATE:].astype(float))

    def put(self, plant: str, V_fps: float, gamma_rad: float, h_ft: float, equilibrium: Equilibrium) -> None:
        """Keep a computed trim (a busy database skips it)."""
        db = self._connection()
        if db is None:
            return
        blob = None if equilibrium is None else np.concatenate(equilibrium).astype(_VALUE).tobytes()
        try:
            # a trim is a deterministic function of the key, so replacing a row only mends a damaged one
            db.execute("INSERT OR REPLACE INTO trims VALUES (?, ?, ?, ?, ?)", (plant, V_fps, gamma_rad, h_ft, blob))
        except sqlite3.Error:  # busy beyond the timeout too: the trim is not kept
            self._off = True


@functools.cache
def _store_at(path: Path) -> TrimStore:
    return TrimStore(path)


def default_store() -> TrimStore:
    """The process's store in the cache folder (``$ACFC_CACHE_DIR`` read at each call)."""
    return _store_at(cache_dir() / STORE_FILE)
