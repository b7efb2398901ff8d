"""The ``raildyn`` command line.

Each subcommand is a small function that parses its arguments, calls the public API and prints.
User mistakes (a :class:`~raildyn.errors.RaildynError`) are printed on one line per problem with
no traceback, and the exit status is 2; every numeric option is checked before any work is done.
A run stopped early keeps its samples and exits with 1; a signal before a run has anything to keep
(Ctrl-C, SIGTERM, SIGHUP) exits with 128 + the signal's number (130 for Ctrl-C).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path

import numpy as np

from raildyn.errors import OptionError, RaildynError
from raildyn.progress import TextProgress
from raildyn.signals import Interrupted, describe


def _track_show(args: argparse.Namespace) -> int:
    from raildyn.plotting import plot_track, save_figure
    from raildyn.track import Track

    track = Track.from_yaml(args.file)
    print(track.summary())
    out = Path(args.out) if args.out else Path(args.file).with_suffix(".png").name
    figure, _ = plot_track(track)
    save_figure(figure, out, overwrite=args.overwrite)
    print(f"figure written to {out}")
    if track.irregularity_model is not None:
        from raildyn.plotting import plot_irregularities

        extra = Path(out).with_name(f"{Path(out).stem}_irregularities{Path(out).suffix}")
        figure, _ = plot_irregularities(track)
        save_figure(figure, extra, overwrite=args.overwrite)
        print(f"irregularities and their PSD against the target written to {extra}")
    return 0


def _pair(args: argparse.Namespace):
    from raildyn.contact import WheelRailPair
    from raildyn.units import parse_quantity

    laying_angle = parse_quantity(args.laying_angle, where="--laying-angle")
    return WheelRailPair(wheel=args.wheel, rail=args.rail, laying_angle=laying_angle)


def _positive(args: argparse.Namespace, *names: str) -> None:
    """Refuse a zero or negative value of each integer option ``names`` (dest names)."""
    for name in names:
        value = getattr(args, name)
        if value < 1:
            raise OptionError(f"--{name.replace('_', '-')}: {value} must be a positive integer")


def _output_path(args: argparse.Namespace, default: str) -> Path:
    """The figure path of a command: --out, or ``default`` in the current folder; refuses to
    overwrite an existing file without --overwrite before any work is done."""
    out = Path(args.out) if args.out else Path(default)
    if out.exists() and not args.overwrite:
        raise OptionError(f"{out}: exists; pass --overwrite to replace it")
    return out


def _contact_points(args: argparse.Namespace) -> int:
    import json

    from raildyn.contact import detect
    from raildyn.settings import MAX_PENETRATION
    from raildyn.units import MM, parse_quantity

    pair = _pair(args)
    values = {name: parse_quantity(getattr(args, name), unit, where=f"--{name}")
              for name, unit in (("gy", "length"), ("yaw", "angle"), ("roll", "angle"))}
    gz = parse_quantity(args.gz, "length", where="--gz") if args.gz is not None else None
    points = detect(args.method, pair, values["gy"], values["yaw"], values["roll"], gz, side=args.side)
    deepest = max((p.penetration for p in points), default=0.0)
    if deepest > MAX_PENETRATION:
        raise OptionError(f"--gz: {args.gz!r} puts the wheel {deepest / MM:.0f} mm into the rail, beyond the "
                          f"{MAX_PENETRATION / MM:g} mm a steel contact can take; give a higher Gz, or leave "
                          f"--gz out to lower the wheel until it touches")
    if args.json:
        print(json.dumps([p.__dict__ for p in points], indent=2))
        return 0
    print(f"{args.method.upper()} contact points, {pair!r}, {args.side} wheel, Gy = {values['gy'] / MM:g} mm, "
          f"yaw = {values['yaw']:g} rad, roll = {values['roll']:g} rad")
    if not points:
        print("no contact: the wheel is off the rail's domain")
        return 0
    print(f"{'wheel x':>9} {'wheel y':>9} {'rail x':>9} {'rail y':>9} {'rail z':>8} {'pen.':>8} {'angle':>7} {'radius':>9}")
    print(f"{'[mm]':>9} {'[mm]':>9} {'[mm]':>9} {'[mm]':>9} {'[mm]':>8} {'[mm]':>8} {'[deg]':>7} {'[mm]':>9}")
    for p in points:
        print(f"{p.wheel_x / MM:9.3f} {p.wheel_y / MM:9.3f} {p.rail_x / MM:9.3f} {p.rail_y / MM:9.3f} "
              f"{p.rail_z / MM:8.3f} {p.penetration / MM:8.4f} {np.degrees(p.contact_angle):7.2f} "
              f"{p.rolling_radius / MM:9.3f}")
    return 0


def _contact_compare(args: argparse.Namespace) -> int:
    from raildyn.contact.analysis import metrics

    _positive(args, "samples", "grid_stride", "workers")
    if not np.isfinite(args.tolerance) or args.tolerance <= 0.0:
        raise OptionError(f"--tolerance: {args.tolerance} must be a positive number of mm")
    pair = _pair(args)
    methods = [m.strip().upper() for m in args.methods.split(",") if m.strip()]
    la = pair.laying_angle
    paper_key = min(metrics.PAPER_TABLE_10["DIST"], key=lambda k: abs(k - la))
    print(f"raildyn contact compare: {pair!r}; {args.samples} random configurations in the Table 9 ranges, "
          f"tolerance {args.tolerance} mm, reference DIFF")
    ref_time, results = metrics.compare_methods(pair, methods, args.samples, args.tolerance * 1e-3, seed=args.seed)
    print("\nTable 10: global error e_AB against DIFF (eq 61) [%]")
    print(f"{'method':>9} {'raildyn':>9} {'paper':>7}   {'max matched distance [mm]':>26}")
    for r in results:
        paper = metrics.PAPER_TABLE_10.get(r.method, {}).get(paper_key)
        print(f"{r.method:>9} {100 * r.global_error:9.3f} {paper if paper is not None else '-':>7}   "
              f"{r.max_matched_distance * 1e3:26.4f}")
    print("\nTable 11: mean time per configuration (this run, batched) [s]")
    print(f"{'method':>9} {'raildyn':>12} {'paper (P4 3 GHz)':>17}")
    for name, seconds in [("DIFF", ref_time)] + [(r.method, r.time_per_configuration) for r in results]:
        print(f"{name:>9} {seconds:12.3e} {metrics.PAPER_TABLE_11.get(name, '-'):>17}")
    alpha, beta, gy = (axis[:: args.grid_stride] for axis in metrics.table_1_axes())
    A, B, G = np.meshgrid(alpha, beta, gy, indexing="ij")
    print(f"\nTable 2: contact points per configuration over the Table 1 grid ({A.size} configurations"
          f"{', every ' + str(args.grid_stride) + 'th value per axis' if args.grid_stride > 1 else ''}), DIFF")
    counts = metrics.contact_counts(pair, G.ravel(), A.ravel(), B.ravel(), workers=args.workers,
                                    progress=TextProgress("Table 2"))
    share = np.bincount(counts, minlength=5) / counts.size * 100
    paper2 = metrics.PAPER_TABLE_2[paper_key]
    print(f"{'points':>7} {'configurations':>15} {'raildyn [%]':>12} {'paper [%]':>10}")
    for k in range(1, max(len(share), 5)):
        if k < len(share) and (share[k] > 0 or k in paper2):
            print(f"{k:>7} {int(np.sum(counts == k)):>15} {share[k]:12.4f} {paper2.get(k, 0.0):>10}")
    if share[0] > 0:
        print(f"{0:>7} {int(np.sum(counts == 0)):>15} {share[0]:12.4f} {'-':>10}   (no contact found)")
    return 0


def _contact_map(args: argparse.Namespace) -> int:
    from raildyn.contact.analysis import metrics
    from raildyn.plotting import plot_contact_map, save_figure
    from raildyn.units import parse_quantity

    _positive(args, "workers")
    pair = _pair(args)
    yaw = parse_quantity(args.yaw, "angle", where="--yaw")
    out = _output_path(args, f"contact_map_{args.laying_angle.replace('/', '-')}_yaw{yaw:g}.png")
    _, beta, gy = metrics.table_1_axes()
    B, G = np.meshgrid(beta, gy, indexing="ij")
    counts = metrics.contact_counts(pair, G.ravel(), yaw, B.ravel(), workers=args.workers).reshape(B.shape)
    shares = np.bincount(counts.ravel()) / counts.size * 100
    print(f"{pair!r}, yaw = {yaw:g} rad: " + ", ".join(f"{k} points {s:.2f} %" for k, s in enumerate(shares) if s))
    figure, _ = plot_contact_map(beta, gy, counts, title=f"local minima, laying angle {args.laying_angle}, yaw {yaw:g} rad")
    save_figure(figure, out, overwrite=args.overwrite)
    print(f"figure written to {out}")
    return 0


def _contact_conicity(args: argparse.Namespace) -> int:
    from raildyn.contact.analysis.conicity import equivalent_conicity, rolling_radius_difference
    from raildyn.plotting import plot_conicity, save_figure
    from raildyn.units import MM

    pair = _pair(args)
    out = _output_path(args, f"conicity_{args.laying_angle.replace('/', '-')}.png")
    y = np.linspace(-12 * MM, 12 * MM, 481)
    result = rolling_radius_difference(pair, y, method=args.method)
    amplitudes = np.arange(1, 11) * MM
    conicity = equivalent_conicity(y, result.rolling_radius_difference, amplitudes)
    print(f"{pair!r}; roll solved so both wheels touch; {args.method.upper()}")
    print(f"{'y [mm]':>8} {'Delta r [mm]':>13} {'Delta gamma [deg]':>18} {'roll [mrad]':>12}")
    for k in range(0, y.size, 20):
        print(f"{y[k] / MM:8.2f} {result.rolling_radius_difference[k] / MM:13.4f} "
              f"{np.degrees(result.contact_angle_difference[k]):18.3f} {result.roll[k] * 1e3:12.4f}")
    print("equivalent conicity by harmonic linearisation of Delta r:")
    print("  " + "  ".join(f"A={a / MM:g} mm: {c:.4f}" for a, c in zip(amplitudes, conicity)))
    figure, _ = plot_conicity(result, amplitudes, conicity, title=f"S1002/UIC60-type pair: {pair!r}")
    save_figure(figure, out, overwrite=args.overwrite)
    print(f"figure written to {out}")
    return 0


def _nn_train(args: argparse.Namespace) -> int:
    from raildyn.contact.nn.backend import default_weights, save_model
    from raildyn.contact.nn.training import train_model

    _positive(args, "samples")
    hidden = _hidden_sizes(args.hidden)
    pair = _pair(args)
    out = Path(args.out) if args.out else default_weights(pair)
    if out.exists() and not args.overwrite:
        raise OptionError(f"--out: {out} exists (the shipped weights if --out is not given); "
                          f"name a new file or add --overwrite")
    model, report = train_model(pair, hidden, args.samples, args.seed,
                                progress=lambda line: print(line, flush=True),
                                data_progress=TextProgress("DIFF over the Table 3 grid"))
    for k, row in report.items():
        r = row["result"]
        print(f"k={k}: sets {row['sizes']} of {row['available']}, {r.epochs} epochs in {r.seconds:.0f} s "
              f"({r.stop_reason}), E_k(1 mm) = {100 * row['E_k']:.3f} %")
    save_model(model, out)
    print(f"weights written to {out}")
    return 0


#: the numbers of contact points k the NN backend has a network for
NETWORK_POINTS = (1, 2, 3)


def _hidden_sizes(text: str):
    """--hidden: "N" for every network or "k:N,k:N" per number of points k (k in
    :data:`NETWORK_POINTS`, N >= 1)."""
    try:
        sizes = int(text) if ":" not in text else {int(k): int(n) for k, n in (item.split(":") for item in text.split(","))}
    except ValueError:
        raise OptionError(f"--hidden: {text!r} is not N or k:N,k:N (e.g. 25 or 1:60,2:40)") from None
    for k in sizes if isinstance(sizes, dict) else ():
        _network_points(k, f"--hidden: {text!r}: k = {k}")
    _neurons(text, sizes.values() if isinstance(sizes, dict) else [sizes])
    return sizes


def _network_points(k: int, where: str) -> None:
    if k not in NETWORK_POINTS:
        raise OptionError(f"{where} is not one of the networks' numbers of contact points {list(NETWORK_POINTS)}")


def _neurons(text: str, sizes) -> None:
    """Refuse a hidden layer of fewer than one neuron (``text``: the --hidden option as given)."""
    if min(sizes) < 1:
        raise OptionError(f"--hidden: {text!r}: {min(sizes)} hidden neurons; a network needs at least 1")


def _nn_evaluate(args: argparse.Namespace) -> int:
    from raildyn.contact.nn.training import evaluation_lines

    _positive(args, "samples")
    for line in evaluation_lines(_pair(args), args.weights, args.samples, TextProgress("DIFF reference data")):
        print(line, flush=True)
    return 0


def _nn_sweep(args: argparse.Namespace) -> int:
    from raildyn.contact.nn.training import hidden_sweep

    _network_points(args.points, f"--points: {args.points}")
    _positive(args, "samples")
    try:
        sizes = [int(v) for v in args.hidden.split(",")]
    except ValueError:
        raise OptionError(f"--hidden: {args.hidden!r} is not a comma-separated list of integers (e.g. 5,10,15)") from None
    _neurons(args.hidden, sizes)
    print(f"E_k on the test set (1 mm) against hidden neurons, k = {args.points}, {args.samples} training samples")
    for size, error, seconds in hidden_sweep(_pair(args), args.points, sizes, args.samples, args.seed):
        print(f"hidden {size:3d}: E_k = {100 * error:7.3f} %   ({seconds:.0f} s)", flush=True)
    return 0


#: the contact method of a scenario that names none (raildyn.settings.WheelRailSettings' default,
#: which a test checks; read here without importing the contact layer, before anything compiles)
DEFAULT_CONTACT_METHOD = "DIFF"
#: what the first run's notice says of the compilation's length
FIRST_RUN_NOTICE = "about 40 s on two cores, 70 s on one"


def _run(args: argparse.Namespace) -> int:
    """``raildyn run``: on a first run the notice comes first, and the kernels' compilation in two
    processes starts before the scenario is loaded (its own imports and set-up overlap it)."""
    from raildyn._compiled.first_compile import TwoProcessCompile, recorded_methods
    from raildyn._compiled.kernel_cache import kernels_compiled

    compiling = []
    method = args.contact or _scenario_contact_method(args.scenario)
    if method in recorded_methods() and not kernels_compiled(f"run-{method}"):
        _first_run_notice(method)
        compiling.append(TwoProcessCompile(method))
    try:
        return _run_scenario(args, compiling)
    finally:
        for started in compiling:
            started.stop()


def _first_run_notice(method: str) -> None:
    print(f"raildyn: the first run of {method} since raildyn was installed or updated compiles "
          f"its kernels now, once ({FIRST_RUN_NOTICE}); later runs start at once", flush=True)


def _scenario_contact_method(path: str) -> str | None:
    """The scenario file's contact method (``contact.method``, else the default of
    :class:`~raildyn.settings.WheelRailSettings`), read before the scenario is loaded; None when
    the file does not say it plainly (the scenario's own reading then reports any mistake)."""
    from raildyn.config import load_yaml

    try:
        data = load_yaml(path)
    except RaildynError:
        return None
    contact = data.get("contact", {}) if isinstance(data, dict) else None
    method = contact.get("method", DEFAULT_CONTACT_METHOD) if isinstance(contact, dict) else None
    return method if isinstance(method, str) else None


def _run_scenario(args: argparse.Namespace, compiling: list) -> int:
    """``raildyn run``'s work once the first-run compilation (``compiling``: the one started, if
    any; one started here for the run's own method is added) has started."""
    import dataclasses

    from raildyn._compiled.first_compile import TwoProcessCompile
    from raildyn._compiled.kernel_cache import kernels_compiled, mark_compiled

    from raildyn.plotting import save_run_figures
    from raildyn.scenario import load_scenario
    from raildyn.settings import MAX_DURATION, shortest_duration
    from raildyn.simulation import Simulation
    from raildyn.units import parse_quantity

    scenario = load_scenario(args.scenario)
    if args.duration is not None:
        duration = parse_quantity(args.duration, "time", where="--duration")
        if not duration > 0.0:
            raise OptionError(f"--duration: {args.duration!r} must be positive")
        if duration < shortest_duration():
            raise OptionError(f"--duration: {args.duration!r} is shorter than the integrator's first step "
                              f"{shortest_duration() * 1e3:g} ms")
        if duration > MAX_DURATION:
            raise OptionError(f"--duration: {args.duration!r} is longer than the {MAX_DURATION:g} s a run may last")
        scenario = dataclasses.replace(scenario, duration=duration, distance=None)
    if args.speed is not None:
        speed = parse_quantity(args.speed, "speed", where="--speed")
        if not speed > 0.0:
            raise OptionError(f"--speed: {args.speed!r} must be positive")
        # a run given by its distance keeps the distance; one given by its duration, the duration
        duration = scenario.distance / speed if scenario.distance is not None else scenario.duration
        scenario = dataclasses.replace(scenario, speed=speed, duration=duration)
    simulation = Simulation(scenario, contact=args.contact, creep=args.creep)
    kernels = f"run-{simulation.contact_method}"
    if not kernels_compiled(kernels) and not any(c.method == simulation.contact_method for c in compiling):
        for started in compiling:   # the file's method was not the run's (a spelling the scenario reads)
            started.stop()
        _first_run_notice(simulation.contact_method)
        compiling.append(TwoProcessCompile(simulation.contact_method))
    print(simulation.summary(), flush=True)
    for started in compiling:
        if started.started and started.method == simulation.contact_method:
            print(f"raildyn: kernels compiled in {started.finish():.0f} s, in two processes", flush=True)
    results = simulation.run(progress=not args.no_progress, out=args.out if args.out else True,
                             overwrite=args.overwrite)
    if results["time [s]"].size:
        mark_compiled(kernels)
    folder = Path(results.metadata["folder"])
    if results["time [s]"].size:
        save_run_figures(results, folder, overwrite=args.overwrite)
    print(f"results written to {folder}")
    if results["time [s]"].size and scenario.outputs.assessment_series:
        _assess_run(results, folder)
    meta = results.metadata
    wall, simulated = meta.get("wall_time_s"), meta.get("simulated_time_s")
    if wall is not None and simulated:
        print(f"wall time {wall:.1f} s for {simulated:.3f} s simulated: {wall / simulated:.2f} s per simulated second "
              f"(set-up before it {meta.get('setup_time_s', 0.0):.1f} s, with any compilation of kernels)")
    if not results.success:
        print(f"raildyn: run stopped: {results.message}", file=sys.stderr)
        return 1
    return 0


def _assess_run(results, folder: Path) -> None:
    """The assessment of a finished run (passenger class), saved beside its results; a run too
    short or too odd to assess says why in one line and keeps its results."""
    from raildyn.analyses.assessment import assess

    try:
        assessment = assess(results)
        assessment.save(folder, overwrite=True)      # the folder is the run's own: cleared before it
    except RaildynError as exc:
        print(f"raildyn: no assessment: {exc}", file=sys.stderr)
        return
    print(f"assessment ({assessment.vehicle_class}): {assessment.verdict_text()}; written to {folder / 'assessment.md'} "
          f"(raildyn assess {folder} for the table)")


def _assess(args: argparse.Namespace) -> int:
    from raildyn.analyses.assessment import assess
    from raildyn.analyses.assessment.report import summary_lines

    results = _load_results(args.results)
    assessment = assess(results, args.vehicle_class)
    paths = assessment.save(args.results, overwrite=args.overwrite)
    if args.json:
        print(assessment.to_json())
    else:
        print("\n".join(summary_lines(assessment)))
    print(f"assessment written to {paths[1]} ({len(paths)} files)", file=sys.stderr if args.json else sys.stdout)
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from raildyn.study import Study

    if args.workers is not None:
        _positive(args, "workers")
    study = Study(args.study, out=args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                  overwrite=args.overwrite, progress=not args.no_progress, say=lambda line: print(line, flush=True))
    summary = study.run()
    if not summary.success:
        print(f"raildyn: not every run completed: {summary.message} (status and message of each in "
              f"{summary.folder / 'summary.csv'})", file=sys.stderr)
        return 1
    return 0


def _load_results(folder: str):
    from raildyn.results import Results

    return Results.load(folder)


def _plot(args: argparse.Namespace) -> int:
    from raildyn.plotting import RUN_FIGURES, save_run_figures
    from raildyn.study.folder import is_study_folder

    if is_study_folder(args.results):
        from raildyn.study.plots import save_study_figures

        paths = save_study_figures(args.results, args.out, overwrite=args.overwrite)
        print(f"{len(paths)} figures written to {Path(args.out) if args.out else Path(args.results)}: "
              f"{', '.join(path.name for path in paths)}")
        return 0
    results = _load_results(args.results)
    # the figures of a results folder are drawn from its results.csv, so redrawing them there
    # replaces them; into another folder, existing files are kept unless --overwrite
    out = Path(args.out) if args.out else Path(args.results)
    same = out.resolve() == Path(args.results).resolve()
    try:
        paths = save_run_figures(results, out, overwrite=args.overwrite or same)
    except KeyError as exc:
        raise OptionError(f"{args.results}: {exc.args[0]}") from None
    print(f"{len(paths)} figures written to {out}: {', '.join(RUN_FIGURES)}")
    return 0


def _compare(args: argparse.Namespace) -> int:
    from raildyn.plotting import plot_comparison, run_label, save_figure
    from raildyn.results import compare_results

    if len(args.results) < 2:
        raise OptionError("compare: give at least two results folders")
    out = _output_path(args, "compare.png")
    runs = [_load_results(folder) for folder in args.results]
    labels = [run_label(run, Path(folder).name) for run, folder in zip(runs, args.results)]
    if len(set(labels)) < len(labels):
        labels = [f"{label} [{k + 1}]" for k, label in enumerate(labels)]
    try:
        rows = compare_results(runs)
        figure, _ = plot_comparison(runs, labels)
    except KeyError as exc:
        raise OptionError(f"compare: {exc.args[0]}") from None
    print(f"RMS difference against {labels[0]} (on its distance samples, where the runs overlap):")
    width = max(len(label) for label in labels)
    print(f"{'run':<{width}} {'samples':>8} {'lateral [mm]':>13} {'Q [% peak]':>11} {'Y [% peak]':>11}")
    for label, row in zip(labels, rows):
        print(f"{label:<{width}} {row['samples']:>8d} {row['lateral_displacement [mm]']:13.4f} "
              f"{row['Q [%]']:11.3f} {row['Y [%]']:11.3f}")
    save_figure(figure, out, overwrite=args.overwrite)
    print(f"figure written to {out}")
    _compare_assessments(runs, labels)
    return 0


def _compare_assessments(runs, labels) -> None:
    """The runs' assessments side by side, if every run can be assessed; else one line saying why."""
    from raildyn.analyses.assessment import assess
    from raildyn.analyses.assessment.report import comparison_table

    assessments = []
    for run, label in zip(runs, labels):
        try:
            assessments.append(assess(run))
        except RaildynError as exc:
            print(f"no assessment to compare: {label}: {str(exc).splitlines()[0]}")
            return
    print("\nassessment (passenger class; the worst of each figure over the run):")
    print("\n".join(comparison_table(assessments, labels)))


def _curving(args: argparse.Namespace) -> int:
    import json
    import math

    from raildyn import curving
    from raildyn.scenario import load_scenario
    from raildyn.units import parse_quantity

    def values(text, dimension, option):
        return [parse_quantity(part.strip(), dimension, where=option) for part in text.split(",")]

    radius = values(args.radius, "length", "--radius") if args.radius else None
    speed = values(args.speed, "speed", "--speed") if args.speed else None
    if radius is not None and any(not r > 0 for r in radius):
        raise OptionError(f"--radius: {args.radius!r} is not allowed; a curve radius must be positive (e.g. 190 m)")
    if speed is not None and any(not v > 0 for v in speed):
        raise OptionError(f"--speed: {args.speed!r} is not allowed; the speed must be positive (e.g. 40 km/h)")
    scenario = load_scenario(args.scenario)
    cant = None
    if args.cant is not None:
        height = parse_quantity(args.cant, "length", where="--cant")
        if not abs(height) < scenario.track.cant_base:
            raise OptionError(f"--cant: {args.cant!r} is not allowed; the cant height must be smaller than the "
                              f"cant base {scenario.track.cant_base * 1e3:g} mm")
        cant = math.asin(height / scenario.track.cant_base)
    sweep = any(v is not None and len(v) > 1 for v in (radius, speed))
    out = _output_path(args, "curving.png") if sweep else None
    one = (lambda v: v[0] if v is not None and len(v) == 1 else v)
    result = curving(scenario, radius=one(radius), speed=one(speed), cant=cant, hand=args.hand,
                     contact=args.contact, creep=args.creep)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print(result.table())
    if out is not None:
        from raildyn.plotting import save_figure

        figure, _ = result.plot()
        save_figure(figure, out, overwrite=args.overwrite)
        if not args.json:
            print(f"figure written to {out}")
    return 0


def _stability(args: argparse.Namespace) -> int:
    import json

    from raildyn import stability
    from raildyn.analyses.stability import speed_range
    from raildyn.plotting import save_figure
    from raildyn.units import parse_quantity

    if args.ramp_down:
        return _ramp_down(args)
    speeds = speed_range(args.speeds)
    amplitude = (parse_quantity(args.conicity_amplitude, "length", where="--conicity-amplitude")
                 if args.conicity_amplitude is not None else None)
    out = Path(args.out) if args.out else None
    if out is not None and out.exists() and any(out.iterdir()) and not args.overwrite:
        raise OptionError(f"--out: {out} exists and is not empty; choose another folder or pass --overwrite")
    result = stability(args.scenario, speeds, amplitude, contact=args.contact, creep=args.creep)
    data = result.to_dict()
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(result.table())
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "stability.json").write_text(json.dumps(data, indent=2))
        figure, _ = result.plot()
        save_figure(figure, out / "stability.png", overwrite=True)
        if not args.json:
            print(f"stability.json and stability.png written to {out}")
    return 0


def _ramp_down(args: argparse.Namespace) -> int:
    import json

    from raildyn.analyses.stability import ramp_down
    from raildyn.plotting import save_figure
    from raildyn.units import parse_quantity

    values = {}
    for name, option, dimension in (("from_speed", "--from", "speed"), ("to_speed", "--to", "speed"),
                                    ("deceleration", "--deceleration", "acceleration"), ("kick", "--kick", "length")):
        text = getattr(args, name)
        if text is None and name != "kick":
            raise OptionError(f"{option}: required with --ramp-down (e.g. --from 80m/s --to 10m/s "
                              f"--deceleration 0.5m/s^2)")
        values[name] = parse_quantity(text, dimension, where=option) if text is not None else 5e-3
    out = Path(args.out) if args.out else None
    if out is not None and out.exists() and any(out.iterdir()) and not args.overwrite:
        raise OptionError(f"--out: {out} exists and is not empty; choose another folder or pass --overwrite")
    result = ramp_down(args.scenario, values["from_speed"], values["to_speed"], values["deceleration"],
                       values["kick"], contact=args.contact, creep=args.creep)
    data = result.to_dict()
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(f"{'speed [m/s]':>11} " + " ".join(f"{name + ' [mm]':>16}" for name in result.wheelsets))
        for speed, row in zip(result.speeds, result.amplitudes):
            print(f"{speed:11.2f} " + " ".join(f"{1e3 * value:16.3f}" for value in row))
        print("nonlinear critical speed: " + (f"{result.critical_speed:.2f} m/s" if result.critical_speed is not None
                                              else "not found (no limit cycle died out in the ramp)")
              + ("" if result.success else f"; run stopped: {result.message}"))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "ramp_down.json").write_text(json.dumps(data, indent=2))
        figure, _ = result.plot()
        save_figure(figure, out / "ramp_down.png", overwrite=True)
        if not args.json:
            print(f"ramp_down.json and ramp_down.png written to {out}")
    return 0 if result.success else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="raildyn", description="Railway vehicle dynamics simulator.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    track = commands.add_parser("track", help="track geometry").add_subparsers(dest="action", required=True)
    show = track.add_parser("show", help="print a track's segments and draw plan view, curvature and cant versus s; "
                                        "with irregularities also them along s and their Welch PSD against the target")
    show.add_argument("file", help="track YAML file")
    show.add_argument("--out", help="PNG file to write (default: <track name>.png in the current folder)")
    show.add_argument("--overwrite", action="store_true", help="replace the PNG file if it exists")
    show.set_defaults(handler=_track_show)

    contact = commands.add_parser("contact", help="wheel-rail contact geometry").add_subparsers(dest="action", required=True)

    def pair_options(sub, figure: bool = False):
        sub.add_argument("--laying-angle", default="1/40", help="rail inclination as a slope (default 1/40)")
        sub.add_argument("--wheel", default="S1002", help="wheel profile name or file (default S1002)")
        sub.add_argument("--rail", default="UIC60", help="rail profile name or file (default UIC60)")
        if figure:
            sub.add_argument("--out", help="PNG file to write")
            sub.add_argument("--overwrite", action="store_true", help="replace the PNG file if it exists")

    points = contact.add_parser("points", help="contact points of one wheel in one configuration")
    pair_options(points)
    points.add_argument("--method", default="DIFF", help="contact method (default DIFF)")
    points.add_argument("--gy", default="0 mm", help="lateral displacement Gy, e.g. 3mm")
    points.add_argument("--yaw", default="0", help="yaw angle alpha [rad unless a unit is given]")
    points.add_argument("--roll", default="0", help="roll angle beta [rad unless a unit is given]")
    points.add_argument("--gz", default=None, help="vertical position Gz (default: lowered until it touches)")
    points.add_argument("--side", default="left", help="left or right wheel")
    points.add_argument("--json", action="store_true", help="print JSON (SI units)")
    points.set_defaults(handler=_contact_points)

    compare = contact.add_parser("compare", help="the paper's Tables 10, 11 and 2")
    pair_options(compare)
    compare.add_argument("--samples", type=int, default=2000, help="configurations for Tables 10 and 11")
    compare.add_argument("--methods", default="DIST,GRID,SIMPLEX,COMPASS", help="methods compared with DIFF")
    compare.add_argument("--tolerance", type=float, default=2.0, help="matching tolerance [mm] (default 2)")
    compare.add_argument("--grid-stride", type=int, default=1, help="use every k-th value of each Table 1 axis")
    compare.add_argument("--workers", type=int, default=2, help="processes for the Table 2 count")
    compare.add_argument("--seed", type=int, default=0, help="random seed of the Table 9 sample")
    compare.set_defaults(handler=_contact_compare)

    cmap = contact.add_parser("map", help="number of minima over (beta, gy), like Figs 15-18")
    pair_options(cmap, figure=True)
    cmap.add_argument("--yaw", default="0", help="yaw angle alpha (default 0)")
    cmap.add_argument("--workers", type=int, default=2, help="processes")
    cmap.set_defaults(handler=_contact_map)

    conicity = contact.add_parser("conicity", help="rolling-radius difference and equivalent conicity")
    pair_options(conicity, figure=True)
    conicity.add_argument("--method", default="DIFF", help="contact method (default DIFF)")
    conicity.set_defaults(handler=_contact_conicity)

    nn = commands.add_parser("nn", help="the neural-network contact backend").add_subparsers(dest="action", required=True)
    nn_train = nn.add_parser("train", help="train the NN networks on DIFF over the Table 3 grid (section 4)")
    pair_options(nn_train)
    nn_train.add_argument("--out", help="weights file (default: the shipped file of the laying angle)")
    nn_train.add_argument("--overwrite", action="store_true", help="replace an existing weights file")
    nn_train.add_argument("--hidden", default="1:90,2:50,3:40",
                          help="hidden neurons: N for every network or k:N,... per network (default 1:90,2:50,3:40)")
    nn_train.add_argument("--samples", type=int, default=30000, help="training configurations per network")
    nn_train.add_argument("--seed", type=int, default=0, help="random seed of the sets and initial weights")
    nn_train.set_defaults(handler=_nn_train)
    nn_evaluate = nn.add_parser("evaluate", help="E_k, E_NN, Ec and e_DNN of NN weights (Tables 5, 7, 10)")
    pair_options(nn_evaluate)
    nn_evaluate.add_argument("--weights", help="weights file (default: the shipped file of the laying angle)")
    nn_evaluate.add_argument("--samples", type=int, default=2000, help="Table 9 configurations for e_DNN")
    nn_evaluate.set_defaults(handler=_nn_evaluate)
    nn_sweep = nn.add_parser("sweep", help="test error against hidden neurons (Fig 19)")
    pair_options(nn_sweep)
    nn_sweep.add_argument("--points", type=int, default=1, help="network of k points (default 1)")
    nn_sweep.add_argument("--hidden", default="5,10,15,20,25,30,35,40", help="hidden sizes, comma separated")
    nn_sweep.add_argument("--samples", type=int, default=10000, help="training configurations")
    nn_sweep.add_argument("--seed", type=int, default=0, help="random seed")
    nn_sweep.set_defaults(handler=_nn_sweep)

    run = commands.add_parser("run", help="run a scenario and save results and figures into a new folder")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--contact", help="contact method, overrides contact.method (e.g. DIFF, DIST)")
    run.add_argument("--creep", help="creep model, overrides contact.creep_model (e.g. polach)")
    run.add_argument("--out", help="results folder (default: the scenario's outputs.folder, with _2, _3 ... "
                                   "appended if it exists)")
    run.add_argument("--overwrite", action="store_true", help="write into an existing results folder")
    run.add_argument("--duration", help="simulated time, overrides run.duration / run.distance (e.g. '2 s')")
    run.add_argument("--speed", help="speed, overrides the scenario's (e.g. '100 km/h'); a run.distance is kept")
    run.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    run.set_defaults(handler=_run)

    assess = commands.add_parser("assess", help="the verdicts of a run: derailment, track loading, wear, comfort "
                                               "(EN 14363, EN 12299), written to assessment.json / .md")
    assess.add_argument("results", help="results folder written by raildyn run")
    assess.add_argument("--vehicle-class", choices=("passenger", "freight"), default="passenger",
                        help="sets Prud'homme's factor of the track-shift limit (default passenger)")
    assess.add_argument("--json", action="store_true", help="print the assessment as JSON (SI units in the keys)")
    assess.add_argument("--overwrite", action="store_true", help="replace an assessment already in the folder")
    assess.set_defaults(handler=_assess)

    sweep = commands.add_parser("sweep", help="a study: the runs of a study file (parameter sweep, Monte Carlo) "
                                              "on a Dask cluster, into one folder with summary.csv")
    sweep.add_argument("study", help="study YAML file")
    sweep.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the machine's cores)")
    sweep.add_argument("--scheduler", help="address of a running Dask scheduler (e.g. tcp://host:8786) instead of "
                                           "a local cluster")
    sweep.add_argument("--out", help="study folder (default: the study file's outputs.folder, results/<name>)")
    sweep.add_argument("--resume", action="store_true", help="make only the runs the folder lacks or that failed")
    sweep.add_argument("--overwrite", action="store_true", help="replace the study the folder holds")
    sweep.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    sweep.set_defaults(handler=_sweep)

    plot = commands.add_parser("plot", help="redraw the figures of a results folder or of a study folder")
    plot.add_argument("results", help="results folder written by raildyn run, or study folder written by raildyn sweep")
    plot.add_argument("--out", help="folder for the figures (default: the results folder, whose figures are replaced)")
    plot.add_argument("--overwrite", action="store_true", help="replace figures in --out if they exist")
    plot.set_defaults(handler=_plot)

    runs_compare = commands.add_parser("compare", help="overlay runs and print RMS differences against the first")
    runs_compare.add_argument("results", nargs="+", help="two or more results folders")
    runs_compare.add_argument("--out", help="PNG file to write (default compare.png in the current folder)")
    runs_compare.add_argument("--overwrite", action="store_true", help="replace the PNG file if it exists")
    runs_compare.set_defaults(handler=_compare)

    curving = commands.add_parser("curving", help="quasi-static curving: the steady state on a constant curve")
    curving.add_argument("scenario", help="scenario YAML file (vehicle, contact model; radius and speed defaults)")
    curving.add_argument("--radius", help="curve radius, or several comma separated for a sweep (e.g. 190 m; "
                                          "default: the scenario track's sharpest curve)")
    curving.add_argument("--speed", help="speed, or several comma separated (e.g. 40 km/h; default the scenario's)")
    curving.add_argument("--cant", help="cant height of the outer rail (e.g. 100 mm; default the curve's)")
    curving.add_argument("--hand", choices=("left", "right"), help="hand of the curve (default the curve's)")
    curving.add_argument("--contact", help="contact method, overrides contact.method")
    curving.add_argument("--creep", help="creep model, overrides contact.creep_model")
    curving.add_argument("--json", action="store_true", help="print JSON (SI units in the keys)")
    curving.add_argument("--out", help="figure of a sweep (default curving.png)")
    curving.add_argument("--overwrite", action="store_true", help="replace the figure if it exists")
    curving.set_defaults(handler=_curving)

    stab = commands.add_parser("stability", help="linear stability: eigenvalues on straight track over speeds")
    stab.add_argument("scenario", help="scenario YAML file")
    stab.add_argument("--speeds", default="10:100:2", help="start:stop:step in m/s (or with a unit), or a list "
                                                         "(default 10:100:2)")
    stab.add_argument("--conicity-amplitude", help="also report the equivalent conicity at this amplitude (e.g. 3 mm)")
    stab.add_argument("--contact", help="contact method, overrides contact.method")
    stab.add_argument("--creep", help="creep model, overrides contact.creep_model")
    stab.add_argument("--json", action="store_true", help="print JSON (SI units in the keys)")
    stab.add_argument("--out", help="folder for stability.json and stability.png (with --ramp-down ramp_down.json and ramp_down.png)")
    stab.add_argument("--overwrite", action="store_true", help="write into a non-empty --out folder")
    stab.add_argument("--ramp-down", action="store_true",
                      help="nonlinear critical speed: a kicked run decelerating from --from to --to")
    stab.add_argument("--from", dest="from_speed", help="ramp's top speed (e.g. 80 m/s)")
    stab.add_argument("--to", dest="to_speed", help="ramp's end speed (e.g. 10 m/s)")
    stab.add_argument("--deceleration", help="ramp's deceleration (e.g. 0.5 m/s^2)")
    stab.add_argument("--kick", help="initial lateral shift of every body (default 5 mm)")
    stab.set_defaults(handler=_stability)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``raildyn`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.handler(args)
    except RaildynError as exc:
        for line in str(exc).splitlines():
            print(f"raildyn: error: {line}", file=sys.stderr)
        return 2
    except Interrupted as exc:
        print(f"raildyn: interrupted ({describe(exc.signal_name)})", file=sys.stderr)
        return 128 + signal.Signals[exc.signal_name].value
    except KeyboardInterrupt:
        print("raildyn: interrupted", file=sys.stderr)
        return 130


def command() -> None:
    """The ``raildyn`` console script: :func:`main`, then the process ends at once, without
    Python's freeing of every object it made (after a first run the kernels compiled in this
    process take 1.5 s to free, after a later run 0.4 s). Every file is closed and every helper
    process stopped when :func:`main` returns; stdout and stderr are flushed here. An unexpected
    exception ends the process as usual, with its traceback."""
    status = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


if __name__ == "__main__":
    command()
