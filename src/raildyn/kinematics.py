"""Kinematics of a vehicle's bodies in their track-following frames, compiled (numba).

dynamics.py's module docstring has the coordinates: body b rides with the auxiliary frame F(s_b)
at s_b = s_start + V t + x_b + q_x (eqs 4-6), its position is O_r(s_b) + F (0, q_y, h_b + q_z),
its attitude F Rz(yaw) Ry(pitch) Rx(roll), its absolute angular velocity F w (w the velocity
states), and the frame moves with the velocity (V + q_x') i_r and the angular velocity
(V + q_x') (kappa k_f + dbeta_c/ds i_r). A wheelset also spins about its axle at V/r0 plus its
spin perturbation.

:func:`body_kinematics` takes the vehicle's :class:`Bodies` (constant for a run) and the track's
alignment (track.alignment.AlignmentPieces) and returns a :class:`BodyMotion`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from raildyn._compiled.borrow import borrowed
from raildyn.track.alignment import _on_piece
from raildyn._compiled.rotations import cross_into, rz_rx_into


class Bodies(NamedTuple):
    """A vehicle's n bodies, w of them wheelsets, as the compiled kinematics and equations of
    motion read them (dynamics.VehicleModel builds it once), SI."""

    x: np.ndarray
    """The nominal positions along the vehicle (n,) [m], forward."""
    height: np.ndarray
    """The heights of the centres of mass above the top of rail (n,) [m]."""
    mass: np.ndarray
    """The masses (n,) [kg]."""
    inertia: np.ndarray
    """The principal inertias Ixx, Iyy, Izz (n, 3) [kg m^2]."""
    locked: np.ndarray
    """The degrees of freedom held at 0 (n, 6)."""
    wheelsets: np.ndarray
    """The wheelsets' body indices (w,), leading first."""
    radius: np.ndarray
    """The wheelsets' nominal rolling radii r0 (w,) [m]."""


class BodyMotion(NamedTuple):
    """The bodies' motion at one time (:func:`body_kinematics`), fixed frame, SI."""

    s: np.ndarray
    """The bodies' abscissae along the track (n,) [m]."""
    frame: np.ndarray
    """Their track-following frames F (n, 3, 3) (eq 5)."""
    kappa: np.ndarray
    """The track's curvature there (n,) [1/m]."""
    omega_frame: np.ndarray
    """The frames' angular velocities (n, 3) [rad/s]."""
    position: np.ndarray
    """The centres of mass (n, 3) [m]."""
    velocity: np.ndarray
    """Their velocities (n, 3) [m/s]."""
    attitude: np.ndarray
    """The bodies' attitudes F Rz(yaw) Ry(pitch) Rx(roll) (n, 3, 3)."""
    omega: np.ndarray
    """The absolute angular velocities without the wheelsets' spin (n, 3) [rad/s]."""
    omega_total: np.ndarray
    """... and with it (n, 3) [rad/s]."""
    axle: np.ndarray
    """The wheelsets' axle directions (w, 3)."""
    spin_speed: np.ndarray
    """The wheelsets' spin speeds V/r0 + spin (w,) [rad/s]."""


@njit(cache=True, nogil=True)
def small_rotation_into(roll, pitch, yaw, out):
    """Rz(yaw) Ry(pitch) Rx(roll) [rad] into ``out`` (3, 3)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    out[0, 0], out[0, 1], out[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    out[1, 0], out[1, 1], out[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    out[2, 0], out[2, 1], out[2, 2] = -sp, cp * sr, cp * cr


@njit(cache=True, nogil=True)
def body_kinematics(t, q, v, spin, start, speed, bodies, alignment):
    """The :class:`BodyMotion` of n bodies with positions q and velocities v (n, 6) at time t [s]
    (the vehicle's front at ``start`` [m] at t = 0, moving at ``speed`` [m/s]; the :class:`Bodies`'
    nominal positions along the vehicle and heights, the wheelsets' body indices and nominal
    radii; the wheelsets' spin perturbations ``spin`` (w,) or (0,) [rad/s]; the track's alignment
    as track.alignment.alignment_states reads it, an AlignmentPieces)."""
    q, v, spin, bodies, alignment = borrowed((q, v, spin, bodies, alignment))
    x_nominal, height, wheelsets, radius = bodies.x, bodies.height, bodies.wheelsets, bodies.radius
    joins, pieces, nodes, weights = alignment.joins, alignment.pieces, alignment.nodes, alignment.weights
    n = q.shape[0]
    s = np.empty(n)
    frame, attitude, rotation = np.empty((n, 3, 3)), np.empty((n, 3, 3)), np.empty((3, 3))
    kappa, omega_frame = np.empty(n), np.empty((n, 3))
    position, velocity, omega = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    for i in range(n):
        s[i] = start + speed * t + x_nominal[i] + q[i, 0]
        index = np.searchsorted(joins, s[i], side="right")
        x, y, heading, kappa[i], cant, cant_rate = _on_piece(pieces[index], s[i] - pieces[index, 0], nodes, weights)
        F = frame[i]
        rz_rx_into(heading, cant, F)                                   # eq (5)
        ds = speed + v[i, 0]
        omega_frame[i, 0], omega_frame[i, 1] = ds * cant_rate * F[0, 0], ds * cant_rate * F[1, 0]
        omega_frame[i, 2] = ds * (kappa[i] + cant_rate * F[2, 0])
        arm = F[:, 1] * q[i, 1] + F[:, 2] * (height[i] + q[i, 2])
        position[i, 0], position[i, 1], position[i, 2] = x + arm[0], y + arm[1], arm[2]
        cross_into(omega_frame[i], arm, velocity[i])
        for k in range(3):      # no array assigned into a slice (docs/architecture.md, compiled kernels)
            velocity[i, k] += ds * F[k, 0] + F[k, 1] * v[i, 1] + F[k, 2] * v[i, 2]
        small_rotation_into(q[i, 3], q[i, 4], q[i, 5], rotation)
        np.dot(F, rotation, attitude[i])
        np.dot(F, v[i, 3:6], omega[i])      # absolute, from its frame-axes components
    w = wheelsets.size
    axle, spin_speed = np.empty((w, 3)), np.empty(w)
    omega_total = omega.copy()
    for j in range(w):
        spin_speed[j] = speed / radius[j] + (spin[j] if spin.size else 0.0)
        for k in range(3):
            axle[j, k] = attitude[wheelsets[j], k, 1]
            omega_total[wheelsets[j], k] += spin_speed[j] * axle[j, k]
    return BodyMotion(s, frame, kappa, omega_frame, position, velocity, attitude, omega, omega_total, axle, spin_speed)
