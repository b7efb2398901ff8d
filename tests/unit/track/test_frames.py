"""Reference frames (eqs 4-6) and the projection of points on the track (eq 3)."""

import math
from pathlib import Path

import numpy as np
import pytest

from raildyn.track import Clothoid, Curve, Straight, Track

TRACKS = Path(__file__).resolve().parents[3] / "tracks"
GRAVITY = np.array([0.0, 0.0, -9.81])


def canted_track():
    """Transitions, both hands, cant ramps through zero: every piece type of the alignment."""
    return Track([
        Straight(20.0), Clothoid(30.0), Curve(60.0, 190.0, "left", cant=math.asin(0.15 / 1.5)),
        Clothoid(25.0), Curve(40.0, 250.0, "right", cant=0.05), Straight(10.0),
    ])


def rodrigues(axis, angle, vector):
    """vector rotated about the unit ``axis`` by ``angle`` (right-hand rule)."""
    return (vector * math.cos(angle) + np.cross(axis, vector) * math.sin(angle)
            + axis * np.dot(axis, vector) * (1.0 - math.cos(angle)))


@pytest.mark.parametrize("track", [canted_track(), Track.from_yaml(TRACKS / "s_curve_r190.yaml")], ids=["canted", "s_curve"])
def test_frames_are_orthonormal_right_handed_and_follow_the_tangent(track):
    s = np.linspace(-5.0, track.length + 5.0, 301)
    origin, rotation = track.frame(s)
    assert np.allclose(origin, track.position(s), rtol=0.0, atol=0.0)
    identity = np.einsum("nji,njk->nik", rotation, rotation)
    assert np.max(np.abs(identity - np.eye(3))) < 1e-15
    assert np.max(np.abs(np.linalg.det(rotation) - 1.0)) < 1e-15
    # i_r is the unit tangent dGamma/ds (central difference), eq (4)
    h = 1e-3
    tangent = (track.position(s + h) - track.position(s - h)) / (2.0 * h)
    off_join = np.min(np.abs(s[:, None] - track.joins[None, :]), axis=1) > h
    assert np.max(np.abs(rotation[off_join, :, 0] - tangent[off_join])) < 1e-9
    # j_r points left of the direction of travel: positive along k_f x i_r
    left = np.cross([0.0, 0.0, 1.0], rotation[:, :, 0])
    assert np.all(np.einsum("ni,ni->n", rotation[:, :, 1], left) > 0.99)


def test_cant_is_a_rotation_about_the_tangent_eq6():
    track = canted_track()
    s = np.array([35.0, 80.0, 125.0, 150.0])
    _, rotation = track.frame(s)
    for k, point in enumerate(s):
        psi, beta = track.heading(point), track.cant(point)
        tangent = np.array([math.cos(psi), math.sin(psi), 0.0])
        left = np.array([-math.sin(psi), math.cos(psi), 0.0])
        assert np.allclose(rotation[k, :, 0], tangent, atol=1e-15)
        assert np.allclose(rotation[k, :, 1], rodrigues(tangent, beta, left), atol=1e-15)
        assert np.allclose(rotation[k, :, 2], rodrigues(tangent, beta, np.array([0.0, 0.0, 1.0])), atol=1e-15)


@pytest.mark.parametrize("hand, sign", [("left", 1.0), ("right", -1.0)])
def test_positive_cant_raises_the_outer_rail_and_tilts_k_r_to_the_centre(hand, sign):
    height, base = 0.150, 1.5
    track = Track([Straight(5.0), Curve(50.0, 190.0, hand, cant=math.asin(height / base))])
    s = np.array([10.0, 30.0, 54.0])
    origin, rotation = track.frame(s)
    centre = np.array([5.0, sign * 190.0, 0.0])
    to_centre = (centre - origin) / 190.0
    # the outer rail (right on a left-hand curve) is higher by the cant height
    left_rail, right_rail = track.to_fixed(s, 0.75, 0.0), track.to_fixed(s, -0.75, 0.0)
    outer_minus_inner = sign * (right_rail[:, 2] - left_rail[:, 2])
    assert np.allclose(outer_minus_inner, height, rtol=1e-14, atol=0.0)
    # k_r tilts towards the centre by the cant angle
    assert np.allclose(np.einsum("ni,ni->n", rotation[:, :, 2], to_centre), height / base, rtol=1e-14)
    # gravity has a lateral component g h / base in the track plane, towards the centre; j_r points
    # left, i.e. to the centre of a left-hand curve and away from it on a right-hand one
    along_j = rotation[:, :, 1] @ GRAVITY
    assert np.allclose(sign * along_j, 9.81 * height / base, rtol=1e-14)


def test_projection_round_trip_with_cant_and_near_every_join():
    rng = np.random.default_rng(20090101)
    for track in (canted_track(), Track.from_yaml(TRACKS / "s_curve_r190.yaml")):
        near_joins = (track.joins[:, None] + rng.uniform(-1e-3, 1e-3, (track.joins.size, 200))).ravel()
        s = np.concatenate([rng.uniform(0.0, track.length, 4000), near_joins, track.joins])
        lateral = rng.uniform(-1.5, 1.5, s.size)
        vertical = rng.uniform(-0.5, 1.0, s.size)
        found = track.project(track.to_fixed(s, lateral, vertical))
        assert np.max(np.abs(found - s)) < 1e-9


def test_projection_beyond_the_ends_follows_the_end_tangents():
    track = canted_track()
    s = np.array([-40.0, -1e-4, track.length + 1e-4, track.length + 60.0])
    lateral = np.array([1.2, -0.4, 0.9, -1.5])
    points = track.to_fixed(s, lateral, 0.2)
    assert np.max(np.abs(track.project(points) - s)) < 1e-9
    # independently: behind the start the track is the x_f axis, so s is the x coordinate
    assert track.project(np.array([-40.0, 3.0, 0.0])) == pytest.approx(-40.0, abs=1e-12)


def test_projection_keeps_the_shape_and_satisfies_eq3():
    track = Track.from_yaml(TRACKS / "s_curve_r190.yaml")
    rng = np.random.default_rng(7)
    points = track.to_fixed(rng.uniform(0.0, track.length, (4, 5)), rng.uniform(-1.0, 1.0, (4, 5)), 0.4)
    s = track.project(points)
    assert s.shape == (4, 5)
    origin, rotation = track.frame(s)
    residual = np.einsum("...i,...i->...", points - origin, rotation[..., :, 0])  # eq (3)
    assert np.max(np.abs(residual)) < 1e-10


def test_projection_rejects_malformed_points():
    track = Track([Straight(10.0)])
    with pytest.raises(ValueError, match=r"points must have shape \(\.\.\., 3\), got \(2,\)"):
        track.project(np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match="points must be finite"):
        track.project(np.array([1.0, np.nan, 0.0]))


def test_auxiliary_frame_is_the_heading_frame_times_the_cant_rotation_eq5():
    # the multiplied-out frame is eq (5)'s product of eq (4) and eq (6)
    from raildyn.track.frames import auxiliary_frame, cant_rotation, secondary_frame

    rng = np.random.default_rng(2)
    heading, cant = rng.uniform(-math.pi, math.pi, (4, 5)), rng.uniform(-0.2, 0.2, (4, 5))
    np.testing.assert_allclose(auxiliary_frame(heading, cant), secondary_frame(heading) @ cant_rotation(cant), atol=1e-15)
    np.testing.assert_allclose(auxiliary_frame(0.3, 0.0), secondary_frame(0.3), atol=1e-15)


def test_frame_state_is_the_frame_the_curvature_and_the_cant_rate():
    # one pass over the alignment gives what the separate evaluations give, clothoids included
    track = canted_track()
    s = np.linspace(-5.0, track.length + 5.0, 401)
    origin, rotation, kappa, cant_rate = track.frame_state(s)
    xy = track.alignment.planar(s)[0]
    np.testing.assert_allclose(origin[:, :2], xy, atol=1e-12)
    from raildyn.track.frames import auxiliary_frame

    np.testing.assert_allclose(rotation, auxiliary_frame(track.heading(s), track.cant(s)), atol=1e-15)
    np.testing.assert_allclose(kappa, track.curvature(s), atol=1e-15)
    np.testing.assert_allclose(cant_rate, track.cant_rate(s), atol=1e-15)
