"""ROS34PW2: a linearly implicit Rosenbrock-W method with a lagged, finite-difference Jacobian.

Why this method for rail vehicles (simulation.py has the measurements): the stiff modes -- the
wheelsets bouncing on their Hertz contacts and the creep forces damping their lateral and yaw
motion -- belong to the wheel-rail contact, and they change slowly except where a contact appears
or goes. A W-method keeps its order with *any* matrix W in place of the Jacobian (Hairer and
Wanner, Solving ODEs II, section IV.7), so one Jacobian estimate can serve many steps: it only has
to hold the stiff modes for stability. Newton-type implicit methods (scipy's BDF and Radau)
instead need a good Jacobian to converge at all, and recompute it at every change of the contact
set.

The scheme (Rang and Angermann, BIT 45 (2005) 761-787; 4 stages, order 3, embedded order 2,
L-stable, stiffly accurate, W-method of order 3), for y' = f(t, y) and step h:

    (I - h gamma J) k_i = h f(t + alpha_i h, y + sum_j alpha_ij k_j) + h J sum_j gamma_ij k_j
    y_new = y + sum_i b_i k_i,      error estimate  sum_i (b_i - b^_i) k_i

with J the lagged Jacobian and, by default, no df/dt term: the time is treated as a state whose
column of J is taken as zero, which a W-method allows. With ``time_derivative`` the stages take
the non-autonomous term of Hairer and Wanner's eq (7.4') too, + gamma_i h^2 f_t with
gamma_i = sum_(j <= i) gamma_ij, f_t = df/dt at the step's start by a forward difference (one more
right-hand side a step). The order is the same either way; what changes is the error of stiff
modes driven by an explicit time dependence when J is not exact. A stiff oscillator driven
through its spring by a moving base (x'' = -w^2 (x - g(t)) - 2 zeta w x', w = 2500 rad/s,
zeta = 0.3, h = 1 ms) with a Jacobian 20 % off: error estimate of x' 0.53 without f_t, 0.13 with
it (with the exact Jacobian 4e-6 both). That is the wheel-rail contact on irregular track: the
rails move under the wheels at V times their slopes, the contact stiffness changes with the wheel
load, and the lagged J is never exact (simulation.py switches it on there; docs/performance.md has
the measurements). The step size follows the usual controller on the error norm (exponent 1/3).
J is estimated by finite differences, columns grouped by the sparsity pattern (columns touching
disjoint rows share one evaluation), and re-estimated when a step is rejected with a Jacobian at
least ``min_jacobian_age`` accepted steps old, and after ``jacobian_age`` accepted steps. A stage's
trial state can land far from the solution (a lagged matrix with a spurious unstable eigenvalue
where a contact appears, I - h gamma J nearly singular): exceptions of ``trial_errors`` raised by f
at a trial state (a wheelset turned beyond the contact search's range) reject the attempt like a
non-finite error estimate -- a step five times shorter, and J re-estimated unless fresh -- instead
of ending the integration; raised at an accepted state they propagate. An
integration that continues another (the next stretch of a ramp-down, whose right-hand side changed
with the speed) can start from that one's Jacobian, its age and its step size (``jacobian``,
``jacobian_age0``, ``first_step``) instead of estimating a new Jacobian and growing the step from
``first_step``'s default again. Dense output: cubic Hermite interpolation between the step's end
points and derivatives.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg
from scipy.integrate import DenseOutput, OdeSolver

# ROS34PW2 (Rang and Angermann 2005), in the form of Hairer and Wanner; tests/unit/test_rosenbrock.py
# checks its order, with any Jacobian, and its stability function
GAMMA = 4.3586652150845900e-01
ALPHA = np.array([[0.0, 0.0, 0.0, 0.0],
                  [8.7173304301691801e-01, 0.0, 0.0, 0.0],
                  [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
GAMMAS = np.array([[0.0, 0.0, 0.0, 0.0],
                   [-8.7173304301691801e-01, 0.0, 0.0, 0.0],
                   [-9.0338057013044082e-01, 5.4180672388095326e-02, 0.0, 0.0],
                   [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0.0]])
B = np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, 4.3586652150845900e-01])
B_EMBEDDED = np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 0.5, 2.1793326075422950e-01])
STAGE_TIMES = ALPHA.sum(axis=1)
#: gamma_i = sum_(j <= i) gamma_ij, the factors of the stages' h^2 f_t (the last is 0: stiffly accurate)
TIME_GAMMAS = np.array([GAMMA, GAMMA + GAMMAS[1, 0], GAMMA + GAMMAS[2, 0] + GAMMAS[2, 1], 0.0])

_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 5.0

# LAPACK's LU factorisation and solve, which scipy.linalg.lu_factor and lu_solve call (the same
# routines, the same results), without those wrappers' checks: about 40 us a step
_GETRF, _GETRS = scipy.linalg.get_lapack_funcs(("getrf", "getrs"), (np.zeros(1),))


def column_groups(sparsity: np.ndarray) -> list[np.ndarray]:
    """Columns of a Jacobian grouped so that no two columns of a group have a nonzero in the same
    row (greedy colouring, densest columns first): one function evaluation per group."""
    sparsity = np.asarray(sparsity, dtype=bool)
    order = np.argsort(-sparsity.sum(axis=0), kind="stable")
    groups: list[list[int]] = []
    rows: list[np.ndarray] = []
    for column in order:
        for group, used in zip(groups, rows):
            if not np.any(used & sparsity[:, column]):
                group.append(column)
                used |= sparsity[:, column]
                break
        else:
            groups.append([column])
            rows.append(sparsity[:, column].copy())
    return [np.array(sorted(g)) for g in groups]


class ROS34PW2(OdeSolver):
    """scipy ``OdeSolver`` for ROS34PW2 (module docstring). ``atol`` scalar or per component;
    ``jac_sparsity`` (n, n) bool, which f_i may depend on y_j (default: dense);
    ``jacobian_age``: accepted steps after which J is re-estimated; ``min_jacobian_age``: accepted
    steps before a rejection may re-estimate it (measured on the S-curve's entry, 2.5 s: 400 and 50
    need 4,608 right-hand sides, 100 and 5 need 5,643 -- rejections there mostly come from the
    non-smooth contact, not from a stale J); ``difference_step`` the least finite-difference step
    per component (scalar or (n,)), at least 1.5e-8 |y| is taken; ``jacobian`` (n, n) a matrix to
    start with instead of an estimate at (t0, y0) (a previous integration's, ``jacobian_age0``
    accepted steps old), which any matrix may be for a W-method; ``time_derivative``: the stages
    take the h^2 f_t term (module docstring), f_t from f(t + ``time_difference_step``, y).
    ``trial_errors``: exception classes that reject an attempt when a stage's trial state raises
    them (module docstring). ``next_step``: the step size the controller proposes after the last
    step, or the one it had proposed for it if the end of the interval shortened it (where an
    integration that continues this one starts)."""

    def __init__(self, fun, t0, y0, t_bound, max_step=np.inf, rtol=1e-4, atol=1e-7, first_step=None,
                 jac_sparsity=None, jacobian_age=400, min_jacobian_age=50, difference_step=1.5e-8,
                 jacobian=None, jacobian_age0=0, time_derivative=False, time_difference_step=1e-6,
                 trial_errors=()):
        super().__init__(fun, t0, y0, t_bound, vectorized=False)
        self.rtol, self.atol = rtol, np.broadcast_to(np.asarray(atol, dtype=float), self.y.shape)
        self.max_step = max_step
        self.h = min(first_step or 1e-5, max_step)
        self.jacobian_age, self.min_jacobian_age = jacobian_age, min_jacobian_age
        self.difference_step = np.broadcast_to(np.asarray(difference_step, dtype=float), self.y.shape)
        self.time_derivative, self.time_difference_step = bool(time_derivative), float(time_difference_step)
        sparsity = np.ones((self.n, self.n), dtype=bool) if jac_sparsity is None else np.asarray(jac_sparsity, bool)
        self._sparsity = sparsity
        self._groups = column_groups(sparsity)
        self.trial_errors, self._trial_failed, self._trial_error = tuple(trial_errors), False, None
        self.f = self.fun(self.t, self.y)
        if jacobian is None:
            self.J, self._age = self._jacobian(self.t, self.y, self.f), 0
        else:
            self.J, self._age = np.array(jacobian, dtype=float), int(jacobian_age0)
        self._identity = np.eye(self.n)
        self.next_step = self.h
        self.t_old = self.f_old = self.y_old = None

    def _jacobian(self, t, y, f):
        """Finite-difference Jacobian at (t, y), f = f(t, y), one evaluation per column group."""
        self.njev += 1
        step = np.maximum(self.difference_step, 1.5e-8 * np.abs(y))
        J = np.zeros((self.n, self.n))
        for group in self._groups:
            y_plus = y.copy()
            y_plus[group] += step[group]
            df = self.fun(t, y_plus) - f
            for column in group:
                rows = self._sparsity[:, column]
                J[rows, column] = df[rows] / step[column]
        return J

    def _trial(self, t, y):
        """f at a stage's trial state; NaN (a rejected attempt) where it raises a trial error."""
        try:
            return self.fun(t, y)
        except self.trial_errors as exc:
            self._trial_failed, self._trial_error = True, exc
            return np.full(self.n, np.nan)

    def _step_impl(self):
        t, y, f = self.t, self.y, self.f
        fresh = self._age == 0
        proposed = min(self.h, self.max_step)
        # df/dt at (t, y), the same for every attempt of this step
        f_t = None
        if self.time_derivative:
            f_t = (self.fun(t + self.time_difference_step, y) - f) / self.time_difference_step
        while True:
            h = min(self.h, self.max_step, abs(self.t_bound - t))
            lu, piv, info = _GETRF(self._identity - h * GAMMA * self.J, overwrite_a=True)
            if info < 0:
                raise ValueError(f"illegal value in {-info}th argument of internal getrf (lu_factor)")
            if info > 0:
                warnings.warn(f"Diagonal number {info} is exactly zero. Singular matrix.",
                              scipy.linalg.LinAlgWarning, stacklevel=2)
            self.nlu += 1
            self._trial_failed = False
            k = np.zeros((4, self.n))
            for i in range(4):
                stage_f = f if i == 0 else self._trial(t + STAGE_TIMES[i] * h, y + ALPHA[i, :i] @ k[:i])
                stage = h * stage_f + h * (self.J @ (GAMMAS[i, :i] @ k[:i]))
                if f_t is not None and TIME_GAMMAS[i]:
                    stage += (TIME_GAMMAS[i] * h * h) * f_t
                k[i] = _GETRS(lu, piv, stage, overwrite_b=True)[0]
            y_new = y + B @ k
            scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            error = np.sqrt(np.mean((((B - B_EMBEDDED) @ k) / scale) ** 2))
            if np.isfinite(error) and error <= 1.0:
                break
            if not fresh and (self._age >= self.min_jacobian_age or self._trial_failed):
                self.J = self._jacobian(t, y, f)
                self._age, fresh = 0, True
            factor = _MIN_FACTOR if not np.isfinite(error) else max(_MIN_FACTOR, _SAFETY * error ** (-1 / 3))
            self.h = h * factor
            proposed = self.h
            if self.h < 1e-12:
                why = f" (the last trial state: {self._trial_error})" if self._trial_failed else ""
                return False, f"step size {self.h:.3g} s too small{why}"
        self.t_old, self.y_old, self.f_old = t, y, f
        self.t, self.y = t + h, y_new
        self.f = self.fun(self.t, self.y)
        self.h = h * min(_MAX_FACTOR, _SAFETY * max(error, 1e-10) ** (-1 / 3))
        # the end of the interval shortened the step: a continuing integration starts from the
        # step the controller had proposed, not from the shortened one's successor
        self.next_step = max(self.h, proposed) if h < proposed else self.h
        self._age += 1
        if self._age >= self.jacobian_age:
            self.J = self._jacobian(self.t, self.y, self.f)
            self._age = 0
        return True, None

    def _dense_output_impl(self):
        return HermiteOutput(self.t_old, self.t, self.y_old, self.y, self.f_old, self.f)


class HermiteOutput(DenseOutput):
    """Cubic Hermite interpolation on one step from the end values and derivatives."""

    def __init__(self, t_old, t, y_old, y, f_old, f):
        super().__init__(t_old, t)
        self.h = t - t_old
        self.y_old, self.y_new, self.f_old, self.f_new = y_old, y, f_old, f

    def _call_impl(self, t):
        x = (np.asarray(t) - self.t_old) / self.h
        h00, h10 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x
        h01, h11 = -2 * x**3 + 3 * x**2, x**3 - x**2
        y = (np.multiply.outer(self.y_old, h00) + np.multiply.outer(self.f_old * self.h, h10)
             + np.multiply.outer(self.y_new, h01) + np.multiply.outer(self.f_new * self.h, h11))
        return y
