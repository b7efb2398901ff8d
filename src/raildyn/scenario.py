"""Scenario files: one YAML file naming a vehicle, a track, a speed, the contact model and the run.

:func:`load_scenario` reads and validates a scenario file and returns a :class:`Scenario` with every
value resolved and in SI; :class:`raildyn.simulation.Simulation` runs it and returns
:class:`~raildyn.results.Results`. The limits and defaults checked here are in :mod:`raildyn.settings`.

Scenario YAML keys (units may be written with the value, e.g. ``"40 km/h"``; a bare number is SI)::

    name: manchester_s_curve  # str; default: the file name without extension
    description: "..."        # str; default ""
    vehicle: ../vehicles/manchester_wagon.yaml
                              # vehicle YAML file, relative to this file (required)
    track: ../tracks/s_curve_r190.yaml
                              # track YAML file, relative to this file (required); the rail profile,
                              # laying angle and gauge of the wheel-rail pair come from the track
    speed: 40 km/h            # forward speed, constant, in [0, 720 km/h] (required); 0 only with run.duration
    contact:                  # optional mapping; every key has a default
      method: DIFF            # contact-point method, one of raildyn.contact.backend_names()
                              # (COMPASS, DIFF, DIST, GRID, SIMPLEX; any case); default DIFF
      creep_model: shen-hedrick-elkins
                              # one of raildyn.contact.forces.creep.CREEP_MODELS (fastsim, kalker-linear,
                              # kalker-saturated, polach, shen-hedrick-elkins); default:
                              # WheelRailSettings' default
      creep_options: {slip_reduction: 0.4}
                              # optional mapping: the creep model's options (bare numbers, SI),
                              # default each model's own; unknown keys and values are refused:
                              #   polach: adhesion_reduction (k_A, in (0, 1]), slip_reduction
                              #     (k_S, in (0, k_A]), friction_ratio (A = mu_inf/mu_0, in (0, 1]),
                              #     friction_decay (B [s/m], >= 0), spin_split (sliding or
                              #     polach-1999); see creep/laws/polach.py
                              #   fastsim: strips, elements (integers >= 2)
                              #   kalker-linear, kalker-saturated, shen-hedrick-elkins: none
                              # (`raildyn run --creep` with another model drops them)
      friction: 0.4           # friction coefficient in [0, 1]; default: WheelRailSettings' (0.4)
      wheel: S1002            # wheel profile: a standard name, or a profile file (a name with an
                              # extension) relative to this file; default S1002
      youngs_modulus: 210 GPa # Young's modulus of wheel and rail, in [1 GPa, 10000 GPa]; default steel's
      poisson: 0.28           # Poisson's ratio in [0, 0.5); default steel's
      normal_damping: 10 s/m  # Hunt-Crossley coefficient c of N = K p^1.5 (1 + c p') [s/m], in
                              # [0, 1000] s/m; default: WheelRailSettings' (10 s/m, see dynamics.py)
      wheelset_spin: quasi-static
                              # quasi-static (moments about the axle balance) or dynamic (a degree
                              # of freedom); default quasi-static (dynamics.py explains)
      patches: region         # region (one Hertz contact per hump of vertical interpenetration in
                              # each region where a wheel lies inside its rail, the same for every
                              # method) or point (one per point the method finds, the paper's);
                              # default region (contact/forces/patches.py explains)
      contact_model: hertz    # the ellipse the creep laws take: hertz (each contact's Hertz
                              # ellipse) or kik-piotrowski (Kik and Piotrowski's equivalent ellipse
                              # of its region of interpenetration, contact/forces/conformal.py);
                              # the normal force stays Hertz's; default hertz
    run:                      # required: exactly one of duration and distance
      duration: 19 s          # simulated time, at least the integrator's first step (0.01 ms)
      distance: 211 m         # or the distance to travel, > 0 (duration = distance / speed, as above)
      start: auto             # track position s [m] of the vehicle frame's origin (x = 0 of the
                              # vehicle file) at t = 0, in [-1000 km, 1000 km]; auto (default): the
                              # rear wheelset at s = 0, i.e. start = -min(wheelset x)
      initial_lateral_displacement: 0 mm
                              # sideways shift of every body at t = 0 (kinematic-oscillation runs),
                              # in [-50 mm, 50 mm]; default 0
    solver:                   # optional; defaults from raildyn.settings.SolverSettings
      method: ROS34PW2        # one of raildyn.settings.SOLVERS (ROS34PW2, RK45, DOP853, BDF,
                              # Radau); default ROS34PW2 (simulation.py compares them)
      rtol: 1e-4              # relative tolerance, in [1e-12, 1]
      atol_position: 1e-7     # absolute tolerance of positions [m, rad], > 0
      atol_velocity: 1e-5     # of velocities [m/s, rad/s], > 0
      atol_spin: 1e-3         # of the wheelsets' spin speeds [rad/s], > 0
      atol_rail_velocity: 1e-4  # of a flexible track's rail-mass velocities [m/s], > 0
      max_step: 10 ms         # largest integration step, > 0
      output_step: 10 ms      # interval of the saved samples, > 0
    derailment:               # optional; defaults from raildyn.settings.DerailmentSettings
      flange_margin: 0.5 mm   # a contact closer than this to the flange tip is derailment, >= 0
      wheel_lift_time: 50 ms  # a wheel without contact for longer derails, > 0
    outputs:                  # optional
      folder: results/manchester_s_curve
                              # results folder, relative to the working folder (not to this file);
                              # default results/<name>. A new folder is made each run: if it
                              # exists, _2, _3 ... is appended (see Simulation.run)
      assessment_series: true # also write the series the assessment needs (raildyn.series):
                              # creepages, creep forces, T-gamma, floor accelerations; default true
      floor_height: 1.2 m     # height of the car body's floor points above the top of rail, > 0;
                              # default the car body's centre of mass height

Every problem is reported at once, one line each, naming the file and the key
(``scenarios/bad.yaml: contact.method: 'DIF' is not one of the allowed values [...]``); problems
inside the vehicle and track files are reported with their own file and key. No key is ignored:
unknown keys are problems, with close-match suggestions.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from raildyn.config import Problems, Section, _suggest, brief, folder_name, open_top
from raildyn.errors import OptionError, ScenarioError
from raildyn.settings import (DEFAULT_OUTPUT_FOLDER, MAX_DURATION, Limit, OutputSettings, scenario_limits,
                              shortest_duration)

@dataclass
class Scenario:
    """A validated scenario, every value resolved and SI (see the module docstring for the keys).

    ``vehicle`` and ``track`` are the loaded :class:`~raildyn.vehicle.Vehicle` and
    :class:`~raildyn.track.Track`; ``pair`` is the :class:`~raildyn.contact.WheelRailPair` placed
    from the track's rail, laying angle and gauge, the scenario's wheel and wheelset_1's radius.
    ``duration`` [s] is always set (from ``distance`` [m] / ``speed`` [m/s] when the file gives a
    distance); ``start`` [m] is resolved (``start_auto`` says whether it was ``auto``).
    """

    name: str
    description: str
    source: Path | None
    vehicle_file: Path
    track_file: Path
    vehicle: Any
    track: Any
    speed: float
    duration: float
    distance: float | None
    start: float
    start_auto: bool
    initial_lateral_displacement: float
    contact_method: str
    creep_model: str
    creep_options: dict
    friction: float
    wheel: str
    youngs_modulus: float
    poisson: float
    normal_damping: float
    wheelset_spin: str
    patches: str
    contact_model: str
    pair: Any
    solver: Any = None
    derailment: Any = None
    output_folder: Path = field(default_factory=lambda: Path("results"))
    outputs: Any = field(default_factory=lambda: OutputSettings())

    def check(self) -> None:
        """Raise :class:`ScenarioError` unless the bounded values lie in the intervals a scenario
        file is checked against (:func:`raildyn.settings.scenario_limits`), every problem on its own
        line. :class:`~raildyn.simulation.Simulation` calls it, so a scenario changed in Python
        (``dataclasses.replace``, attribute assignment) is checked again before it runs."""
        limits = scenario_limits()
        values = {name: (getattr(self, name), unit) for name, unit in _CHECKED.items()}
        if self.solver is not None:
            values["solver.rtol"] = (self.solver.rtol, "")
        lines = []
        for name, (value, unit) in values.items():
            if not limits[name.removeprefix("solver.")].allows(value):
                shown = f"{brief(value)} {unit}".rstrip() if isinstance(value, (int, float)) else brief(value)
                lines.append(f"Scenario.{name}: {shown} must lie in {limits[name.removeprefix('solver.')].text}")
        position = _track_position()
        if not position.allows(self.start):
            lines.append(f"Scenario.start: {brief(self.start)} m must lie in {position.text}")
        if lines:
            raise ScenarioError("\n".join(lines))

    def to_dict(self) -> dict:
        """The resolved scenario as plain JSON-able values (SI; paths as strings)."""
        return {
            "name": self.name,
            "description": self.description,
            "source": None if self.source is None else str(self.source),
            "vehicle": str(self.vehicle_file),
            "track": str(self.track_file),
            "speed [m/s]": self.speed,
            "run": {"duration [s]": self.duration, "distance [m]": self.distance, "start [m]": self.start,
                    "start_auto": self.start_auto,
                    "initial_lateral_displacement [m]": self.initial_lateral_displacement},
            "contact": {"method": self.contact_method, "creep_model": self.creep_model,
                        "creep_options": dict(self.creep_options), "friction": self.friction,
                        "wheel": self.wheel, "rail": str(self.track.rail_resolved),
                        "laying_angle [rad]": self.track.laying_angle, "gauge [m]": self.track.gauge,
                        "nominal_radius [m]": self.pair.nominal_radius, "youngs_modulus [Pa]": self.youngs_modulus,
                        "poisson": self.poisson, "normal_damping [s/m]": self.normal_damping,
                        "wheelset_spin": self.wheelset_spin, "patches": self.patches,
                        "contact_model": self.contact_model},
            "solver": dataclasses.asdict(self.solver),
            "derailment": dataclasses.asdict(self.derailment),
            "outputs": {"folder": str(self.output_folder), **dataclasses.asdict(self.outputs)},
        }

    def summary(self, contact: str | None = None, creep: str | None = None) -> str:
        """One line: vehicle, track, speed, run length, contact model, solver."""
        wheelsets = len(self.vehicle.wheelsets)
        return (f"{self.name}: {self.vehicle.name} ({wheelsets} wheelset{'s' * (wheelsets != 1)}, "
                f"{self.vehicle.total_mass:.0f} kg) on {self.track.name} ({self.track.length:.1f} m) at "
                f"{self.speed * 3.6:.4g} km/h ({self.speed:.4g} m/s) for {self.duration:.4g} s "
                f"({self.speed * self.duration:.1f} m) from s = {self.start:.3f} m; "
                f"{contact or self.contact_method} + {creep or self.creep_model}, friction {self.friction:g}, "
                f"{self.solver.method}; track model: {self.track.model_summary()}")


def _track_position() -> Limit:
    """Where a run may start [m]: within a longest track's length of s = 0 on either side (the
    track runs on straight beyond its ends; farther out a position in metres loses the resolution
    of the contact geometry's micrometres)."""
    from raildyn.track.track import MAX_TRACK_LENGTH

    return Limit(-MAX_TRACK_LENGTH, MAX_TRACK_LENGTH, f"[{-MAX_TRACK_LENGTH:g}, {MAX_TRACK_LENGTH:g}] m")


#: the bounded fields :meth:`Scenario.check` checks, with their SI units
_CHECKED = {"speed": "m/s", "duration": "s", "friction": "", "youngs_modulus": "Pa", "poisson": "",
            "normal_damping": "s/m", "initial_lateral_displacement": "m"}


def _defaults(cls) -> dict:
    return {f.name: f.default for f in dataclasses.fields(cls) if f.default is not dataclasses.MISSING}


def _display(path: Path) -> Path:
    """``path`` with ``..`` folded, as shown in messages (symlinks are not resolved)."""
    return Path(os.path.normpath(path))


def _read_file(top: Section, key: str, loader) -> tuple[Path | None, Any]:
    """(resolved path, loaded object) of a file named at ``key`` relative to the scenario file;
    records a missing file, and the loaded file's own problems, one line each."""
    problems = top.problems
    spec = top.string(key, required=True)
    if spec is None:
        return None, None
    base = Path(problems.source).parent
    try:
        path = _display(base / Path(spec).expanduser())
        found = path.is_file()
    except (OSError, ValueError, RuntimeError) as exc:  # too long, a NUL character, ~user unknown
        problems.add(key, f"{spec!r} is not a usable file name ({exc})")
        return None, None
    if not found:
        problems.add(key, f"file {spec!r} not found (looked for {path}; paths are relative to the scenario file)")
        return path, None
    try:
        return path, loader(path)
    except ScenarioError as exc:
        problems.lines.extend(str(exc).splitlines())
        return path, None


def _number(section: Section, key: str, default: float, **signs) -> float | None:
    """A dimensionless bare number (or ratio such as ``1/40``) at ``key``."""
    count = len(section.problems.lines)
    value = section.quantity(key, "dimensionless", default, **signs)
    if value is None and len(section.problems.lines) > count and section.problems.lines[-1].endswith("allowed: "):
        section.problems.lines[-1] = section.problems.lines[-1][: -len("; allowed: ")] + "; give a bare number"
    return value


def _within(section: Section, key: str, value: float | None, limit: Limit) -> float | None:
    """``value`` if ``limit`` allows it, else None after recording that ``key`` must lie in it."""
    if value is None or limit.allows(value):
        return value
    section.problems.add(section.key_path(key), f"{section.data[key]!r} must lie in {limit.text}")
    return None


def _read_contact(top: Section, source: Path) -> dict:
    from raildyn.contact import backend_names
    from raildyn.contact.forces.creep import CREEP_MODELS
    from raildyn.settings import CONTACT_MODELS, PATCH_MODELS, SPIN_MODELS, WheelRailSettings
    from raildyn.profiles import load_wheel

    defaults = _defaults(WheelRailSettings)
    limits = scenario_limits()
    section = Section(top.raw("contact", {}), top.problems, "contact")
    values = {
        "contact_method": section.choice("method", backend_names(), defaults["contact_method"]),
        "creep_model": section.choice("creep_model", sorted(CREEP_MODELS), defaults["creep_model"]),
        "friction": _within(section, "friction", _number(section, "friction", defaults["friction"]),
                            limits["friction"]),
        "youngs_modulus": _within(section, "youngs_modulus",
                                  section.quantity("youngs_modulus", "pressure", defaults["youngs_modulus"], positive=True),
                                  limits["youngs_modulus"]),
        "poisson": _within(section, "poisson", _number(section, "poisson", defaults["poisson"]), limits["poisson"]),
        "wheelset_spin": section.choice("wheelset_spin", SPIN_MODELS, defaults["wheelset_spin"]),
        "patches": section.choice("patches", PATCH_MODELS, defaults["patches"]),
        "contact_model": section.choice("contact_model", CONTACT_MODELS, defaults["contact_model"]),
    }
    values["creep_options"] = _read_creep_options(section, values["creep_model"])
    values["normal_damping"] = _within(section, "normal_damping",
                                       section.quantity("normal_damping", "inverse speed", defaults["normal_damping"],
                                                        nonnegative=True),
                                       limits["normal_damping"])
    wheel = section.raw("wheel", "S1002")
    values["wheel"] = values["wheel_profile"] = None
    if not isinstance(wheel, str):
        top.problems.add("contact.wheel", f"{wheel!r} must be a wheel profile name or a file path")
    else:
        spec = str(_display(source.parent / wheel)) if Path(wheel).suffix else wheel
        try:
            values["wheel_profile"] = load_wheel(spec, f"{source}: contact.wheel")
            values["wheel"] = spec
        except ScenarioError as exc:
            top.problems.lines.extend(str(exc).splitlines())
        except (OSError, ValueError) as exc:  # a file name too long or with a NUL character
            top.problems.add("contact.wheel", f"{wheel!r} is not a usable profile file name ({exc})")
    section.finish()
    return values


def _read_creep_options(contact: Section, model: str | None) -> dict:
    """``contact.creep_options``: a mapping of the options of the creep model ``model`` (its
    class's ``options``), each checked against its default's type and allowed values, then
    together (the model is built once); every problem recorded with its key."""
    from raildyn.contact.forces.creep import CREEP_MODELS

    section = Section(contact.raw("creep_options", {}), contact.problems, "contact.creep_options")
    if model is None or section.broken:
        return {}
    cls = CREEP_MODELS[model]
    options, well_typed = {}, True
    for key, value in section.data.items():
        if key not in cls.options:
            allowed = sorted(cls.options)
            section.problems.add(section.key_path(str(key)), f"is not an option of creep model {model!r}; allowed: "
                                                             f"{', '.join(allowed) or 'none'}{_suggest(key, allowed)}")
            well_typed = False
            continue
        section.used.add(key)
        try:
            options[key] = cls.check_option(key, value)
        except OptionError as exc:
            section.problems.add(section.key_path(key), str(exc))
            well_typed = False
    if well_typed and options:
        try:
            cls(**options)
        except OptionError as exc:
            section.problems.add(section.path, str(exc))
    return options


def _read_run(top: Section, speed: float | None, vehicle) -> dict:
    section = Section(top.raw("run", None, required=True), top.problems, "run")
    problems = top.problems
    duration = section.quantity("duration", "time", positive=True)
    distance = section.quantity("distance", "length", positive=True)
    given = [key for key in ("duration", "distance") if section.data.get(key) is not None]
    if "run" in top.data and not given and not section.broken:
        problems.add("run", "give exactly one of duration (e.g. '19 s') or distance (e.g. '211 m')")
    elif len(given) == 2:
        problems.add("run", f"give exactly one of duration and distance, not both "
                            f"(duration {section.data['duration']!r}, distance {section.data['distance']!r})")
        duration = None
    elif distance is not None and speed is not None:
        if speed > 0.0:
            duration = distance / speed
        else:
            problems.add("run.distance", f"{section.data['distance']!r} cannot be travelled at speed 0; "
                                         f"give a positive speed or a run.duration")
    key = given[0] if len(given) == 1 else "duration"
    if duration is not None and duration < shortest_duration():
        problems.add(f"run.{key}", f"{section.data.get(key)!r} gives a run of {duration:g} s, shorter than the "
                                   f"integrator's first step {shortest_duration() * 1e3:g} ms")
        duration = None
    elif duration is not None and duration > MAX_DURATION:
        problems.add(f"run.{key}", f"{section.data.get(key)!r} gives a run of {duration:g} s, longer than the "
                                   f"{MAX_DURATION:g} s a run may last")
        duration = None
    start_value = section.raw("start", "auto")
    start, start_auto = None, False
    if isinstance(start_value, str) and start_value.strip().lower() == "auto":
        start_auto = True
        if vehicle is not None:
            start = 0.0 - min(body.x for body in vehicle.wheelsets)  # 0.0 - : no -0.0
    else:
        start = _within(section, "start", section.quantity("start", "length"), _track_position())
        if start is None and problems.lines and "is not a quantity" in problems.lines[-1]:
            problems.lines[-1] += " or auto"
    lateral = _within(section, "initial_lateral_displacement",
                      section.quantity("initial_lateral_displacement", "length", 0.0),
                      scenario_limits()["initial_lateral_displacement"])
    section.finish()
    return {"duration": duration, "distance": distance, "start": start, "start_auto": start_auto,
            "initial_lateral_displacement": lateral}


def _read_solver(top: Section):
    from raildyn.settings import SOLVERS, SolverSettings

    defaults = _defaults(SolverSettings)
    section = Section(top.raw("solver", {}), top.problems, "solver")
    values = {"method": section.choice("method", SOLVERS, defaults["method"])}
    values["rtol"] = _within(section, "rtol", _number(section, "rtol", defaults["rtol"], positive=True),
                             scenario_limits()["rtol"])
    for key in ("atol_position", "atol_velocity", "atol_spin", "atol_rail_velocity"):  # mixed units: bare SI numbers
        values[key] = _number(section, key, defaults[key], positive=True)
    for key in ("max_step", "output_step"):
        values[key] = section.quantity(key, "time", defaults[key], positive=True)
    section.finish()
    return None if None in values.values() else SolverSettings(**values)


def _read_derailment(top: Section):
    from raildyn.settings import DerailmentSettings

    defaults = _defaults(DerailmentSettings)
    section = Section(top.raw("derailment", {}), top.problems, "derailment")
    values = {
        "flange_margin": section.quantity("flange_margin", "length", defaults["flange_margin"], nonnegative=True),
        "wheel_lift_time": section.quantity("wheel_lift_time", "time", defaults["wheel_lift_time"], positive=True),
    }
    section.finish()
    return None if None in values.values() else DerailmentSettings(**values)


#: the most recently placed wheel-rail pairs, by :func:`_pair_key`: placing one builds its profile
#: tables (about 0.2 s), and the runs of a study load many scenarios with the same pair. A pair is
#: not changed once placed (its window tables are a cache of its own), so scenarios may share one
_PAIRS: "OrderedDict[tuple, Any]" = OrderedDict()
_PAIRS_KEPT = 4


def _profile_key(spec) -> tuple | None:
    """What identifies a profile spec: a standard name, or a file with its size and time stamp
    (an edited file is read again); None for anything else (not cached)."""
    if not isinstance(spec, str):
        return None
    if not Path(spec).suffix:
        return ("name", spec.strip().upper())
    try:
        stat = Path(spec).stat()
    except OSError:
        return None
    return ("file", str(Path(spec).resolve()), stat.st_mtime_ns, stat.st_size)


def _pair_key(wheel: str, track, radius: float) -> tuple | None:
    keys = (_profile_key(wheel), _profile_key(track.rail_resolved))
    return None if None in keys else (*keys, track.laying_angle, track.gauge, radius)


def _make_pair(problems: Problems, vehicle, track, wheel: str, wheel_profile):
    """The wheel-rail pair of the run (the same object as an earlier scenario's with the same
    wheel ``wheel``, rail, laying angle, gauge and radius); records why it cannot be built."""
    from raildyn.contact import WheelRailPair

    radii = sorted({body.nominal_radius for body in vehicle.wheelsets})
    if len(radii) > 1:
        problems.add("vehicle", f"{vehicle.source}: the wheelsets have different nominal radii "
                                f"{[round(r, 6) for r in radii]} m; one wheel-rail pair needs one radius")
        return None
    key = _pair_key(wheel, track, radii[0])
    if key is not None and key in _PAIRS:
        _PAIRS.move_to_end(key)
        return _PAIRS[key]
    try:
        pair = WheelRailPair(wheel=wheel_profile, rail=track.rail_profile, laying_angle=math.tan(track.laying_angle),
                             gauge=track.gauge, nominal_radius=radii[0])
    except (OptionError, ScenarioError) as exc:
        problems.add("contact", f"the wheel {wheel_profile.name if hasattr(wheel_profile, 'name') else ''} "
                                f"cannot be placed on the track's rail: {exc}")
        return None
    if key is not None:
        _PAIRS[key] = pair
        while len(_PAIRS) > _PAIRS_KEPT:
            _PAIRS.popitem(last=False)
    return pair


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file (keys in this module's docstring).

    Every problem of the scenario, vehicle and track files is collected and raised together as one
    :class:`~raildyn.errors.ScenarioError`, one line per problem naming the file and the key.
    """
    from raildyn.track import Track
    from raildyn.vehicle import Vehicle

    path, problems, top = open_top(path, "load_scenario", "scenario")
    name = folder_name(top, path.stem, "results folder")
    description = top.text("description", "")
    vehicle_file, vehicle = _read_file(top, "vehicle", Vehicle.from_yaml)
    track_file, track = _read_file(top, "track", Track.from_yaml)
    speed = _within(top, "speed", top.quantity("speed", "speed", required=True, nonnegative=True),
                    scenario_limits()["speed"])
    contact = _read_contact(top, path)
    run = _read_run(top, speed, vehicle)
    solver = _read_solver(top)
    derailment = _read_derailment(top)
    outputs = Section(top.raw("outputs", {}), problems, "outputs")
    folder = outputs.string("folder", DEFAULT_OUTPUT_FOLDER.format(name=name or path.stem))
    output_settings = OutputSettings(assessment_series=outputs.flag("assessment_series", True),
                                     floor_height=outputs.quantity("floor_height", "length", None, positive=True))
    outputs.finish()
    top.finish()
    pair = None
    if vehicle is not None and track is not None and contact["wheel_profile"] is not None:
        pair = _make_pair(problems, vehicle, track, contact["wheel"], contact["wheel_profile"])
    problems.raise_if_any()
    del contact["wheel_profile"]
    return Scenario(name=name, description=description, source=path, vehicle_file=vehicle_file,
                    track_file=track_file, vehicle=vehicle, track=track, speed=speed, pair=pair, solver=solver,
                    derailment=derailment, output_folder=Path(folder), outputs=output_settings, **contact, **run)


