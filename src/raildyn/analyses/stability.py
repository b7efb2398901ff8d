"""Linear stability: eigenvalues of the vehicle linearised about its straight-track equilibrium.

The linearisation. At each speed V the right-hand side of the full model (dynamics.py: the
track-following frames, the contact geometry of the actual profiles, Hertz, the creep law, the
quasi-static spin balance) is differentiated by central differences about the static equilibrium
on straight track (every body centred, no velocity; the same at every speed, the creep forces
vanish there):

    A_ij = (f_i(x + h_j e_j) - f_i(x - h_j e_j)) / (2 h_j),     h = 1e-7 m or rad, 1e-6 m/s or rad/s

over the states that move (the held degrees of freedom removed). The contact is therefore
linearised through the contact geometry's own derivatives at the centred position: its rolling
radius difference, contact angle difference (gravitational stiffness) and the roll they impose
all enter with their tangent at y = 0, which is the equivalent conicity of EN 15302 in the limit
of a vanishing amplitude. This was chosen over a linear model built around a prescribed conicity
because it linearises the same model that the time runs integrate (every coupling, the
gravitational stiffness and the spin creepage included) and needs no separate contact model;
its limitation is that the conicity is the tangent one at y = 0. With an amplitude A (the
``--conicity-amplitude`` of the command line) each wheelset's lateral column is instead the
describing function of the model over y = A sin(phi) (EN 15302's harmonic linearisation, applied
to the whole contact: rolling radii, contact angles, loads, creep), eq (DF):

    A_i,y = (2 / (K A)) sum_k f_i(x_k) sin(phi_k) - A_i,roll (2 / (K A)) sum_k roll_k sin(phi_k)

with the wheelset seated on both rails at each of the K = 16 phases (its height and roll solved,
no creep), so that its roll's first harmonic, which the roll column carries, is not counted
twice; and raildyn's equivalent conicity at A (contact/analysis/conicity.py) is reported beside
it.

Modes. The eigenvalues lambda = sigma +- i omega of A give the frequency omega / (2 pi) [Hz] and the
damping ratio zeta = -sigma / |lambda|. Each mode is named by the body and degree of freedom
with the largest share of its kinetic-energy weight m |q|^2 (I |q|^2 for rotations) in the
eigenvector: a wheelset's lateral or yaw mode below 20 Hz is its kinematic mode; a car body's
coupled lateral and roll is its lower sway if it rolls about a point below its centre of mass,
upper sway if above. The linear critical speed is where the least damped mode's damping ratio
crosses zero, interpolated between the speeds of the sweep and refined by bisection.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from raildyn.analyses.curving import constant_curve
from raildyn.dynamics import Assembly, VehicleModel
from raildyn.errors import OptionError
from raildyn.settings import MAX_SPEED

#: central-difference steps of positions [m, rad] and velocities [m/s, rad/s]
_POSITION_STEP, _VELOCITY_STEP = 1e-7, 1e-6
#: eigenvalues smaller than this [1/s] are rigid-body modes (a degree of freedom nothing holds)
_RIGID = 1e-6
#: [1/s] modes with |sigma| below this are neutral (undamped), not stable or unstable
_NEUTRAL = 1e-4
#: a wheelset's lateral or yaw mode below this frequency [Hz] is its kinematic mode
_KINEMATIC_BELOW = 20.0
#: [m] straight track each side of the vehicle
_MARGIN = 50.0
#: bisections of the critical speed between two speeds of the sweep
_BISECTIONS = 8
#: the phases phi_k of the describing function's samples y = A sin(phi_k) (midpoint rule, exact
#: for the first harmonic of a trigonometric polynomial of degree < 15)
_PHASES = (np.arange(16) + 0.5) * 2 * np.pi / 16

_DOF = ("longitudinal", "lateral", "bounce", "roll", "pitch", "yaw")
#: the words naming the lateral modes, the ones that hunt: the wheelsets' and bogies' lateral, yaw
#: and kinematic modes and the car body's sways (:meth:`LinearStability._name`)
LATERAL_MODE_WORDS = ("lateral", "yaw", "kinematic", "sway")


@dataclass
class Mode:
    """One eigenvalue of the linearised model (the one with omega >= 0 of a conjugate pair)."""

    eigenvalue: complex           # [1/s]
    body: str
    degree_of_freedom: str
    name: str

    @property
    def frequency(self) -> float:
        """[Hz], 0 for a real eigenvalue."""
        return abs(self.eigenvalue.imag) / (2 * math.pi)

    @property
    def damping_ratio(self) -> float:
        """-sigma / |lambda| [-]."""
        return -self.eigenvalue.real / abs(self.eigenvalue)

    def to_dict(self) -> dict:
        return {"name": self.name, "body": self.body, "degree_of_freedom": self.degree_of_freedom,
                "eigenvalue_real [1/s]": self.eigenvalue.real, "eigenvalue_imag [rad/s]": self.eigenvalue.imag,
                "frequency [Hz]": self.frequency, "damping_ratio [-]": self.damping_ratio}


@dataclass
class SpeedModes:
    """The modes at one speed [m/s], least damped first."""

    speed: float
    modes: list

    @property
    def least_damped(self) -> Mode:
        """The least damped mode, neutral modes (|sigma| below _NEUTRAL: an undamped suspension
        mode, whose sign is round-off) left aside."""
        return next((m for m in self.modes if abs(m.eigenvalue.real) > _NEUTRAL), self.modes[0])

    @property
    def least_damped_lateral(self) -> Mode:
        """The least damped of the lateral modes (:data:`LATERAL_MODE_WORDS`): the wagon's least damped
        mode of all is the bogies' longitudinal one on their traction links (1.1 Hz, 0.01-0.5 % of
        critical at every speed), which hides how the hunting modes approach their critical speed."""
        return min((m for m in self.modes if any(word in m.name for word in LATERAL_MODE_WORDS)),
                   key=lambda m: m.damping_ratio)

    def to_dict(self) -> dict:
        return {"speed [m/s]": self.speed, "modes": [m.to_dict() for m in self.modes]}


@dataclass
class StabilityResult:
    """Modes over a sweep of speeds and the linear critical speed (None if none is crossed)."""

    vehicle: str
    sweep: list                   # SpeedModes, by speed
    critical_speed: float | None  # [m/s]
    critical_mode: str | None
    conicity_amplitude: float | None        # [m]
    equivalent_conicity: float | None       # [-] at conicity_amplitude

    def to_dict(self) -> dict:
        return {"vehicle": self.vehicle,
                "linearisation": "central differences of the full right-hand side about the straight-track "
                                 "equilibrium (contact geometry's own derivatives)"
                                 + ("" if self.conicity_amplitude is None else
                                    "; each wheelset's lateral column the describing function over "
                                    "y = A sin(phi), A = conicity_amplitude"),
                "linear_critical_speed [m/s]": self.critical_speed,
                "linear_critical_speed [km/h]": None if self.critical_speed is None else 3.6 * self.critical_speed,
                "critical_mode": self.critical_mode,
                "conicity_amplitude [m]": self.conicity_amplitude,
                "equivalent_conicity [-]": self.equivalent_conicity,
                "least_damped": [{"speed [m/s]": s.speed, "name": s.least_damped.name,
                                  "frequency [Hz]": s.least_damped.frequency,
                                  "damping_ratio [-]": s.least_damped.damping_ratio} for s in self.sweep],
                "speeds": [s.to_dict() for s in self.sweep]}

    def table(self) -> str:
        lines = [f"{'speed [m/s]':>11} {'least damped mode':>28} {'f [Hz]':>8} {'zeta [-]':>9}"]
        for s in self.sweep:
            m = s.least_damped
            lines.append(f"{s.speed:11.3f} {m.name:>28} {m.frequency:8.3f} {m.damping_ratio:9.4f}")
        if self.critical_speed is None:
            lines.append("linear critical speed: not reached in the sweep")
        else:
            lines.append(f"linear critical speed: {self.critical_speed:.3f} m/s ({3.6 * self.critical_speed:.2f} km/h), "
                         f"{self.critical_mode}")
        if self.equivalent_conicity is not None:
            lines.append(f"linearised with the describing function at {1e3 * self.conicity_amplitude:g} mm; "
                         f"raildyn's equivalent conicity there: {self.equivalent_conicity:.4f}")
        return "\n".join(lines)

    def plot(self):
        """Root locus and damping ratio against speed; (figure, axes)."""
        from raildyn.plotting import plot_stability

        return plot_stability(self)


class LinearStability:
    """The linearised model of a scenario's vehicle on straight track (module docstring)."""

    def __init__(self, scenario, contact: str | None = None, creep: str | None = None,
                 amplitude: float | None = None):
        from raildyn.simulation import Simulation

        simulation = Simulation(scenario, contact, creep)
        self.scenario = scenario
        self.settings = simulation.wheel_rail_settings(wheelset_spin="quasi-static")
        self.assembly = Assembly.from_vehicle(scenario.vehicle)
        self.length = 2 * (_MARGIN + float(np.max(np.abs(self.assembly.x))))
        self.track = constant_curve(scenario.track, None, 0.0, "left", self.length)
        model = self.model(scenario.speed)
        self.equilibrium = model.static_equilibrium()
        n = self.assembly.size
        moving = ~np.ravel(model.locked)
        self.states = np.flatnonzero(np.concatenate([moving, moving]))
        self.steps = np.where(self.states < 6 * n, _POSITION_STEP, _VELOCITY_STEP)
        self._samples, self.amplitude, self.evaluations = [], None, 0
        # degrees of freedom that nothing holds or moves (the pitch of a single axle's load frame,
        # loaded through its centre of mass) only add rigid-body modes: left out
        matrix = self.matrix(scenario.speed)
        positions = self.states[self.states < 6 * n]
        column = np.linalg.norm(matrix[:, : positions.size], axis=0)
        rigid = positions[column <= 1e-9 * column.max()]
        self.states = np.setdiff1d(self.states, np.concatenate([rigid, rigid + 6 * n]))
        self.steps = np.where(self.states < 6 * n, _POSITION_STEP, _VELOCITY_STEP)
        self.evaluations += model.evaluations
        # kinetic-energy weights of the position states (mass, inertia)
        weights = np.column_stack([np.repeat(self.assembly.mass[:, None], 3, 1), self.assembly.inertia]).ravel()
        self.weights = weights[self.states[self.states < 6 * n]]
        self.labels = [(self.assembly.names[k // 6], k % 6) for k in self.states[self.states < 6 * n]]
        self.amplitude = amplitude
        self._samples = [self._seated_samples(model, body) for body in self.assembly.wheelsets] if amplitude else []

    def model(self, speed: float) -> VehicleModel:
        return VehicleModel(self.assembly, self.track, self.settings, speed, start=0.5 * self.length)

    def matrix(self, speed: float) -> np.ndarray:
        """The system matrix A (module docstring) at ``speed`` [m/s] over the moving states."""
        model = self.model(speed)
        columns = []
        for index, h in zip(self.states, self.steps):
            plus, minus = self.equilibrium.copy(), self.equilibrium.copy()
            plus[index] += h
            minus[index] -= h
            columns.append((model.accelerations(0.0, plus) - model.accelerations(0.0, minus))[self.states] / (2 * h))
        matrix = np.column_stack(columns)
        position = {index: k for k, index in enumerate(self.states)}
        for body, (states, roll) in zip(self.assembly.wheelsets, self._samples):
            # eq (DF): the first harmonic of the accelerations over y = A sin(phi), the wheelset
            # seated at every sample, less what its roll's first harmonic brings through its own column
            weights = np.sin(_PHASES) * 2 / _PHASES.size / self.amplitude
            harmonic = sum(w * model.accelerations(0.0, state)[self.states] for w, state in zip(weights, states))
            lateral, rolled = position[6 * body + 1], position[6 * body + 3]
            matrix[:, lateral] = harmonic - matrix[:, rolled] * float(weights @ roll)
        self.evaluations += model.evaluations
        return matrix

    def _seated_samples(self, model, body):
        """The describing function's samples of one wheelset: the equilibrium with its lateral
        displacement at y_k = A sin(phi_k), its height and roll solved so that it sits on both
        rails (vertical and roll accelerations zero, no creep forces); (states, rolls (K,))."""
        from scipy.optimize import least_squares

        n = self.assembly.size
        creep, model.creep_enabled = model.creep_enabled, False
        rows = [6 * n + 6 * body + 2, 6 * n + 6 * body + 3]
        states, rolls = [], []
        try:
            for phase in _PHASES:
                state = self.equilibrium.copy()
                state[6 * body + 1] = self.amplitude * np.sin(phase)

                def residual(values, state=state):
                    state[[6 * body + 2, 6 * body + 3]] = values
                    return model.accelerations(0.0, state)[rows] * self.assembly.mass[body] / 1e3

                solution = least_squares(residual, state[[6 * body + 2, 6 * body + 3]], method="lm",
                                         x_scale=1e-4, xtol=1e-15, ftol=1e-15, gtol=1e-15)
                state[[6 * body + 2, 6 * body + 3]] = solution.x
                states.append(state)
                rolls.append(solution.x[1])
        finally:
            model.creep_enabled = creep
        return states, np.array(rolls)

    def modes(self, speed: float) -> SpeedModes:
        """Eigenvalues of A at ``speed``, named (module docstring), least damped first."""
        values, vectors = np.linalg.eig(self.matrix(speed))
        m = self.weights.size
        modes = []
        for value, vector in zip(values, vectors.T):
            if value.imag < 0 or abs(value) < _RIGID:
                continue
            share = self.weights * np.abs(vector[:m]) ** 2
            k = int(np.argmax(share))
            body, dof = self.labels[k]
            modes.append(Mode(complex(value), body, _DOF[dof], self._name(body, dof, value, vector[:m])))
        modes.sort(key=lambda mode: mode.damping_ratio)
        return SpeedModes(float(speed), modes)

    def _name(self, body: str, dof: int, value: complex, shape: np.ndarray) -> str:
        kind = self.assembly.kinds[self.assembly.names.index(body)]
        frequency = abs(value.imag) / (2 * math.pi)
        if kind == "wheelset" and dof in (1, 5):
            return f"{body} kinematic" if 0 < frequency < _KINEMATIC_BELOW else f"{body} {_DOF[dof]}"
        if kind == "car_body" and dof in (1, 3):
            lateral, roll = (shape[self.labels.index((body, d))] if (body, d) in self.labels else 0.0 for d in (1, 3))
            if roll == 0:
                return f"{body} lateral"
            # a point at height dz above the centre of mass moves by y - roll dz: the centre of the
            # sway is at dz = Re(y / roll)
            centre = (lateral / roll).real
            return f"{body} {'lower' if centre < 0 else 'upper'} sway"
        return f"{body} {_DOF[dof]}"


def equivalent_conicity_at(pair, amplitude: float) -> float:
    """raildyn's equivalent conicity of ``pair`` at ``amplitude`` [m] (harmonic linearisation,
    contact/analysis/conicity.py)."""
    from raildyn.contact.analysis.conicity import equivalent_conicity, rolling_radius_difference

    y = np.linspace(-1.05 * amplitude, 1.05 * amplitude, 85)
    dr = rolling_radius_difference(pair, y).rolling_radius_difference
    return float(equivalent_conicity(y, dr, [amplitude])[0])


def speed_range(text: str) -> np.ndarray:
    """Speeds [m/s] from ``start:stop:step`` (stop included when the steps reach it), or a
    comma-separated list; each value a bare number in m/s or a quantity ("36 km/h")."""
    from raildyn.units import parse_quantity

    problem = OptionError(f"--speeds: {text!r} is not allowed; give start:stop:step in m/s (each may carry a "
                          f"unit, e.g. 36km/h) with 0 < start < stop and step > 0, or a list such as 10,20,30")
    parts = [p.strip() for p in str(text).split(":" if ":" in str(text) else ",")]
    try:
        values = [parse_quantity(p, "speed", where="--speeds") for p in parts]
    except ValueError:
        raise problem from None
    if ":" in str(text):
        if len(values) != 3 or not (0 < values[0] < values[1] and values[2] > 0):
            raise problem
        start, stop, step = values
        return checked_speeds(np.arange(start, stop + 1e-9 * stop, step), "--speeds")
    return checked_speeds(values, "--speeds")


def checked_speeds(speeds, option: str = "speeds") -> np.ndarray:
    """``speeds`` as an array of finite speeds in (0, MAX_SPEED] m/s, else OptionError."""
    try:
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise OptionError(f"{option}: {speeds!r} is not allowed; give speeds in m/s, each in (0, {MAX_SPEED:g}]") from None
    bad = speeds[~(np.isfinite(speeds) & (speeds > 0) & (speeds <= MAX_SPEED))]
    if speeds.size == 0 or bad.size:
        shown = f"{float(bad[0]):g} m/s" if bad.size else "no speed"
        raise OptionError(f"{option}: {shown} is not allowed; each speed must lie in (0, {MAX_SPEED:g}] m/s")
    return speeds


def stability(scenario, speeds, conicity_amplitude: float | None = None, contact: str | None = None,
              creep: str | None = None) -> StabilityResult:
    """Linear stability of ``scenario``'s vehicle (a Scenario or a scenario file) on straight track
    at ``speeds`` [m/s] (module docstring); ``conicity_amplitude`` [m] adds raildyn's equivalent
    conicity at that amplitude to the result, for comparison with the tangent one."""
    from raildyn.scenario import Scenario, load_scenario

    speeds = np.sort(checked_speeds(speeds))
    if conicity_amplitude is not None and not (math.isfinite(conicity_amplitude) and 0 < conicity_amplitude <= 0.012):
        raise OptionError(f"--conicity-amplitude: {conicity_amplitude!r} m is not allowed; give an amplitude in (0, 12 mm]")
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    analysis = LinearStability(scenario, contact, creep, conicity_amplitude)
    sweep = [analysis.modes(v) for v in speeds]
    critical, mode = None, None
    for low, high in zip(sweep, sweep[1:]):
        if low.least_damped.damping_ratio > 0 >= high.least_damped.damping_ratio:
            a, b = low.speed, high.speed
            for _ in range(_BISECTIONS):
                middle = 0.5 * (a + b)
                if analysis.modes(middle).least_damped.damping_ratio > 0:
                    a = middle
                else:
                    b = middle
            za, zb = analysis.modes(a).least_damped, analysis.modes(b).least_damped
            critical = a + (b - a) * za.damping_ratio / (za.damping_ratio - zb.damping_ratio)
            mode = zb.name
            break
    equivalent = (equivalent_conicity_at(scenario.pair, conicity_amplitude)
                  if conicity_amplitude is not None else None)
    return StabilityResult(scenario.vehicle.name, sweep, critical, mode, conicity_amplitude, equivalent)


@dataclass
class RampDown:
    """A ramp-down run: the wheelsets' largest lateral displacement [m] in each stretch of constant
    speed (the bifurcation diagram) and the nonlinear critical speed [m/s] where the limit cycle
    dies out (None if it never does, or if there was none)."""

    vehicle: str
    speeds: np.ndarray            # [m/s], one per stretch
    amplitudes: np.ndarray        # [m], (stretches, wheelsets)
    wheelsets: list
    critical_speed: float | None
    threshold: float              # [m]
    success: bool
    message: str
    #: the solver's work over the whole ramp: accepted steps, right-hand sides (the samples'
    #: included), Jacobians, LU factorisations
    counters: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"vehicle": self.vehicle, "nonlinear_critical_speed [m/s]": self.critical_speed,
                "amplitude_threshold [m]": self.threshold, "success": self.success, "message": self.message,
                "counters": dict(self.counters),
                "speed [m/s]": self.speeds.tolist(),
                "lateral_amplitude [m]": {name: self.amplitudes[:, k].tolist() for k, name in enumerate(self.wheelsets)}}

    def plot(self):
        """The bifurcation diagram; (figure, axes)."""
        from raildyn.plotting import plot_ramp_down

        return plot_ramp_down(self)


#: [s] length of a stretch of the ramp run at constant speed
_STRETCH = 1.0
#: [m] a wheelset moving less than this laterally within a stretch is not hunting
_HUNTING_AMPLITUDE = 0.5e-3
#: [rad/s] the wheelsets' bounce and roll on their Hertz contacts (dynamics.py, simulation.py:
#: about 1500 rad/s); the ramp's absolute tolerance of those two velocities is atol_position times
#: this, the velocity error of that mode which moves the wheelset by atol_position (ramp_down)
_BOUNCE_FREQUENCY = 1500.0
#: accepted steps before a rejected step of the ramp may re-estimate ROS34PW2's Jacobian (the
#: solver's default is 50, for the S-curve's flange impacts): on straight track the rejections
#: come from the non-smooth contact at about one step in eight, and the steps were no longer
#: with a fresh Jacobian than with one 50-100 steps old
_MIN_JACOBIAN_AGE = 200
#: ROS34PW2's options for the ramp
_RAMP_SOLVER = {"min_jacobian_age": _MIN_JACOBIAN_AGE}


def _ramp_tolerances(integration) -> np.ndarray:
    """The ramp-down's absolute tolerances: the solver settings' (Integration.tolerances), with
    each wheelset's vertical and roll velocity at atol_position times _BOUNCE_FREQUENCY."""
    atol = integration.tolerances().copy()
    model, settings = integration.model, integration.solver
    n = model.a.size
    for i in model.a.wheelsets:
        for d in (2, 3):
            atol[6 * n + 6 * i + d] = max(atol[6 * n + 6 * i + d], settings.atol_position * _BOUNCE_FREQUENCY)
    return atol


def ramp_down(scenario, start_speed: float, end_speed: float, deceleration: float, kick: float = 5e-3,
              contact: str | None = None, creep: str | None = None) -> RampDown:
    """The nonlinear critical speed by ramp-down: the vehicle, every body shifted ``kick`` [m]
    sideways, runs on straight track from ``start_speed`` down to ``end_speed`` [m/s] at
    ``deceleration`` [m/s^2], in stretches of _STRETCH seconds at constant speed (each at the ramp's
    mean speed over it; the states are carried from stretch to stretch, the track position kept
    continuous). The speed at which the largest wheelset amplitude of a stretch falls below
    _HUNTING_AMPLITUDE for good is the nonlinear critical speed.

    How it is integrated, for speed (docs/performance.md, "The analyses (issue 23)"): each stretch
    is an Integration of its own (its model has the stretch's speed, a parameter of the right-hand
    side, so the right-hand side jumps between stretches and the solver starts again there), but
    it starts from the previous stretch's step size and Jacobian (a W-method keeps its order with
    any matrix; the Jacobian changes little with the speed) instead of a new estimate and a step
    grown again from 10 us; a rejected step re-estimates the Jacobian only once it is
    _MIN_JACOBIAN_AGE steps old; it samples only the basic series (outputs.assessment_series
    off: the ramp reads the wheelsets' lateral displacements), with the derailment checks at every
    output step; and the wheelsets' vertical and roll velocities have the absolute tolerance of
    the bounce they stand for (_BOUNCE_FREQUENCY), which otherwise held the error norm, and so
    the step, while the vehicle hunts. That last one trades accuracy for speed: the steps grow
    and the lateral motion is integrated less far inside its tolerance."""
    from dataclasses import replace

    from raildyn.scenario import Scenario, load_scenario
    from raildyn.simulation import Integration, Simulation

    for option, value in (("--from", start_speed), ("--to", end_speed)):
        checked_speeds([value], option)
    if not (math.isfinite(deceleration) and deceleration > 0):
        raise OptionError(f"--deceleration: {deceleration!r} m/s^2 is not allowed; a ramp-down needs a positive "
                          f"deceleration")
    if not start_speed > end_speed:
        raise OptionError(f"--from, --to: {start_speed:g} -> {end_speed:g} m/s does not decelerate; "
                          f"--from must be above --to")
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    settings = Simulation(scenario, contact, creep).wheel_rail_settings(wheelset_spin="quasi-static")
    a = Assembly.from_vehicle(scenario.vehicle)
    length = (start_speed**2 - end_speed**2) / (2 * deceleration) + 2 * _MARGIN + float(np.ptp(a.x))
    track = constant_curve(scenario.track, None, 0.0, "left", length)
    position = _MARGIN + float(np.max(a.x))
    state = VehicleModel(a, track, settings, start_speed, position).static_equilibrium(lateral_displacement=kick)
    stretches = int(math.ceil((start_speed - end_speed) / deceleration / _STRETCH))
    outputs = replace(scenario.outputs, assessment_series=False)
    speeds, amplitudes = [], []
    success, message = True, "completed"
    previous = None
    counters = dict.fromkeys(("steps", "rhs_evaluations", "jacobians", "lu_decompositions"), 0)
    for k in range(stretches):
        speed = start_speed - deceleration * (k + 0.5) * _STRETCH
        model = VehicleModel(a, track, settings, speed, position)
        integration = Integration(model, scenario.solver, scenario.derailment, outputs,
                                  solver_options=_RAMP_SOLVER)
        integration.atol = _ramp_tolerances(integration)
        success, message = integration.run(state, _STRETCH, resume=previous)
        work = integration.counters()
        counters["rhs_evaluations"] += model.evaluations
        for key, name in (("steps", "steps"), ("jacobians", "jacobians"), ("lu_decompositions", "lu_decompositions")):
            counters[key] += work[name]
        if not success:
            message = f"stretch at {speed:.2f} m/s: {message}"
            break
        previous = integration.solver_object
        state = previous.y
        position += speed * _STRETCH
        rows = np.vstack(integration.rows)
        columns = [integration.names.index(f"{a.names[i]}.lateral_displacement [m]") for i in a.wheelsets]
        speeds.append(speed)
        amplitudes.append(np.max(np.abs(rows[:, columns]), axis=0))
    speeds, amplitudes = np.array(speeds), np.array(amplitudes).reshape(len(speeds), a.wheelsets.size)
    hunting = np.max(amplitudes, axis=1) > _HUNTING_AMPLITUDE if speeds.size else np.zeros(0, bool)
    critical = None
    if hunting.any() and not hunting[-1]:
        last = int(np.flatnonzero(hunting)[-1])
        critical = float(speeds[last] - 0.5 * deceleration * _STRETCH)
    return RampDown(scenario.vehicle.name, speeds, amplitudes, [a.names[i] for i in a.wheelsets], critical,
                    _HUNTING_AMPLITUDE, success, message, counters)
