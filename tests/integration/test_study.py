"""Studies on a local 2-worker Dask cluster: runs equal to the same runs made alone, a worker killed
in a run, Ctrl-C and --resume. The runs are short (one bogie under half a car body on a straight
track with irregularities, 0.2-0.6 s simulated); the first run of each worker process loads the
compiled kernels (a few seconds), the others start at once."""

import csv
import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest

from raildyn import Study, load_study
from raildyn.cli import main
from raildyn.errors import OptionError, ScenarioError
from raildyn.plotting import RUN_FIGURES
from raildyn.study.cluster import START_METHOD, dask_client
from raildyn.study.definition import read_study

ROOT = Path(__file__).resolve().parents[2]
PARAMETERS = {"speed": ["15 km/h", "25 km/h"], "contact.friction": [0.3, 0.4], "track.irregularities.seed": [1, 2]}


def _scenario(folder: Path, speed: str, friction: float, track: Path, duration: str) -> Path:
    path = folder / "scenario.yaml"
    path.write_text(f"name: bogie\nvehicle: {ROOT / 'vehicles' / 'single_bogie.yaml'}\ntrack: {track}\n"
                    f"speed: {speed}\ncontact: {{creep_model: shen-hedrick-elkins, friction: {friction}}}\n"
                    f"run: {{duration: {duration}, start: 20 m}}\n"
                    "solver: {output_step: 5 ms}\n", encoding="utf-8")
    return path


def _study(tmp_path: Path, duration: str = "0.2 s") -> Path:
    """A study of 8 runs: 2 speeds x 2 frictions x 2 irregularity seeds."""
    base = tmp_path / "base"
    base.mkdir()
    _scenario(base, "20 km/h", 0.4, ROOT / "tracks" / "straight_irregular.yaml", duration)
    lines = "".join(f"  {path}: [{', '.join(map(str, values))}]\n" for path, values in PARAMETERS.items())
    study = tmp_path / "study.yaml"
    study.write_text(f"name: bogie_study\nscenario: base/scenario.yaml\nparameters:\n{lines}"
                     "results: [car_body.lateral_displacement, wheelset_1.left.Y/Q]\n", encoding="utf-8")
    return study


def _table(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(encoding="utf-8", newline="") as stream:
        rows = list(csv.reader(stream))
    return rows[0], np.array(rows[1:], dtype=float)


def _summary(folder: Path) -> list[dict]:
    with (folder / "summary.csv").open(encoding="utf-8", newline="") as stream:
        return list(csv.DictReader(stream))


def _sweep(study: Path, out: Path, *extra: str, **popen) -> subprocess.Popen:
    """raildyn sweep in a process of its own (its cluster's workers are its children)."""
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    return subprocess.Popen([sys.executable, "-m", "raildyn.cli", "sweep", str(study), "--workers", "2", "--out", str(out),
                             "--no-progress", *extra], env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, **popen)


def _until(condition, what: str, limit: float = 300.0):
    """Poll ``condition`` until it returns something true (a test's wait for a study's state, not a timing)."""
    end = time.monotonic() + limit
    while time.monotonic() < end:
        found = condition()
        if found:
            return found
        time.sleep(0.02)
    raise AssertionError(f"waited {limit:g} s for {what}")


#: the BLAS of the workers and of the runs made alone in these tests. OpenBLAS's kernels for recent
#: x86 processors round differently with the memory address of their operands (the same run made
#: twice, in two processes, differs at round-off in about one case in three here; with the address
#: space not randomised, setarch -R, it does not), and on several threads with the order in which
#: they finish. So runs compared bit for bit use one thread and the kernels of an older processor
#: (Prescott: SSE3), whose results do not depend on the addresses: the comparison is then of the
#: study's making of a run, not of the BLAS. (Elsewhere OpenBLAS ignores the name it does not know.)
REPRODUCIBLE_BLAS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                     "OPENBLAS_CORETYPE": "Prescott"}


def _alone(runs: list[tuple[str, str]]) -> None:
    """Make each (scenario file, results folder) run alone: each in a process of its own (no
    wheel-rail pair or kernel shared with another run), with the workers' BLAS
    (:data:`REPRODUCIBLE_BLAS`)."""
    code = ("import sys\nfrom raildyn import Simulation, load_scenario\n"
            "Simulation(load_scenario(sys.argv[1])).run(out=sys.argv[2])\n")
    environment = {**os.environ, **REPRODUCIBLE_BLAS,
                   "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    for scenario, out in runs:
        subprocess.run([sys.executable, "-c", code, scenario, out], env=environment, check=True, timeout=600)


def test_runs_on_two_workers_equal_the_same_runs_made_alone(tmp_path, capsys):
    import dask
    from distributed import Client, LocalCluster, get_task_stream

    study = _study(tmp_path)
    # a running cluster of two worker processes, reached through its scheduler's address
    spawn = {**dask.config.get("distributed.nanny.pre-spawn-environ"), **REPRODUCIBLE_BLAS}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": spawn}), \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                         silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        pids = set(client.run(os.getpid).values())
        # a run's value refused: found by the checks of the 8 runs' files, made on the workers, before anything runs
        bad = tmp_path / "bad_study.yaml"
        bad.write_text(study.read_text(encoding="utf-8").replace("contact.friction: [0.3, 0.4]",
                                                                 "contact.friction: [0.3, 1.5]"), encoding="utf-8")
        with get_task_stream(client) as tasks, pytest.raises(ScenarioError) as error:
            Study(bad, out=tmp_path / "bad_out", scheduler=cluster.scheduler_address).run()
        assert str(error.value).splitlines() == [
            f"{tmp_path / 'base' / 'scenario.yaml'}: contact.friction: 1.5 must lie in [0, 1] [run run_0003 "
            "(speed = 15 km/h, contact.friction = 1.5, track.irregularities.seed = 1) and 3 more runs]"]
        assert sorted(task["key"].split("-")[2] for task in tasks.data) == [f"run_000{k}" for k in range(1, 9)]
        assert all(task["key"].startswith("raildyn-check-") for task in tasks.data)
        assert not (tmp_path / "bad_out").exists()
        summary = Study(study, out=tmp_path / "out", scheduler=cluster.scheduler_address).run()
    assert f"connected to the Dask scheduler at {cluster.scheduler_address}: 2 workers" in capsys.readouterr().out
    assert summary.success and summary.counts == {"completed": 8}
    # the two worker processes made the 8 runs, one after another: each compiled or loaded the
    # kernels once, at its first run (whose setup_time in summary.csv holds it)
    workers = [row["worker"] for row in summary.rows.values()]
    assert {int(worker.rsplit(":", 1)[1]) for worker in workers} == pids
    rows = _summary(tmp_path / "out")
    assert [row["run"] for row in rows] == [f"run_000{k}" for k in range(1, 9)]
    assert all(row["status"] == "completed" and float(row["wall_time [s]"]) > 0 for row in rows)
    definition = read_study(study)
    irregular = (ROOT / "tracks" / "straight_irregular.yaml").read_text(encoding="utf-8")
    alone = []
    for run in definition.runs:
        # the same run made alone, from files written here by hand
        folder = tmp_path / "alone" / run.run_id
        folder.mkdir(parents=True)
        track = folder / "track.yaml"
        track.write_text(irregular.replace("seed: 1", f"seed: {run.values['track.irregularities.seed']}"),
                         encoding="utf-8")
        alone.append((str(_scenario(folder, run.values["speed"], run.values["contact.friction"], track, "0.2 s")),
                      str(folder / "results")))
    _alone(alone)
    for run, row in zip(definition.runs, rows):
        names, expected = _table(tmp_path / "alone" / run.run_id / "results" / "results.csv")
        study_names, got = _table(tmp_path / "out" / "runs" / run.run_id / "results.csv")
        assert study_names == names and got.shape == expected.shape == (41, len(names))
        np.testing.assert_array_equal(got, expected)
        peak = np.max(np.abs(expected[:, names.index("car_body.lateral_displacement [m]")]))
        assert float(row["max_abs car_body.lateral_displacement [m]"]) == peak
    # the runs differ (the parameters reach the runs)
    peaks = {row["max_abs car_body.lateral_displacement [m]"] for row in rows}
    assert len(peaks) == 8
    dataset = load_study(tmp_path / "out")
    assert dataset["car_body.lateral_displacement [m]"].shape == (8, 41)
    assert list(dataset["track.irregularities.seed [-]"].values) == [1.0, 2.0] * 4
    # raildyn plot: a study folder's figures, and a run folder's as for any results folder
    assert main(["plot", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").glob("study_*.png")) == [
        "study_max_abs_car_body.lateral_displacement_m.png", "study_max_abs_wheelset_1.left.Y_Q_-.png"]
    assert main(["plot", str(tmp_path / "out" / "runs" / "run_0001")]) == 0
    assert all((tmp_path / "out" / "runs" / "run_0001" / name).stat().st_size > 0 for name in RUN_FIGURES)


def test_a_running_cluster_whose_worker_lacks_raildyn_is_refused_before_anything_starts(tmp_path):
    from distributed import Client, LocalCluster

    study = _study(tmp_path)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        # one worker's raildyn cannot be imported, as on a machine without it
        client.run(lambda: sys.modules.__setitem__("raildyn", None), workers=[list(client.nthreads())[0]])
        clients = client.run_on_scheduler(lambda dask_scheduler: sorted(dask_scheduler.clients))
        with pytest.raises(OptionError, match=rf"^--scheduler: 1 of 2 workers at {cluster.scheduler_address} do not "
                                              rf"have raildyn \S+ installed \(they have: none\); install it where"):
            Study(study, out=tmp_path / "out", scheduler=cluster.scheduler_address).run()
        assert not (tmp_path / "out").exists()
        _until(lambda: client.run_on_scheduler(lambda dask_scheduler: sorted(dask_scheduler.clients)) == clients,
               "the study's client to close", 10)


@pytest.mark.skipif(START_METHOD != "forkserver", reason="this platform spawns the workers: each imports for itself")
def test_a_local_clusters_worker_starts_with_what_a_run_imports_and_numbas_target_set_up():
    modules = ("raildyn.scenario", "raildyn.simulation", "raildyn.study.run", "numba.np.npyimpl")
    with dask_client(1, say=lambda line: None) as client:
        # before its first task: forked from the fork server, which imported them (study/preload.py)
        loaded = client.run(lambda: [name for name in modules if name in sys.modules])
    assert list(loaded.values()) == [list(modules)]


def test_a_worker_killed_in_a_run_has_its_run_made_again_and_the_study_completes(tmp_path):
    study = _study(tmp_path, duration="0.6 s")
    process = _sweep(study, tmp_path / "out")

    def making():   # (worker process, run id) of a run under way: its results.csv open for writing
        for child in psutil.Process(process.pid).children(recursive=True):
            try:
                for opened in child.open_files():
                    if opened.path.endswith(".partial/results.csv"):
                        return child, Path(opened.path).parent.name[1:-len(".partial")]
            except psutil.Error:
                continue
        return None

    worker, run_id = _until(making, "a run under way")
    # a worker process of the local cluster: one BLAS and numba thread (one thread for runs: Dask's)
    assert {name: worker.environ().get(name) for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                                          "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")} == \
        dict.fromkeys(("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"), "1")
    if START_METHOD == "forkserver":   # forked from multiprocessing's fork server, not spawned by the study's process
        server = worker.parent()
        assert server.pid != process.pid and "multiprocessing.forkserver" in " ".join(server.cmdline())
    worker.send_signal(signal.SIGKILL)
    out, err = process.communicate(timeout=600)
    assert process.returncode == 0, err
    rows = {row["run"]: row for row in _summary(tmp_path / "out")}
    assert len(rows) == 8 and all(row["status"] == "completed" for row in rows.values())
    assert rows[run_id]["worker"].rsplit(":", 1)[1] != str(worker.pid)   # made again by another process
    assert not list((tmp_path / "out" / "runs").glob(".*"))              # no folder left under a temporary name
    counts = {len(_table(folder / "results.csv")[1]) for folder in (tmp_path / "out" / "runs").iterdir()}
    assert counts == {121}


def test_ctrl_c_keeps_the_finished_runs_and_resume_makes_only_the_others(tmp_path):
    study = _study(tmp_path, duration="0.6 s")
    out = tmp_path / "out"
    process = _sweep(study, out, start_new_session=True)
    runs = out / "runs"
    _until(lambda: runs.is_dir() and len([p for p in runs.iterdir() if not p.name.startswith(".")]) >= 2,
           "two finished runs")
    os.killpg(process.pid, signal.SIGINT)       # Ctrl-C at a terminal: the whole process group
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130 and "raildyn: interrupted (Ctrl-C)" in err and "Traceback" not in err
    finished = sorted(p.name for p in runs.iterdir() if not p.name.startswith("."))
    assert [row["run"] for row in _summary(out)] == finished and 2 <= len(finished) < 8
    assert all(json.loads((runs / name / "study_run.json").read_text())["status"] == "completed" for name in finished)
    before = {name: (runs / name / "results.csv").stat() for name in finished}

    summary = Study(study, out=out, workers=2, resume=True).run()
    assert summary.success and len(summary.rows) == 8
    after = {p.name: (p / "results.csv").stat() for p in runs.iterdir()}
    assert sorted(after) == [f"run_000{k}" for k in range(1, 9)]
    for name, stat in before.items():      # the finished runs were kept, not made again
        assert (after[name].st_ino, after[name].st_mtime_ns) == (stat.st_ino, stat.st_mtime_ns)
    made = {name for name in after if name not in before}
    assert made == {f"run_000{k}" for k in range(1, 9)} - set(finished)
    assert [row["run"] for row in _summary(out)] == sorted(after)


def _workers() -> list:
    """This process's Dask worker processes (multiprocessing's spawned children)."""
    found = []
    for child in psutil.Process().children(recursive=True):
        try:
            if any("spawn_main" in word for word in child.cmdline()):
                found.append(child)
        except psutil.Error:
            continue
    return found


@pytest.fixture(autouse=True)
def _no_workers_left():
    """A study leaves no worker process behind."""
    yield
    _until(lambda: not _workers(), "the worker processes to end", 60)
