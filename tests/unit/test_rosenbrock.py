"""ROS34PW2 against closed forms: its order with the exact and with a wrong Jacobian (the W-method
property), L-stability, stiff problems at steps far beyond an explicit method's, dense output."""

import numpy as np
import pytest

from raildyn.rosenbrock import ALPHA, B, B_EMBEDDED, GAMMA, GAMMAS, ROS34PW2, column_groups

STIFF = 50.0  # [1/s] the decay rate of the test problem's second component


def rhs(t, y):
    """Logistic growth and a stiff relaxation towards cos t (non-autonomous)."""
    return np.array([y[0] * (1.0 - y[0]), -STIFF * (y[1] - np.cos(t)) - np.sin(t)])


def exact(t, y0):
    """Closed form of :func:`rhs` from y0 at t = 0."""
    return np.array([1.0 / (1.0 + (1.0 / y0[0] - 1.0) * np.exp(-t)), np.cos(t) + (y0[1] - 1.0) * np.exp(-STIFF * t)])


def fixed_steps(h, T, jacobian=None, time_derivative=False):
    """Integrate with constant steps h (a tolerance no error reaches); ``jacobian`` replaces the
    estimated one for the whole run."""
    y0 = np.array([0.2, 0.3])
    solver = ROS34PW2(rhs, 0.0, y0, T, max_step=h, first_step=h, rtol=1e9, atol=1e9, jacobian_age=10**9,
                      time_derivative=time_derivative)
    if jacobian is not None:
        solver.J = jacobian
    while solver.status == "running":
        solver.step()
    return np.max(np.abs(solver.y - exact(T, y0)))


@pytest.mark.parametrize("time_derivative", [False, True], ids=["autonomous form", "with f_t"])
@pytest.mark.parametrize("jacobian", [None, np.array([[0.3, 0.0], [0.5, -20.0]]), np.zeros((2, 2))],
                         ids=["estimated", "wrong", "zero"])
def test_third_order_with_any_jacobian(jacobian, time_derivative):
    # a W-method: the order does not depend on the matrix standing for the Jacobian, nor on the
    # stages' h^2 f_t term
    errors = np.array([fixed_steps(h, 2.0, jacobian, time_derivative) for h in (0.005, 0.0025, 0.00125)])
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(orders - 3.0) < 0.2), orders


def test_l_stable_and_consistent():
    # stability function R(z) = 1 + z b^T (I - z (alpha + Gamma))^-1 1 for y' = lambda y, z = h lambda
    beta = ALPHA + GAMMAS + GAMMA * np.eye(4)

    def R(z, b=B):
        return 1.0 + z * b @ np.linalg.solve(np.eye(4) - z * beta, np.ones(4))

    assert abs(R(-1e9)) < 1e-6                                     # L-stable
    assert all(abs(R(1j * w)) <= 1.0 + 1e-12 for w in np.logspace(-2, 4, 200))   # A-stable on the axis
    assert abs(B.sum() - 1.0) < 1e-14 and abs(B_EMBEDDED.sum() - 1.0) < 1e-14
    for z in (1e-2, -1e-2):                                         # R(z) = e^z to third order
        assert abs(R(z) - np.exp(z)) < 0.1 * abs(z) ** 4


def test_stiff_problem_takes_steps_beyond_explicit_stability():
    # y' = -1e5 (y - cos t) - sin t: an explicit method needs steps below 3e-5 s
    def f(t, y):
        return -1e5 * (y - np.cos(t)) - np.sin(t)

    solver = ROS34PW2(f, 0.0, np.array([1.0]), 10.0, rtol=1e-6, atol=1e-9, max_step=1.0)
    steps = 0
    while solver.status == "running":
        solver.step()
        steps += 1
    assert solver.status == "finished"
    assert abs(solver.y[0] - np.cos(10.0)) < 1e-5
    assert steps < 500


def test_adaptive_run_meets_its_tolerance_and_dense_output_interpolates():
    y0 = np.array([0.2, 0.3])
    solver = ROS34PW2(rhs, 0.0, y0, 3.0, rtol=1e-7, atol=1e-10)
    worst = 0.0
    while solver.status == "running":
        solver.step()
        dense = solver.dense_output()
        t = np.linspace(dense.t_old, dense.t, 5)
        worst = max(worst, np.max(np.abs(dense(t) - np.stack([exact(u, y0) for u in t], -1))))
    assert np.max(np.abs(solver.y - exact(3.0, y0))) < 1e-5
    assert worst < 1e-5


def test_column_groups_share_no_row():
    rng = np.random.default_rng(3)
    sparsity = rng.random((30, 30)) < 0.1
    sparsity |= np.eye(30, dtype=bool)
    groups = column_groups(sparsity)
    assert sorted(np.concatenate(groups).tolist()) == list(range(30))
    for group in groups:
        assert np.all(sparsity[:, group].sum(axis=1) <= 1)
    # a block-diagonal pattern of 3 x 3 blocks needs 3 groups
    assert len(column_groups(np.kron(np.eye(10, dtype=bool), np.ones((3, 3), dtype=bool)))) == 3


def test_estimated_jacobian_matches_the_analytic_one():
    y = np.array([0.4, 0.7])
    solver = ROS34PW2(rhs, 0.5, y, 1.0, atol=1e-8)
    analytic = np.array([[1.0 - 2.0 * y[0], 0.0], [0.0, -STIFF]])
    assert np.allclose(solver.J, analytic, rtol=1e-5, atol=1e-6)


def test_time_derivative_lets_an_inexact_jacobian_follow_a_driven_stiff_mode():
    # a stiff oscillator driven through its spring by a moving base, x'' = -w^2 (x - sin 5t) - 2
    # zeta w x' (the wheel-rail contact under a wheel on irregular rails): with the exact Jacobian
    # the steps follow the slow base motion whether or not the stages take f_t (the same steps);
    # with one 20 % off (a lagged Jacobian of a contact whose stiffness has changed) the error
    # estimate of the stiff mode holds the steps fifty times shorter, and f_t saves a third of them
    w, zeta = 2500.0, 0.3
    exact_jacobian = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])

    def f(t, y):
        return np.array([y[1], -w * w * (y[0] - np.sin(5 * t)) - 2 * zeta * w * y[1]])

    def steps(factor, time_derivative):
        solver = ROS34PW2(f, 0.0, np.array([0.0, 5.0]), 0.5, rtol=1e-4, atol=np.array([1e-7, 1e-5]),
                          jacobian_age=10**9, min_jacobian_age=10**9, time_derivative=time_derivative)
        solver.J = factor * exact_jacobian
        count = 0
        while solver.status == "running":
            solver.step()
            count += 1
        assert abs(solver.y[0] - 0.5994352) < 1e-6
        return count

    assert steps(1.0, False) == steps(1.0, True) < 120
    for factor in (0.8, 1.2):
        assert steps(factor, True) < 0.7 * steps(factor, False)


class OffTrack(Exception):
    """Raised by the right-hand side at a state it cannot evaluate (a wheelset beyond the contact
    search's range)."""


def test_a_trial_state_the_right_hand_side_cannot_take_rejects_the_attempt():
    # y' = -50 (y - cos t) - sin t (y = cos t) with a matrix whose eigenvalue has the wrong sign (a
    # spurious unstable mode) and I - h gamma J nearly singular at the first step (h = 0.2): the
    # stages leave |y| <= 3, where f raises. As a trial error that is a rejected attempt, the
    # matrix is re-estimated and the integration follows cos t; otherwise it ends the run
    def f(t, y):
        if abs(y[0]) > 3.0:
            raise OffTrack(f"y = {y[0]:.3g}")
        return -50.0 * (y - np.cos(t)) - np.sin(t)

    def solve(trial_errors):
        solver = ROS34PW2(f, 0.0, np.array([1.0]), 3.0, rtol=1e-6, atol=1e-8, first_step=0.2, max_step=0.2,
                          jacobian=np.array([[11.4]]), jacobian_age0=1, jacobian_age=10**9, min_jacobian_age=10**9,
                          trial_errors=trial_errors)
        while solver.status == "running":
            solver.step()
        return solver

    with pytest.raises(OffTrack):
        solve(())
    solver = solve((OffTrack,))
    assert solver.status == "finished" and abs(solver.y[0] - np.cos(3.0)) < 1e-5
    assert solver.njev >= 1          # the rejected attempt re-estimated the wrong matrix
    # at an accepted state the error is the run's: here the initial one
    with pytest.raises(OffTrack):
        ROS34PW2(f, 0.0, np.array([4.0]), 1.0, trial_errors=(OffTrack,))
    # a right-hand side that refuses every state after the first: the steps shrink to nothing, and
    # the failure names the trial error

    def refusing(t, y):
        if t > 0.0:
            raise OffTrack(f"no state at t = {t:.3g} s")
        return f(t, y)

    solver = ROS34PW2(refusing, 0.0, np.array([1.0]), 1.0, trial_errors=(OffTrack,))
    message = solver.step()
    assert solver.status == "failed" and "too small (the last trial state: no state at t = " in message
