"""The Manchester Wagon on real track: irregular rails (ERRI B176 spectra) and a flexible track
(co-running rail masses). Against physics: the static rail deflection is Q / k with Q the wagon's
weight over its eight wheels; a very stiff flexible track gives the rigid track's motion and
forces; runs with DIFF and NN on irregular track at 40 and 120 km/h complete; the wheel loads
fluctuate at the frequencies V / wavelength of the level irregularity; the flexible track lowers the
flange impact's peak Q at the S-curve's abrupt entry; and a track without irregularities is the
perfect track to the bit."""

import math

import numpy as np
import pytest

from raildyn.contact import WheelRailPair
from raildyn.dynamics import GRAVITY, Assembly, VehicleModel
from raildyn.settings import WheelRailSettings
from raildyn.simulation import simulate
from raildyn.track import Straight, Track
from raildyn.track.flexibility import TrackFlexibility
from raildyn.track.irregularities import realise
from raildyn.vehicle import Bushing, Vehicle

PAIR = WheelRailPair(laying_angle=1 / 40)
WAGON = "vehicles/manchester_wagon.yaml"
SHIPPED = Track.from_yaml("tracks/s_curve_r190_flexible.yaml").flexibility


def settings(method="DIFF"):
    return WheelRailSettings(pair=PAIR, contact_method=method, creep_model="shen-hedrick-elkins")


def test_static_rail_deflection_is_the_wheel_load_over_the_track_stiffness():
    vehicle = Vehicle.from_yaml(WAGON)
    track = Track([Straight(400.0)], flexibility=SHIPPED)
    model = VehicleModel(Assembly.from_vehicle(vehicle), track, settings(), speed=40 / 3.6, start=100.0)
    state = model.static_equilibrium()
    position = model.rail_masses(state)[: model.track_states // 2].reshape(4, 2, 2)
    load = vehicle.total_mass * GRAVITY / 8            # symmetric wagon: an eighth of its weight per wheel
    assert np.allclose(position[:, :, 1], -load / SHIPPED.vertical_stiffness, rtol=0.01, atol=0.0)
    # laterally the coned treads on the inclined rails push the rails apart: each rail deflects
    # outwards by its wheel's Y / k_y, the same on both sides
    record = {}
    model.creep_enabled = False
    derivative = model.accelerations(0.0, state, record)
    Y = record["rails"]["wheel_force"][:, :, 0]
    assert np.all(Y[:, 0] < 0.0) and np.allclose(Y[:, 1], -Y[:, 0], rtol=1e-6)
    assert np.allclose(position[:, :, 0], -Y / SHIPPED.lateral_stiffness, rtol=0.01, atol=0.0)
    assert np.all(position[:, 0, 0] > 0.0)                # the left rail to the left
    # and it is an equilibrium: the rail masses do not accelerate
    rail_acceleration = model.rail_masses(derivative)[model.track_states // 2:]
    assert np.max(np.abs(rail_acceleration)) * SHIPPED.vertical_mass < 1e-4 * load


def test_a_track_without_irregularities_or_flexibility_is_the_perfect_rigid_track_to_the_bit():
    vehicle = Vehicle.from_yaml(WAGON)
    assembly = Assembly.from_vehicle(vehicle)         # shared: the static equilibrium sets its preloads
    plain = VehicleModel(assembly, Track([Straight(400.0)]), settings(), speed=40 / 3.6, start=100.0)
    assert plain.track_states == 0 and not plain.irregular and plain.state_size == 12 * len(vehicle.bodies)
    zero = realise("ERRI-B176-low", 1, components=[], length=400.0)        # irregularities all zero
    flat = VehicleModel(assembly, Track([Straight(400.0)], irregularity_model=zero), settings(), speed=40 / 3.6,
                        start=100.0)
    state = plain.static_equilibrium(lateral_displacement=2e-3)
    n = len(vehicle.bodies)
    state[6 * n: 12 * n] += 1e-3                                       # some velocities
    # zero offsets through the rail-frame path change nothing: the same contact forces
    assert np.array_equal(plain.accelerations(0.1, state), flat.accelerations(0.1, state))


def test_very_stiff_flexible_track_reproduces_the_rigid_track():
    # the leading wheelset strikes its flange at the abrupt entry of the S-curve's first curve:
    # on a track 1000 times stiffer than the shipped one (critically damped masses) the motion and
    # forces are the rigid track's
    vehicle = Vehicle.from_yaml(WAGON)
    mass, stiffness = 50.0, 1e11
    stiff = TrackFlexibility(mass, mass, stiffness, stiffness, 2 * np.sqrt(stiffness * mass), 2 * np.sqrt(stiffness * mass))
    segments = Track.from_yaml("tracks/s_curve_r190.yaml").segments
    runs = [simulate(Assembly.from_vehicle(vehicle), Track(segments, flexibility=flexibility), settings(),
                     speed=40 / 3.6, duration=1.0, start=32.0) for flexibility in (None, stiff)]
    for run in runs:
        assert run.success, run.message
    Y = runs[0]["wheelset_1.left.Y [N]"]
    assert np.max(np.abs(Y)) > 20e3                     # the flange impact happened in the window
    for name in ("wheelset_1.lateral_displacement [m]", "car_body.lateral_displacement [m]"):
        assert np.max(np.abs(runs[0][name] - runs[1][name])) < 0.02e-3, name
    from raildyn.results import compare_results

    for wheel in ("wheelset_1.left", "wheelset_1.right"):
        row = compare_results(runs, wheel=wheel)[1]      # RMS differences in % of the peaks, as RK45 vs ROS34PW2
        assert row["Q [%]"] < 1.0 and row["Y [%]"] < 1.0, (wheel, row)
    deflection = runs[1]["wheelset_1.left.rail_vertical_displacement [m]"]
    assert np.all(np.abs(deflection) < 2 * np.max(runs[1]["wheelset_1.left.Q [N]"]) / stiffness)


def test_flexible_track_lowers_the_flange_impact_at_the_abrupt_curve_entry():
    # the leading wheelset strikes its flange where the S-curve's first curve begins without a
    # transition; with the same contact law (Hunt-Crossley damping 10 s/m) on both tracks, the
    # shipped flexible track (co-running rail masses) takes the impact through the rails' own
    # mass and springs in series with the Hertz contact: a lower peak Q, and the same
    # quasi-static load once the wheel runs on its flange (20 Hz low-passed, EN 14363's filter).
    # Sampled every 1 ms: the impact lasts a few milliseconds.
    from raildyn.analyses.assessment.track_loading import low_pass
    from raildyn.settings import SolverSettings

    vehicle = Vehicle.from_yaml(WAGON)
    segments = Track.from_yaml("tracks/s_curve_r190.yaml").segments
    solver = SolverSettings(output_step=1e-3)
    rigid, flexible = (simulate(Assembly.from_vehicle(vehicle), Track(segments, flexibility=flexibility), settings(),
                                speed=40 / 3.6, duration=1.0, start=32.0, solver=solver)
                       for flexibility in (None, SHIPPED))
    assert rigid.success and flexible.success, (rigid.message, flexible.message)
    load = vehicle.total_mass * GRAVITY / 8
    peak = {name: np.max(run["wheelset_1.left.Q [N]"]) for name, run in (("rigid", rigid), ("flexible", flexible))}
    assert peak["rigid"] > 2.5 * load, peak             # the impact happened in the window
    assert peak["flexible"] < 0.7 * peak["rigid"], peak
    quasi_static = [np.max(low_pass(run["wheelset_1.left.Q [N]"], 1 / solver.output_step)) for run in (rigid, flexible)]
    assert quasi_static[1] == pytest.approx(quasi_static[0], rel=0.05)


@pytest.mark.parametrize("method", ["DIFF", "NN"])
@pytest.mark.parametrize("speed_kmh", [40, 120])
def test_wagon_runs_cleanly_on_irregular_flexible_track(method, speed_kmh):
    vehicle = Vehicle.from_yaml(WAGON)
    irregular = Track.from_yaml("tracks/straight_irregular.yaml")
    track = Track(irregular.segments, irregularity_model=irregular.irregularity_model, flexibility=SHIPPED)
    run = simulate(Assembly.from_vehicle(vehicle), track, settings(method), speed=speed_kmh / 3.6, duration=0.4,
                   start=30.0)
    assert run.success, run.message
    load = vehicle.total_mass * GRAVITY / 8
    for j in range(1, 5):
        for side in ("left", "right"):
            Q = run[f"wheelset_{j}.{side}.Q [N]"]
            assert np.all(np.isfinite(Q)) and np.all(Q > 0.2 * load) and np.all(Q < 3 * load)
            assert np.std(Q) > 1e-3 * load                   # the irregularities load and unload the wheels


def wheel_load_spectrum(speed_kmh: float, duration: float):
    """The wagon on straight track with ERRI B176 high level irregularities alone, wavelengths
    6-12 m: the wheel load's power spectrum (wheelset 1, left; Hann window, after 0.3 s) and the
    level's under that wheel (at s = start + V t + its x along the vehicle) on the same frequencies
    [Hz], the share of the load's power between V / 12 m and V / 6 m (one frequency bin of
    tolerance; of the power between one bin and 30 Hz) and the bin [Hz]."""
    vehicle = Vehicle.from_yaml(WAGON)
    shortest, longest = 6.0, 12.0
    level = realise("ERRI-B176-high", 2, (shortest, longest), ["level"], length=1000.0)
    speed = speed_kmh / 3.6
    run = simulate(Assembly.from_vehicle(vehicle), Track([Straight(1000.0)], irregularity_model=level), settings(),
                   speed=speed, duration=duration, start=30.0)
    assert run.success, run.message
    time = run["time [s]"]
    settled = time > 0.3
    Q = run["wheelset_1.left.Q [N]"][settled]
    frequency = np.fft.rfftfreq(Q.size, time[1] - time[0])
    window = np.hanning(Q.size)
    power = np.abs(np.fft.rfft((Q - Q.mean()) * window)) ** 2
    resolution = frequency[1]
    band = (frequency >= speed / longest - resolution) & (frequency <= speed / shortest + resolution)
    considered = (frequency > resolution) & (frequency < 30.0)
    power = np.where(considered, power, 0.0)
    s = 30.0 + speed * time[settled] + next(body.x for body in vehicle.bodies if body.name == "wheelset_1")
    excitation = level.components(s)[1]
    excited = np.abs(np.fft.rfft((excitation - excitation.mean()) * window)) ** 2
    return frequency, power, excited, power[band].sum() / power.sum(), resolution


@pytest.mark.slow
def test_wheel_load_follows_the_level_at_120_kmh():
    """At 120 km/h the band, 2.8-5.6 Hz, lies above the car body's modes: 70 % of the wheel load's
    power is in it, and its spectrum peaks where the level under that wheel does."""
    frequency, power, excited, share, resolution = wheel_load_spectrum(120, 2.5)
    assert share > 0.7
    assert abs(frequency[np.argmax(power)] - frequency[np.argmax(excited)]) <= 1.5 * resolution


def test_wheel_load_follows_the_level_at_40_kmh_and_peaks_at_the_car_body_bounce():
    """At 40 km/h the band, 0.93-1.85 Hz, holds the car body's bounce: 70 % of the wheel load's
    power is in the band (97 % measured), and the spectrum peaks at the bounce frequency, of the
    body (32 t) on the secondary springs (4 x 430 kN/m) in series with the primary ones
    (8 x 1220 kN/m): 1.08 Hz, where the level's own spectrum under the wheel peaks elsewhere
    (1.40 Hz) -- the wheel load is the level filtered by the vehicle."""
    vehicle = Vehicle.from_yaml(WAGON)
    body = next(b for b in vehicle.bodies if b.name == "car_body")
    def vertical(kind):   # the bushings' vertical stiffnesses [N/m] summed (they act in parallel)
        return sum(e.stiffness[2] for e in vehicle.elements if isinstance(e, Bushing) and f".{kind}" in e.name)

    secondary, primary = vertical("secondary."), vertical("primary_")
    assert (secondary, primary) == (4 * 430e3, 8 * 1220e3)
    bounce = math.sqrt(secondary * primary / (secondary + primary) / body.mass) / (2 * math.pi)
    frequency, power, excited, share, resolution = wheel_load_spectrum(40, 6.0)
    speed = 40 / 3.6
    assert speed / 12.0 < bounce < speed / 6.0
    assert share > 0.7
    assert abs(frequency[np.argmax(power)] - bounce) <= 1.5 * resolution


def test_jacobian_sparsity_covers_the_rail_masses_dependences():
    # every entry of a finite-difference Jacobian of the wagon on irregular, flexible track that
    # is not zero lies inside the pattern the integrator groups its columns by (the columns of the
    # degrees of freedom held at zero excepted: those states never move)
    from raildyn.settings import DerailmentSettings, SolverSettings
    from raildyn.simulation import Integration

    vehicle = Vehicle.from_yaml(WAGON)
    irregular = Track.from_yaml("tracks/straight_irregular.yaml")
    track = Track(irregular.segments, irregularity_model=irregular.irregularity_model, flexibility=SHIPPED)
    model = VehicleModel(Assembly.from_vehicle(vehicle), track, settings(), speed=40 / 3.6, start=60.0)
    state = model.static_equilibrium()
    state[12 * len(vehicle.bodies):] += 1e-5                   # rail masses off their equilibrium
    pattern = Integration(model, SolverSettings(), DerailmentSettings()).jacobian_sparsity()
    f0 = model.accelerations(0.0, state)
    outside = 0.0
    held = np.r_[np.ravel(model.locked), np.ravel(model.locked), np.zeros(model.track_states, dtype=bool)]
    for column in np.flatnonzero(~held):
        shifted = state.copy()
        shifted[column] += 1e-7
        change = np.abs(model.accelerations(0.0, shifted) - f0)
        outside = max(outside, np.max(change[~pattern[:, column]], initial=0.0))
    assert outside == 0.0
