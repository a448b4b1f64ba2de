"""A campaign's plan and its folder: the tasks (a run flown by one law), the digest of the code,
the drawn plan with its fingerprint, the claim of a folder by one plan (``PLAN_FILE``) and the
finished tasks' files (``RUN_FOLDER``) that resuming skips.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from fdm_bridge.campaigns.campaign_file import Campaign, CampaignError
from fdm_bridge.flight.logs import atomic_write_text, check_file_name, remove_stale_temporaries
from fdm_bridge.flight.output_folder import OutputError

RUN_FOLDER = "runs"
PLAN_FILE = "campaign.json"


@dataclass(frozen=True)
class Task:
    """One run flown by one law."""

    index: int
    law: str

    @property
    def stem(self) -> str:
        """File stem of its result: ``<index>-<law>`` (index zero-padded, so files sort)."""
        return f"{self.index:05d}-{self.law}"


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 of the code and aircraft data the runs depend on (the ``controller``,
    ``fdm_bridge`` and ``aircraft`` packages: :func:`tree_digest`), so that a folder's results
    are only ever resumed by the code that flew them."""
    import aircraft
    import controller
    import fdm_bridge

    return tree_digest([next(Path(p).resolve() for p in package.__path__ if Path(p).is_dir())  # namespace-safe
                        for package in (aircraft, controller, fdm_bridge)])


def tree_digest(roots: list[Path]) -> str:
    """SHA-256 of the XML, TOML and Python files under each of ``roots``: each file's path
    below its root's parent and its content, a Python file's as its syntax tree without
    docstrings (:func:`python_meaning`), so that documentation and comments do not count."""
    digest = hashlib.sha256()
    for root in roots:
        for path in sorted(root.rglob("*")):
            if path.suffix in {".py", ".xml", ".toml"} and "__pycache__" not in path.parts:
                digest.update(path.relative_to(root.parent).as_posix().encode())
                digest.update(python_meaning(path) if path.suffix == ".py" else path.read_bytes())
    return digest.hexdigest()


def python_meaning(path: Path) -> bytes:
    """The syntax tree of a Python file without the docstrings of its module, classes and
    functions (comments are not in the tree), dumped without line numbers."""
    tree = ast.parse(path.read_bytes(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
                node.body = node.body[1:] or [ast.Pass()]
    return ast.dump(tree).encode()


def plan(campaign: Campaign) -> dict:
    """The drawn plan (what a folder's results belong to) with its fingerprint, which covers
    the code (:func:`code_digest`) as well as the drawn runs."""
    body = {"name": campaign.name, "source": str(campaign.source), "code": code_digest(), "plant": campaign.plant,
            "laws": campaign.laws, "keys": campaign.keys,
            "runs": [{"run": r.index, "values": r.values, "scenario": r.scenario.model_dump(mode="json")}
                     for r in campaign.runs]}
    digest = hashlib.sha256(json.dumps({k: v for k, v in body.items() if k != "source"},
                                       sort_keys=True).encode()).hexdigest()
    return {"fingerprint": digest, **body}


def claim_folder(folder: Path, campaign: Campaign) -> None:
    """Write the plan into a new folder, or check that an existing folder holds the same plan."""
    drawn = plan(campaign)
    path = folder / PLAN_FILE
    if path.is_file():
        if _json_object(path).get("fingerprint") != drawn["fingerprint"]:
            raise CampaignError(f"{campaign.source}: 'name': {folder} holds the results of a different campaign "
                                f"(or another version of this one, or of acfc); use another --out or remove that folder")
        return
    atomic_write_text(path, json.dumps(drawn, indent=1) + "\n")


def finished_stems(folder: Path) -> set[str]:
    """Stems of the finished tasks: their run files read as a result (a file damaged since,
    by hand or by a disk, is not one: that task is flown again and its file replaced); removes
    temporary files a killed campaign left behind."""
    remove_stale_temporaries(folder / RUN_FOLDER)
    return {p.stem for p in (folder / RUN_FOLDER).glob("*.json") if _is_result(p)}


def check_run_files(folder: Path, tasks: list[Task]) -> None:
    """Before the plan is written and anything flown: the run files' folder is a folder (or
    not there yet), and no task's run file has its name taken by a folder, a device or a pipe
    (each would be found only when that task's result is written, after its flight).

    Raises
    ------
    OutputError
        Naming the path and what is allowed.
    """
    runs = folder / RUN_FOLDER
    if runs.exists() and not runs.is_dir():
        raise OutputError(f"--out {runs}: is a file, where acfc keeps a campaign's run files; allowed: remove or "
                          f"rename it")
    for task in tasks:
        check_file_name(runs / f"{task.stem}.json")


def _json_object(path: Path) -> dict:
    """The JSON object the regular file ``path`` holds; empty when it holds none (not a
    regular file, unreadable, not UTF-8, not JSON, or a JSON value that is not an object)."""
    if not path.is_file():  # a pipe would block the read
        return {}
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        return {}
    return record if isinstance(record, dict) else {}


def _is_result(path: Path) -> bool:
    """Whether ``path`` holds a task's result: a JSON object with the status ``ok`` and the
    flight's summary (an object), or the status ``failed`` and the error (a text)."""
    record = _json_object(path)
    status = record.get("status")
    return ((status == "ok" and isinstance(record.get("summary"), dict))
            or (status == "failed" and isinstance(record.get("error"), str)))
