"""A Monte Carlo study: the Manchester Wagon at 100 km/h over 20 realisations of the ERRI B176
low-level irregularities of a straight track (studies/straight_irregular_seeds.yaml: seeds 1 to 20
of track.irregularities.seed), then the spread of the results over the seeds: mean, standard
deviation and largest of each figure, and a figure of the car body's lateral displacement of every
run against time with their envelope.

    python examples/study_monte_carlo.py [--out FOLDER] [--workers N | --scheduler ADDRESS] [--resume]

Into FOLDER (default results/straight_irregular_seeds): runs/, summary.csv, study_*.png (each
figure against the seed) and monte_carlo_lateral_displacement.png. Each run is 300 m (10.8 s
simulated), several minutes of wall time; on two cores the study takes about an hour.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import raildyn
from raildyn.plotting import save_figure
from raildyn.units import MM
from study_s_curve import run_study   # the same command line (this folder)

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "straight_irregular_seeds.yaml"
SERIES = "car_body.lateral_displacement [m]"


def envelope_figure(study):
    """Every run's car-body lateral displacement [mm] against time [s], and the envelope over the runs."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(8.0, 4.5), layout="constrained")
    axis = figure.subplots()
    time = study["time [s]"].values
    values = study[SERIES].values / MM
    for row in values:
        axis.plot(time, row, color="0.7", linewidth=0.6)
    axis.plot(time, np.nanmax(values, axis=0), color="tab:red", linewidth=1.2, label="largest over the seeds")
    axis.plot(time, np.nanmin(values, axis=0), color="tab:blue", linewidth=1.2, label="smallest over the seeds")
    axis.set_xlabel("time [s]")
    axis.set_ylabel("car body lateral displacement [mm]")
    axis.set_title(f"{study.attrs['study']}: {values.shape[0]} realisations of the irregularities")
    axis.grid(True, linewidth=0.5)
    axis.legend(loc="best", fontsize="small")
    return figure


def main() -> None:
    summary = run_study(__doc__.splitlines()[0], STUDY, "results/straight_irregular_seeds")
    study = raildyn.load_study(summary.folder)
    completed = study.isel(run=np.flatnonzero(study["status"].values == "completed"))
    print(f"{completed.sizes['run']} of {study.sizes['run']} runs completed")
    for name in [name for name in study.data_vars if name.startswith("max_abs ")]:
        values = completed[name]
        seed = completed["track.irregularities.seed [-]"].sel(run=values.idxmax("run").item()).item()
        print(f"{name}: mean {float(values.mean()):.6g}, standard deviation {float(values.std(ddof=1)):.6g}, "
              f"largest {float(values.max()):.6g} (seed {seed:g})")
    path = save_figure(envelope_figure(study), summary.folder / "monte_carlo_lateral_displacement.png", overwrite=True)
    print(f"figure written to {path}")


if __name__ == "__main__":
    main()
