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
  total cost, the completed runs' medians of tracking nMAE and control smoothness
  (``V_nmae_median``, ``gamma_nmae_median``, ``throttle_smoothness_median``,
  ``elevator_smoothness_deg2_median``), when ``pinn`` is one of the laws the median and 95th
  percentile of ``J / J_pinn`` over the runs both laws completed (``cost_vs_pinn_median``,
  ``cost_vs_pinn_p95``), and for each numeric varied key the range of its values over the
  succeeding and over the other runs;
* ``vary-<key>.png`` (``fdm_bridge.campaigns.campaign_plots``): cost and success against each varied
  quantity, one colour per law.

A run **succeeds** when it completed, did not stall, and, in still air, its steady-state errors
are within ``SSE_LIMIT_GAMMA_DEG`` and ``SSE_LIMIT_V_FPS`` (the bounds of the adaptive-critic
tests); in turbulence (its scenario's ``[plant] turbulence`` is not ``none``), where gusts make
the end-of-run error meaningless, its tracking nMAE of both channels is within
``NMAE_LIMIT_GAMMA`` and ``NMAE_LIMIT_V`` (``campaign_tables``, which says why these values).

The parts: the tasks, the code digest, the plan and the folder's claim (``campaign_plan``),
the local pool and Dask (``campaign_engines``), and the result tables (``campaign_tables``);
this module holds the progress display and :func:`run_campaign`.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from controller.design.aircraft import aircraft_design
from fdm_bridge.campaigns.campaign_engines import connect, dask_results, local_results, worker_count
from fdm_bridge.campaigns.campaign_file import Campaign
from fdm_bridge.campaigns.campaign_plan import RUN_FOLDER, Task, check_run_files, claim_folder, finished_stems
from fdm_bridge.campaigns.campaign_plots import figure_names
from fdm_bridge.campaigns.campaign_tables import write_outputs
from fdm_bridge.flight.logs import atomic_write_text, check_file_name, remove_stale_temporaries
from fdm_bridge.flight.output_folder import claimed_folder
from fdm_bridge.flight.setup import check_design_step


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


def check_designs(campaign: Campaign) -> None:
    """Build the design of every aircraft a run flies or is designed on (the workers read it
    back from the design cache), so that an aircraft's files that admit no design, or a
    discrete design's step that is not the loop's, are bad input before the first flight
    instead of the failed result of every task.

    Raises
    ------
    ParameterError
        One line naming the aircraft's file (``controller.design.aircraft.aircraft_design``).
    """
    names = {name for run in campaign.runs for name in (run.scenario.plant.aircraft, run.scenario.design_aircraft)}
    for name in sorted(names):
        check_design_step(aircraft_design(name), name)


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
    ParameterError
        When an aircraft of the runs admits no design (:func:`check_designs`), before any flight.
    """
    if scheduler is not None:
        connect(scheduler).close()  # bad address or no scheduler: refused before anything is written
    check_designs(campaign)
    tasks = [Task(r.index, law) for r in campaign.runs for law in campaign.laws]
    with claimed_folder(Path(out) / campaign.name) as folder:
        for name in ("campaign.csv", "campaign_summary.csv", *figure_names(campaign.keys)):
            check_file_name(folder / name)  # before the flights, not after hours of them
        check_run_files(folder, tasks)
        claim_folder(folder, campaign)
        remove_stale_temporaries(folder)
        done = finished_stems(folder)
        todo = [(t, campaign.runs[t.index].scenario) for t in tasks if t.stem not in done]
        start = time.perf_counter()
        if todo:
            bar = Progress(len(tasks), len(tasks) - len(todo)) if progress else None
            if scheduler is not None:
                results = dask_results(todo, campaign.plant, scheduler)
            else:
                n, note = worker_count(workers, len(todo))
                if note is not None:
                    print(note, file=sys.stderr)
                results = local_results(todo, campaign.plant, n)
            for task, result in results:
                record = {"run": task.index, "law": task.law, "values": campaign.runs[task.index].values, **result}
                atomic_write_text(folder / RUN_FOLDER / f"{task.stem}.json", json.dumps(record, indent=1) + "\n")
                if bar is not None:
                    bar.update(task, result)
        wall = time.perf_counter() - start
        table = write_outputs(campaign, folder)
    return {"folder": folder, "flown": len(todo), "skipped": len(tasks) - len(todo), "wall_time_s": wall,
            "summary": table}
