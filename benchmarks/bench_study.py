"""Study overhead: a 16-run study of 2 s runs on 2 workers against the runs' own wall times.

    python benchmarks/bench_study.py [--workers 2] [--duration "2 s"]

The study: the Manchester Wagon on the paper's S-curve (scenarios/manchester_s_curve.yaml) for
``--duration`` from its start, 4 speeds x 4 friction coefficients. Measured three times, each
into a new folder, ``Study(...).run()`` from the call to its return (the checks of every run's
files, the submission, the runs, the summary):

1. on a local cluster already running (started here as ``raildyn sweep`` starts one, then reached
   through its scheduler's address, as ``--scheduler`` does), the first study of this process and
   of these workers: with the one-off costs (the checks of the runs' files on the workers, each
   worker's first scenario; each worker's loading of the kernels, inside its first run's wall time);
2. the same study again on the same cluster: the steady state of a study on a running cluster;
3. the study with the local cluster started and stopped by it, in this process (whose earlier
   cluster left the workers' fork server running, cluster.py), which checks the runs' files
   itself for the first time (importing raildyn's scenario module, its first scenario);
4. the same again: a later study of a process with its own local cluster;
5. the whole of ``raildyn sweep``'s work: the same in a new process (``--local-only``), which
   imports Dask and raildyn's scenario, starts the fork server and the cluster, and checks the
   runs' files for the first time in Study.run.

Reported: the elapsed time, the sum of the runs' wall times (``wall_time [s]`` of summary.csv: each
run on its worker, from writing its files to its last one, with its share of loading the kernels
at a worker's first run), the ideal sum / workers, their ratio, and the scheduling overhead per
run, (elapsed x workers - sum) / runs: the worker time not spent in runs, per run. Targets
(issue 26): elapsed <= 1.15 x sum / workers on a running cluster, overhead <= 0.2 s per run. The
first run on each worker and the later ones are shown apart (``setup_time [s]``: the kernels are
loaded once per worker process). The machine's load average is printed before and after: on a
busy machine the runs compete with other work and the numbers mean little.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _study(folder: Path, duration: str) -> Path:
    study = folder / "bench_study.yaml"
    study.write_text(f"name: bench_study\nscenario: {ROOT / 'scenarios' / 'manchester_s_curve.yaml'}\n"
                     "parameters:\n  speed: [30 km/h, 35 km/h, 40 km/h, 45 km/h]\n"
                     "  contact.friction: [0.25, 0.3, 0.35, 0.4]\n"
                     f"  run.duration: {duration}\n"
                     "results: [car_body.lateral_displacement, wheelset_1.left.Y/Q]\n", encoding="utf-8")
    return study


def _report(label: str, elapsed: float, summary, workers: int) -> None:
    rows = list(summary.rows.values())
    walls = [row["wall_time [s]"] for row in rows]
    total = sum(walls)
    ideal = total / workers
    overhead = (elapsed * workers - total) / len(rows)
    seen, first, later = set(), [], []
    for row in rows:
        (later if row["worker"] in seen else first).append(row)
        seen.add(row["worker"])
    print(f"{label}: {len(rows)} runs ({summary.message}) in {elapsed:.2f} s; runs' wall times sum to "
          f"{total:.2f} s, / {workers} workers = {ideal:.2f} s; elapsed / ideal = {elapsed / ideal:.3f} "
          f"(target <= 1.15); overhead {overhead:.3f} s per run (target <= 0.2)")
    for name, group in (("first run of each worker", first), ("later runs", later)):
        if group:
            print(f"  {name}: {len(group)} runs, wall {sum(r['wall_time [s]'] for r in group) / len(group):.2f} s, "
                  f"setup {sum(r['setup_time [s]'] for r in group) / len(group):.2f} s on average")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--duration", default="2 s", help="simulated time of each run")
    parser.add_argument("--local-only", action="store_true", help="only the study with its own local cluster")
    args = parser.parse_args()
    import raildyn

    if args.local_only:
        with tempfile.TemporaryDirectory(prefix="raildyn-bench-study-") as folder:
            _local(Path(folder), args, "in a new process, with the local cluster's start and stop")
        return
    from raildyn.study.cluster import dask_client

    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory(prefix="raildyn-bench-study-") as folder:
        study = _study(Path(folder), args.duration)
        with dask_client(args.workers, say=lambda line: None) as client:
            address = client.scheduler.address
            for label, out in (("on a running cluster, first study", "first"), ("on a running cluster, again", "again")):
                start = time.perf_counter()
                summary = raildyn.Study(study, out=Path(folder) / out, scheduler=address, say=lambda line: None).run()
                _report(label, time.perf_counter() - start, summary, args.workers)
        _local(Path(folder) / "local", args, "with the local cluster's start and stop, this process's first check of files")
        _local(Path(folder) / "again", args, "with the local cluster's start and stop, again")
    subprocess.run([sys.executable, __file__, "--local-only", "--workers", str(args.workers), "--duration",
                    args.duration], check=True)
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


def _local(folder: Path, args, label: str) -> None:
    import raildyn

    folder.mkdir(exist_ok=True)
    study = _study(folder, args.duration)
    start = time.perf_counter()
    summary = raildyn.Study(study, out=folder / "local", workers=args.workers, say=lambda line: None).run()
    _report(label, time.perf_counter() - start, summary, args.workers)


if __name__ == "__main__":
    main()
