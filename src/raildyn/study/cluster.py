"""Where a study's runs are made: a Dask cluster, local by default.

- Without a scheduler address, a :class:`distributed.LocalCluster` of ``workers`` processes (default:
  as many as the machine has cores), one thread each, started for the study and closed after it.
  Each worker process is started with OMP_NUM_THREADS, OPENBLAS_NUM_THREADS, MKL_NUM_THREADS and
  NUMBA_NUM_THREADS set to 1 (the processes share the cores; a run's linear algebra is small), and
  inherits this process's environment (PYTHONPATH, NUMBA_CACHE_DIR). Its dashboard listens on a
  free port, printed when the cluster starts (the page needs bokeh installed).
- Where the platform has it (POSIX), the worker processes are forked from a server process
  (multiprocessing's ``forkserver``, Dask's ``distributed.worker.multiprocessing-method``) that
  imported Dask, raildyn's run modules and numba's CPU target once (:data:`FORK_SERVER_PRELOAD`,
  preload.py), instead of each being a new interpreter importing them at its start and its first
  run; and a forked worker ends without an interpreter's finalisation (freeing numba's kernels
  and LLVM took 0.4 s a worker). The server starts as this process's first local cluster starts,
  with the environment above, its imports going on while the cluster's scheduler starts, and
  serves the later clusters: it keeps the environment it started with, so a variable this process
  changes afterwards does not reach their workers (Dask's note on ``multiprocessing-method``).
  docs/performance.md has the measurements. Elsewhere (Windows) the workers are spawned.
- With ``scheduler`` (``tcp://host:8786``, or ``host:8786``) the study connects to a running
  cluster -- ``dask scheduler`` and ``dask worker ADDRESS --nthreads 1`` started by hand, or one
  of dask-jobqueue's batch-system clusters (an optional extra, not a dependency of raildyn). An
  address that does not answer within :data:`CONNECT_TIMEOUT` is an :class:`OptionError`, and so
  is a cluster with a worker that lacks this version of raildyn. Only
  the run's files and its row travel through the scheduler: the workers must have raildyn
  installed and write their run folders into the study folder, so it must be on a file system
  they share (as the home or scratch folders of a batch cluster are); start their processes with
  the environment above.

:class:`ClientStart` starts the local cluster (1-2 s: its processes, their imports) or connects
in a background thread, while the study checks its runs' files (about 1 s: the first scenario's
imports and wheel-rail pair).

Ctrl-C at a terminal reaches the local cluster's worker processes too; they ignore it, and the
study stops them (study.py). On every worker the plugin ``RunWorker`` sets raildyn's batch
threads (:mod:`raildyn._compiled.threads`) to one. A worker process stays up for the whole study
and makes one run after another, so the compiled kernels are compiled or loaded from numba's
cache once per process, at its first run.

A worker that dies in a run (killed, out of memory) is replaced by the local cluster's nanny, and
the run is started again on a worker, up to :data:`ALLOWED_FAILURES` times (Dask's
``distributed.scheduler.allowed-failures``, set for the local cluster; a running cluster keeps its
own setting); after that it is a failed run.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import re
import socket
import threading
from typing import Callable, Iterator

from raildyn.errors import OptionError

#: times a run is started again after the worker making it died (Dask's allowed-failures)
ALLOWED_FAILURES = 3
#: [s] how long connecting to a running scheduler may take
CONNECT_TIMEOUT = 5.0
#: the environment of the local cluster's worker processes
WORKER_ENVIRONMENT = {name: "1" for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                                             "NUMBA_NUM_THREADS")}
#: how the local cluster's worker processes start (module docstring): forked from a server process
#: where the platform has one (POSIX), else spawned
START_METHOD = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
#: what the fork server imports before it forks a worker (preload.py)
FORK_SERVER_PRELOAD = ["distributed", "raildyn.study.preload"]
_HOST_PORT = re.compile(r"^(?:tcp://)?\[?([^\[\]/]+?)\]?:(\d+)$")


def _worker_plugin(local: bool):
    from distributed import WorkerPlugin

    class RunWorker(WorkerPlugin):
        """Set up a worker for runs: raildyn's batch threads to one; a local cluster's worker
        (one restarted after its process died) ignores SIGINT, as :func:`_ignoring_interrupts`
        makes the first ones do."""

        def setup(self, worker) -> None:
            import signal
            import threading

            from raildyn._compiled import threads

            threads.THREADS = 1
            if local and threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGINT, signal.SIG_IGN)

    return RunWorker()


@contextlib.contextmanager
def _environment(values: dict[str, str]) -> Iterator[None]:
    """This process's environment with ``values`` while the local cluster is made: its nannies
    take the variables to set before each worker process starts (its first and any restart) from
    Dask's pre-spawn-environ, where a variable of this process's environment wins (the libraries
    read them as they load, too late for Dask's other way, a nanny's ``env``)."""
    previous = {name: os.environ.get(name) for name in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for name, value in previous.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


@contextlib.contextmanager
def _ignoring_interrupts() -> Iterator[None]:
    """Ignore SIGINT while the local cluster's worker processes are started, so that they ignore it
    too (an ignored signal stays ignored in a started program, and Python then leaves it so):
    Ctrl-C at a terminal reaches every process of the terminal's group, and it is the study, not
    each worker, that stops on it -- cancelling the runs, closing the cluster, writing the summary."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def check_scheduler(address: str) -> None:
    """Raise OptionError within :data:`CONNECT_TIMEOUT` unless a Dask server greets at the tcp
    ``address`` (other schemes are left to Dask). Dask's own connection retries a refused port
    until its timeout and then waits for the greeting without one, for ever if a server accepts and
    stays silent; a Dask server writes its greeting as soon as it accepts a connection."""
    match = _HOST_PORT.match(address.strip())
    if match is None:
        return
    hint = "start one (dask scheduler) or leave out --scheduler for a local cluster"
    try:
        with socket.create_connection((match.group(1), int(match.group(2))), timeout=CONNECT_TIMEOUT) as probe:
            probe.settimeout(CONNECT_TIMEOUT)
            greeting = probe.recv(1)
    except TimeoutError:
        raise OptionError(f"--scheduler: {address} accepted the connection but said nothing within "
                          f"{CONNECT_TIMEOUT:g} s: not a Dask scheduler; {hint}") from None
    except OSError as exc:
        raise OptionError(f"--scheduler: no Dask scheduler answers at {address} ({exc.strerror or exc}); "
                          f"{hint}") from None
    if not greeting:
        raise OptionError(f"--scheduler: {address} closed the connection without a greeting: not a Dask "
                          f"scheduler; {hint}")


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None,
                say: Callable[[str], None] = print) -> Iterator:
    """A :class:`distributed.Client` of the local cluster or of the running one at ``scheduler``
    (module docstring), closed (and a local cluster stopped) on leaving."""
    if scheduler is None and START_METHOD == "forkserver":
        with _environment(WORKER_ENVIRONMENT):
            _start_fork_server()
    import dask
    from distributed import Client, LocalCluster

    cluster = None
    if scheduler is not None:
        check_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except Exception as exc:  # an address Dask cannot use, or a server that is not a scheduler
            raise OptionError(f"--scheduler: cannot connect to a Dask scheduler at {scheduler} "
                              f"({' '.join(str(exc).split())})") from None
        _check_workers(client, scheduler)
        threads = set(client.nthreads().values())
        say(f"connected to the Dask scheduler at {scheduler}: {len(client.nthreads())} workers"
            + (f"; dashboard {client.dashboard_link}" if client.dashboard_link else ""))
        if threads - {1}:
            say(f"note: workers with {max(threads)} threads each make that many runs at once in one process; "
                f"start them with --nthreads 1")
    else:
        count = (os.cpu_count() or 1) if workers is None else workers
        spawn = {**dask.config.get("distributed.nanny.pre-spawn-environ"), **WORKER_ENVIRONMENT}
        with dask.config.set({"distributed.scheduler.allowed-failures": ALLOWED_FAILURES,
                              "distributed.nanny.pre-spawn-environ": spawn,
                              "distributed.worker.multiprocessing-method": START_METHOD}), \
                _environment(WORKER_ENVIRONMENT), _ignoring_interrupts():
            cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=logging.ERROR)
        client = Client(cluster)
        say(f"local Dask cluster: {count} worker process{'es' * (count != 1)}, dashboard {client.dashboard_link}"
            + ("" if _has_bokeh() else " (install bokeh to see it)"))
    try:
        client.register_plugin(_worker_plugin(local=cluster is not None), name="raildyn-run-worker")
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _check_workers(client, scheduler: str) -> None:
    """Raise OptionError (the client closed) unless every worker of the running cluster has this
    process's version of raildyn installed: a worker without it cannot even read a run's task, and
    Dask then waits for it for ever."""
    import raildyn

    here = raildyn.__version__
    # a function sent by value (no module of raildyn to import on the worker first)
    found = client.run(lambda: __import__("raildyn").__version__, on_error="return")
    wrong = {address: value for address, value in found.items() if value != here}
    if wrong:
        client.close()
        have = sorted({value if isinstance(value, str) else "none" for value in wrong.values()})
        raise OptionError(f"--scheduler: {len(wrong)} of {len(found)} workers at {scheduler} do not have raildyn "
                          f"{here} installed (they have: {', '.join(have)}); install it where the workers run")


def _start_fork_server() -> None:
    """Start the workers' fork server with :data:`FORK_SERVER_PRELOAD` now, unless it runs: its
    imports (2 s) then go on while Dask starts the scheduler, before the first worker is asked for.
    Dask sets its own preload at its first worker's start, having first imported in this process
    every package it would name (pandas among them: 0.24 s, competing with the scheduler and the
    study's checks); with the server running, that list would no longer reach it, so Dask's flag
    saying it is set is set here."""
    from multiprocessing import forkserver

    multiprocessing.get_context("forkserver").set_forkserver_preload(FORK_SERVER_PRELOAD)
    forkserver.ensure_running()
    import distributed.utils

    distributed.utils._forkserver_preload_set = True


class ClientStart:
    """:func:`dask_client` entered in a background thread, so that the caller goes on meanwhile.
    :meth:`client` waits for the client, says the cluster's line and raises what the start raised;
    leaving the ``with`` waits for the start and closes the client and a local cluster, whether or
    not the client was asked for.

    Started from this thread the worker processes do not inherit an ignored SIGINT
    (:func:`_ignoring_interrupts` acts in the main thread only): they ignore it from the
    ``RunWorker`` plugin's set-up on, which is before the first run is submitted; a Ctrl-C before
    that stops the study anyway."""

    def __init__(self, workers: int | None, scheduler: str | None, say: Callable[[str], None] = print):
        self._say, self._lines = say, []
        self._context = dask_client(workers, scheduler, self._lines.append)
        self._client = self._error = None
        self._thread = threading.Thread(target=self._start, name="raildyn-cluster-start", daemon=True)
        self._thread.start()

    def _start(self) -> None:
        try:
            self._client = self._context.__enter__()
        except BaseException as exc:   # raised in the caller's thread by client()
            self._error = exc

    def client(self):
        """The started client (waits for it)."""
        self._thread.join()
        for line in self._lines:
            self._say(line)
        self._lines.clear()
        if self._error is not None:
            raise self._error
        return self._client

    def __enter__(self) -> "ClientStart":
        return self

    def __exit__(self, *exc) -> None:
        self._thread.join()
        if self._error is None:
            self._context.__exit__(*exc)


def _has_bokeh() -> bool:
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None
