"""Figures of raildyn objects. Each function returns ``(figure, axes)``; nothing is shown.

matplotlib is imported inside the functions. Figures are built on the Agg canvas directly
(``matplotlib.figure.Figure``), not through pyplot, so no GUI backend and no global figure list are
involved; :func:`save_figure` writes them. Quantities are SI inside; conversions for display (cant
in mm) happen here, with :data:`raildyn.units.MM`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from raildyn.errors import ScenarioError
from raildyn.units import MM

_SAMPLES_PER_SEGMENT = 400


def _new_figure(rows: int, size: tuple[float, float], layout: str | None = "constrained", sharex: bool = False):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=size, layout=layout)
    FigureCanvasAgg(figure)
    return figure, figure.subplots(rows, 1, squeeze=False, sharex=sharex)[:, 0]


def plot_track(track):
    """Plan view (x, y [m], equal aspect, segment joins marked), curvature [1/m] and cant [mm] versus s [m].

    Cant is drawn as the height of the left rail above the right one, cant_base sin(beta_c) [mm]:
    positive on a canted right-hand curve, negative on a canted left-hand curve. Each segment is
    sampled up to just before its end, so jumps at joins show as vertical steps.
    """
    s = np.concatenate(
        [np.linspace(a, np.nextafter(b, a), _SAMPLES_PER_SEGMENT) for a, b in zip(track.joins, track.joins[1:])]
    )
    position = track.position(s)
    joins = track.position(track.joins)
    figure, axes = _new_figure(3, (8.0, 9.0))
    plan, curvature, cant = axes
    plan.plot(position[:, 0], position[:, 1], color="black", linewidth=1.0, label="centreline")
    plan.plot(joins[:, 0], joins[:, 1], "o", color="tab:red", markersize=4, label="segment joins")
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_xlabel("x [m]")
    plan.set_ylabel("y [m]")
    plan.set_title(f"{track.name}: plan view ({track.length:.1f} m)")
    plan.legend(loc="best", fontsize="small")
    curvature.plot(s, track.curvature(s), color="tab:blue")
    curvature.set_ylabel("curvature [1/m]\n(left-hand > 0)")
    cant.plot(s, track.cant_height(s) / MM, color="tab:green")
    cant.set_ylabel("cant [mm]\n(left rail above right)")
    for axis in (curvature, cant):
        axis.set_xlabel("s [m]")
        axis.grid(True, linewidth=0.5)
        for join in track.joins:
            axis.axvline(join, color="0.8", linewidth=0.5, zorder=0)
    return figure, axes


def plot_irregularities(track, segment_length: float | None = None):
    """Each irregularity component [mm] along the track (0 .. length [m]), and the Welch PSD
    [m^2/(rad/m)] of the whole realisation (or measured file) against the target spectrum's
    formula over its band of wavelengths (track/irregularities.py, track/spectra.py), on
    logarithmic axes of the angular wavenumber Omega [rad/m]. ``segment_length`` [m]: Welch's
    segments, default a quarter of the record."""
    from raildyn.track.spectra import COMPONENTS

    model = track.irregularity_model
    if model is None:
        raise ScenarioError(f"track {track.name}: has no irregularities to draw")
    s = np.linspace(0.0, track.length, max(2000, int(track.length / 0.05)))
    values = model.components(s)
    figure = _new_figure(1, (11.0, 10.0))[0]
    figure.clear()
    axes = figure.subplots(len(COMPONENTS), 2, squeeze=False)
    for index, name in enumerate(COMPONENTS):
        along, spectrum = axes[index]
        along.plot(s, values[index] / MM, color="black", linewidth=0.7)
        along.set_ylabel(f"{name} [mm]")
        along.grid(True, linewidth=0.5)
        omega, density = model.psd(name, segment_length)
        keep = omega > 0
        if np.any(model.values[index]):
            spectrum.loglog(omega[keep], density[keep], color="tab:blue", linewidth=0.8, label="realisation (Welch)")
        if model.spectrum is not None and model.wavelengths is not None and np.any(model.values[index]):
            band = np.geomspace(2 * np.pi / model.wavelengths[1], 2 * np.pi / model.wavelengths[0], 200)
            target = model.spectrum.psd(name, band)
            spectrum.loglog(band, target, color="tab:red", linewidth=1.2, label=f"target {model.spectrum.name}")
            spectrum.set_xlim(band[0] / 2, band[-1] * 2)        # the band, and where its edges cut off
            spectrum.set_ylim(target.min() / 100, target.max() * 10)
        spectrum.set_ylabel("PSD [m$^2$/(rad/m)]")
        spectrum.grid(True, which="both", linewidth=0.3)
        if spectrum.has_data():
            spectrum.legend(loc="lower left", fontsize="small")
    axes[-1, 0].set_xlabel("s [m]")
    axes[-1, 1].set_xlabel("angular wavenumber Omega [rad/m] (wavelength 2 pi / Omega)")
    axes[0, 0].set_title(f"{track.name}: {model.description}", fontsize="small")
    axes[0, 1].set_title("one-sided PSD", fontsize="small")
    return figure, axes


def save_figure(figure, path, overwrite: bool = False, png_compression: int | None = None) -> Path:
    """Write ``figure`` to ``path`` (format from the extension), creating parent folders.

    An existing file is kept unless ``overwrite``: :class:`~raildyn.errors.ScenarioError`.
    ``png_compression``: the zlib level 0-9 of a PNG (None: matplotlib's default, 6); a low level
    writes faster and larger files.
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise ScenarioError(f"{path}: exists; pass --overwrite to replace it")
    path.parent.mkdir(parents=True, exist_ok=True)
    options = {} if png_compression is None else {"pil_kwargs": {"compress_level": png_compression}}
    figure.savefig(path, dpi=150, **options)
    return path


def plot_contact_map(roll, lateral_displacement, counts, title: str = ""):
    """Number of contact points (local minima of D) over (beta, Gy), like the paper's Figs 15-18.
    ``counts`` has shape (len(roll), len(lateral_displacement)); axes in mrad and mm."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    figure, (axis,) = _new_figure(1, (7.0, 5.0))
    levels = int(max(counts.max(), 1))
    # as in the paper: one minimum unfilled, more minima darker; no contact at all in red
    colours = ListedColormap(["tab:red", "white", "0.8", "0.55", "0.3", "0.1"][: levels + 1])
    norm = BoundaryNorm(np.arange(-0.5, levels + 1.5), colours.N)
    mesh = axis.pcolormesh(np.asarray(roll) / 1e-3, np.asarray(lateral_displacement) / MM, np.asarray(counts).T,
                           cmap=colours, norm=norm, shading="nearest")
    figure.colorbar(mesh, ax=axis, ticks=range(levels + 1), label="number of local minima")
    axis.set_xlabel("roll beta [mrad]")
    axis.set_ylabel("lateral displacement Gy [mm]")
    axis.set_title(title)
    return figure, (axis,)


def plot_conicity(result, amplitudes, conicity, title: str = ""):
    """Rolling-radius difference and contact-angle difference versus y, and the equivalent
    conicity versus amplitude; ``result`` is a :class:`raildyn.contact.analysis.conicity.RollingRadiusDifference`."""
    figure, axes = _new_figure(3, (7.0, 9.0))
    y = result.lateral_displacement / MM
    axes[0].plot(y, result.rolling_radius_difference / MM, color="black")
    axes[0].set_ylabel("Delta r [mm]")
    axes[1].plot(y, np.degrees(result.contact_angle_difference), color="tab:blue")
    axes[1].set_ylabel("Delta gamma [deg]")
    for axis in axes[:2]:
        axis.set_xlabel("lateral displacement y [mm]")
    axes[2].plot(np.asarray(amplitudes) / MM, conicity, "o-", color="tab:red")
    axes[2].set_xlabel("amplitude [mm]")
    axes[2].set_ylabel("equivalent conicity [-]")
    axes[0].set_title(title)
    for axis in axes:
        axis.grid(True, linewidth=0.5)
    return figure, axes


# ------------------------------------------------------------------------------ simulation results

#: one kilonewton in newtons: forces are drawn in kN
_KN = 1.0e3
#: the figures a results folder holds, by file name (see :func:`save_run_figures`)
RUN_FIGURES = ("lateral_displacement.png", "wheel_forces.png", "contact_positions.png")
_DISTANCE_LABEL = "distance travelled [m]"


def main_body(results) -> str:
    """The body whose lateral displacement stands for the vehicle's (paper Fig 21): the car body,
    else the first bogie or load frame, else the first wheelset (kinds from ``metadata["bodies"]``)."""
    suffix = ".lateral_displacement [m]"
    names = [name[: -len(suffix)] for name in results.names() if name.endswith(suffix)]
    if not names:
        raise ScenarioError("results: no body lateral displacement series to plot")
    kinds = results.metadata.get("bodies") or {}
    for kind in ("car_body", "bogie", "wheelset"):
        for name in names:
            if kinds.get(name) == kind:
                return name
    return "car_body" if "car_body" in names else names[0]


def run_label(results, fallback: str = "run") -> str:
    """Legend text of a run: its folder name and contact method, e.g. ``manchester_s_curve (DIFF)``."""
    folder = results.metadata.get("folder")
    name = Path(folder).name if folder else (results.metadata.get("scenario") or {}).get("name", fallback)
    method = results.metadata.get("contact_method")
    return f"{name} ({method})" if method else name


def _runs(runs, labels):
    """[(label, results)] from one Results or a sequence of them."""
    if hasattr(runs, "series"):
        runs = [runs]
    runs = list(runs)
    if labels is None:
        labels = [run_label(run, f"run {k + 1}") for k, run in enumerate(runs)]
    if len(labels) != len(runs):
        raise ScenarioError(f"plotting: {len(labels)} labels for {len(runs)} runs")
    return list(zip(labels, runs))


def _title(results) -> str:
    scenario = results.metadata.get("scenario") or {}
    text = scenario.get("name", "")
    if not results.success:
        text += f" (stopped: {results.message})" if text else f"stopped: {results.message}"
    return text


def _finish_axes(axes) -> None:
    for axis in axes:
        axis.grid(True, linewidth=0.5)
    axes[-1].set_xlabel(_DISTANCE_LABEL)


def plot_lateral_displacement(runs, body: str | None = None, labels=None):
    """Lateral displacement [mm] of the car body (``body``, default :func:`main_body`) versus
    distance travelled [m], relative to its track frame, like the paper's Fig 21. ``runs``: one
    :class:`~raildyn.results.Results` or several, overlaid (``labels`` default :func:`run_label`)."""
    pairs = _runs(runs, labels)
    body = body or main_body(pairs[0][1])
    figure, (axis,) = _new_figure(1, (8.0, 4.5))
    for label, run in pairs:
        axis.plot(run["distance [m]"], run[f"{body}.lateral_displacement [m]"] / MM, label=label, linewidth=1.0)
    axis.set_ylabel(f"{body} lateral displacement [mm]\n(to the left > 0)")
    axis.set_title(_title(pairs[0][1]) if len(pairs) == 1 else f"{body} lateral displacement")
    axis.legend(loc="best", fontsize="small")
    _finish_axes([axis])
    return figure, (axis,)


def plot_wheel_forces(runs, wheel: str = "wheelset_1.left", labels=None):
    """Vertical force Q and lateral force Y [kN] of the rail on one wheel (``"wheelset_1.left"``)
    versus distance travelled [m], like the paper's Figs 22-23; several runs are overlaid."""
    pairs = _runs(runs, labels)
    figure, axes = _new_figure(2, (8.0, 7.0))
    for label, run in pairs:
        axes[0].plot(run["distance [m]"], run[f"{wheel}.Q [N]"] / _KN, label=label, linewidth=1.0)
        axes[1].plot(run["distance [m]"], run[f"{wheel}.Y [N]"] / _KN, label=label, linewidth=1.0)
    axes[0].set_ylabel(f"{wheel} Q [kN]\n(vertical)")
    axes[1].set_ylabel(f"{wheel} Y [kN]\n(lateral, to the left > 0)")
    axes[0].set_title(_title(pairs[0][1]) if len(pairs) == 1 else f"{wheel} wheel-rail forces")
    axes[0].legend(loc="best", fontsize="small")
    _finish_axes(axes)
    return figure, axes


def plot_contact_positions(results, wheelset: str = "wheelset_1"):
    """Lateral positions [mm] of up to three contact points on the left and right rails (rail_y, in
    the auxiliary frame) and wheels (wheel_y, in the wheelset frame) of one wheelset versus distance
    travelled [m], like the paper's Fig 24; points are drawn as dots since they jump."""
    figure, axes = _new_figure(4, (8.0, 11.0))
    distance = results["distance [m]"]
    markers = ("o", "s", "^")
    for row, (side, surface) in enumerate([(s, f) for s in ("left", "right") for f in ("rail", "wheel")]):
        axis = axes[row]
        for k in range(1, 4):
            name = f"{wheelset}.{side}.contact_{k}.{surface}_y [m]"
            if name in results.series:
                axis.plot(distance, results[name] / MM, markers[k - 1], markersize=1.5, label=f"contact {k}")
        axis.set_ylabel(f"{side} {surface} y [mm]")
        axis.legend(loc="best", fontsize="small", markerscale=3)
    axes[0].set_title(f"{_title(results)}: {wheelset} contact points".lstrip(": "))
    _finish_axes(axes)
    return figure, axes


def plot_comparison(runs, labels=None, body: str | None = None, wheel: str = "wheelset_1.left"):
    """Runs overlaid: car body lateral displacement [mm], Q and Y [kN] of ``wheel`` versus distance."""
    pairs = _runs(runs, labels)
    body = body or main_body(pairs[0][1])
    figure, axes = _new_figure(3, (8.0, 10.0))
    for label, run in pairs:
        distance = run["distance [m]"]
        axes[0].plot(distance, run[f"{body}.lateral_displacement [m]"] / MM, label=label, linewidth=1.0)
        axes[1].plot(distance, run[f"{wheel}.Q [N]"] / _KN, label=label, linewidth=1.0)
        axes[2].plot(distance, run[f"{wheel}.Y [N]"] / _KN, label=label, linewidth=1.0)
    axes[0].set_ylabel(f"{body} lateral\ndisplacement [mm]")
    axes[1].set_ylabel(f"{wheel} Q [kN]")
    axes[2].set_ylabel(f"{wheel} Y [kN]")
    axes[0].set_title("comparison of runs")
    axes[0].legend(loc="best", fontsize="small")
    _finish_axes(axes)
    return figure, axes


def save_run_figures(results, folder, overwrite: bool = False) -> list[Path]:
    """Draw :data:`RUN_FIGURES` of one run into ``folder``; returns their paths. Existing files are
    kept unless ``overwrite`` (:class:`~raildyn.errors.ScenarioError`)."""
    folder = Path(folder)
    existing = [str(folder / name) for name in RUN_FIGURES if (folder / name).exists()]
    if existing and not overwrite:
        raise ScenarioError(f"{existing[0]}: exists; pass --overwrite to replace it")
    figures = (plot_lateral_displacement(results)[0], plot_wheel_forces(results)[0], plot_contact_positions(results)[0])
    return [save_figure(figure, folder / name, overwrite=overwrite) for figure, name in zip(figures, RUN_FIGURES)]


def plot_study_figure(x, y, x_label: str, y_label: str, groups=None, group_label: str = "", lines: bool = True,
                      marked=None, title: str = ""):
    """One figure of a study's runs against one of its parameters: a dot per run (a cross for the
    ``marked`` runs: derailed or failed), coloured by ``groups`` (the values of another parameter,
    ``group_label``), and with ``lines`` one line per group through the largest value at each x
    (over the parameters neither axis nor colour shows). ``x`` numbers, ``y`` numbers (NaN: not
    drawn), ``groups`` any values or None; units are in the labels, values drawn as given."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    groups = np.asarray(groups if groups is not None else [""] * x.size, dtype=object)
    marked = np.zeros(x.size, dtype=bool) if marked is None else np.asarray(marked, dtype=bool)
    figure, (axis,) = _new_figure(1, (8.0, 5.0))
    for index, group in enumerate(dict.fromkeys(groups.tolist())):
        colour = f"C{index % 10}"
        pick = groups == group
        label = f"{group_label} = {group}" if group_label else None
        axis.plot(x[pick & ~marked], y[pick & ~marked], "o", color=colour, markersize=4,
                  label=None if lines else label)
        if lines:
            at = np.unique(x[pick])
            top = [np.nanmax(y[pick & (x == value)]) if np.isfinite(y[pick & (x == value)]).any() else np.nan
                   for value in at]
            axis.plot(at, top, "-", color=colour, linewidth=1.2, label=label)
    if marked.any():
        axis.plot(x[marked], y[marked], "x", color="black", markersize=6, label="derailed or failed")
    axis.set_xlabel(x_label)
    axis.set_ylabel(y_label)
    axis.set_title(title)
    axis.grid(True, linewidth=0.5)
    if axis.get_legend_handles_labels()[0]:
        axis.legend(loc="best", fontsize="small")
    return figure, (axis,)


def plot_curving_sweep(sweep):
    """Quasi-static curving over a sweep (analyses/curving.py): every wheel's Q and Y [kN] and every
    wheelset's angle of attack [mrad] against 1/R [1/km] (or against the speed [km/h])."""
    figure, axes = _new_figure(3, (8.0, 9.0))
    solutions = sweep.solutions
    if sweep.swept == "radius":
        x, label = [1e3 / s.radius for s in solutions], "1/R [1/km]"
    else:
        x, label = [3.6 * s.speed for s in solutions], "speed [km/h]"
    for k, wheel in enumerate(solutions[0].wheels):
        name = f"{wheel.wheelset}.{wheel.side}"
        axes[0].plot(x, [s.wheels[k].Q / 1e3 for s in solutions], "o-", label=name)
        axes[1].plot(x, [s.wheels[k].Y / 1e3 for s in solutions], "o-", label=name)
    for k, wheelset in enumerate(solutions[0].wheelsets):
        axes[2].plot(x, [1e3 * s.wheelsets[k]["angle_of_attack [rad]"] for s in solutions], "o-",
                     label=wheelset["name"])
    for ax, ylabel in zip(axes, ("Q [kN]", "Y [kN]", "angle of attack [mrad]")):
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", ncol=2)
    axes[-1].set_xlabel(label)
    axes[0].set_title("quasi-static curving")
    return figure, axes


def plot_stability(result):
    """Linear stability (analyses/stability.py): the root locus (imaginary part [Hz] against the real
    part [1/s] of every eigenvalue, coloured by speed) and every mode's damping ratio against the
    speed [m/s], the least damped joined, the linear critical speed marked."""
    figure, axes = _new_figure(2, (8.0, 9.0))
    speeds = np.array([s.speed for s in result.sweep])
    for s in result.sweep:
        values = np.array([m.eigenvalue for m in s.modes])
        points = axes[0].scatter(values.real, values.imag / (2 * np.pi), c=np.full(values.size, s.speed), s=6,
                                 vmin=speeds.min(), vmax=speeds.max(), cmap="viridis")
        axes[1].plot(np.full(values.size, s.speed), [m.damping_ratio for m in s.modes], ".", color="0.7", ms=3)
    figure.colorbar(points, ax=axes[0], label="speed [m/s]")
    axes[0].set_xlim(-60, 10)
    axes[0].set_ylim(0, 30)
    axes[0].axvline(0.0, color="k", lw=0.8)
    axes[0].set_xlabel("real part [1/s]")
    axes[0].set_ylabel("frequency [Hz]")
    axes[0].set_title(f"{result.vehicle}: root locus")
    axes[1].plot(speeds, [s.least_damped.damping_ratio for s in result.sweep], "r-", label="least damped")
    axes[1].axhline(0.0, color="k", lw=0.8)
    if result.critical_speed is not None:
        axes[1].axvline(result.critical_speed, color="r", ls="--",
                        label=f"critical {result.critical_speed:.1f} m/s")
    axes[1].set_ylim(-0.2, 1.0)
    axes[1].set_xlabel("speed [m/s]")
    axes[1].set_ylabel("damping ratio [-]")
    axes[1].legend(fontsize="small")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return figure, axes


def plot_ramp_down(result):
    """The ramp-down's bifurcation diagram (analyses/stability.py): each wheelset's largest lateral
    displacement [mm] in each stretch against the stretch's speed [m/s], the hunting threshold
    dashed, the nonlinear critical speed marked."""
    figure, axes = _new_figure(1, (8.0, 4.5))
    axis = axes[0]
    for k, name in enumerate(result.wheelsets):
        axis.plot(result.speeds, result.amplitudes[:, k] / MM, ".-", label=name)
    axis.axhline(result.threshold / MM, color="k", ls="--", lw=0.8, label=f"hunting threshold {result.threshold / MM:g} mm")
    if result.critical_speed is not None:
        axis.axvline(result.critical_speed, color="r", ls="--",
                     label=f"nonlinear critical {result.critical_speed:.1f} m/s")
    axis.set_xlabel("speed [m/s]")
    axis.set_ylabel("largest lateral displacement in a stretch [mm]")
    axis.set_title(f"{result.vehicle}: ramp-down" + ("" if result.success else f" (stopped: {result.message})"))
    axis.legend(fontsize="small")
    axis.grid(True, alpha=0.3)
    return figure, axes


# ------------------------------------------------------------------------------ assessments
#
# The assessment's figures have fixed margins instead of the constrained layout: they are drawn on
# every assessment, and the layout engine took about a third of their drawing time.

def _stacked(rows: int, row_height: float):
    """A figure of ``rows`` axes sharing the x axis, with fixed margins [in]."""
    height = row_height * rows + 1.0
    figure, axes = _new_figure(rows, (8.0, height), layout=None, sharex=True)
    figure.subplots_adjust(left=0.13, right=0.98, top=1 - 0.4 / height, bottom=0.55 / height, hspace=0.12)
    return figure, axes


def _rows(traces: dict, row_of) -> dict:
    """Traces grouped into rows: {row name: [(label, trace), ...]} in the traces' order."""
    rows: dict = {}
    for name, trace in traces.items():
        row, label = row_of(name)
        rows.setdefault(row, []).append((label, trace))
    return rows


def _draw_limits(axis, trace, scale: float, colour="black") -> None:
    """+- the trace's limit (a line that steps where the limit changes), dashed."""
    if trace.limit is not None and trace.x.size:
        for sign in (1.0, -1.0):
            axis.plot(trace.x, sign * trace.limit / scale, "--", color=colour, linewidth=0.8)


def _wheel_rows(assessment, group: str, ylabel: str, scale: float = 1.0, limits: bool = True):
    """One row per wheelset, its left and right wheels' traces of ``group`` against track position."""
    rows = _rows(assessment.traces[group], lambda name: tuple(name.split(".", 1)))
    figure, axes = _stacked(len(rows), 2.2)
    for axis, (wheelset, wheels) in zip(axes, rows.items()):
        for side, trace in wheels:
            axis.plot(trace.x, trace.y / scale, linewidth=0.9, label=side)
        if limits:
            _draw_limits(axis, wheels[0][1], scale)
        axis.set_ylabel(f"{wheelset}\n{ylabel}")
        axis.grid(True, linewidth=0.5)
        axis.legend(loc="upper right", fontsize="small")
    axes[-1].set_xlabel("track position of the wheelset [m]")
    return figure, axes


def plot_assessment_derailment(assessment):
    """(Y/Q)_2m [-] of every wheel against its wheelset's track position [m], one row per
    wheelset, with +- EN 14363's limit dashed (analyses/assessment/derailment.py)."""
    figure, axes = _wheel_rows(assessment, "derailment", "(Y/Q)_2m [-]")
    axes[0].set_title("derailment: 2 m sliding mean of Y/Q, limits dashed")
    return figure, axes


def plot_assessment_track_loading(assessment):
    """sum Y_2m [kN] of every wheelset against its track position [m], with +- Prud'homme's
    limit dashed (analyses/assessment/track_loading.py)."""
    figure, (axis,) = _stacked(1, 3.5)
    for index, (wheelset, trace) in enumerate(assessment.traces["track loading"].items()):
        colour = f"C{index % 10}"
        axis.plot(trace.x, trace.y / _KN, color=colour, linewidth=0.9, label=wheelset)
        _draw_limits(axis, trace, _KN, colour)
    axis.set_ylabel("sum Y_2m [kN]\n(to the left > 0)")
    axis.set_xlabel("track position of the wheelset [m]")
    axis.set_title("track shift: 2 m sliding mean of sum Y, Prud'homme's limits dashed")
    axis.grid(True, linewidth=0.5)
    axis.legend(loc="upper right", fontsize="small")
    return figure, (axis,)


def plot_assessment_wear(assessment):
    """T-gamma [N] of every wheel against its wheelset's track position [m], one row per wheelset
    (analyses/assessment/wear.py)."""
    figure, axes = _wheel_rows(assessment, "wear", "T-gamma [N]", limits=False)
    axes[0].set_title("wear number T-gamma (sum over each wheel's contacts)")
    return figure, axes


def plot_assessment_comfort(assessment):
    """The frequency-weighted car body floor accelerations [m/s^2] against time [s], one row per
    floor point, titled with its N_MV and Sperling's Wz (analyses/assessment/comfort.py)."""
    rows = _rows(assessment.traces["comfort"], lambda name: tuple(name.rsplit(".", 1)))
    values = assessment.figures()
    figure, axes = _stacked(len(rows), 2.4)
    for axis, (point, directions) in zip(axes, rows.items()):
        for _, trace in directions:
            axis.plot(trace.x, trace.y, linewidth=0.7, label=trace.y_name)
        indices = ", ".join(f"{label} {values[f'{point}.{key}']:.2f}" for label, key in
                            (("N_MV", "N_MV [-]"), ("Wz lateral", "Wz_lateral [-]"), ("Wz vertical", "Wz_vertical [-]"))
                            if np.isfinite(values.get(f"{point}.{key}", np.nan)))
        axis.text(0.01, 0.97, f"{point}: {indices}" if indices else point, transform=axis.transAxes,
                  fontsize="small", va="top", bbox={"facecolor": "white", "alpha": 0.8, "linewidth": 0})
        axis.set_ylabel("weighted\nacceleration [m/s^2]")
        axis.grid(True, linewidth=0.5)
        axis.legend(loc="upper right", fontsize="x-small")
    axes[-1].set_xlabel("time [s]")
    return figure, axes


#: the PNGs of an assessment (Assessment.save): file name -> (the group of traces it draws, function)
ASSESSMENT_FIGURES = {
    "assessment_derailment.png": ("derailment", plot_assessment_derailment),
    "assessment_track_loading.png": ("track loading", plot_assessment_track_loading),
    "assessment_wear.png": ("wear", plot_assessment_wear),
    "assessment_comfort.png": ("comfort", plot_assessment_comfort),
}
