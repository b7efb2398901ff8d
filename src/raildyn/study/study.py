"""A study: the runs of a study file, made on a Dask cluster, gathered in one folder.

``Study("studies/s_curve_speed_friction.yaml", workers=2).run()`` reads the study file
(definition.py), checks the study folder (folder.py), checks every run's files load (every
problem of every run reported at once, before any run starts), makes the runs on the cluster
(cluster.py, run.py) and writes ``summary.csv`` as they finish. It returns a
:class:`StudySummary`; :func:`raildyn.load_study` reads the folder back.

Where the runs' files are checked: with a local cluster, in this process while the cluster starts
(the check's imports and first scenario, 1.4 s, then take no time of their own); with a running
cluster (``scheduler``), on its workers once connected, one task a run (they would wait
otherwise, and a large cluster checks a thousand runs at once). A study whose files are refused
stops a local cluster before it says why.

Stopping: a signal (Ctrl-C, SIGTERM, SIGHUP) stops the study at once -- runs not started are
cancelled, the cluster is closed, the summary is written for the runs that finished (their folders
are complete) and :class:`~raildyn.signals.Interrupted` is raised; ``resume=True`` then makes the
others. Progress: one line on stderr, the runs done, failed and running and the time left.
"""

from __future__ import annotations

import os
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from raildyn.config import brief
from raildyn.errors import OptionError, ScenarioError
from raildyn.progress import TextProgress
from raildyn.signals import Interrupted, StopRequest
from raildyn.study.definition import StudyDefinition, read_study
from raildyn.study.folder import StudyFolder
from raildyn.study.run import COMPLETED, FAILED, check, make

#: [s] how often the study looks at its runs (progress, signals) while none finishes
_POLL = 0.25
#: [s] the least time between two writes of summary.csv while runs finish
_SUMMARY_EVERY = 2.0


@dataclass
class StudySummary:
    """The outcome of :meth:`Study.run`: the folder, each finished run's row (by run id, in run
    order), the number of runs of each status, ``success`` (every run completed) and a message."""

    folder: Path
    rows: dict = field(default_factory=dict)
    counts: dict = field(default_factory=dict)
    success: bool = True
    message: str = ""


class Study:
    """The runs of the study file ``file`` (keys: :mod:`raildyn.study.definition`).

    ``out``: the study folder (default the file's ``outputs.folder``); ``workers``: processes of
    the local cluster (default: the machine's cores); ``scheduler``: the address of a running
    Dask scheduler instead; ``resume``: make only the runs the folder lacks or that failed;
    ``overwrite``: replace what the folder holds; ``progress``: the progress line on stderr;
    ``say``: where the study's few lines of text go (default print).
    """

    def __init__(self, file: str | Path, out: str | Path | None = None, workers: int | None = None,
                 scheduler: str | None = None, resume: bool = False, overwrite: bool = False,
                 progress: bool = False, say=print):
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise OptionError(f"--workers: {brief(workers)} must be a whole number >= 1")
        if workers is not None and scheduler is not None:
            raise OptionError("--workers: a running cluster (--scheduler) has its own workers; give one or the other")
        if resume and overwrite:
            raise OptionError("--resume and --overwrite: give one or the other (continue the study, or start again)")
        self.definition: StudyDefinition = read_study(file)
        self.folder = StudyFolder(out if out is not None else self.definition.output_folder)
        self.workers, self.scheduler = workers, scheduler
        self.resume, self.overwrite, self.progress, self.say = resume, overwrite, progress, say

    def run(self) -> StudySummary:
        """Make the study's runs (module docstring); returns the :class:`StudySummary`."""
        from raildyn.study.cluster import ClientStart, check_scheduler

        definition, folder = self.definition, self.folder
        rows = folder.plan(definition, self.resume, self.overwrite)
        if self.scheduler is not None:
            check_scheduler(self.scheduler)
        runs_folder = folder.runs.resolve()     # the workers' working folder may be another
        todo = [definition.spec(run, runs_folder) for run in definition.runs if run.run_id not in rows]
        if not todo:
            self.say(definition.summary())
            self.say(f"{folder.path}: {len(rows)} runs kept, 0 to make")
            folder.prepare(definition, self.overwrite)
            folder.write_summary(definition, rows)
            return self._outcome(rows)
        workers = None if self.scheduler else min(self.workers or os.cpu_count() or 1, len(todo))
        started = False
        try:
            with ClientStart(workers, self.scheduler, self.say) as start:
                if self.scheduler is None:
                    self._check(todo)            # here, while the local cluster starts
                    client = start.client()
                else:
                    client = start.client()
                    self._check(todo, client)    # on the running cluster's workers
                self.say(definition.summary())
                if rows:
                    self.say(f"{folder.path}: {len(rows)} runs kept, {len(todo)} to make")
                folder.prepare(definition, self.overwrite)
                started = True
                folder.write_summary(definition, rows)
                self._make(client, todo, rows)
        except BaseException:
            if started:   # the runs published while the cluster stopped count too
                rows.update({k: row for k, row in folder.kept_rows(definition).items() if k not in rows})
                folder.write_summary(definition, rows)
                self.say(f"study stopped: {len(rows)} of {len(definition.runs)} runs finished, kept in "
                         f"{folder.runs} and {folder.path / 'summary.csv'}; --resume makes the others")
            raise
        return self._outcome(rows)

    def _check(self, specs, client=None) -> None:
        """Every run's files load (run.check), before anything starts: one ScenarioError with
        every problem, each line once with the runs it concerns. Checked in this process, or with
        ``client`` on its cluster's workers, one task a run."""
        definition = self.definition
        arguments = (definition.base.paths, definition.source)
        if client is None:
            problems = [check(spec, *arguments) for spec in specs]
        else:
            token = uuid.uuid4().hex[:8]
            problems = client.gather([client.submit(check, spec, *arguments, key=f"raildyn-check-{spec.run_id}-{token}",
                                                    pure=False) for spec in specs])
        found: dict[str, list[str]] = {}
        for spec, lines in zip(specs, problems):
            for line in lines:
                found.setdefault(line, []).append(spec.run_id)
        if found:
            lines = []
            for line, runs in found.items():
                which = definition.describe(next(r for r in definition.runs if r.run_id == runs[0]))
                more = f" and {len(runs) - 1} more run{'s' * (len(runs) > 2)}" if len(runs) > 1 else ""
                lines.append(f"{line} [run {which}{more}]")
            raise ScenarioError("\n".join(lines))

    def _make(self, client, specs, rows: dict) -> None:
        """Submit the runs, gather their rows as they finish, write the summary now and then and
        at the end; on a signal cancel the rest and raise Interrupted."""
        from distributed import wait

        definition, folder = self.definition, self.folder
        token = uuid.uuid4().hex[:8]
        futures = {client.submit(make, spec, key=f"raildyn-run-{spec.run_id}-{token}", pure=False): spec.run_id
                   for spec in specs}
        total = len(definition.runs)
        bar = TextProgress(definition.name) if self.progress else None
        written = time.monotonic()
        pending = set(futures)
        with StopRequest() as stop:
            stop.arm()
            try:
                while pending:
                    if bar is not None:
                        bar(len(rows) / total, self._note(rows, len(pending), client))
                    try:
                        done, pending = wait(pending, timeout=_POLL, return_when="FIRST_COMPLETED")
                    except TimeoutError:
                        done = set()
                    for future in done:
                        rows[futures[future]] = self._row(future, futures[future])
                    if stop.signal_name is not None:
                        raise Interrupted(stop.heed())
                    if done and time.monotonic() - written > _SUMMARY_EVERY:
                        folder.write_summary(definition, rows)
                        written = time.monotonic()
                if bar is not None:
                    bar(1.0, self._note(rows, 0, client))
            except BaseException:
                client.cancel(list(pending), force=True)
                raise
            finally:
                if bar is not None:
                    bar.close()
        folder.write_summary(definition, rows)

    @staticmethod
    def _row(future, run_id: str) -> dict:
        """A finished run's row; a run lost with its workers (Dask gave up on it) is a failed row."""
        from distributed import KilledWorker

        try:
            return future.result()
        except KilledWorker as exc:
            message = f"lost: the workers making it died (Dask's allowed-failures reached): {exc}"
        except Exception as exc:   # the task failed outside the run (Dask reports it: e.g. its result could not be sent)
            message = f"{type(exc).__name__}: {exc}"
        return {"run": run_id, "status": FAILED, "message": " ".join(message.split()), "figures": {}}

    @staticmethod
    def _note(rows: dict, pending: int, client) -> str:
        failed = sum(row.get("status") == FAILED for row in rows.values())
        running = min(pending, sum(client.nthreads().values()))
        return f"{len(rows)} done, {failed} failed, {running} running"

    def _outcome(self, rows: dict) -> StudySummary:
        definition = self.definition
        counts: dict[str, int] = {}
        for row in rows.values():
            counts[row["status"]] = counts.get(row["status"], 0) + 1
        ordered = {run.run_id: rows[run.run_id] for run in definition.runs if run.run_id in rows}
        success = counts.get(COMPLETED, 0) == len(definition.runs)
        message = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
        summary = StudySummary(self.folder.path, ordered, counts, success, message)
        self.say(f"{len(definition.runs)} runs: {message}; summary written to {self.folder.path / 'summary.csv'}")
        return summary

