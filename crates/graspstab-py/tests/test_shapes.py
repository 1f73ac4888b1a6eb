"""graspstab.Shape: outline queries against closed forms, errors that name the parameter."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import graspstab as gs


def test_circle_against_its_closed_form() -> None:
    c = gs.Shape.circle(0.01)
    assert c.perimeter == pytest.approx(2 * math.pi * 0.01, rel=1e-15)
    assert c.size == pytest.approx(0.01, rel=1e-15)
    for s in np.linspace(0.0, 0.95, 11):
        p = c.at_s(float(s))
        t = 2 * math.pi * s
        np.testing.assert_allclose(p["point"], [0.01 * math.cos(t), 0.01 * math.sin(t)], atol=1e-16)
        np.testing.assert_allclose(p["normal"], [math.cos(t), math.sin(t)], atol=1e-15)
        assert p["curvature"] == pytest.approx(100.0, rel=1e-12)
        assert p["arc_length"] == pytest.approx(s * c.perimeter, rel=1e-12, abs=1e-18)
    q = c.at_angle(math.pi / 3)
    assert q["s"] == pytest.approx(1 / 6, rel=1e-12)
    assert c.signed_distance(0.0025, 0.0) == pytest.approx(-0.0075, rel=1e-12)
    assert c.signed_distance(0.0, 0.02) == pytest.approx(0.01, rel=1e-12)


def test_ellipse_curvature_and_arc_length() -> None:
    a, b = 0.03, 0.01
    e = gs.Shape.ellipse(a, b)
    for phi in np.linspace(-3.0, 3.0, 13):
        p = e.at_angle(float(phi))
        x, y = p["point"]
        assert (x / a) ** 2 + (y / b) ** 2 == pytest.approx(1.0, abs=1e-12)
        t = math.atan2(y / b, x / a)  # the parametric angle
        kappa = a * b / (a**2 * math.sin(t) ** 2 + b**2 * math.cos(t) ** 2) ** 1.5
        assert p["curvature"] == pytest.approx(kappa, rel=1e-10)
        n = np.array([x / a**2, y / b**2])
        np.testing.assert_allclose(p["normal"], n / np.linalg.norm(n), atol=1e-12)
    # The perimeter against a fine polyline of the parametric form (independent of the library).
    t = np.linspace(0.0, 2 * math.pi, 200_001)
    pts = np.stack([a * np.cos(t), b * np.sin(t)], axis=1)
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    assert e.perimeter == pytest.approx(length, rel=1e-9)
    poly = e.polyline(400)
    assert poly.shape[1] == 2 and poly.shape[0] >= 400
    np.testing.assert_allclose((poly[:, 0] / a) ** 2 + (poly[:, 1] / b) ** 2, 1.0, atol=1e-12)


def test_stadium_rectangle_polygon_spline() -> None:
    st = gs.Shape.stadium(0.02, 0.01)
    assert st.perimeter == pytest.approx(2 * 0.02 + 2 * math.pi * 0.01, rel=1e-15)
    top = st.at_angle(math.pi / 2)
    assert top["curvature"] == 0.0
    np.testing.assert_allclose(top["point"], [0.0, 0.01], atol=1e-17)
    r = gs.Shape.rectangle(0.04, 0.02, corner_radius=0.005)
    assert r.perimeter == pytest.approx(2 * (0.04 + 0.02) - 8 * 0.005 + 2 * math.pi * 0.005, rel=1e-14)
    sq = gs.Shape.polygon([[-0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01]], corner_radius=0.002)
    assert sq.at_s(0.0)["curvature"] == pytest.approx(500.0, rel=1e-9)
    pts = np.array([[0.02, 0.0], [0.0, 0.015], [-0.02, 0.0], [0.0, -0.015]])
    sp = gs.Shape.spline(pts)
    np.testing.assert_allclose(sp.at_s(0.0)["point"], pts[0], atol=1e-17)  # interpolates its first point
    assert "spline" in repr(sp)


@pytest.mark.parametrize(
    "build, key, words",
    [
        (lambda: gs.Shape.circle(0.0), "radius", "> 0"),
        (lambda: gs.Shape.ellipse(0.01, -1.0), "semi_axes[1]", "> 0"),
        (lambda: gs.Shape.rectangle(0.04, 0.02, corner_radius=0.011), "corner_radius", "too large"),
        (lambda: gs.Shape.polygon([[0, 0], [1, 1], [1, 0], [0, 1]]), "points", "self-intersecting"),
        (lambda: gs.Shape.polygon([[0, 0], [1, 0]]), "points", "at least 3"),
        (lambda: gs.Shape.spline([[0, 0], [1, 0], [0, 1]]), "points", "at least 4"),
        (lambda: gs.Shape.circle(1.0).at_s(1.5), "s", "[0, 1)"),
        (lambda: gs.Shape.rectangle(1.0, 1.0).at_s(0.125), "s", "sharp corner"),
    ],
)
def test_bad_input_raises_grasp_error_naming_the_parameter(build: object, key: str, words: str) -> None:
    with pytest.raises(gs.GraspError) as e:
        build()  # type: ignore[operator]
    assert e.value.key == key
    assert words in str(e.value)
    assert isinstance(e.value, ValueError)


def test_points_must_be_pairs() -> None:
    with pytest.raises((ValueError, TypeError)):
        gs.Shape.polygon([[0.0, 0.0, 1.0]])


EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_example1_from_its_stadium_equals_the_example1_analysis() -> None:
    stadium = gs.load(EXAMPLES / "yamada-example-1-stadium.toml")
    plain = gs.load(EXAMPLES / "yamada-example-1.toml")
    right = stadium.placements[0]
    assert right is not None
    np.testing.assert_allclose(right["joint_positions"], [math.pi / 4] * 3, atol=1e-12)  # Table 2
    np.testing.assert_allclose(stadium.joint_positions, plain.joint_positions, atol=1e-12)
    for record in stadium.placements:
        assert record is not None
        assert record["residual"] <= 1e-12
        assert record["object_curvature"] == pytest.approx(100.0, rel=1e-9)
    h, h0 = stadium.evaluate().stiffness, plain.evaluate().stiffness
    assert np.max(np.abs(h - h0)) <= 1e-12 * np.max(np.abs(h0))


def test_place_in_python_equals_the_files_placement() -> None:
    stadium = gs.load(EXAMPLES / "yamada-example-1-stadium.toml")
    again = stadium.place(1, angle_deg=0.0, tip_angle=math.pi / 4)
    a, b = stadium.placements[0], again.placements[0]
    assert a is not None and b is not None
    np.testing.assert_allclose(b["joint_positions"], a["joint_positions"], atol=1e-12)
    np.testing.assert_allclose(b["contact_point"], [0.02, 0.0], atol=1e-15)
    assert b["s"] == pytest.approx(a["s"], abs=1e-15)
    # Moving the contact up the right end: the other finger and the object stay put.
    moved = stadium.place(1, angle_deg=10.0)  # the tip angle solved
    m = moved.placements[0]
    assert m is not None and m["contact_point"][1] > 0.0
    np.testing.assert_allclose(moved.placements[1]["joint_positions"], stadium.placements[1]["joint_positions"], atol=1e-12)  # type: ignore[index]
    with pytest.raises(gs.GraspError) as e:
        stadium.place(1, s=1.5)
    assert e.value.key == "finger[1].place.at.s"
    with pytest.raises(ValueError, match="exactly one"):
        stadium.place(1, angle=0.0, s=0.1)
    with pytest.raises(ValueError, match="finger must be"):
        stadium.place(3, s=0.1)
    assert gs.load(EXAMPLES / "yamada-example-1.toml").placements == [None, None]
