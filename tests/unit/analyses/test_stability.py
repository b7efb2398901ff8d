"""Linear stability (analyses/stability.py) against closed forms and an independent linear model:
the free wheelset's kinematic frequency against Klingel's formula, and the wheelset on springs
(Wickens) against the textbook linear wheelset written out here from Kalker's linear theory,
with the spinning axle's gyroscopic coupling and the roll balance's load transfer of the rigidly
seated wheelset (textbook_matrix).

The wheels are cones (conicity 0.15, and 0.05 for Klingel) on UIC60 at 1/40: one contact per wheel at every lateral
shift, so the rolling-radius difference is smooth and the contact geometry's tangent (which the
linearisation uses) is the equivalent conicity at every amplitude. (New S1002 wheels touch the
centred UIC60 rail at two tread points, whose load sharing makes the tangent conicity at y = 0
differ from the describing function at a finite amplitude: docs/theory.md.)"""

import dataclasses
import json
import math

import numpy as np
import pytest

import raildyn
from raildyn.analyses.stability import LinearStability, speed_range
from raildyn.cli import main
from raildyn.contact import backend_for
from raildyn.contact.analysis.conicity import klingel_wavelength, rolling_radius_difference
from raildyn.contact.forces.creep import kalker_coefficients
from raildyn.contact.forces.normal import hertz_contact, relative_curvatures
from raildyn.dynamics import GRAVITY
from raildyn.errors import OptionError

SPRINGS = "scenarios/wheelset_on_springs_straight.yaml"
CONICITY = 0.15


def conical(scenario, conicity=CONICITY):
    """The scenario with conical wheels of ``conicity`` (radius falling linearly outwards, no flange)."""
    from raildyn.profiles import conical_wheel

    return dataclasses.replace(scenario, pair=scenario.pair.with_wheel(conical_wheel(conicity)))


@pytest.fixture(scope="module")
def springs():
    scenario = conical(raildyn.load_scenario(SPRINGS))
    return scenario, LinearStability(scenario)


def tangent_geometry(pair):
    """The contact geometry's derivatives at the centred position, by central differences of
    raildyn's rolling-radius difference (roll solved so both wheels touch): conicity lambda
    (Delta r = 2 lambda y), d(Delta gamma)/dy [rad/m], d(roll)/dy [rad/m], and the contact angle
    and half distance e of the contact points at y = 0."""
    h = 2e-5
    geometry = rolling_radius_difference(pair, [-h, 0.0, h])
    conicity = (geometry.rolling_radius_difference[2] - geometry.rolling_radius_difference[0]) / (4 * h)
    angle_slope = (geometry.contact_angle_difference[2] - geometry.contact_angle_difference[0]) / (2 * h)
    roll_slope = (geometry.roll[2] - geometry.roll[0]) / (2 * h)
    half_distance = 0.5 * (geometry.left_rail_y[1] - geometry.right_rail_y[1])
    points = backend_for("DIFF", pair).find(0.0, 0.0, 0.0, side="left")
    deepest = int(np.argmax(points.penetration))
    return conicity, angle_slope, roll_slope, float(points.contact_angle[deepest]), half_distance, points, deepest


@pytest.mark.parametrize("conicity, tolerance, with_roll", [(0.05, 0.03, False), (0.15, 0.005, True)])
def test_free_wheelset_kinematic_frequency_is_klingels(conicity, tolerance, with_roll):
    # Klingel: a wheelset rolling without slip oscillates with the wavelength L = 2 pi sqrt(r0 e / lambda),
    # at any speed low enough for the creep forces to enforce rolling (here the frequency is V / L
    # within 0.1 % from 4 to 8 m/s). Klingel's geometry leaves out that the wheelset rolls by
    # sigma y as it shifts, which adds r0 sigma y' to the lateral creepage: no slip then means
    # (1 + r0 sigma) y' = V psi and L = 2 pi sqrt(r0 e (1 + r0 sigma) / lambda), 1.5 % longer at
    # lambda = 0.05 (within Klingel's 3 %) and 5 % at 0.15 (checked with the roll term, to 0.5 %)
    from raildyn.vehicle import Vehicle

    scenario = conical(raildyn.load_scenario(SPRINGS), conicity)
    free = dataclasses.replace(scenario, vehicle=Vehicle.from_yaml("vehicles/single_wheelset.yaml"))
    analysis = LinearStability(free)
    lam, _, roll_slope, _, half_distance, points, k = tangent_geometry(free.pair)
    radius = float(points.rolling_radius[k])
    wavelength = klingel_wavelength(lam, radius, half_distance)
    if with_roll:
        wavelength *= math.sqrt(1 + radius * roll_slope)
    for speed in (4.0, 8.0):
        kinematic = [m for m in analysis.modes(speed).modes if m.name == "wheelset_1 kinematic"]
        assert kinematic, [m.name for m in analysis.modes(speed).modes]
        assert abs(kinematic[0].frequency / (speed / wavelength) - 1) < tolerance, (speed, kinematic[0].frequency,
                                                                                    speed / wavelength)


def equilibrium_load(scenario):
    """The contact the linearisation is made about, the inputs of the textbook model: the normal
    force [N] on each wheel at the straight-track equilibrium (with the frame held at its nominal
    height the springs also carry the wheelset's settling into its Hertz contacts) and the
    relative curvatures A, B [1/m] of that contact (the profiles' curvatures over the Hertz window,
    contact/pair.py), from which the test computes the same Hertz ellipse."""
    analysis = LinearStability(scenario)
    model = analysis.model(scenario.speed)
    model.creep_enabled = False
    record = {}
    model.accelerations(0.0, analysis.equilibrium, record)
    q = model.unpack(analysis.equilibrium)[0]
    points = model.contact_points(q)[0]
    curvatures = relative_curvatures(points.wheel_curvature[0, 0], points.wheel_curvature[0, 1],
                                     points.rail_curvature[0, 0], points.rail_curvature[0, 1])
    return float(np.mean(record["normal_force"])), curvatures


def textbook_matrix(scenario, speed, load=None):
    """The linear wheelset on springs, rigidly seated on both rails (its roll and height follow
    y through the contact geometry), states (y, psi, y', psi'):

        m* y''  = F_y + beta (M_s + M_c + M_g)
        F_y     = -2 f22 ((1 + r0 sigma) y'/V - psi) - 2 f23 psi'/V - (k_y + Q0 Dg' / cos^2(g0) - f23 Dg' / r0) y
        I psi'' = -2 f11 e (e psi'/V + lambda y / r0) + 2 f23 ((1 + r0 sigma) y'/V - psi) - 2 f33 psi'/V
                  - k_psi psi - c_psi psi' - I_y (V / r0) sigma y'

    F_y is the classical linear wheelset (Wickens 2003 ch. 2; Knothe & Stichel, Rail Vehicle
    Dynamics, ch. 6): f11 = G a b C11, f22 = G a b C22, f23 = G (a b)^1.5 C23, f33 = G (a b)^2 C33
    per wheel (Kalker; the yaw rate's spin creepage psi'/V and the lateral creepage's spin
    moment), a, b the Hertz ellipse of the centred contact under N0 = Q0 / cos(g0); lambda the
    conicity, Dg' the slope of the contact angle difference (Q0 Dg' the gravitational stiffness,
    f23 Dg' / r0 the opposing lateral spin creep force of the two wheels' contact angles), sigma =
    d roll / dy (the roll rate adds r0 sigma y' to the lateral creepage), k_y = 2 ky,
    k_psi = 2 kx (1.0 m)^2 and c_psi = 2 cx (1.0 m)^2 of the file.

    Two terms the 2-DOF form leaves out and the wheelset's own Newton-Euler equations contain,
    written out here from them with the roll phi = sigma y that the contact geometry imposes (the
    textbooks' linearised wheelset with roll and the gyroscopic coupling I_y (V/r0) phi': Garg &
    Dukkipati, Dynamics of Railway Vehicle Systems, 1984; Wickens 2003; their equation numbers
    were not at hand, the derivation below stands on its own):

    - the gyroscopic yaw moment of the spinning axle, -I_y (V/r0) phi' = -I_y (V/r0) sigma y'
      (the Euler equation's -omega x H with H = I_y (V/r0) along the axle; its roll
      counterpart is +I_y (V/r0) psi', M_g below);
    - the load transfer between the wheels that the roll balance needs, Delta N = (I_x sigma y''
      - M) / (2 l0), l0 = e cos(g0) - r0 sin(g0) the arm of each normal force about the centre,
      M the roll moment of everything but the normal forces: the vertical springs'
      M_s = -(K_phi sigma y + C_phi sigma y') (K_phi = 2 kz (1.0 m)^2, C_phi = 2 cz (1.0 m)^2),
      the lateral creep forces' M_c = F_c (e tan(g0) + r0) (F_c the creep part of F_y, at the
      rail a depth r0 below the centre) and the gyroscopic M_g = I_y (V/r0) psi'. Delta N moves
      the wheels' normal forces' lateral components by -2 Delta N sin(g0) and, since f23 is
      proportional to the load (f23 ~ (a b)^1.5 ~ N), their opposing equilibrium spin creep
      forces f23 sin(g0) / r0 by +2 Delta N (f23 / N0) sin(g0) / r0: the lateral force
      beta (M - I_x sigma y''), beta = sin(g0) (1 - f23 / (N0 r0)) / l0, hence m* = m + beta I_x sigma.

    Left out: the load transfer's change of the spin moments f33 sin(g0)/r0 (below 0.5 % of the
    yaw stiffness) and of the normal forces' arms l with y; the contact is rigid (raildyn's is
    Hertzian: its wheels' penetrations change with the load transfer, and with them the rolling
    radii the creepages see, which the rigid model does not have)."""
    vehicle, pair = scenario.vehicle, scenario.pair
    wheelset, frame = vehicle.body("wheelset_1"), vehicle.body("frame")
    suspension = vehicle.elements_of("bushing")
    lateral_stiffness = sum(e.stiffness[1] for e in suspension)
    yaw_stiffness = sum(e.stiffness[0] * e.y**2 for e in suspension)
    yaw_damping = sum(e.damping[0] * e.y**2 for e in suspension)
    roll_stiffness = sum(e.stiffness[2] * e.y**2 for e in suspension)
    roll_damping = sum(e.damping[2] * e.y**2 for e in suspension)
    conicity, angle_slope, roll_slope, angle, e, points, k = tangent_geometry(pair)
    r0 = pair.nominal_radius
    q0 = (wheelset.mass + frame.mass) * GRAVITY / 2
    A, B = relative_curvatures(points.wheel_curvature[k, 0], points.wheel_curvature[k, 1],
                               points.rail_curvature[k, 0], points.rail_curvature[k, 1])
    normal = q0 / math.cos(angle)
    if load is not None:
        normal, (A, B) = load
        q0 = normal * math.cos(angle)
    hertz = hertz_contact(A, B, normal, scenario.youngs_modulus, scenario.poisson)
    a, b = float(hertz.semi_axis_longitudinal), float(hertz.semi_axis_lateral)
    c11, c22, c23, c33 = (float(c) for c in kalker_coefficients(a / b, scenario.poisson))
    G = scenario.youngs_modulus / (2 * (1 + scenario.poisson))
    f11, f22, f23, f33 = G * a * b * c11, G * a * b * c22, G * (a * b) ** 1.5 * c23, G * (a * b) ** 2 * c33
    m, (roll_inertia, spin_inertia, inertia) = wheelset.mass, wheelset.inertia
    V, spin = speed, speed / r0
    lateral = 1 + r0 * roll_slope                  # the lateral creepage per y'/V, the roll rate's included
    # the lateral creep force (y, psi, y', psi') and the whole lateral force F_y
    creep = np.array([f23 * angle_slope / r0, 2 * f22, -2 * f22 * lateral / V, -2 * f23 / V])
    force = creep - np.array([lateral_stiffness + q0 * angle_slope / math.cos(angle) ** 2, 0, 0, 0])
    # the load transfer's roll moments and its lateral force per roll moment
    arm = e * math.cos(angle) - r0 * math.sin(angle)
    beta = math.sin(angle) * (1 - f23 / (normal * r0)) / arm
    moment = (creep * (e * math.tan(angle) + r0) - roll_slope * np.array([roll_stiffness, 0, roll_damping, 0])
              + np.array([0, 0, 0, spin_inertia * spin]))
    lateral_row = (force + beta * moment) / (m + beta * roll_inertia * roll_slope)
    yaw_row = np.array([-2 * f11 * e * conicity / r0, -(yaw_stiffness + 2 * f23),
                        2 * f23 * lateral / V - spin_inertia * spin * roll_slope,
                        -(2 * f11 * e**2 / V + 2 * f33 / V + yaw_damping)]) / inertia
    return np.array([[0, 0, 1, 0], [0, 0, 0, 1], lateral_row, yaw_row])


def textbook_kinematic(scenario, speed, load=None):
    values = np.linalg.eigvals(textbook_matrix(scenario, speed, load))
    oscillatory = values[values.imag > 1e-6]
    return oscillatory[np.argmin(np.abs(oscillatory))]    # the low-frequency (kinematic) pair


@pytest.mark.parametrize("speed", [10.0, 30.0, 60.0])
def test_wheelset_on_springs_eigenvalue_is_the_textbook_ones(springs, speed):
    scenario, analysis = springs
    expected = textbook_kinematic(scenario, speed, equilibrium_load(scenario))
    kinematic = [m for m in analysis.modes(speed).modes if m.name == "wheelset_1 kinematic"]
    assert kinematic
    got = kinematic[0].eigenvalue
    assert abs(got - expected) < 0.03 * abs(expected), (speed, got, expected)


def textbook_critical_speed(scenario, load) -> float:
    """[m/s] where the textbook kinematic mode's real part crosses zero (bisection)."""
    speeds = np.arange(5.0, 200.0, 5.0)
    real = np.array([textbook_kinematic(scenario, v, load).real for v in speeds])
    crossing = np.flatnonzero((real[:-1] < 0) & (real[1:] >= 0))
    assert crossing.size, "the textbook wheelset has no critical speed below 200 m/s"
    lo, hi = speeds[crossing[0]], speeds[crossing[0] + 1]
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if textbook_kinematic(scenario, mid, load).real < 0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_wheelset_on_springs_critical_speed_is_the_textbook_one(springs):
    scenario, _ = springs
    expected = textbook_critical_speed(scenario, equilibrium_load(scenario))
    result = raildyn.stability(scenario, np.arange(max(5.0, expected - 20), expected + 20, 4.0))
    assert result.critical_speed is not None
    # the issue asks for 3 %; they agree to 0.5 %, and 1 % is held so that the comparison can
    # fail on a single missing term: without the gyroscopic coupling raildyn's critical speed
    # would be 54.3 m/s, 2.7 % below the independent model's 55.8 m/s
    assert abs(result.critical_speed / expected - 1) < 0.01, (result.critical_speed, expected)


def test_a_ramp_down_of_the_linear_wheelset_grows_and_decays_as_its_eigenvalue_says(springs):
    # Conical wheels and Kalker's linear creep law kicked by 0.05 mm: a linear oscillation (its
    # largest amplitude 1.7 mm), whose envelope grows as exp(sigma t) with sigma the kinematic
    # mode's real part at the speed of the moment. So ln(amplitude) is largest where sigma = 0,
    # at the linear critical speed; and from one stretch to the next (1 s) it changes by sigma:
    # sigma of the later stretch while the motion grows (a stretch's largest |y| is at its end),
    # of the earlier one while it decays (at its start), give or take the shift of the peak
    # within a stretch (at most half a period, 0.09 s at 5.5 Hz: 0.1 |sigma|).
    from raildyn.analyses.stability import ramp_down

    scenario, analysis = springs
    critical = textbook_critical_speed(scenario, equilibrium_load(scenario))
    ramp = ramp_down(scenario, critical + 6.0, critical - 6.0, 1.0, kick=0.05e-3)
    assert ramp.success and ramp.wheelsets == ["wheelset_1"]
    np.testing.assert_allclose(ramp.speeds, critical + 6.0 - (np.arange(12) + 0.5), rtol=0, atol=1e-12)
    amplitude = ramp.amplitudes[:, 0]
    assert 1e-3 < amplitude.max() < 3e-3
    fit = np.polyfit(ramp.speeds, np.log(amplitude), 3)
    vertex = [v.real for v in np.roots(np.polyder(fit)) if abs(v.imag) < 1e-9 and abs(v.real - critical) < 6]
    assert len(vertex) == 1 and abs(vertex[0] / critical - 1) < 0.01, (vertex, critical)
    sigma = np.array([next(m for m in analysis.modes(v).modes if m.name == "wheelset_1 kinematic").eigenvalue.real
                      for v in ramp.speeds])
    growth = np.diff(np.log(amplitude))
    checked = 0
    for k in range(len(growth)):
        if sigma[k] > 0 and sigma[k + 1] > 0:
            expected = sigma[k + 1]
        elif sigma[k] < 0 and sigma[k + 1] < 0:
            expected = sigma[k]
        else:
            continue      # the stretch where the motion turns from growing to decaying
        checked += 1
        assert abs(growth[k] - expected) < 0.02 + 0.1 * abs(expected), (ramp.speeds[k], growth[k], expected)
    assert checked == 10
    # the bifurcation diagram as raildyn stability --ramp-down --out draws it
    figure, (axis,) = ramp.plot()
    line = axis.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), ramp.speeds)
    np.testing.assert_allclose(line.get_ydata(), amplitude * 1e3, rtol=1e-12)


def test_stability_ramp_down_out_writes_the_diagram_and_its_numbers(tmp_path, capsys):
    out = tmp_path / "ramp"
    assert main(["stability", SPRINGS, "--ramp-down", "--from=40 m/s", "--to=36 m/s", "--deceleration=2 m/s^2",
                 "--kick=1 mm", f"--out={out}"]) == 0
    assert f"ramp_down.json and ramp_down.png written to {out}" in capsys.readouterr().out
    data = json.loads((out / "ramp_down.json").read_text())
    assert data["speed [m/s]"] == [39.0, 37.0]
    assert (out / "ramp_down.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_roll_rate_yaws_the_wheelset_by_its_gyroscopic_moment(springs):
    # The Euler equation of the spinning axle, I w' = M - w x (I_y (V/r0) a): a roll rate phi'
    # yaws the wheelset by -I_y (V/r0) phi' / I_z. It is the one term of raildyn's
    # d psi''/d phi' that grows with the speed (the creep forces' terms fall as 1/V), so its
    # coefficient of V, fitted through three speeds, must be -I_y / (r0 I_z) of the file.
    scenario, analysis = springs
    wheelset = scenario.vehicle.body("wheelset_1")
    n = analysis.assembly.size
    body = analysis.assembly.names.index("wheelset_1")
    states = list(analysis.states)
    yaw, roll_rate = states.index(6 * body + 5), states.index(6 * n + 6 * body + 3)
    rows = len(states) // 2
    speeds = np.array([20.0, 40.0, 80.0])
    entries = [analysis.matrix(v)[rows + yaw, roll_rate] for v in speeds]
    coefficients = np.linalg.solve(np.column_stack([np.ones(3), 1 / speeds, speeds]), entries)
    expected = -wheelset.inertia[1] / (scenario.pair.nominal_radius * wheelset.inertia[2])
    assert abs(coefficients[2] / expected - 1) < 0.01, (coefficients, expected)


@pytest.mark.parametrize("text", ["0:100:2", "100:10:2", "10:100:-1", "a:b:c", "10:100", "-5,10"])
def test_a_bad_speed_range_is_refused_on_one_line(text, capsys):
    with pytest.raises(OptionError, match=r"--speeds: .* is not allowed"):
        speed_range(text)
    assert main(["stability", SPRINGS, f"--speeds={text}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--speeds" in err[0]


@pytest.mark.parametrize("start, end, deceleration, message", [
    (10.0, 20.0, 0.5, r"--from, --to: 10 -> 20 m/s does not decelerate"),
    (80.0, 10.0, 0.0, r"--deceleration: 0.0 m/s\^2 is not allowed; a ramp-down needs a positive deceleration"),
    (80.0, 0.0, 0.5, r"--to: 0 m/s is not allowed"),
])
def test_a_ramp_that_does_not_decelerate_is_refused(start, end, deceleration, message, capsys):
    from raildyn.analyses.stability import ramp_down

    with pytest.raises(OptionError, match=message):
        ramp_down(SPRINGS, start, end, deceleration)
    argv = ["stability", SPRINGS, "--ramp-down", f"--from={start} m/s", f"--to={end} m/s",
            f"--deceleration={deceleration} m/s^2"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ("--from" in err[0] or "--to" in err[0] or "--deceleration" in err[0])
