"""Example gallery: figures of the shipped tracks, the contact geometry and a short run.

    python examples/gallery.py FOLDER [--quick] [--only tracks,contact,run] [--duration TIME] [--start S] [--compare]

writes into FOLDER (created; existing figures are replaced):

- ``track_<name>.png``: plan view, curvature and cant of every track in ``tracks/`` (``raildyn track show``);
- ``contact_map_1-40.png``, ``contact_map_1-20.png``: number of contact points over roll and lateral
  displacement at yaw 0, S1002 on UIC60 laid at 1/40 and 1/20 (the paper's Figs 15-18, ``raildyn contact map``);
- ``conicity_1-40.png``, ``conicity_1-20.png``: rolling-radius difference, contact-angle difference
  and equivalent conicity (``raildyn contact conicity``);
- ``run_s_curve/``: the first ``--duration`` (default 0.2 s, 0.05 s with ``--quick``) of
  ``scenarios/manchester_s_curve.yaml``, the Manchester Wagon at 40 km/h with DIFF, from the
  scenario's start (the rear wheelset at s = 0) or from ``--start`` (the track position of the
  vehicle centre [m]): ``lateral_displacement.png``, ``wheel_forces.png``, ``contact_positions.png``
  (the paper's Figs 21-24) beside ``results.csv``; with ``--compare`` the same run with DIST too
  (``run_s_curve_dist/``) and ``compare_diff_dist.png``.

Every figure is made by the ``raildyn`` command line (``raildyn.cli.main``), so the gallery also
shows the commands. Wall time: about half a minute with ``--quick``; the run dominates the
default (roughly 150 s of wall time per simulated second on the straight on an unloaded 2-core
machine, several times more under load, and much more at the abrupt curve entries, so a long
``--duration`` or a start close to the curve with ``--start`` makes a long job). The figures are
not committed; docs/gallery.md explains them.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "manchester_s_curve.yaml"
PARTS = ("tracks", "contact", "run")


def raildyn(*argv) -> None:
    """Run one ``raildyn`` command in this process; stop the gallery if it fails."""
    from raildyn.cli import main

    words = [str(word) for word in argv]
    print("$ raildyn " + " ".join(f'"{w}"' if " " in w else w for w in words), flush=True)
    status = main(words)
    if status != 0:
        raise SystemExit(f"gallery: raildyn {' '.join(words)} exited with status {status}")


def tracks(folder: Path) -> None:
    for track in sorted((ROOT / "tracks").glob("*.yaml")):
        raildyn("track", "show", track, "--out", folder / f"track_{track.stem}.png", "--overwrite")


def contact(folder: Path) -> None:
    for slope in ("1/40", "1/20"):
        tag = slope.replace("/", "-")
        raildyn("contact", "map", "--laying-angle", slope, "--workers", 1, "--out", folder / f"contact_map_{tag}.png",
                "--overwrite")
        raildyn("contact", "conicity", "--laying-angle", slope, "--out", folder / f"conicity_{tag}.png", "--overwrite")


def gallery_scenario(folder: Path, duration: str, start: str) -> Path:
    """The shipped S-curve scenario run for ``duration`` from ``start`` (``auto`` or a track
    position of the vehicle centre), written into ``folder`` with absolute file references."""
    data = yaml.safe_load(SCENARIO.read_text(encoding="utf-8"))
    data["name"] = "s_curve_gallery"
    for key in ("vehicle", "track"):
        data[key] = str((SCENARIO.parent / data[key]).resolve())
    data["run"] = {**data["run"], "duration": duration, "start": start}
    data["run"].pop("distance", None)
    data.pop("outputs", None)
    path = folder / "s_curve_gallery.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def run(folder: Path, duration: str, start: str, compare: bool) -> None:
    scenario = gallery_scenario(folder, duration, start)
    raildyn("run", scenario, "--out", folder / "run_s_curve", "--overwrite", "--no-progress")
    if compare:
        raildyn("run", scenario, "--contact", "DIST", "--out", folder / "run_s_curve_dist", "--overwrite",
                "--no-progress")
        raildyn("compare", folder / "run_s_curve", folder / "run_s_curve_dist", "--out",
                folder / "compare_diff_dist.png", "--overwrite")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="folder for the figures (created)")
    parser.add_argument("--quick", action="store_true", help="a 0.05 s run (about half a minute in all)")
    parser.add_argument("--only", default=",".join(PARTS), help=f"comma-separated parts, of {', '.join(PARTS)}")
    parser.add_argument("--duration", help="simulated time of the run (default 0.2 s, 0.05 s with --quick)")
    parser.add_argument("--start", default="auto", help="track position of the vehicle centre at t = 0, e.g. "
                                                        "'37.2 m' (default auto: the rear wheelset at s = 0)")
    parser.add_argument("--compare", action="store_true", help="also run DIST and draw the comparison")
    args = parser.parse_args(argv)
    parts = [part.strip() for part in args.only.split(",") if part.strip()]
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        parser.error(f"--only: {unknown} not among {list(PARTS)}")
    folder = Path(args.folder)
    folder.mkdir(parents=True, exist_ok=True)
    duration = args.duration or ("0.05 s" if args.quick else "0.2 s")
    started = time.perf_counter()
    if "tracks" in parts:
        tracks(folder)
    if "contact" in parts:
        contact(folder)
    if "run" in parts:
        run(folder, duration, args.start, args.compare)
    figures = sorted(path.relative_to(folder) for path in folder.rglob("*.png"))
    print(f"gallery: {len(figures)} figures in {folder} after {time.perf_counter() - started:.0f} s")
    for path in figures:
        print(f"  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
