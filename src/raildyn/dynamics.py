"""Equations of motion of a rail vehicle in track-following frames: bodies, suspension, contact.

Coordinates. Every body b rides with its own auxiliary frame (paper section 2, eqs 4-6): the
track frame at s_b = s_start + V t + x_b + q_x, x_b its nominal position along the vehicle. Its
degrees of freedom are q = (x, y, z, roll, pitch, yaw) relative to that frame: x a small
longitudinal shift (which moves the frame), y and z the displacement of the centre of mass from
(0, 0, h_b), and small rotations (roll, pitch, yaw) about i_r, j_r, k_r, giving the attitude
R_b = F(s_b) Rz(yaw) Ry(pitch) Rx(roll). For a wheelset this is exactly the paper's
o_r^w = (0, Gy, Gz) and [R2] = Rz(alpha) Rx(beta) of eq (8); its pitch is not a degree of freedom
(a wheelset is a body of revolution): its rotation about the axle is carried by the spin speed
omega = V/r0 + spin. The spin perturbation is, by ``WheelRailSettings.wheelset_spin``, either
``dynamic`` -- a degree of freedom of its own, I_y spin' = a . M -- or ``quasi-static`` (default):
solved in every evaluation so that the moments about the axle balance, a . M = 0. The spin mode
relaxes with the time constant I_y V / (2 f_11 r0^2), about 0.2 ms at 40 km/h, two orders faster
than any motion of interest; as a degree of freedom it is the stiffest of the model (eigenvalue
-5155 1/s on the Manchester Wagon) and limits an explicit method's step to 0.6 ms, quasi-static
the contact bounce (1500 rad/s) allows about 2 ms. The balance is solved by two secant steps on
the creep moment, which is monotone in the spin (contact/forces/spin_balance.py, compiled with the creep laws). The car body's x is held at
0: the vehicle is moved along the track at the constant speed V through it.

Kinematics are exact in the track geometry (positions of attachment points in the fixed frame,
from each body's own frame), so a rigid car body on a curve sits on the chord between its bogies
and the suspension deflects by the versine by itself. The frames move with the translational
velocity V i_r and the angular velocity V (kappa k_f + dbeta_c/ds i_r).

Velocities: the translational ones are the rates of (x, y, z); the angular ones are the body's
absolute angular velocity in its frame's axes, w = F^T omega, so that the relative rotation rates
are w - F^T omega_frame. This keeps the equations right where the track's curvature jumps (the
paper's S-curve has no transitions): the frame's yaw rate V kappa jumps there, the bodies' absolute
rates do not, and no impulsive V^2 dkappa/ds term is needed.

Equations (Newton-Euler, small relative rotations, body axes taken as frame axes):

    m q''_xyz = F^T (F_total/m + g) - F^T (V^2 kappa n_h)      n_h horizontal normal to the curve centre
    I w'      = F^T (M_total + M_gyro)                           M_gyro = -(F w) x I_y omega a
    I_y spin' = a . M_total  (dynamic)   or   a . M_total = 0  (quasi-static)   a the axle direction

Neglected, and why: Coriolis and frame-centripetal terms of the relative motion, and the change of
the frame axes in which w is written, all of order (V kappa)^2 or V kappa times a relative rate
(V kappa < 0.06 rad/s on R = 190 m at 40 km/h, against body motions of 1-10 Hz).

Wheel-rail forces: each wheel's contact points come from the chosen contact backend (right wheels
from the left-wheel search by the symmetry of section 3.1.1: rotating by pi about k_r); with
``patches`` "region" (default) the contacts come from the regions of interpenetration
(contact/forces/patches.py), the same whichever method found them. At every point: Hertz normal force
N = K p^(3/2) (1 + c p') from the penetration p and its rate (no pulling),
the contact ellipse, creepages of the wheel material point against the rail, and the creep model's
forces, summed over the points of each wheel.

Real track (track/irregularities.py, track/flexibility.py): each wheel is searched against its own
rail, displaced by the irregularities at its wheelset's s and, on a flexible track, by the rail
mass under it, and rolled with the track by the cross-level angle phi about the rail's nominal
running point: the wheelset's (Gy, roll, Gz) are written in that rail's frame before the search
(G' = R(-phi)(G - t), roll' = roll - phi, t the rail frame's origin) and the contact points and
normals are taken back to the track frame after it (p = R(phi) p' + t), so the forces act where
the rail is. The rail surface under a contact moves, as the wheel sees it, with V times the
irregularities' slope along s plus the rail mass's velocity: creepages and the penetration rate
are taken against it (the rail's yaw and pitch from the slopes enter through this velocity, to
first order). On a flexible track the co-running rail masses' states follow the spin states,
loaded by the opposite of the wheel-rail forces. Without ``irregularities`` and ``flexibility``
none of this runs: the rigid, perfect track's equations are exactly today's.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.contact import backend_for
from raildyn.contact.base import checked_configuration
from raildyn.contact.forces.conformal import QUADRATURE, VIRTUAL_PENETRATION_RATIO, kik_piotrowski_axes
from raildyn.contact.forces.creep import KALKER_TABLES, get_creep_model, reference_speed
from raildyn.contact.forces.normal import contact_modulus
from raildyn.contact.forces.patches import region_contacts
from raildyn.errors import ContactError, OptionError
from raildyn.settings import CONTACT_MODELS, PATCH_MODELS, SPIN_MODELS, WheelRailSettings
from raildyn._compiled.rotations import cross_into
from raildyn.kinematics import Bodies, BodyMotion, body_kinematics
from raildyn.track.rails import on_rails, rail_frames, rail_mass_derivatives, to_track
from raildyn.vehicle.elements import Suspension, suspension_forces
from raildyn.contact.forces.wheel_rail import STATUS as WHEEL_RAIL_STATUS
from raildyn.contact.forces.wheel_rail import ContactGeometry, ContactLaw, WheelsetMotion, wheel_rail_forces

GRAVITY = 9.81  # [m/s^2]
#: the rail masses' states of a rigid track (track/rails.py's rail_frames)
_NO_RAIL_MASSES = np.zeros(0)


@njit(cache=True, nogil=True)
def equations_of_motion(v, bodies, motion, force, moment, speed, dynamic_spin):
    """d(state)/dt (module docstring's equations) of n bodies with velocities v (n, 6), the
    kinematics.Bodies (their masses [kg], principal inertias [kg m^2], degrees of freedom held at
    0, wheelsets' body indices), their kinematics.BodyMotion (frames, curvatures, the frames' and
    the bodies' angular velocities, the axles and spin speeds) and the forces and moments on the
    bodies without gravity (n, 3) [N, N m] (fixed frame), at ``speed`` [m/s]; with
    ``dynamic_spin`` the wheelsets' spin accelerations follow."""
    v, bodies, motion, force, moment = borrowed((v, bodies, motion, force, moment))
    locked, mass, inertia, wheelsets = bodies.locked, bodies.mass, bodies.inertia, bodies.wheelsets
    frame, kappa, omega_frame, omega = motion.frame, motion.kappa, motion.omega_frame, motion.omega
    axle, spin_speed = motion.axle, motion.spin_speed
    n, w = v.shape[0], wheelsets.size
    moment = moment.copy()
    gyroscopic = np.empty(3)
    for j in range(w):
        # gyroscopic moment of the spinning axle: -omega x (I_y spin a)
        cross_into(omega[wheelsets[j]], inertia[wheelsets[j], 1] * spin_speed[j] * axle[j], gyroscopic)
        for d in range(3):
            moment[wheelsets[j], d] -= gyroscopic[d]
    out = np.zeros(12 * n + (w if dynamic_spin else 0))
    for i in range(n):
        F = frame[i]
        # frame acceleration: V^2 kappa towards the curve centre, horizontal (k_f x i_r)
        centripetal = speed**2 * kappa[i] * np.array([-F[1, 0], F[0, 0], 0.0])
        specific = force[i] / mass[i] - centripetal
        specific[2] -= GRAVITY
        linear, angular, frame_rate = F.T @ specific, F.T @ moment[i], F.T @ omega_frame[i]
        for d in range(6):
            if not locked[i, d]:
                out[6 * i + d] = v[i, d] - (frame_rate[d - 3] if d >= 3 else 0.0)   # relative = absolute - frame's
                out[6 * n + 6 * i + d] = linear[d] if d < 3 else angular[d - 3] / inertia[i, d - 3]
    if dynamic_spin:
        for j in range(w):
            out[12 * n + j] = axle[j] @ moment[wheelsets[j]] / inertia[wheelsets[j], 1]
    return out


@dataclass
class Assembly:
    """A vehicle as arrays (SI), the form the right-hand side reads. See :meth:`from_vehicle`."""

    names: list
    kinds: list
    mass: np.ndarray        # (n,)
    inertia: np.ndarray     # (n, 3) Ixx, Iyy, Izz
    x: np.ndarray           # (n,) along the vehicle, forward
    height: np.ndarray      # (n,) centre of mass above the top of rail
    wheelsets: np.ndarray   # (w,) body indices, leading first
    radius: np.ndarray      # (w,) nominal rolling radius
    # bushings: body a (upper) and b (lower, whose axes the element uses), point in vehicle coordinates
    bushing_bodies: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    bushing_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    bushing_stiffness: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    bushing_damping: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    bushing_preload: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    stop_bodies: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    stop_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    stop_axis: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    # force tables (displacement [m], force [N]) padded to (m, L), their row counts (m,)
    stop_xs: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    stop_fs: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    stop_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    spring_bodies: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    spring_axis: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    spring_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))
    spring_damping: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def size(self) -> int:
        return len(self.names)

    def suspension(self) -> Suspension:
        """The suspension elements' arrays as the compiled suspension term reads them
        (vehicle/elements.py's Suspension): the arrays themselves, which a VehicleModel reads
        once, so that a change of an element's parameters is made in place."""
        return Suspension(self.bushing_bodies, self.bushing_points, self.bushing_stiffness, self.bushing_damping,
                          self.bushing_preload, self.stop_bodies, self.stop_points, self.stop_axis, self.stop_xs,
                          self.stop_fs, self.stop_rows, self.spring_bodies, self.spring_axis, self.spring_stiffness,
                          self.spring_damping)

    @classmethod
    def from_vehicle(cls, vehicle) -> "Assembly":
        """Arrays of a :class:`raildyn.vehicle.Vehicle` (wheelsets leading first)."""
        from raildyn.vehicle.suspension import Bushing, BumpStop, RotationalSpring

        bodies = list(vehicle.bodies)
        index = {b.name: i for i, b in enumerate(bodies)}
        wheelsets = np.array([index[w.name] for w in vehicle.wheelsets], dtype=int)

        def of(kind):
            return [e for e in vehicle.elements if isinstance(e, kind)]

        def between(elements):
            return np.array([[index[e.upper], index[e.lower]] for e in elements], dtype=int).reshape(-1, 2)

        def points(elements):
            return np.array([[e.x, e.y, e.height] for e in elements], dtype=float).reshape(-1, 3)

        bushings, stops, springs = of(Bushing), of(BumpStop), of(RotationalSpring)
        rows = max([len(e.table) for e in stops], default=2)

        def padded(column):
            return np.array([[row[column] for row in e.table] + [e.table[-1][column]] * (rows - len(e.table))
                             for e in stops], dtype=float).reshape(-1, rows)

        axes = {"x": 0, "y": 1, "z": 2, "roll": 0, "pitch": 1, "yaw": 2}
        return cls(
            names=[b.name for b in bodies], kinds=[b.kind for b in bodies],
            mass=np.array([b.mass for b in bodies]), inertia=np.array([b.inertia for b in bodies], dtype=float),
            x=np.array([b.x for b in bodies]), height=np.array([b.height for b in bodies]),
            wheelsets=wheelsets, radius=np.array([bodies[i].nominal_radius for i in wheelsets], dtype=float),
            bushing_bodies=between(bushings), bushing_points=points(bushings),
            bushing_stiffness=np.array([e.stiffness for e in bushings], dtype=float).reshape(-1, 3),
            bushing_damping=np.array([e.damping for e in bushings], dtype=float).reshape(-1, 3),
            bushing_preload=np.zeros((len(bushings), 3)),
            stop_bodies=between(stops), stop_points=points(stops),
            stop_axis=np.array([axes[e.direction] for e in stops], dtype=int), stop_xs=padded(0), stop_fs=padded(1),
            stop_rows=np.array([len(e.table) for e in stops], dtype=int),
            spring_bodies=between(springs), spring_axis=np.array([axes[e.about] for e in springs], dtype=int),
            spring_stiffness=np.array([e.stiffness for e in springs], dtype=float),
            spring_damping=np.array([e.damping for e in springs], dtype=float),
        )


#: the largest quasi-static spin perturbation, as a longitudinal slip at r0: 5 % (the creep
#: forces have long saturated there)
_SPIN_SLIP_LIMIT = 0.05


class VehicleModel:
    """Right-hand side of the vehicle's equations of motion on a track (module docstring).

    State vector: q (n, 6), q' (n, 6) flattened, then, with a dynamic wheelset spin, the
    wheelsets' spin perturbations (w,) [rad/s] about V/r0, then, on a flexible track, the rail
    masses' positions and velocities (8 w,) (track/flexibility.py's layout).
    """

    def __init__(self, assembly: Assembly, track, wheel_rail: WheelRailSettings, speed: float, start: float = 0.0):
        self.a = assembly
        self.track = track
        self.wr = wheel_rail
        self.speed = float(speed)
        self.start = float(start)
        self.backend = backend_for(wheel_rail.contact_method, wheel_rail.pair)
        self.creep = get_creep_model(wheel_rail.creep_model, **wheel_rail.creep_options)
        self.shear_modulus = wheel_rail.youngs_modulus / (2 * (1 + wheel_rail.poisson))
        self.contact_modulus = float(contact_modulus(wheel_rail.youngs_modulus, wheel_rail.poisson))
        #: [rad/s] the largest quasi-static spin perturbation of each wheelset
        self._slip_limit = _SPIN_SLIP_LIMIT * self.speed / assembly.radius
        n = assembly.size
        self.is_wheelset = np.zeros(n, dtype=bool)
        self.is_wheelset[assembly.wheelsets] = True
        #: degrees of freedom held at zero: the x of the body that pulls the vehicle (its car body,
        #: else its heaviest body that is not a wheelset), the wheelsets' pitch, and every degree of
        #: freedom of a ``track_frame`` (a frame that follows the track, the classical models' fixed
        #: frame; on straight track only, its angular velocity is not turned with a curve's frame)
        self.locked = np.zeros((n, 6), dtype=bool)
        self.locked[[k == "track_frame" for k in assembly.kinds], :] = True
        carried = [i for i, k in enumerate(assembly.kinds) if k not in ("wheelset", "track_frame")]
        cars = [i for i in carried if assembly.kinds[i] == "car_body"] or carried
        if cars:
            self.locked[max(cars, key=lambda i: assembly.mass[i]), 0] = True
        self.locked[assembly.wheelsets, 4] = True
        if wheel_rail.wheelset_spin not in SPIN_MODELS:
            raise OptionError(f"{wheel_rail.wheelset_spin!r} is not recognized in option 'wheelset_spin'. "
                              f"Possible values are {list(SPIN_MODELS)}")
        if wheel_rail.patches not in PATCH_MODELS:
            raise OptionError(f"{wheel_rail.patches!r} is not recognized in option 'patches'. "
                              f"Possible values are {list(PATCH_MODELS)}")
        if wheel_rail.contact_model not in CONTACT_MODELS:
            raise OptionError(f"{wheel_rail.contact_model!r} is not recognized in option 'contact_model'. "
                              f"Possible values are {list(CONTACT_MODELS)}")
        #: number of spin states: one per wheelset if the spin is a degree of freedom, else none
        self.spin_states = assembly.wheelsets.size if wheel_rail.wheelset_spin == "dynamic" else 0
        self.creep_enabled = True
        #: the bodies' nominal centres of mass (x, 0, height) [m], where element arms start
        self._centres = np.column_stack([assembly.x, np.zeros(n), assembly.height])
        self.evaluations = 0
        #: contact points the method found and Hertz contacts used, summed over all evaluations
        #: (they differ with region patches)
        self.points_found = self.contacts_used = 0
        self._contact_cache: list = []
        # contact_points' wheel rows (Gy, yaw, roll, Gz of the left, then the right wheels) as
        # flat indices into q (n, 6), the signs that mirror the right wheels (Gy and roll negated)
        # and the bodies whose nominal height Gz adds to
        index = 6 * assembly.wheelsets[None, :] + np.array([1, 5, 3, 2])[:, None]
        self._wheel_index = np.concatenate([index, index], axis=1)
        self._wheel_sign = np.ones(self._wheel_index.shape)
        self._wheel_sign[[0, 2], assembly.wheelsets.size:] = -1.0
        self._wheel_bodies = np.concatenate([assembly.wheelsets, assembly.wheelsets])
        #: the track's co-running rail masses (track/flexibility.py) or None, whether it has
        #: irregularities, and the number of rail-mass states (after the spin states)
        self.flexibility = getattr(track, "flexibility", None)
        self.irregular = getattr(track, "irregularity_model", None) is not None
        self.track_states = self.flexibility.states(assembly.wheelsets.size) if self.flexibility is not None else 0
        # the kernels' records of what is constant for the run: they hold the assembly's arrays
        # (which are changed in place, as the static equilibrium sets the bushings' preloads)
        self._bodies = Bodies(assembly.x, assembly.height, assembly.mass, assembly.inertia, self.locked,
                              assembly.wheelsets, assembly.radius)
        self._suspension = assembly.suspension()
        self._law = ContactLaw(self.contact_modulus, float(wheel_rail.normal_damping), not self.spin_states,
                               self.creep.saturates, self.creep.kernel_parameters(), float(wheel_rail.friction),
                               float(self.shear_modulus), float(wheel_rail.poisson), self.speed,
                               float(reference_speed(self.speed)), self._slip_limit, KALKER_TABLES)

    # ------------------------------------------------------------------ state layout
    @property
    def state_size(self) -> int:
        return 12 * self.a.size + self.spin_states + self.track_states

    def unpack(self, state):
        n = self.a.size
        q = state[: 6 * n].reshape(n, 6)
        v = state[6 * n: 12 * n].reshape(n, 6)
        return q, v, state[12 * n: 12 * n + self.spin_states]

    def rail_masses(self, state) -> np.ndarray:
        """The rail masses' states (8 w,) of a flexible track (empty on a rigid one)."""
        return state[12 * self.a.size + self.spin_states:]

    def pack(self, q, v, spin, rails=None) -> np.ndarray:
        """The state vector; ``rails``: the rail masses' states (default at rest, unloaded)."""
        parts = [np.ravel(q), np.ravel(v), np.ravel(spin)]
        if self.track_states:
            parts.append(np.zeros(self.track_states) if rails is None else np.ravel(rails))
        return np.concatenate(parts)

    def distance(self, t: float) -> float:
        """Distance travelled [m] at time t [s]."""
        return self.speed * t

    # ------------------------------------------------------------------ kinematics
    def kinematics(self, t, q, v, spin) -> dict:
        """Frames, attitudes, centre-of-mass positions and velocities, angular velocities (fixed
        frame; kinematics.body_kinematics), by name (kinematics.BodyMotion's fields)."""
        return self.motion(t, q, v, spin)._asdict()

    def motion(self, t, q, v, spin) -> BodyMotion:
        """:meth:`kinematics` as the compiled kernels take it (kinematics.BodyMotion)."""
        return body_kinematics(t, q, v, np.asarray(spin, dtype=float), self.start, self.speed, self._bodies,
                               self.track.alignment.compiled)

    # ------------------------------------------------------------------ suspension
    def suspension(self, kin):
        """Forces and moments (world) on every body from bushings, bump stops and rotational springs
        (vehicle/elements.py)."""
        return suspension_forces(self._centres, kin["attitude"], kin["position"], kin["velocity"], kin["omega"],
                                 kin["omega_total"], self._suspension)

    # ------------------------------------------------------------------ real track
    def rails(self, kin, state) -> dict:
        """Each wheel's rail at its wheelset's s: ``offset`` (w, 2, 2) [m] and ``rate`` (w, 2, 2)
        [m/s] (wheelset, left | right rail, lateral | vertical; irregularities plus rail masses),
        the track's ``roll`` (w,) [rad] from the cross-level (module docstring) and the wheels'
        rail ``frames`` (3, 2w): for the 2w wheels (left, then the right ones mirrored, as
        :meth:`contact_points` orders them) the roll phi of each wheel's rail and the origin
        (t_y, t_z) [m] of its frame (track/rails.py's rail_frames)."""
        w = self.a.wheelsets.size
        if self.irregular:
            offset, slope, roll = self.track.irregularity_model.rail_state(kin["s"][self.a.wheelsets], self.track.cant_base)
        else:
            offset, slope, roll = np.zeros((w, 2, 2)), np.zeros((w, 2, 2)), np.zeros(w)
        masses = self.rail_masses(state) if self.track_states else _NO_RAIL_MASSES
        rate, frames = rail_frames(offset, slope, roll, masses, self.speed, float(self.track.cant_base))
        return {"offset": offset, "rate": rate, "roll": roll, "frames": frames, "masses": masses}

    # ------------------------------------------------------------------ wheel-rail contact
    def contact_points(self, q, rails=None):
        """The contact points of all wheels (the right wheels as left wheels of the mirrored
        wheelsets, section 3.1.1: configurations w..2w-1) and the wheelsets' Gy, Gz [m]. The
        points of the last two sets of wheel positions are kept: most columns of a finite-difference
        Jacobian (velocities, the bodies that are not wheelsets, the wheelsets' x) do not move the
        wheels relative to their rails."""
        a, wr = self.a, self.wr
        w = a.wheelsets.size
        wheels = np.ravel(q)[self._wheel_index] * self._wheel_sign   # Gy, yaw, roll, Gz of the left, then the right wheels
        wheels[3] += a.height[self._wheel_bodies]
        gy, gz = wheels[0, :w].copy(), wheels[3, :w].copy()
        if rails is not None:
            wheels = on_rails(wheels, rails["frames"])
        key = wheels.tobytes()
        for cached, points, axes in self._contact_cache:
            if cached == key:
                return points, axes, gy, gz
        config = checked_configuration(wheels, "left")
        if wr.patches == "region":
            seeds = self.backend.region_seeds(config)
            self.points_found += seeds[0].size
            points = region_contacts(wr.pair, config, *seeds)
        else:
            points = self.backend.find_configurations(config)
            self.points_found += points.size
        self.contacts_used += points.size
        axes = self._creep_axes(config, points)
        self._contact_cache = [(key, points, axes)] + self._contact_cache[:1]
        return points, axes, gy, gz

    def _creep_axes(self, config, points):
        """The semi-axes (k, 2) [m] of the ellipses the creep laws take instead of Hertz's:
        Kik-Piotrowski's with ``contact_model: kik-piotrowski`` (contact/forces/conformal.py), none
        (0, 2) with Hertz."""
        if self.wr.contact_model == "hertz":
            return np.zeros((0, 2))
        pair = self.wr.pair
        lo, hi = sorted(pair.wheel_domain)
        a, b = kik_piotrowski_axes(
            config.rotation(), config.lateral_displacement, config.vertical_position, points.config,
            np.ascontiguousarray(points.wheel[:, 1]), points.penetration, points.contact_angle, pair.kernel_tables(),
            VIRTUAL_PENETRATION_RATIO, QUADRATURE)
        return np.stack([a, b], axis=1)

    def contact(self, kin, q, suspension_moment, record: dict | None = None, rails: dict | None = None):
        """Contact forces and moments (world) on each wheelset (contact/forces/wheel_rail.py); if ``record`` is a
        dict it receives a record of every contact point. With a quasi-static wheelset spin the
        spin perturbation that balances the moments about each axle (``suspension_moment`` (n, 3)
        [N m]: the suspension's moments) is solved and written into ``kin`` (``spin_speed``,
        ``omega_total``). ``rails`` (:meth:`rails`, None on a rigid, perfect track) places each
        wheel's rail; on a flexible track it receives ``wheel_force`` (w, 2, 2) [N], the forces of
        the rails on the wheels (wheelset, left | right, Y | Q)."""
        a = self.a
        points, creep_axes, gy, gz = self.contact_points(q, rails)
        if rails is None:
            rail, normal, rail_velocity = points.rail, points.normal, np.zeros((points.size, 3))
        else:
            # the points' rail points and normals from their rails' frames to the track frame, and
            # the velocity of the rail surface under each contact (track/rails.py)
            rail, normal, rail_velocity = to_track(points.rail, points.normal, points.config, rails["frames"],
                                                   rails["rate"], kin["frame"], a.wheelsets)
        geometry = ContactGeometry(points.config, rail, normal, points.penetration,
                                   points.wheel_curvature, points.rail_curvature, creep_axes, rail_velocity)
        motion = WheelsetMotion(a.wheelsets, kin["frame"], kin["velocity"], kin["omega_total"], kin["spin_speed"],
                                kin["axle"], gy, gz, suspension_moment)
        force, moment, N, force_aux, creepage, creep_local, status, value = wheel_rail_forces(
            geometry, motion, self._law, self.creep.code, self.creep_enabled)
        if status:
            raise ContactError(WHEEL_RAIL_STATUS[status].format(value=value))
        if self.track_states:
            flexibility = self.flexibility
            rails["derivatives"], rails["wheel_force"] = rail_mass_derivatives(
                rails["masses"], points.config, force_aux, flexibility.mass, flexibility.stiffness,
                flexibility.damping, a.wheelsets.size)
        if record is not None:
            w = a.wheelsets.size
            flip = np.ones((points.size, 3))
            flip[points.config >= w, :2] = -1.0
            record.update(wheelset=points.config % w, right=points.config >= w, rail=rail * flip,
                          wheel=points.wheel * flip, normal=normal * flip, normal_force=N, force_aux=force_aux,
                          penetration=points.penetration, contact_angle=points.contact_angle,
                          rolling_radius=points.rolling_radius, creepage=creepage, creep_force=creep_local)
        return force, moment

    # ------------------------------------------------------------------ right-hand side
    def accelerations(self, t, state, record: dict | None = None):
        """d(state)/dt; if ``record`` is a dict it receives the contact record of this evaluation."""
        self.evaluations += 1
        q, v, spin = self.unpack(state)
        q = np.where(self.locked, 0.0, q)
        motion = self.motion(t, q, v, spin)
        kin = motion._asdict()
        f_s, m_s = self.suspension(kin)
        rails = self.rails(kin, state) if self.irregular or self.track_states else None
        f_c, m_c = self.contact(kin, q, m_s, record, rails)
        if record is not None:
            record["kinematics"] = kin
            if rails is not None:
                record["rails"] = rails
        out = equations_of_motion(v, self._bodies, motion, f_s + f_c, m_s + m_c, self.speed, self.spin_states > 0)
        if self.track_states:
            out = np.concatenate([out, rails["derivatives"]])
        return out

    # ------------------------------------------------------------------ static equilibrium
    def static_equilibrium(self, t: float = 0.0, tolerance: float = 1e-6, lateral_displacement: float = 0.0):
        """State of static equilibrium at time t on the track (no creep forces, no velocities),
        with every body shifted sideways by ``lateral_displacement`` [m] (held, not solved).

        Two stages: (1) the bushings' vertical preloads are set to the loads that hold every body
        at its nominal height (a linear least-squares distribution of the weights), then (2) the
        vertical, roll and pitch positions of all bodies are solved (scipy root) with the wheel
        loads from the Hertz contacts, the lateral, longitudinal and yaw positions held at 0, by
        Levenberg-Marquardt least squares (a position that nothing holds, such as the pitch of a
        single axle's frame loaded through its centre of mass, keeps its zero start value). On a
        flexible track the rail masses' positions are solved with them. Returns the state vector; raises ContactError if it does not converge.
        """
        from scipy.optimize import least_squares

        self._set_preloads()
        n = self.a.size
        unknown = np.zeros((n, 6), dtype=bool)
        unknown[:, [2, 3, 4]] = True
        unknown &= ~self.locked
        creep, self.creep_enabled = self.creep_enabled, False
        spin0 = np.zeros(self.spin_states)

        held = np.zeros((n, 6))
        held[:, 1] = lateral_displacement
        count = int(unknown.sum())
        # the rail masses' positions, the first half of their states, weighted by their masses
        rail_count = self.track_states // 2
        rail_weight = np.tile(self.flexibility.mass, rail_count // 2) / self.a.mass.max() if self.track_states else None

        def state_of(values, spin=spin0):
            q = held.copy()
            q[unknown] = values[:count]
            if not self.track_states:
                return self.pack(q, np.zeros((n, 6)), spin)
            return self.pack(q, np.zeros((n, 6)), spin, np.r_[values[count:], np.zeros(rail_count)])

        def residual(values):
            derivative = self.accelerations(t, state_of(values))
            acceleration = self.unpack(derivative)[1]
            body = acceleration[unknown] * self._scale()[unknown]
            if not self.track_states:
                return body
            return np.concatenate([body, self.rail_masses(derivative)[rail_count:] * rail_weight])

        guess = np.zeros((n, 6))
        guess[self.a.wheelsets, 2] = -1e-4  # start with the wheels pressed 0.1 mm into the rails
        start = np.concatenate([guess[unknown], np.zeros(rail_count)]) if self.track_states else guess[unknown]
        try:
            solution = least_squares(residual, start, method="lm", x_scale=1e-3, xtol=1e-14, ftol=1e-14, gtol=1e-14)
        finally:
            self.creep_enabled = creep
        if np.max(np.abs(solution.fun)) > tolerance * GRAVITY:
            raise ContactError(f"static equilibrium not found: {solution.message} (residual {np.max(np.abs(solution.fun)):.3g} m/s^2)")
        record: dict = {}
        self.accelerations(t, state_of(solution.x), record)
        self._check_seated(record, lateral_displacement)
        if not self.spin_states:
            return state_of(solution.x)
        # a dynamic spin starts rolling without longitudinal creepage: V / (mean rolling radius)
        radius = np.array([np.mean(record["rolling_radius"][record["wheelset"] == j]) for j in range(spin0.size)])
        return state_of(solution.x, self.speed / radius - self.speed / self.a.radius)

    def _check_seated(self, record, lateral_displacement):
        """Raise ContactError unless every wheel of the equilibrium bears on its rail: shifted far
        enough sideways, a wheelset can balance on one flange with the other wheel in the air,
        which is a derailed start, not an equilibrium to run from. The same happens on a curve,
        where the lateral positions held at zero deflect the secondary suspension by the car body's
        versine (237 mm on R190 for the Manchester Wagon's 19 m between bogie centres)."""
        for j, body in enumerate(self.a.wheelsets):
            for right, side in ((False, "left"), (True, "right")):
                pick = (record["wheelset"] == j) & (record["right"] == right)
                if not np.any(record["normal_force"][pick] > 0.0):
                    raise ContactError(f"static equilibrium not found: {self.a.names[body]} {side} wheel off its rail "
                                       f"with the vehicle shifted {1e3 * lateral_displacement:g} mm sideways (the "
                                       f"equilibrium holds every body on its track frame's centre line: start "
                                       f"on straight track)")

    def _scale(self):
        """Residual weights turning accelerations into comparable forces (mass, inertia)."""
        return np.column_stack([np.repeat(self.a.mass[:, None], 3, 1), self.a.inertia]) / self.a.mass.max()

    def _set_preloads(self):
        """Vertical bushing preloads carrying each body's weight at the nominal geometry.

        Unknowns: one vertical force per bushing (pushing the upper body up) and the wheel loads
        (two per wheelset, at the nominal contact points y = +-y_taping); equations: vertical force,
        roll and pitch moment of every body. Solved in the least-squares sense (minimum norm for
        a statically indeterminate vehicle, which gives symmetric vehicles symmetric loads).
        """
        a = self.a
        m = a.bushing_bodies.shape[0]
        ws = a.wheelsets
        taping = self.wr.pair.taping_line
        columns = []
        for k in range(m):
            upper, lower = a.bushing_bodies[k]
            x, y, _ = a.bushing_points[k]
            column = np.zeros((a.size, 3))
            for body, sign in ((upper, 1.0), (lower, -1.0)):
                column[body] += sign * np.array([1.0, y, -(x - a.x[body])])
            columns.append(column.ravel())
        for j, body in enumerate(ws):
            for y in (taping, -taping):
                column = np.zeros((a.size, 3))
                column[body] = [1.0, y, 0.0]
                columns.append(column.ravel())
        matrix = np.column_stack(columns)
        weight = np.zeros((a.size, 3))
        weight[:, 0] = a.mass * GRAVITY
        loads = np.linalg.lstsq(matrix, weight.ravel(), rcond=None)[0]
        # in place: the models sharing the assembly read this array (their Suspension records hold it)
        if a.bushing_preload.shape != (m, 3) or not a.bushing_preload.flags.writeable:
            a.bushing_preload = np.zeros((m, 3))
            self._suspension = a.suspension()
        a.bushing_preload[:] = 0.0
        a.bushing_preload[:, 2] = loads[:m]
