"""A parameter sweep: the Manchester Wagon through the paper's S-curve at three speeds and three
friction coefficients (studies/s_curve_speed_friction.yaml, 9 runs of 150 m), then the largest
|Y/Q| of the leading wheels and the largest car-body lateral displacement against speed, one line
per friction coefficient.

    python examples/study_s_curve.py [--out FOLDER] [--workers N | --scheduler ADDRESS] [--resume]

The runs go into FOLDER/runs/ (default results/s_curve_speed_friction), the table into
FOLDER/summary.csv and the figures into FOLDER/study_*.png (what ``raildyn sweep`` and
``raildyn plot`` do). Each run is a few minutes of wall time (more under load); on two cores the
study takes about half an hour. ``--resume`` makes only the runs a stopped study left.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import raildyn
from raildyn.study.plots import save_study_figures

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "s_curve_speed_friction.yaml"


def run_study(description: str, study: Path, default_out: str):
    """Make the study of an example's command line (--study, default ``study``; --out, default
    ``default_out``; --workers or --scheduler; --resume) and write its figures (those of
    ``raildyn plot``); returns the :class:`raildyn.study.StudySummary`. study_monte_carlo.py uses it too."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--study", default=str(study), help="study file (default %(default)s)")
    parser.add_argument("--out", help=f"study folder (default {default_out})")
    parser.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the cores)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--resume", action="store_true", help="make only the runs the folder lacks")
    args = parser.parse_args()
    summary = raildyn.Study(args.study, out=args.out, workers=args.workers, scheduler=args.scheduler,
                            resume=args.resume, progress=True).run()
    for path in save_study_figures(summary.folder):
        print(f"figure written to {path}")
    return summary


def main() -> None:
    summary = run_study(__doc__.splitlines()[0], STUDY, "results/s_curve_speed_friction")
    study = raildyn.load_study(summary.folder)
    table = study[["max_abs wheelset_1.left.Y/Q [-]", "max_abs wheelset_1.right.Y/Q [-]"]].to_dataframe()
    print(table.to_string())


if __name__ == "__main__":
    main()
