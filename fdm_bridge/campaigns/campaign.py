"""``acfc campaign``: fly every run of a campaign (``fdm_bridge.campaigns.campaign_file``) with every law.

Execution. A task is one run flown by one law. By default the tasks go to a local pool of
processes (``workers``, default every core); with a scheduler address they go to a Dask
distributed cluster (``dask.distributed.Client``; start its workers with
``OMP_NUM_THREADS=1``, as the local pool's are). Each worker builds the design once and
flies its tasks with ``fdm_bridge.flight.loop.run_scenario``. A task that raises is recorded as
failed, with its error, and the campaign goes on (on Dask, so is a task that kills every
worker that tries it). A lost local worker process (``BrokenProcessPool``) or a lost cluster
stops the campaign, unrecorded: the tasks it held are flown when the campaign is resumed.

Reproducibility. Every run's values (and its turbulence seed) are drawn up front from the
campaign's seed, and a flight depends only on its scenario and law, so the numbers do not
depend on the number of workers, the engine or the order of completion.

Resuming. Each finished task is written at once, atomically, to
``OUT/<name>/runs/<index>-<law>.json``; an interrupted campaign started again on the same
folder flies only the tasks without a file (a failed task is finished too: it is not flown
again). ``OUT/<name>/campaign.json`` holds the drawn plan and a digest of the code; a folder
holding a different plan, or flown by other code, is refused, so results of two campaigns (or
of two versions of acfc) are never mixed.

Outputs (``OUT/<name>/``), rebuilt from the run files at the end:

* ``campaign.csv``: a row per run and law: ``run``, ``law``, ``plant``, ``status`` (``ok`` or
  ``failed``), ``error``, the varied values (one column per key), ``success``, then the run
  summary's metrics (``fdm_bridge.flight.metrics``; the wall time is left out, so the numbers are
  the same on any machine);
* ``campaign_summary.csv``: a row per law: runs, failed, completed, stalled, successes,
  ``success_rate``, ``cost_median`` and ``cost_p90`` (90th percentile) of the completed runs'
  total cost, and for each numeric varied key the range of its values over the succeeding
  and over the other runs;
* ``vary-<key>.png`` (``fdm_bridge.campaigns.campaign_plots``): cost and success against each varied
  quantity, one colour per law.

A run **succeeds** when it completed, did not stall, and its steady-state errors are within
``SSE_LIMIT_GAMMA_DEG`` and ``SSE_LIMIT_V_FPS`` (the bounds of the adaptive-critic tests).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import multiprocessing
import os
import re
import socket
import sys
import threading
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from fdm_bridge.campaigns.campaign_file import Campaign, CampaignError
from fdm_bridge.flight.logs import atomic_write_text, remove_stale_temporaries
from fdm_bridge.flight.metrics import SUMMARY_KEYS
from fdm_bridge.flight.output_folder import claimed_folder

SSE_LIMIT_GAMMA_DEG = 0.05
SSE_LIMIT_V_FPS = 0.2
RUN_FOLDER = "runs"
PLAN_FILE = "campaign.json"
SCHEDULER_TIMEOUT_S = 10.0
PARENT_POLL_S = 0.5  # how often a worker checks that the campaign's process is alive
EXIT_ORPHANED = 3  # a worker's exit code when the campaign's process is gone
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
#: Summary keys that are not campaign.csv metrics (already columns, or machine-dependent).
_NOT_METRICS = ("scenario", "law", "plant", "wall_time_s")


@dataclass(frozen=True)
class Task:
    """One run flown by one law."""

    index: int
    law: str

    @property
    def stem(self) -> str:
        """File stem of its result: ``<index>-<law>`` (index zero-padded, so files sort)."""
        return f"{self.index:05d}-{self.law}"


def fly_task(scenario, law: str, plant: str) -> dict:
    """Fly one task in a worker; never raises (an exception becomes a failed result).

    Returns
    -------
    dict
        ``{"status": "ok", "summary": {...}, "wall_time_s": ...}`` or
        ``{"status": "failed", "error": "<Type>: <message>", "traceback": "..."}``.
    """
    from controller.design.aircraft import aircraft_design
    from fdm_bridge.flight.flights import fly_one

    start = time.perf_counter()
    try:
        _, summary = fly_one(scenario, law, plant, aircraft_design())
        summary.pop("wall_time_s")
    except Exception as exc:  # recorded as the run's result: the campaign goes on
        return {"status": "failed", "error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
    return {"status": "ok", "summary": summary, "wall_time_s": time.perf_counter() - start}


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 of the code and aircraft data the runs depend on (the ``controller``,
    ``fdm_bridge`` and ``aircraft`` packages' sources, XML and TOML files), so that a
    folder's results are only ever resumed by the code that flew them."""
    import aircraft
    import controller
    import fdm_bridge

    digest = hashlib.sha256()
    for package in (aircraft, controller, fdm_bridge):
        root = next(Path(p).resolve() for p in package.__path__ if Path(p).is_dir())  # namespace-safe
        for path in sorted(root.rglob("*")):
            if path.suffix in {".py", ".xml", ".toml"} and "__pycache__" not in path.parts:
                digest.update(path.relative_to(root.parent).as_posix().encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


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


def _claim_folder(folder: Path, campaign: Campaign) -> None:
    """Write the plan into a new folder, or check that an existing folder holds the same plan."""
    drawn = plan(campaign)
    path = folder / PLAN_FILE
    if path.is_file():
        try:
            existing = json.loads(path.read_text()).get("fingerprint")
        except json.JSONDecodeError:
            existing = None
        if existing != drawn["fingerprint"]:
            raise CampaignError(f"{campaign.source}: 'name': {folder} holds the results of a different campaign "
                                f"(or another version of this one, or of acfc); use another --out or remove that folder")
        return
    atomic_write_text(path, json.dumps(drawn, indent=1) + "\n")


def _finished(folder: Path) -> set[str]:
    """Stems of the finished tasks; removes temporary files a killed campaign left behind."""
    remove_stale_temporaries(folder / RUN_FOLDER)
    return {p.stem for p in (folder / RUN_FOLDER).glob("*.json")}


class Progress:
    """Progress on stderr: a bar redrawn in place on a terminal, else a line per task."""

    def __init__(self, total: int, done: int, stream=None):
        self.total, self.done, self.failed = total, done, 0
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()
        self.flown = 0
        self.tty = self.stream.isatty()

    def update(self, task: Task, result: dict) -> None:
        self.done += 1
        self.flown += 1
        self.failed += result["status"] != "ok"
        rate = self.flown / max(time.perf_counter() - self.start, 1e-9)
        status = "ok" if result["status"] == "ok" else f"failed ({result['error']})"
        if self.tty:
            filled = int(30 * self.done / self.total)
            self.stream.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {self.done}/{self.total} "
                              f"({self.failed} failed, {rate:.2f} runs/s)")
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(f"campaign: {self.done}/{self.total} run {task.index} {task.law}: {status}\n")
        self.stream.flush()


@contextlib.contextmanager
def _single_threaded_math():
    """Environment in which new processes run numpy's BLAS on one thread (unless the user
    chose a thread count): the laws' arrays are small, and BLAS threads only fight the other
    workers for the cores (measured: an adaptive run on JSBSim 1.7x faster on one thread)."""
    saved = {name: os.environ.get(name) for name in BLAS_THREAD_VARIABLES}
    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _exit_with_parent(parent_pid: int) -> None:
    """Worker initializer: a thread that ends the worker when the campaign's process is gone
    (killed with SIGKILL, a pool's workers would otherwise fly on, orphaned)."""

    def watch():
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_S)
        os._exit(EXIT_ORPHANED)

    threading.Thread(target=watch, daemon=True, name="acfc-parent-watch").start()


def worker_count(workers: int | None, tasks: int) -> tuple[int, str | None]:
    """Local worker processes for ``tasks`` tasks and the note to print when ``workers`` was capped.

    At most one process per core (more only fight for the cores: each task is CPU-bound) and
    per task.
    """
    cores = os.cpu_count() or 1
    n = min(workers or cores, cores, max(tasks, 1))
    note = None
    if workers is not None and workers > n:
        limit = f"{cores} cores" if n == cores else f"{tasks} tasks to fly"
        note = f"acfc: --workers {workers} capped to {n} ({limit})"
    return n, note


def _local_results(work: list[tuple[Task, object]], plant: str, workers: int):
    """Yield ``(task, result)`` as a local process pool finishes them."""
    context = multiprocessing.get_context("spawn")  # no state inherited from the parent
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_exit_with_parent,
                               initargs=(os.getpid(),))
    try:
        with _single_threaded_math():  # the workers start during the submissions
            futures = {pool.submit(fly_task, scenario, task.law, plant): task for task, scenario in work}
        for future in as_completed(futures):
            yield futures[future], future.result()  # a lost worker (BrokenProcessPool) stops the campaign
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask_results(work: list[tuple[Task, object]], plant: str, address: str):
    """Yield ``(task, result)`` as the Dask cluster at ``address`` finishes them."""
    from dask.distributed import KilledWorker
    from dask.distributed import as_completed as dask_as_completed

    with connect(address) as client:
        futures = {}
        for task, scenario in work:
            futures[client.submit(fly_task, scenario, task.law, plant, pure=False)] = task
        try:
            for future in dask_as_completed(list(futures)):
                try:
                    result = future.result()
                except KilledWorker as exc:  # this task killed every worker that tried it
                    result = {"status": "failed", "error": f"KilledWorker: {exc}", "traceback": ""}
                yield futures[future], result
        finally:
            client.cancel(list(futures))


def _address(address: str) -> tuple[str, int]:
    """``tcp://host:port`` (or ``host:port``) -> ``(host, port)``; anything else is bad input."""
    match = re.fullmatch(r"(?:tcp://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.-]+):(\d{1,5})", address)
    if match is None or not 0 < int(match[2]) < 65536:
        raise CampaignError(f"--scheduler '{address}': not an address; allowed: tcp://HOST:PORT, e.g. tcp://host:8786")
    return match[1].strip("[]"), int(match[2])


def connect(address: str):
    """A ``dask.distributed.Client`` of the scheduler at ``address``.

    Raises
    ------
    CampaignError
        When the address is malformed, nothing listens there, or what answers is not a Dask
        scheduler (within ``SCHEDULER_TIMEOUT_S``).
    """
    from dask.distributed import Client

    host, port = _address(address)
    try:
        socket.create_connection((host, port), timeout=SCHEDULER_TIMEOUT_S).close()
    except OSError as exc:
        raise CampaignError(f"--scheduler {address}: nothing answers there ({exc.strerror or exc}); "
                            f"start a Dask scheduler or use --workers") from None
    try:
        return Client(address, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, ValueError, TypeError, MemoryError, TimeoutError) as exc:  # TimeoutError: asyncio.TimeoutError
        raise CampaignError(f"--scheduler {address}: not a Dask scheduler, or it did not answer within "
                            f"{SCHEDULER_TIMEOUT_S:g} s ({type(exc).__name__})") from None


def run_campaign(campaign: Campaign, out: Path, workers: int | None = None, scheduler: str | None = None,
                 progress: bool = True) -> dict:
    """Fly the campaign's unfinished tasks and write its outputs.

    Parameters
    ----------
    campaign : Campaign
        A validated, drawn campaign (``fdm_bridge.campaigns.campaign_file.load_campaign``).
    out : path-like
        Output root; results go to ``out/<campaign name>/``.
    workers : int, optional
        Local worker processes (default ``os.cpu_count()``); ignored with ``scheduler``.
    scheduler : str, optional
        Address of a Dask distributed scheduler (``tcp://host:8786``).
    progress : bool
        Report progress on stderr.

    Returns
    -------
    dict
        ``folder``, ``flown`` (tasks flown now), ``skipped`` (already finished),
        ``wall_time_s``, ``summary`` (the campaign_summary table).

    Raises
    ------
    CampaignError
        When ``out/<name>/`` holds another campaign's results.
    """
    if scheduler is not None:
        connect(scheduler).close()  # bad address or no scheduler: refused before anything is written
    with claimed_folder(Path(out) / campaign.name) as folder:
        _claim_folder(folder, campaign)
        remove_stale_temporaries(folder)
        done = _finished(folder)
        tasks = [Task(r.index, law) for r in campaign.runs for law in campaign.laws]
        todo = [(t, campaign.runs[t.index].scenario) for t in tasks if t.stem not in done]
        start = time.perf_counter()
        if todo:
            bar = Progress(len(tasks), len(tasks) - len(todo)) if progress else None
            if scheduler is not None:
                results = _dask_results(todo, campaign.plant, scheduler)
            else:
                n, note = worker_count(workers, len(todo))
                if note is not None:
                    print(note, file=sys.stderr)
                results = _local_results(todo, campaign.plant, n)
            for task, result in results:
                record = {"run": task.index, "law": task.law, "values": campaign.runs[task.index].values, **result}
                atomic_write_text(folder / RUN_FOLDER / f"{task.stem}.json", json.dumps(record, indent=1) + "\n")
                if bar is not None:
                    bar.update(task, result)
        wall = time.perf_counter() - start
        table = write_outputs(campaign, folder)
    return {"folder": folder, "flown": len(todo), "skipped": len(tasks) - len(todo), "wall_time_s": wall,
            "summary": table}


def succeeded(summary: dict) -> bool:
    """Completed, not stalled, and steady-state errors within the bounds (module docstring)."""
    V, gamma = summary.get("V_sse_fps"), summary.get("gamma_sse_deg")
    return bool(summary.get("completed") and not summary.get("stalled") and V is not None and gamma is not None
                and abs(V) <= SSE_LIMIT_V_FPS and abs(gamma) <= SSE_LIMIT_GAMMA_DEG)


def campaign_table(campaign: Campaign, folder: Path) -> pd.DataFrame:
    """``campaign.csv`` as a table, from the run files (every task must have one)."""
    rows = []
    for r in campaign.runs:
        for law in campaign.laws:
            record = json.loads((folder / RUN_FOLDER / f"{Task(r.index, law).stem}.json").read_text())
            summary = record.get("summary") or {}
            row = {"run": r.index, "law": law, "plant": campaign.plant, "status": record["status"],
                   "error": record.get("error", ""), **r.values, "success": succeeded(summary)}
            row.update({k: v for k, v in summary.items() if k not in _NOT_METRICS})
            rows.append(row)
    table = pd.DataFrame(rows)
    metrics = [k for k in SUMMARY_KEYS if k not in _NOT_METRICS]
    for k in metrics:  # columns of the contract even when every run failed
        if k not in table:
            table[k] = np.nan
    first = ["run", "law", "plant", "status", "error", *campaign.keys, "success", *metrics]
    return table[first + [c for c in table.columns if c not in first]]


def summary_table(campaign: Campaign, table: pd.DataFrame) -> pd.DataFrame:
    """``campaign_summary.csv``: a row per law (module docstring)."""
    numeric = [k for k in campaign.keys if pd.api.types.is_numeric_dtype(table[k]) and k != "plant.seed"]
    rows = []
    for law in campaign.laws:
        t = table[table["law"] == law]
        completed = t[t["completed"] == True]  # noqa: E712 (NaN for failed runs)
        cost = completed["cost_total"].astype(float)
        row = {"law": law, "runs": len(t), "failed": int((t["status"] != "ok").sum()),
               "completed": len(completed), "stalled": int((t["stalled"] == True).sum()),  # noqa: E712
               "successes": int(t["success"].sum()), "success_rate": float(t["success"].mean()),
               "cost_median": float(cost.median()) if len(cost) else np.nan,
               "cost_p90": float(cost.quantile(0.9)) if len(cost) else np.nan}
        for key in numeric:
            for label, part in (("succeeded", t[t["success"]]), ("other", t[~t["success"]])):
                row[f"{key} {label} min"] = float(part[key].min()) if len(part) else np.nan
                row[f"{key} {label} max"] = float(part[key].max()) if len(part) else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def write_outputs(campaign: Campaign, folder: Path) -> pd.DataFrame:
    """Write campaign.csv, campaign_summary.csv and the figures; return the summary table."""
    from fdm_bridge.campaigns.campaign_plots import write_campaign_figures

    table = campaign_table(campaign, folder)
    summary = summary_table(campaign, table)
    atomic_write_text(folder / "campaign.csv", table.to_csv(index=False, float_format="%.9g", lineterminator="\n"))
    atomic_write_text(folder / "campaign_summary.csv",
                      summary.to_csv(index=False, float_format="%.6g", lineterminator="\n"))
    write_campaign_figures(table, campaign.keys, campaign.laws, folder, campaign.name)
    return summary
