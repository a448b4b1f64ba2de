"""A campaign's engines: the flight of one task in a worker, the local process pool (forked
from a server that has imported the flight code once, single-threaded BLAS, workers that end
when the campaign's process is gone) and the Dask distributed cluster, each yielding
``(task, result)`` as tasks finish.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import re
import signal
import socket
import threading
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed

from fdm_bridge.campaigns.campaign_file import CampaignError
from fdm_bridge.campaigns.campaign_plan import Task

SCHEDULER_TIMEOUT_S = 10.0
PARENT_POLL_S = 0.5  # how often a worker checks that the campaign's process is alive
EXIT_ORPHANED = 3  # a worker's exit code when the campaign's process is gone
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
#: What a local worker imports before its first task, once, in the pool's fork server (a fresh
#: process, nothing of the campaign's state): each worker is forked from it instead of
#: importing numpy, pandas, scipy, numba and the flight code anew (about 1 s a worker).
WORKER_PRELOAD = ["fdm_bridge.campaigns.campaign_engines", "fdm_bridge.flight.flights", "controller.design.aircraft"]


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
        _, summary = fly_one(scenario, law, plant, aircraft_design(scenario.design_aircraft))
        summary.pop("wall_time_s")
    except Exception as exc:  # recorded as the run's result: the campaign goes on
        return {"status": "failed", "error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
    return {"status": "ok", "summary": summary, "wall_time_s": time.perf_counter() - start}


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


def _exit_with_parent(campaign_pid: int) -> None:
    """Worker initializer: a thread that ends the worker when the campaign's process is gone
    (killed with SIGKILL, a pool's workers would otherwise fly on, orphaned): when the worker's
    parent changes (the fork server ends with the campaign's process) or that process is gone."""
    parent = os.getppid()

    def watch():
        while os.getppid() == parent and _exists(campaign_pid):
            time.sleep(PARENT_POLL_S)
        os._exit(EXIT_ORPHANED)

    threading.Thread(target=watch, daemon=True, name="acfc-parent-watch").start()


def _exists(pid: int) -> bool:
    """Whether process ``pid`` exists (not yet reaped)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, another user's
        pass
    return True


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


def local_results(work: list[tuple[Task, object]], plant: str, workers: int):
    """Yield ``(task, result)`` as a local process pool finishes them."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")  # no state inherited from the campaign's process
        context.set_forkserver_preload(WORKER_PRELOAD)
        _start_fork_server_deaf_to_ctrl_c()
    else:  # Windows
        context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_exit_with_parent,
                               initargs=(os.getpid(),))
    try:
        with _single_threaded_math():  # the fork server's workers start during the submissions
            futures = {pool.submit(fly_task, scenario, task.law, plant): task for task, scenario in work}
        for future in as_completed(futures):
            yield futures[future], future.result()  # a lost worker (BrokenProcessPool) stops the campaign
    except BaseException:  # Ctrl-C (which the workers got too), or the campaign stopped: nothing more to fly
        _end_workers()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _start_fork_server_deaf_to_ctrl_c() -> None:
    """Start the fork server (if it is not running) with SIGINT ignored, which it and the
    workers it forks inherit: a terminal's Ctrl-C reaches the whole process group, and each of
    them printed its own traceback (a worker interrupted while importing). The campaign's
    process ignores it only while it spawns the server; interrupted, it ends the workers
    (:func:`_end_workers`)."""
    import multiprocessing.forkserver  # POSIX only

    if threading.current_thread() is not threading.main_thread():
        multiprocessing.forkserver.ensure_running()
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        multiprocessing.forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)


def _end_workers() -> None:
    """Terminate this process's children, the pool's workers (started and starting): a stopped
    campaign waits neither for their tasks (flown again on resuming) nor for a worker that
    Ctrl-C interrupted inside one of the pool's locks (once in 9 Ctrl-C's the campaign's process
    waited on one forever at its exit); a worker still starting printed a traceback once the
    campaign's semaphores were gone."""
    for process in multiprocessing.active_children():
        process.terminate()


def dask_results(work: list[tuple[Task, object]], plant: str, address: str):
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
    except (OSError, UnicodeError) as exc:  # UnicodeError: a host name label over 63 characters (IDNA)
        raise CampaignError(f"--scheduler {address}: nothing answers there ({getattr(exc, 'strerror', None) or exc}); "
                            f"start a Dask scheduler or use --workers") from None
    try:
        return _within(lambda: Client(address, timeout=SCHEDULER_TIMEOUT_S), SCHEDULER_TIMEOUT_S + 1.0)
    except (OSError, ValueError, TypeError, MemoryError, TimeoutError) as exc:  # TimeoutError: asyncio.TimeoutError
        raise CampaignError(f"--scheduler {address}: not a Dask scheduler, or it did not answer within "
                            f"{SCHEDULER_TIMEOUT_S:g} s ({type(exc).__name__})") from None


def _within(make, timeout_s: float):
    """``make()``, run in a daemon thread and given up after ``timeout_s`` (TimeoutError): a
    listener that accepts the connection and never answers held ``Client(..., timeout=...)``
    in its handshake for good (measured); the abandoned thread ends with the process."""
    done: dict = {}

    def run():
        try:
            done["value"] = make()
        except BaseException as exc:  # noqa: BLE001 (re-raised in the caller's thread)
            done["error"] = exc

    thread = threading.Thread(target=run, name="acfc-scheduler-connect", daemon=True)
    thread.start()
    thread.join(timeout_s)
    if "error" in done:
        raise done["error"]
    if "value" not in done:
        raise TimeoutError(f"no answer within {timeout_s:g} s")
    return done["value"]
