"""Wheel-rail forces on a vehicle's wheelsets from their contact points, compiled (numba).

For the contacts of the 2w wheels of w wheelsets (the right wheels given as left wheels of the
mirrored wheelsets, the symmetry of section 3.1.1: configurations w..2w-1, mirrored back here by
y -> -y in the auxiliary frame), at every contact (dynamics.py's module docstring):

1. the contact point, its rail normal n (eq 17) and the rolling direction t_x = i_r, with
   t_y = n x t_x, in the fixed frame; its arm from the wheelset's centre and the velocity of the
   wheel's material point there;
2. Hertz: the relative curvatures A, B (Johnson eq. 4.4; B at least MIN_CURVATURE, a conformal
   contact's floor), the load-independent ellipse and the constant K (contact/forces/normal.py), the
   normal force N = K p^1.5 (1 + c p') with the penetration p and its rate (Hunt-Crossley, never
   pulling), the loaded ellipse's semi-axes (or, for the creep laws, a non-Hertzian patch's
   given ones: contact_model kik-piotrowski);
3. the creep forces of the creep model's compiled law (contact/forces/creep/compiled.py) with Kalker's
   coefficients, and with a quasi-static wheelset spin the spin perturbation that balances the
   moments about each axle (contact/forces/spin_balance.py);
4. the forces and moments summed on the wheelsets.

:func:`wheel_rail_forces` takes three records: the contacts' :class:`ContactGeometry` (from the
search, per evaluation), the bodies' :class:`WheelsetMotion` (per evaluation) and the
:class:`ContactLaw` (constant for a run), with the creep model's compiled law on its own (numba
would type a record holding it in Python at every call: creep/compiled.py), and returns a
:class:`WheelRailForces`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.contact.forces.creep import kalker_kernel
from raildyn.contact.forces.creep.compiled import CreepLaw, PreparedContacts
from raildyn.contact.forces.normal import ellipse_point
from raildyn._compiled.rotations import cross_into, dot, triple
from raildyn.contact.forces.spin_balance import ContactKinematics, creep_forces

#: [1/m] floor of the relative lateral curvature B (conformal contact)
MIN_CURVATURE = 1e-3
#: the status codes of :func:`wheel_rail_forces` (0: all well) and what they mean
STATUS = {1: "Hertz contact needs positive relative curvatures A and B [1/m]; got A={value!r}",
          2: "Hertz eccentricity did not converge for a curvature ratio {value:.3g}",
          3: "Hertz contact needs normal forces >= 0 N; got {value!r}",
          4: "creep forces: the creepages of a contact are not finite"}


class ContactGeometry(NamedTuple):
    """k contacts of the 2w wheels as the search gives them (the right wheels as left wheels of
    the mirrored wheelsets, module docstring), SI."""

    config: np.ndarray
    """The configuration of each contact (k,): wheelset j's left wheel j, its right wheel w + j."""
    rail: np.ndarray
    """The rail points (k, 3) [m], auxiliary frame, as left wheels."""
    normal: np.ndarray
    """The rail normals (k, 3) (eq 17), auxiliary frame, as left wheels."""
    penetration: np.ndarray
    """The normal penetrations (k,) [m], positive when overlapping."""
    wheel_curvature: np.ndarray
    """The wheel's curvatures (longitudinal, lateral) (k, 2) [1/m]."""
    rail_curvature: np.ndarray
    """The rail's curvatures (k, 2) [1/m]."""
    creep_axes: np.ndarray
    """The semi-axes (a, b) (k, 2) [m] of the ellipses the creep laws take instead of Hertz's (a
    non-Hertzian patch, contact/forces/conformal.py); (0, 2): Hertz's."""
    rail_velocity: np.ndarray
    """The velocity (k, 3) [m/s] (fixed frame) of the rail surface under each contact as the wheel
    sees it -- a flexible rail's motion plus V times an irregularity's slope along s; zeros on a
    rigid, perfect track -- which the creepages and the penetration rate are taken against."""


class WheelsetMotion(NamedTuple):
    """The motion of a vehicle's n bodies, of which w are wheelsets, as the contact forces need it
    (fixed frame, SI)."""

    wheelsets: np.ndarray
    """The wheelsets' body indices (w,)."""
    frame: np.ndarray
    """The bodies' track-following frames (n, 3, 3)."""
    velocity: np.ndarray
    """The bodies' velocities (n, 3) [m/s]."""
    omega_total: np.ndarray
    """The bodies' angular velocities with the wheelsets' spin (n, 3) [rad/s]."""
    spin_speed: np.ndarray
    """The wheelsets' spin speeds (w,) [rad/s]."""
    axle: np.ndarray
    """The wheelsets' axle directions (w, 3)."""
    gy: np.ndarray
    """The wheelsets' Gy (w,) [m]."""
    gz: np.ndarray
    """The wheelsets' Gz (w,) [m]."""
    suspension_moment: np.ndarray
    """The suspension's moments on all bodies (n, 3) [N m] (for the spin balance)."""


class ContactLaw(NamedTuple):
    """The constants of the contact forces for a run: Hertz, the creep law and the spin balance
    (dynamics.VehicleModel builds it once)."""

    contact_modulus: float
    """E* [Pa] of the Hertz contact (normal.contact_modulus)."""
    damping: float
    """The Hunt-Crossley coefficient c [s/m]: N = K p^1.5 (1 + c p')."""
    balance: bool
    """Whether the wheelsets' spin is quasi-static (balanced in every evaluation)."""
    saturates: bool
    """Whether the creep law saturates (|F| <= mu N: no force where mu = 0)."""
    creep_parameters: np.ndarray
    """The creep law's parameters (CreepModel.kernel_parameters())."""
    friction: float
    """mu [-]."""
    shear_modulus: float
    """G [Pa]."""
    poisson: float
    """Poisson's ratio [-] (Kalker's coefficients)."""
    speed: float
    """The vehicle's speed V [m/s] (the laws' rolling speed)."""
    reference_speed: float
    """The creepages' reference speed [m/s] (creep.reference_speed)."""
    slip_limit: np.ndarray
    """The largest spin perturbation of each wheelset (w,) [rad/s]."""
    kalker: tuple
    """Kalker's tables (creep.KALKER_TABLES: knots, spline, end slopes)."""


class WheelRailForces(NamedTuple):
    """:func:`wheel_rail_forces`' results."""

    force: np.ndarray
    """The forces on the bodies (n, 3) [N], fixed frame."""
    moment: np.ndarray
    """The moments on the bodies about their centres of mass (n, 3) [N m], fixed frame."""
    normal_force: np.ndarray
    """N (k,) [N]."""
    force_aux: np.ndarray
    """The contact forces in the auxiliary frame (k, 3) [N], the right wheels' mirrored back."""
    creepage: np.ndarray
    """The creepages (xi_x, xi_y [-], phi [1/m]) (k, 3)."""
    creep_local: np.ndarray
    """The creep forces of the rail on the wheel in the contact plane and the spin moment (T_x
    along t_x, T_y along t_y [N], M_z [N m]) (k, 3)."""
    status: int
    """0, or a code of STATUS."""
    value: float
    """The offending value of a status."""


@njit(cache=True, nogil=True, error_model="numpy")
def wheel_rail_forces(geometry, motion, law, creep_law, creep):
    """The forces and moments (fixed frame, about the centres of mass) on the wheelsets of the
    contacts of the :class:`ContactGeometry` ``geometry`` (module docstring), with the bodies'
    :class:`WheelsetMotion`, the run's :class:`ContactLaw` and the creep model's compiled law
    ``creep_law`` (CreepModel.code); ``creep``: whether to compute creep forces (False: the normal
    forces alone, as the static equilibrium wants).

    With ``law.balance`` the spin perturbations are added to ``motion.spin_speed`` and
    ``motion.omega_total`` in place. Returns a :class:`WheelRailForces`: status 0, or a code of
    STATUS with the offending value."""
    geometry, motion, law = borrowed((geometry, motion, law))
    config, rail, normal, penetration = geometry.config, geometry.rail, geometry.normal, geometry.penetration
    wheel_curvature, rail_curvature = geometry.wheel_curvature, geometry.rail_curvature
    creep_axes, rail_velocity = geometry.creep_axes, geometry.rail_velocity
    wheelsets, frame, velocity, omega_total = motion.wheelsets, motion.frame, motion.velocity, motion.omega_total
    spin_speed, axle, gy, gz, suspension_moment = (motion.spin_speed, motion.axle, motion.gy, motion.gz,
                                                   motion.suspension_moment)
    e_star, damping, balance, saturates = law.contact_modulus, law.damping, law.balance, law.saturates
    friction, shear_modulus, poisson, speed = law.friction, law.shear_modulus, law.poisson, law.speed
    knots, spline, end_slopes = law.kalker
    n_bodies = frame.shape[0]
    w, k = wheelsets.size, config.size
    force, moment = np.zeros((n_bodies, 3)), np.zeros((n_bodies, 3))
    N, force_aux = np.zeros(k), np.zeros((k, 3))
    wheelset, body = np.empty(k, dtype=np.int64), np.empty(k, dtype=np.int64)
    arm, n_world, t_long, t_lat = np.empty((k, 3)), np.empty((k, 3)), np.empty((k, 3)), np.empty((k, 3))
    point_velocity, omega, axles = np.empty((k, 3)), np.empty((k, 3)), np.empty((k, 3))
    a, b, log_ratio = np.ones(k), np.ones(k), np.zeros(k)
    contact = np.zeros(k, dtype=np.bool_)
    fixed = np.zeros(w)
    creepage, creep_local = np.zeros((k, 3)), np.zeros((k, 3))
    for i in range(k):
        j = config[i] % w
        mirror = -1.0 if config[i] >= w else 1.0
        wheelset[i], body[i] = j, wheelsets[j]
        F = frame[body[i]]
        rx, ry, rz = mirror * rail[i, 0], mirror * rail[i, 1] - gy[j], rail[i, 2] - gz[j]
        nx, ny, nz = mirror * normal[i, 0], mirror * normal[i, 1], normal[i, 2]
        for d in range(3):
            arm[i, d] = F[d, 0] * rx + F[d, 1] * ry + F[d, 2] * rz
            n_world[i, d] = F[d, 0] * nx + F[d, 1] * ny + F[d, 2] * nz
            t_long[i, d] = F[d, 0]
            omega[i, d], axles[i, d] = omega_total[body[i], d], axle[j, d]
        cross_into(n_world[i], t_long[i], t_lat[i])
        cross_into(omega[i], arm[i], point_velocity[i])
        for d in range(3):      # relative to the rail surface
            point_velocity[i, d] = point_velocity[i, d] + velocity[body[i], d] - rail_velocity[i, d]
        rate = -(point_velocity[i, 0] * n_world[i, 0] + point_velocity[i, 1] * n_world[i, 1]
                 + point_velocity[i, 2] * n_world[i, 2])    # the spin moves points along the surface
        A = 0.5 * (wheel_curvature[i, 0] + rail_curvature[i, 0])
        B = max(0.5 * (wheel_curvature[i, 1] + rail_curvature[i, 1]), MIN_CURVATURE)
        if not (A > 0.0 and B > 0.0):
            return WheelRailForces(force, moment, N, force_aux, creepage, creep_local, 1, A)
        size, aspect, _, longitudinal_is_major, stiffness, converged = ellipse_point(A, B, e_star)
        if not converged:
            return WheelRailForces(force, moment, N, force_aux, creepage, creep_local, 2, max(A, B) / min(A, B))
        depth = max(penetration[i], 0.0)
        N[i] = max(depth**1.5 * (stiffness + stiffness * damping * rate), 0.0)
        if not N[i] >= 0.0:
            return WheelRailForces(force, moment, N, force_aux, creepage, creep_local, 3, N[i])
        major = size * np.cbrt(N[i])
        minor = major * aspect
        semi_a, semi_b = (major, minor) if longitudinal_is_major else (minor, major)
        if creep_axes.shape[0] > 0:
            semi_a, semi_b = creep_axes[i, 0], creep_axes[i, 1]
        contact[i] = N[i] > 0.0 and semi_a > 0.0 and semi_b > 0.0 and (friction > 0.0 or not saturates)
        if contact[i]:
            a[i], b[i] = semi_a, semi_b
            log_ratio[i] = np.log(semi_a / semi_b)
        fixed[j] += N[i] * triple(axles[i], arm[i], n_world[i])       # a . (arm x N n)
    delta = np.zeros(w)
    creep_force, spin_moment = np.zeros((k, 3)), np.zeros(k)
    if creep and k > 0:
        if balance:
            for j in range(w):
                m = suspension_moment[wheelsets[j]]
                fixed[j] += axle[j, 0] * m[0] + axle[j, 1] * m[1] + axle[j, 2] * m[2]
        coefficients = kalker_kernel(log_ratio, np.full(k, poisson), knots, spline, end_slopes)
        loads = np.ones(k)          # a loop, not np.where: no broadcasting code to compile
        for i in range(k):
            if contact[i]:
                loads[i] = N[i]
        mu = np.full(k, friction) if friction > 0.0 or not saturates else np.ones(k)
        kinematics = ContactKinematics(wheelset, point_velocity, omega, axles, arm, t_long, t_lat, n_world)
        contacts = PreparedContacts(a, b, loads, mu, np.full(k, shear_modulus),
                                    (coefficients[0], coefficients[1], coefficients[2], coefficients[3]),
                                    np.full(k, speed), contact)
        delta, creep_force, spin_moment, creepage, finite = creep_forces(
            balance, CreepLaw(creep_law, law.creep_parameters), law.reference_speed, kinematics, contacts,
            fixed if balance else np.zeros(w), law.slip_limit)
        if not finite:
            return WheelRailForces(force, moment, N, force_aux, creepage, creep_local, 4, 0.0)
        if balance:
            for j in range(w):
                spin_speed[j] += delta[j]
                for d in range(3):
                    omega_total[wheelsets[j], d] += delta[j] * axle[j, d]
    f, torque = np.empty(3), np.empty(3)
    for i in range(k):
        F = frame[body[i]]
        for d in range(3):
            f[d] = N[i] * n_world[i, d] + creep_force[i, d]
        cross_into(arm[i], f, torque)
        for d in range(3):
            force[body[i], d] += f[d]
            moment[body[i], d] += torque[d] + spin_moment[i] * n_world[i, d]
            force_aux[i, d] = F[0, d] * f[0] + F[1, d] * f[1] + F[2, d] * f[2]
        creep_local[i, 0], creep_local[i, 1] = dot(creep_force[i], t_long[i]), dot(creep_force[i], t_lat[i])
        creep_local[i, 2] = spin_moment[i]
    return WheelRailForces(force, moment, N, force_aux, creepage, creep_local, 0, 0.0)
