"""The design phase's result kept on disk between runs, keyed by what it is computed from.

An entry is one JSON file in the user's cache folder (:func:`cache_dir`) named by its key: a
SHA-256 of the aircraft's design files, of the source of the modules that compute a design
(``controller.assumed``, ``controller.design``, ``controller.compiled``) and of the numpy and
scipy versions. JSON, not pickle: loading an entry runs no code, and Python's float repr
round-trips every float64 exactly, so a loaded design equals the built one to the bit.

The points, the ideal model and the schedule's grid are stored; the model parameters and
the design configuration are the loaded files themselves and the regions are rebuilt from
the grid (``controller.assumed.envelope.Regions``). An entry is written atomically (a
temporary file renamed), with the SHA-256 of its design; one that is missing, unreadable, no
regular file, corrupt, edited or of another key is rebuilt by the caller and written again; a folder that cannot be written is no error (the
design is then built at every start).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import stat
import tempfile
from pathlib import Path

import numpy as np
import scipy

import controller
from controller.assumed.envelope import Regions
from controller.assumed.linearize import LinearModel
from controller.assumed.modes import Mode
from controller.assumed.params import ModelParams
from controller.assumed.trim import OperatingPoint
from controller.design.config import DesignConfig
from controller.design.phase import Design, PointDesign

#: Environment variable naming the cache folder (default ``$XDG_CACHE_HOME/acfc``, else
#: ``~/.cache/acfc``).
CACHE_DIR_ENV = "ACFC_CACHE_DIR"
#: Packages whose source a design depends on (their ``.py`` files enter the key).
_DESIGN_CODE = ("assumed", "design")
#: The dataclasses an entry may hold, by name (nothing else is ever constructed from a file).
_CLASSES = {cls.__name__: cls for cls in (PointDesign, LinearModel, OperatingPoint, Mode)}
_FORMAT = 2  # 1: one JSON object without its digest
#: An entry is ~0.2 MB for the shipped aircraft's 36 design points (a design grid holds at most 2,550).
_MAX_ENTRY_BYTES = 64_000_000


class CacheEntryError(ValueError):
    """A cache entry that cannot be decoded (corrupt, of another format or of another key)."""


def cache_dir() -> Path:
    """The folder of the cache: ``$ACFC_CACHE_DIR``, else ``$XDG_CACHE_HOME/acfc``, else
    ``~/.cache/acfc``."""
    if os.environ.get(CACHE_DIR_ENV):
        return Path(os.environ[CACHE_DIR_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "acfc"


def code_digest() -> str:
    """SHA-256 of the design modules' source and of the numpy and scipy versions."""
    root = Path(controller.__file__).parent
    digest = hashlib.sha256(f"numpy {np.__version__} scipy {scipy.__version__}".encode())
    files = [root / "compiled.py", *(p for pkg in _DESIGN_CODE for p in sorted((root / pkg).glob("*.py")))]
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def entry_path(aircraft: str, files_digest: str) -> tuple[Path, str]:
    """The file of the entry of ``aircraft`` with design files of content ``files_digest``,
    and its key."""
    key = hashlib.sha256(f"{files_digest} {code_digest()}".encode()).hexdigest()
    return cache_dir() / f"design-{aircraft}-{key[:32]}.json", key


def _encode(value):
    """JSON tree of a design value: dataclasses of :data:`_CLASSES`, arrays, scalars, tuples."""
    if dataclasses.is_dataclass(value) and type(value).__name__ in _CLASSES:
        return {"class": type(value).__name__,
                "fields": {f.name: _encode(getattr(value, f.name)) for f in dataclasses.fields(value)}}
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "fi":
            raise TypeError(f"a design array of dtype {value.dtype} is not cached")
        return {"array": value.tolist(), "dtype": value.dtype.str, "shape": list(value.shape)}
    if isinstance(value, tuple):
        return {"tuple": [_encode(v) for v in value]}
    if value is None or type(value) in (bool, int, float, str):
        return {"value": value}
    raise TypeError(f"a design value of type {type(value).__name__} is not cached")


def _decode(tree):
    """Inverse of :func:`_encode`; raises CacheEntryError on anything it did not write."""
    if not isinstance(tree, dict):
        raise CacheEntryError("not a cache node")
    if "class" in tree:
        cls = _CLASSES.get(tree["class"])
        if cls is None:
            raise CacheEntryError(f"unknown class {tree['class']!r}")
        return cls(**{name: _decode(v) for name, v in tree["fields"].items()})
    if "array" in tree:
        return np.array(tree["array"], dtype=np.dtype(tree["dtype"])).reshape(tree["shape"])
    if "tuple" in tree:
        return tuple(_decode(v) for v in tree["tuple"])
    if "value" in tree:
        return tree["value"]
    raise CacheEntryError("unknown cache node")


def save_design(path: Path, key: str, design: Design) -> None:
    """Write ``design`` as the entry ``path`` of ``key`` atomically; an unwritable folder is
    skipped silently. The entry is two lines: a header (format, key, SHA-256 of the second
    line) and the design."""
    body = json.dumps({"Fm": _encode(design.Fm), "grid": _encode(design.regions.points),
                       "points": [_encode(p) for p in design.points]})
    header = json.dumps({"format": _FORMAT, "key": key, "sha256": hashlib.sha256(body.encode()).hexdigest()})
    text = f"{header}\n{body}"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as handle:
                handle.write(text)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    except OSError:
        return


def _entry_text(path: Path) -> str | None:
    """The entry's text, or None when it is no regular file (a named pipe would block the read,
    a device such as /dev/zero never end it) or is larger than :data:`_MAX_ENTRY_BYTES`."""
    status = path.stat()
    if not stat.S_ISREG(status.st_mode) or status.st_size > _MAX_ENTRY_BYTES:
        return None
    return path.read_text()


def load_design(path: Path, key: str, params: ModelParams, config: DesignConfig) -> Design | None:
    """The design of the entry ``path`` of ``key`` for ``params`` and ``config``, or None when
    the entry is missing, unreadable, no regular file, corrupt or edited (its design no longer
    the SHA-256 its header holds), or of another key or format."""
    try:
        text = _entry_text(path)
        if text is None:
            return None
        first, _, body = text.partition("\n")
        header = json.loads(first)
        if (header.get("format") != _FORMAT or header.get("key") != key
                or header.get("sha256") != hashlib.sha256(body.encode()).hexdigest()):
            return None
        data = json.loads(body)
        points = [_decode(p) for p in data["points"]]
        grid = _decode(data["grid"])
        if not points or not all(isinstance(p, PointDesign) for p in points) or grid.shape != (len(points), 2):
            return None
        return Design(points=points, Fm=_decode(data["Fm"]), regions=Regions(grid), config=config, params=params)
    except (OSError, ValueError, TypeError, KeyError, AttributeError, RuntimeError):  # JSON, CacheEntryError, Qhull
        return None
