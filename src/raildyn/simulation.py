"""Running a scenario: static equilibrium, time integration, derailment checks, results.

``Simulation(scenario, contact="DIFF").run()`` returns :class:`~raildyn.results.Results` with the
series :mod:`raildyn.series` names (SI; the unit in brackets): positions of the bodies, wheel-rail
forces Q, Y and contact points, and with ``outputs.assessment_series`` (the default) what the
assessment needs (creepages, creep forces, T-gamma, the car body's floor accelerations). The
metadata's ``assessment_inputs`` hold the run's constants the assessment takes: friction, the
wheel's steepest flange angle, the static wheel loads, the speed, the track's sections and the
floor points.

Integration: a variable-step method, driven step by step so that every accepted step can be
checked and the run interrupted. The equations are stiff: the wheelsets bounce on the Hertz
contacts at about 1500 rad/s, and the creep forces damp the lateral, yaw and spin motions at rates
proportional to 1/V -- about 2000 1/s laterally and 5000 1/s for the spin (2 f_11 r0^2 / (I_y V))
at 40 km/h. The methods:

- ``ROS34PW2`` (default; rosenbrock.py): a linearly implicit Rosenbrock-W method of order 3 whose
  finite-difference Jacobian is reused for hundreds of steps -- a W-method keeps its order with
  any such matrix, so the Jacobian only has to hold the stiff contact modes. Where nothing changes
  fast (straight track, steady curving) its steps reach ``max_step``; where contacts come and go
  they shrink to 1-2 ms (docs/theory.md says what holds them there). Measured on the S-curve with DIFF
  (19 s): 6,876 steps, 39,063 right-hand sides, 95 Jacobians; it agrees with RK45 to 0.02 mm
  in the car body and 0.7 % of the peak Q and Y.
- ``RK45`` (explicit Dormand-Prince, also ``DOP853``): no Jacobian; its steps are limited by
  stability to 1-2.5 ms everywhere (the contact bounce) and shrink as 1/V at low speed. The same
  S-curve run: 7,775 steps, 58,559 right-hand sides.
- ``BDF`` or ``Radau`` (scipy, Newton-implicit): each change of the contact set makes their Newton
  iteration fail and recompute the Jacobian (48 right-hand sides each on the Manchester Wagon): for
  the first 0.5 s of the wagon on straight track, BDF needed 16,138 right-hand sides and Radau
  28,953, ROS34PW2 about 250.

Outputs are sampled every ``output_step`` from the solver's dense output. A run stops cleanly --
keeping everything computed so far, ``success`` False and a message -- on derailment (a wheel's
contact beyond its flange tip, a wheel lifted off for longer than ``wheel_lift_time``), on a wheel
sunk deeper into its rail than :data:`~raildyn.settings.MAX_PENETRATION` (a mass or stiffness in the
wrong unit), on a failed contact search, on a solver failure, or on a signal (Ctrl-C, SIGTERM,
SIGHUP: :mod:`raildyn.signals`). A run with a results folder streams its samples into it as they
are computed (:class:`~raildyn.results.ResultsWriter`), so a stop of any kind keeps them on disk.
"""

from __future__ import annotations

import time as _time
from pathlib import Path
from typing import Callable

import numpy as np

from raildyn.dynamics import Assembly, VehicleModel
from raildyn.errors import ContactError, OptionError, ScenarioError, SolverError
from raildyn.progress import TextProgress
from raildyn.results import Results, ResultsWriter, clear_run_files
from raildyn.rosenbrock import ROS34PW2
from raildyn.scenario import Scenario
from raildyn.series import Sampler, series_names
from raildyn.settings import (IMPLICIT, MAX_PENETRATION, DerailmentSettings, OutputSettings, SolverSettings,
                              WheelRailSettings)
from raildyn.signals import Interrupted, StopRequest, describe
from raildyn.units import MM


#: ROS34PW2's Jacobian ages (accepted steps) on a real track: re-estimated after this many, and
#: after a rejection once this many old (rosenbrock.py; the ideal track's 400 and 50). Equal: every
#: 40 accepted steps and not on rejections, which on a real track come from the contacts (1 s of
#: the S-curve entry, right-hand sides with the contact damping 10 s/m | 1 s/m: 40/10 4,978 |
#: 34,769; 40/25 4,732 | 27,678; 40/40 4,697 | 25,675; 60/30 5,056 | 26,937)
REAL_TRACK_JACOBIAN_AGE = 40
REAL_TRACK_MIN_JACOBIAN_AGE = 40


class Derailment(SolverError):
    """The vehicle derailed; the message says which wheel, where and why."""


class ImplausibleMotion(SolverError):
    """A wheel sank deeper into its rail than steel can (:data:`~raildyn.settings.MAX_PENETRATION`)."""


class Integration:
    """Time integration of a :class:`VehicleModel` with output sampling and derailment checks."""

    def __init__(self, model: VehicleModel, solver: SolverSettings, derailment: DerailmentSettings,
                 outputs: OutputSettings | None = None, atol: np.ndarray | None = None,
                 solver_options: dict | None = None):
        self.model = model
        self.solver = solver
        self.derailment = derailment
        #: per-component absolute tolerances replacing :meth:`tolerances` in the error norm (the
        #: finite-difference steps of ROS34PW2's Jacobian stay :meth:`tolerances`), or None
        self.atol = atol
        #: keywords for ROS34PW2 (its Jacobian's ages; other methods ignore them)
        self.solver_options = dict(solver_options or {})
        outputs = outputs or OutputSettings()
        self.sampler = Sampler(model, outputs.assessment_series, outputs.floor_height)
        self.names = self.sampler.names
        self.rows: list[np.ndarray] = []
        self._lifted = np.zeros((model.a.wheelsets.size, 2))
        self.steps = 0
        self.solver_object = None
        self._flange_tip = model.wr.pair.flange_tip()

    def check(self, t: float, record: dict, step: float) -> None:
        """Raise :class:`ImplausibleMotion` if a wheel sinks into its rail beyond
        :data:`~raildyn.settings.MAX_PENETRATION`, :class:`Derailment` if a wheel climbs over its
        flange or stays lifted."""
        a = self.model.a
        names = [a.names[i] for i in a.wheelsets]
        penetration = record["penetration"]
        if penetration.size and np.max(penetration) > MAX_PENETRATION:
            k = int(np.argmax(penetration))
            raise ImplausibleMotion(
                f"implausible motion at t = {t:.3f} s: {names[record['wheelset'][k]]} "
                f"{'right' if record['right'][k] else 'left'} wheel {penetration[k] / MM:.1f} mm deep in its rail, "
                f"beyond the {MAX_PENETRATION / MM:g} mm a steel contact can take (a mass or stiffness in the wrong unit?)")
        # each wheel (2 j + 1 the right one of wheelset j): in contact, and its contact nearest the flange tip
        wheels = 2 * a.wheelsets.size
        touching = record["normal_force"] > 0
        wheel = (2 * record["wheelset"] + record["right"])[touching]
        in_contact = np.bincount(wheel, minlength=wheels) > 0
        nearest = np.full(wheels, np.inf)
        np.minimum.at(nearest, wheel, np.abs(record["wheel"][touching, 1]))
        lifted = self._lifted.reshape(wheels)
        lifted[in_contact] = 0.0
        lifted[~in_contact] += step
        climbing = in_contact & (nearest < self._flange_tip + self.derailment.flange_margin)
        off = ~in_contact & (lifted > self.derailment.wheel_lift_time)
        if climbing.any() or off.any():
            i = int(np.argmax(climbing | off))           # the first such wheel, wheelset by wheelset
            where = (f"derailment at t = {t:.3f} s, distance {self.model.distance(t):.2f} m: {names[i // 2]} "
                     f"{'right' if i % 2 else 'left'} wheel ")
            if climbing[i]:
                raise Derailment(where + f"in contact {1e3 * (nearest[i] - self._flange_tip):.2f} mm from its flange "
                                         f"tip (flange climb)")
            raise Derailment(where + f"without contact for {lifted[i]:.3f} s (wheel lift)")

    def tolerances(self) -> np.ndarray:
        """The absolute tolerance of each state component, from the solver settings."""
        model, settings = self.model, self.solver
        n = model.a.size
        half = model.track_states // 2   # a flexible track's rail masses: positions, then velocities
        return np.concatenate([np.full(6 * n, settings.atol_position), np.full(6 * n, settings.atol_velocity),
                               np.full(model.spin_states, settings.atol_spin), np.full(half, settings.atol_position),
                               np.full(half, settings.atol_rail_velocity)])

    def run(self, state: np.ndarray, duration: float, progress=None, writer: ResultsWriter | None = None,
            stop: StopRequest | None = None, resume=None) -> tuple[bool, str]:
        """Integrate from t = 0 for ``duration`` [s]; returns (success, message). Rows accumulate
        in ``self.rows`` as the run goes, and go to ``writer`` as they are computed, so an
        interrupted or failed run keeps them. ``stop`` is armed here: a signal is checked between
        steps (the run stops at the next one), a second signal stops it at once. ``resume``: the
        ROS34PW2 solver of an integration that this one continues (from its final state), whose
        step size, Jacobian and the Jacobian's age it starts with (other methods start afresh)."""
        import scipy.integrate

        model, settings = self.model, self.solver
        steps = self.tolerances()
        atol = steps if self.atol is None else self.atol
        method = ROS34PW2 if settings.method == "ROS34PW2" else getattr(scipy.integrate, settings.method)
        carried = {}
        if settings.method == "ROS34PW2":
            carried.update(self.rosenbrock_options(steps))
            carried.update(self.solver_options)
            if isinstance(resume, ROS34PW2):
                carried.update(jacobian=resume.J, jacobian_age0=resume._age)
        first_step = (resume.next_step if isinstance(resume, ROS34PW2) and settings.method == "ROS34PW2"
                      else settings.first_step)
        solver = method(
            model.accelerations, 0.0, state, duration, rtol=settings.rtol, atol=atol, max_step=settings.max_step,
            first_step=first_step,
            **({"jac_sparsity": self.jacobian_sparsity()} if settings.method in IMPLICIT else {}), **carried)
        self.solver_object = solver
        next_output = 0.0
        t = 0.0
        if writer is not None:
            writer.start(self.names)
        if stop is not None:
            stop.arm()
        try:
            while True:
                while next_output <= solver.t + 1e-12 and next_output <= duration + 1e-12:
                    sample_state = state if next_output == 0.0 else solver.dense_output()(next_output)
                    record: dict = {}
                    derivative = model.accelerations(next_output, sample_state, record)
                    row = self.sampler.sample(next_output, sample_state, record, derivative)
                    self.rows.append(row)
                    if writer is not None:
                        try:
                            writer.append(row)
                        except OSError as exc:
                            return False, f"the results could not be written at t = {next_output:.3f} s: {exc}"
                    self.check(next_output, record, settings.output_step)
                    if progress:
                        progress(min(next_output / duration, 1.0))
                    next_output += settings.output_step
                if solver.status != "running":
                    break
                if stop is not None and stop.signal_name is not None:
                    return False, _interrupted(solver.t, stop.heed())
                t = solver.t
                message = solver.step()
                self.steps += 1
                if solver.status == "failed":
                    return False, f"the solver failed at t = {t:.4f} s: {message}"
                if not np.all(np.isfinite(solver.y)):
                    return False, f"the solution became non-finite at t = {solver.t:.4f} s"
        except (Derailment, ImplausibleMotion) as exc:
            return False, str(exc)
        except ContactError as exc:
            return False, f"contact search failed at t = {t:.4f} s: {exc}"
        except (KeyboardInterrupt, SystemError) as exc:
            if not (isinstance(exc, KeyboardInterrupt) or (stop is not None and stop.caused(exc))):
                raise
            name = stop.heed() if stop is not None and stop.signal_name else "SIGINT"
            return False, _interrupted(t, name)
        return True, "completed"

    def rosenbrock_options(self, atol) -> dict:
        """ROS34PW2's options (rosenbrock.py): finite-difference steps of the tolerances' size; on
        irregular track the stages' df/dt term (the rails move under the wheels with time); on a
        real track (irregular or flexible) a Jacobian re-estimated every REAL_TRACK_JACOBIAN_AGE
        accepted steps instead of 400, since the contact stiffnesses follow the fluctuating wheel
        loads (the ideal track's runs keep their settings, and so their results). On every track a
        stage's trial state that the contact cannot take (ContactError: a wheelset turned beyond
        the search's range) rejects the attempt instead of ending the run."""
        model = self.model
        options = {"difference_step": atol, "trial_errors": (ContactError,)}
        if model.irregular:
            options["time_derivative"] = True
        if model.irregular or model.track_states:
            options.update(jacobian_age=REAL_TRACK_JACOBIAN_AGE, min_jacobian_age=REAL_TRACK_MIN_JACOBIAN_AGE)
        return options

    def jacobian_sparsity(self) -> np.ndarray:
        """Which state components can change which derivatives: each body's motion depends on the
        bodies it is connected to by an element, its rotation rates also on its own x and x' (the
        frame's rotation V kappa(s)), and a dynamic spin on its wheelset's motion; the held degrees
        of freedom on nothing."""
        a = self.model.a
        n, w = a.size, self.model.spin_states
        coupled = np.eye(n, dtype=bool)
        for pairs in (a.bushing_bodies, a.stop_bodies, a.spring_bodies):
            for i, j in pairs:
                coupled[i, j] = coupled[j, i] = True
        body = np.eye(6, dtype=bool)
        body[3:6, 0] = True
        dv = np.kron(coupled, np.ones((6, 6), dtype=bool))
        sparsity = np.zeros((12 * n + w, 12 * n + w), dtype=bool)
        sparsity[: 6 * n, 6 * n: 12 * n] = np.kron(np.eye(n, dtype=bool), body)  # q' = v - frame rotation
        sparsity[: 6 * n, : 6 * n] = np.kron(np.eye(n, dtype=bool), body & ~np.eye(6, dtype=bool))
        sparsity[6 * n: 12 * n, : 12 * n] = np.hstack([dv, dv])
        for k, i in enumerate(a.wheelsets[:w]):
            rows = slice(6 * n + 6 * i, 6 * n + 6 * i + 6)
            sparsity[rows, 12 * n + k] = True
            sparsity[12 * n + k, 6 * i: 6 * i + 6] = True
            sparsity[12 * n + k, 6 * n + 6 * i: 6 * n + 6 * i + 6] = True
            sparsity[12 * n + k, 12 * n + k] = True
        # degrees of freedom held at zero neither change nor are changed
        held = np.r_[np.ravel(self.model.locked), np.ravel(self.model.locked), np.zeros(w, dtype=bool)]
        sparsity[held, :] = sparsity[:, held] = False
        extra = self.model.track_states
        if not extra:
            return sparsity
        # a flexible track's rail masses under wheelset j (track/flexibility.py's layout): their
        # positions' rates are their velocities; their accelerations depend on their own states
        # and wheelset j's (the contact force); wheelset j's accelerations (and spin) on them
        base = sparsity.shape[0]
        full = np.zeros((base + extra,) * 2, dtype=bool)
        full[:base, :base] = sparsity
        half = extra // 2
        for j, i in enumerate(a.wheelsets):
            position = base + 4 * j + np.arange(4)
            velocity = position + half
            rail = np.r_[position, velocity]
            body = np.r_[6 * i + np.arange(6), 6 * n + 6 * i + np.arange(6)]
            driven = np.r_[6 * n + 6 * i + np.arange(6), [12 * n + j] if j < w else []].astype(int)
            full[position, velocity] = True
            full[np.ix_(velocity, np.r_[rail, body])] = True
            full[np.ix_(driven, rail)] = True
        keep = np.r_[~held, np.ones(extra, dtype=bool)]
        return full & keep[:, None] & keep[None, :]

    def counters(self) -> dict:
        """The solver's work: accepted steps, right-hand sides it evaluated, Jacobians, LU factorisations."""
        solver = self.solver_object
        return {"steps": self.steps, "solver_rhs_evaluations": getattr(solver, "nfev", 0),
                "jacobians": getattr(solver, "njev", 0), "lu_decompositions": getattr(solver, "nlu", 0)}

    def results(self, success: bool, message: str, metadata: dict) -> Results:
        table = np.vstack(self.rows) if self.rows else np.zeros((0, len(self.names)))
        return Results({n: table[:, k] for k, n in enumerate(self.names)}, metadata, success, message)


def _interrupted(t: float, signal_name: str) -> str:
    return f"interrupted at t = {t:.3f} s ({describe(signal_name)}); results up to then are kept"


def simulate(assembly: Assembly, track, wheel_rail: WheelRailSettings, speed: float, duration: float, start: float,
             solver: SolverSettings | None = None, derailment: DerailmentSettings | None = None,
             initial_lateral_displacement: float = 0.0, progress=None, metadata: dict | None = None,
             writer: ResultsWriter | None = None, stop: StopRequest | None = None,
             outputs: OutputSettings | None = None) -> Results:
    """Static equilibrium, then integration for ``duration`` [s] at ``speed`` [m/s] from ``start``
    (track position [m] of the vehicle frame's origin at t = 0). The metadata's ``setup_time_s``
    [s] is the static equilibrium's wall time with, on the first run after an install, the
    compilation of the kernels; ``wall_time_s`` [s] and ``wall_per_simulated`` [-] are the
    integration's alone. ``initial_lateral_displacement``
    [m] shifts the whole vehicle sideways at t = 0, seated on the rails (vertical equilibrium solved
    there), for kinematic-oscillation runs. ``writer`` and ``stop``: :meth:`Integration.run`;
    ``outputs``: which series (:class:`~raildyn.settings.OutputSettings`). The metadata's
    ``assessment_inputs`` (:func:`assessment_inputs`) are written as soon as the static
    equilibrium is known, so that a run stopped early keeps them."""
    solver = solver or SolverSettings()
    derailment = derailment or DerailmentSettings()
    model = VehicleModel(assembly, track, wheel_rail, speed, start)
    setup = _time.perf_counter()
    state = model.static_equilibrium(lateral_displacement=initial_lateral_displacement)
    static: dict = {}
    creep, model.creep_enabled = model.creep_enabled, False
    model.accelerations(0.0, state, static)
    model.creep_enabled = creep
    model.accelerations(0.0, state, {})     # with the creep forces: every kernel of the run is now compiled
    wall = _time.perf_counter()
    setup = wall - setup
    integration = Integration(model, solver, derailment, outputs)
    inputs = assessment_inputs(model, static, integration.sampler.floor_points)
    if writer is not None:
        writer.metadata["assessment_inputs"] = inputs
    success, message = integration.run(state, duration, progress, writer, stop)
    wall = _time.perf_counter() - wall
    simulated = integration.rows[-1][0] if integration.rows else 0.0
    meta = {"contact_method": wheel_rail.contact_method, "creep_model": wheel_rail.creep_model, **(metadata or {}),
            "setup_time_s": setup, "wall_time_s": wall, "simulated_time_s": simulated,
            "wall_per_simulated": wall / simulated if simulated else None,
            "rhs_evaluations": model.evaluations, "contact_points_found": model.points_found,
            "hertz_contacts": model.contacts_used, "solver": solver.method, **integration.counters(),
            "assessment_inputs": inputs}
    return integration.results(success, message, meta)


def assessment_inputs(model: VehicleModel, static: dict, floor_points: list[str]) -> dict:
    """The constants of a run that the assessment takes (SI, units in the keys): the friction
    coefficient, the wheel's steepest flange angle (Nadal's gamma), each wheel's static load Q0
    (its Q in the static equilibrium at the start, from ``static``, the contact record of that
    state without creep forces), the speed, the track's sections and the floor points' names."""
    a = model.a
    loads = {}
    for j, i in enumerate(a.wheelsets):
        for right, side in ((False, "left"), (True, "right")):
            pick = (static["wheelset"] == j) & (static["right"] == right)
            loads[f"{a.names[i]}.{side}"] = float(static["force_aux"][pick, 2].sum())
    return {"friction [-]": model.wr.friction, "max_flange_angle [rad]": model.wr.pair.max_flange_angle(),
            "static_wheel_load [N]": loads, "speed [m/s]": model.speed, "track_sections": model.track.sections(),
            "floor_points": list(floor_points)}


def _normalise_creep(name: str) -> str:
    from raildyn.contact.forces.creep import CREEP_MODELS, get_creep_model

    for option in CREEP_MODELS:
        if isinstance(name, str) and name.lower() == option.lower():
            return option
    get_creep_model(name)  # raises OptionError listing the names
    return name


def run_series_names(scenario: Scenario) -> list[str]:
    """The names of the series a run of ``scenario`` gives (:mod:`raildyn.series`), in order."""
    return series_names(Assembly.from_vehicle(scenario.vehicle), scenario.track.flexibility is not None,
                        scenario.outputs.assessment_series, scenario.outputs.floor_height)


def new_folder(folder: str | Path) -> Path:
    """``folder`` if it does not exist yet, else the first of ``folder_2``, ``folder_3`` ... that does
    not; the folder is created (empty) so that concurrent runs cannot pick the same one."""
    folder = Path(folder)
    candidate, number = folder, 1
    while True:
        try:
            candidate.mkdir(parents=True, exist_ok=False)
            return candidate
        except FileExistsError:
            number += 1
            candidate = folder.with_name(f"{folder.name}_{number}")


class Simulation:
    """A run of a :class:`Scenario`; ``contact`` and ``creep`` override the scenario's contact
    method and creep model (names checked against their registries: OptionError)."""

    def __init__(self, scenario: Scenario, contact: str | None = None, creep: str | None = None):
        from raildyn.contact import get_backend

        if not isinstance(scenario, Scenario):
            raise OptionError(f"Simulation: scenario must be a Scenario (from load_scenario), got {type(scenario).__name__}")
        scenario.check()
        self.scenario = scenario
        self.contact_method = get_backend(contact).name if contact is not None else scenario.contact_method
        self.creep_model = _normalise_creep(creep) if creep is not None else scenario.creep_model
        #: the scenario's contact.creep_options, which belong to its creep model (none for another)
        self.creep_options = scenario.creep_options if self.creep_model == scenario.creep_model else {}

    def wheel_rail_settings(self, wheelset_spin: str | None = None) -> WheelRailSettings:
        """The contact model of this run: the scenario's, with this simulation's method, creep law
        and options (``wheelset_spin`` overrides the scenario's, as the analyses need)."""
        scenario = self.scenario
        return WheelRailSettings(pair=scenario.pair, contact_method=self.contact_method, creep_model=self.creep_model,
                                 creep_options=self.creep_options, friction=scenario.friction,
                                 youngs_modulus=scenario.youngs_modulus, poisson=scenario.poisson,
                                 normal_damping=scenario.normal_damping,
                                 wheelset_spin=wheelset_spin or scenario.wheelset_spin, patches=scenario.patches,
                                 contact_model=scenario.contact_model)

    def summary(self) -> str:
        return self.scenario.summary(self.contact_method, self.creep_model)

    def metadata(self) -> dict:
        """What a results folder records about the run: the resolved scenario, versions, bodies."""
        from raildyn import __version__

        scenario = self.scenario.to_dict()
        scenario["contact"].update(method=self.contact_method, creep_model=self.creep_model,
                                   creep_options=self.creep_options)
        return {"scenario": scenario, "raildyn_version": __version__, "contact_method": self.contact_method,
                "creep_model": self.creep_model,
                "bodies": {body.name: body.kind for body in self.scenario.vehicle.bodies},
                "start [m]": self.scenario.start, "track_model": self.scenario.track.model_summary()}

    def run(self, progress: bool | Callable[[float], None] = False, out: str | Path | None = None,
            overwrite: bool = False):
        """Static equilibrium and time integration; returns :class:`~raildyn.results.Results`.

        ``progress``: True for a text bar on stderr, or a callable receiving the fraction done.
        ``out``: a results folder to save results.csv and metadata.json into, checked before the
        run starts: an existing non-empty folder is refused (ScenarioError) unless ``overwrite``.
        ``out=True`` saves into a new folder made from the scenario's ``outputs.folder`` (``_2``,
        ``_3`` ... appended if it exists; with ``overwrite``, that folder itself). The folder used is
        in ``results.metadata["folder"]``. A run that fails or derails returns (and saves) what it
        computed with ``success`` False and the reason in ``message``; a failure before the first
        step (static equilibrium) gives results without samples.
        """

        scenario = self.scenario
        scenario.check()
        folder, created = self._reserve(out, overwrite)
        bar = TextProgress(scenario.name, scenario.duration) if progress is True else None
        callback = bar if bar is not None else (progress if callable(progress) else None)
        metadata = self.metadata()
        if folder is not None:
            metadata["folder"] = str(folder)
        settings = self.wheel_rail_settings()
        with StopRequest() as stop:
            writer = ResultsWriter(folder, metadata) if folder is not None else None
            try:
                results = simulate(Assembly.from_vehicle(scenario.vehicle), scenario.track, settings, scenario.speed,
                                   scenario.duration, scenario.start, scenario.solver, scenario.derailment,
                                   scenario.initial_lateral_displacement, callback, metadata, writer=writer, stop=stop,
                                   outputs=scenario.outputs)
            except (SolverError, ContactError) as exc:
                results = self._empty_results(metadata, f"failed before the first step: {exc}")
            except BaseException as exc:
                self._abandon(writer, folder if created else None, exc)
                if stop.signal_name is not None and stop.caused(exc):
                    raise Interrupted(stop.signal_name) from None
                raise
            else:
                if bar is not None and results.success:
                    bar(1.0)
            finally:
                if bar is not None:
                    bar.close()
            if writer is not None:
                try:
                    writer.finish(results)
                except OSError as exc:
                    writer.close()
                    raise ScenarioError(f"{folder}: the results could not be written ({exc})") from None
        return results

    @staticmethod
    def _abandon(writer: ResultsWriter | None, created: Path | None, exc: BaseException) -> None:
        """A run stopped by an exception it does not handle (a signal before the first step, a
        bug): samples already written are kept with a message saying why the run ended; a run
        without samples leaves nothing, and a folder it created is removed if that leaves it empty."""
        if writer is None:
            return
        if writer.samples:
            reason = f"stopped by {type(exc).__name__}: {exc}" if str(exc) else f"stopped by {type(exc).__name__}"
            writer.record_stop(reason)
            return
        writer.discard()
        if created is not None:
            _remove_if_empty(created)

    def _empty_results(self, metadata: dict, message: str):
        """Results with every series and no samples (a run that failed before integrating)."""
        return Results({name: np.zeros(0) for name in run_series_names(self.scenario)}, metadata, False, message)

    def _reserve(self, out, overwrite: bool) -> tuple[Path | None, bool]:
        """(folder to save into or None, whether it was created here). The folder is checked
        writable now, before the run; with ``overwrite`` the files of an earlier run are removed."""
        if out is None or out is False:
            return None, False
        if out is True and not overwrite:
            try:
                folder = new_folder(self.scenario.output_folder)
            except OSError as exc:
                raise _unwritable(self.scenario.output_folder, exc) from None
            _check_writable(folder)
            return folder, True
        folder = self.scenario.output_folder if out is True else Path(out)
        if folder.exists() and not folder.is_dir():
            raise ScenarioError(f"{folder}: exists and is not a folder; choose another --out")
        if folder.exists() and any(folder.iterdir()) and not overwrite:
            raise ScenarioError(f"{folder}: results folder exists and is not empty; choose another --out or pass --overwrite")
        created = not folder.exists()
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _unwritable(folder, exc) from None
        _check_writable(folder)
        if overwrite:
            clear_run_files(folder)
        return folder, created


def _unwritable(folder: Path, exc: OSError) -> ScenarioError:
    reason = exc.strerror or type(exc).__name__
    return ScenarioError(f"{folder}: cannot write the results there ({reason}); choose another --out")


def _check_writable(folder: Path) -> None:
    """Raise ScenarioError unless a file can be created in ``folder`` (a probe, removed again)."""
    probe = folder / ".raildyn-write-probe"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise _unwritable(folder, exc) from None


def _remove_if_empty(folder: Path) -> None:
    try:
        folder.rmdir()
    except OSError:
        pass


