"""Grasp.draw / _repr_svg_ and sweep_plot: SVG that parses, with the expected elements."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import graspstab as gs


def classes(svg: str, name: str) -> int:
    return svg.count(f'class="{name}"')


def test_grasp_picture(balanced: gs.Grasp) -> None:
    svg = balanced.draw()
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    assert classes(svg, "link") == 6  # 2 fingers x 3 links
    assert classes(svg, "force-arrow") == 2  # one per contact
    assert classes(svg, "stiffness-ellipse") == 0
    with_k = balanced.draw(stiffness=True, width=800, height=600, title="Example 1")
    ET.fromstring(with_k)
    assert classes(with_k, "stiffness-ellipse") == 1
    assert "Example 1" in with_k
    assert balanced._repr_svg_() == svg


def test_draw_errors(balanced: gs.Grasp) -> None:
    with pytest.raises(gs.GraspError, match="leave no room for a .* legend"):
        balanced.draw(width=10, height=10)  # too small for its legend
    g = balanced.copy()
    g.joint_positions = [[np.pi / 4] * 3, [1e-9, 0.0, 0.0]]
    g.set("finger[2].tip.contact_angle", 0.0)  # a singular finger: no analysis
    assert g.draw().startswith("<svg")  # still drawn, without the verdict
    with pytest.raises(gs.GraspError) as e:
        g.draw(stiffness=True)
    assert e.value.key.startswith("finger[2]")


def test_sweep_plot(balanced: gs.Grasp) -> None:
    svg = gs.sweep_plot(balanced, "object.mass", np.linspace(0.0, 1.0, 11).tolist(), unit="kg")
    ET.fromstring(svg)
    assert classes(svg, "panel-title") >= 9  # force, torques, conditions, eigenvalues
    assert classes(svg, "stability-boundary") >= 1  # Example 1 turns unstable with mass
    with pytest.raises(gs.GraspError, match="did you mean"):
        gs.sweep_plot(balanced, "object.mas", [0.0, 1.0])
    # A value the grasp cannot take is a hatched sample with its reason; only a plot of
    # such values alone is an error.
    gaps = gs.sweep_plot(balanced, "object.mass", [0.1, -1.0, 0.2])
    assert classes(gaps, "invalid-range") >= 1  # one band per panel
    assert "object.mass" in gaps and "-1" in gaps
    with pytest.raises(gs.GraspError, match="no value could be set.*object.mass"):
        gs.sweep_plot(balanced, "object.mass", [-1.0, -2.0])


def test_sweep_plot_takes_numpy_values_and_infers_unit_and_title(balanced: gs.Grasp) -> None:
    svg = gs.sweep_plot(balanced, "object.mass", np.linspace(0.0, 1.0, 5))
    assert "object.mass (kg)" in svg  # the axis unit, as `graspstab sweep --plot` gives it
    assert ": object.mass varied" in svg
    torque = gs.sweep_plot(balanced, "finger[1].joint[1].position", np.array([0.7, 0.8]))
    assert "finger[1].joint[1].position (rad)" in torque
    assert "(N)" in gs.sweep_plot(balanced, "forces.grip", (5.0, 10.0), title="grip")
    with pytest.raises(TypeError):
        gs.sweep_plot(balanced, "object.mass", np.array(["a", "b"]))


def test_sweep_plot_hatches_samples_that_fail(balanced: gs.Grasp) -> None:
    # kappa_o + kappa_f > 0 fails below -200 1/m: those samples are hatched, with the reason.
    svg = gs.sweep_plot(balanced, "finger[1].contact.object_curvature", np.linspace(-300.0, 100.0, 9))
    assert 'class="invalid-range"' in svg
    assert "not evaluated at 3 of 9 points" in svg


def test_draw_zoom_and_font_size(balanced: gs.Grasp) -> None:
    # Example 1's object spans 40 % of the picture: no inset by default, one when asked.
    assert classes(balanced.draw(), "zoom-inset") == 0
    on = balanced.draw(zoom="on", font_size=20)
    ET.fromstring(on)
    assert classes(on, "zoom-inset") == 1
    assert classes(on, "zoom-force-arrow") == 2  # the contacts, magnified
    assert 'clip-path="url(#zoom-clip)"' in on
    assert 'font-size="' in on and on != balanced.draw(zoom="on")  # the font size is used
    assert classes(balanced.draw(zoom="off"), "zoom-inset") == 0
    with pytest.raises(ValueError, match="zoom must be one of"):
        balanced.draw(zoom="big")
