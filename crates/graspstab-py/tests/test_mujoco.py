"""The MuJoCo export as an independent physical check (docs/mujoco.md): the exported model
balances at the file configuration, its static stiffness measured in MuJoCo is H, an
unstable grasp leaves along the unstable eigenvector and a stable one settles back.

MuJoCo itself is not ours: these tests compare our closed forms with its rigid-body
dynamics and contact solver. The longer campaign is scripts/mujoco_campaign.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import graspstab as gs

mujoco = pytest.importorskip("mujoco")

REPO = Path(__file__).resolve().parents[3]

# The four grasps of the stiffness check: Example 1 at m_o = 0.5 kg (unstable, measured
# with a stabilising spring), its frictionless sliding variant (unstable in two directions),
# an asymmetric three-finger grasp with a prismatic joint and a full stiffness matrix, and
# the redundant four-joint fingers.
GRASPS = [
    "yamada-example-1",
    "yamada-example-1-sliding",
    "three-finger-prismatic",
    "four-joint-redundant",
]


def load(name: str) -> gs.Grasp:
    return gs.load(str(REPO / "examples" / f"{name}.toml"))


def model_of(grasp: gs.Grasp):  # type: ignore[no-untyped-def]
    m = mujoco.MjModel.from_xml_string(grasp.to_mjcf())
    return m, mujoco.MjData(m)


def scaled(h: np.ndarray, length: float) -> np.ndarray:
    """D H D with D = diag(1, 1, 1/L): every entry in N/m."""
    d = np.diag([1.0, 1.0, 1.0 / length])
    return d @ h @ d


def planar_to_mujoco(v: np.ndarray) -> np.ndarray:
    return np.array([v[0], 0.0, v[1]])


@pytest.mark.parametrize("name", GRASPS + ["yamada-example-2"])
def test_every_dof_balances_at_the_file_configuration(name: str) -> None:
    """Springs, gravity and the analysis's contact forces applied through the contact
    Jacobians give zero generalised force on every joint of the model (1e-9 relative to
    the largest single term)."""
    g = load(name)
    a = g.evaluate()
    m, d = model_of(g)
    mujoco.mj_forward(m, d)
    total = d.qfrc_passive - d.qfrc_bias  # springs (and gravcomp) + gravity, at rest
    largest = max(np.abs(d.qfrc_passive).max(), np.abs(d.qfrc_bias).max())
    obj = m.body("object").id
    jacp = np.zeros((3, m.nv))
    jacr = np.zeros((3, m.nv))
    for f in a.fingers:
        x, y, angle = np.asarray(f.contact_frame)  # Σ_Lfk in the base frame
        c, s = np.cos(angle), np.sin(angle)
        on_finger = planar_to_mujoco(np.array([[c, -s], [s, c]]) @ np.asarray(f.force))
        point = planar_to_mujoco(np.array([x, y]))
        site = m.site(f"{f.name}/contact").id
        np.testing.assert_allclose(d.site_xpos[site], point, atol=1e-15)
        mujoco.mj_jac(m, d, jacp, jacr, point, m.site_bodyid[site])
        finger_term = jacp.T @ on_finger
        mujoco.mj_jac(m, d, jacp, jacr, point, obj)
        object_term = -(jacp.T @ on_finger)
        total += finger_term + object_term
        largest = max(largest, np.abs(finger_term).max(), np.abs(object_term).max())
    assert largest > 0.1
    assert np.abs(total).max() <= 1e-9 * largest, total


@pytest.mark.parametrize("name", GRASPS)
def test_static_stiffness_measured_in_mujoco_is_h(name: str) -> None:
    """Small +-loads on the object, settled, central differences, extrapolated to rigid
    contacts from two contact stiffnesses: H within 1e-3 of max|D H D| entrywise (seen:
    about 1e-5 or better). An unstable grasp is measured with a known spring k u u^T along
    its unstable eigenvector(s) u, subtracted afterwards."""
    g = load(name)
    a = g.evaluate()
    h = np.asarray(a.stiffness)
    length = gs._simulate.object_size(g)
    # one spring per unstable scaled direction w, 2 |lambda| + 1e-3 lambda_max along it in
    # scaled coordinates: k_s w w^T in s = (x, y, L zeta) is k_s u u^T in (x, y, zeta)
    # with u = diag(1, 1, L) w, i.e. k_s |u|^2 along u / |u|
    lam, vec = np.linalg.eigh(scaled(h, length))
    stabiliser = []
    for j in np.flatnonzero(lam <= 0.0):
        u = vec[:, j] * np.array([1.0, 1.0, length])
        k_s = 2.0 * abs(float(lam[j])) + 1e-3 * float(lam[-1])
        stabiliser.append((k_s * float(u @ u), u))
    r = gs.measure_stiffness(g, stabiliser=stabiliser)
    err = np.abs(scaled(r.stiffness - h, length)).max() / np.abs(scaled(h, length)).max()
    assert err <= 1e-3, (err, r.stiffness, h)


def test_unstable_grasp_leaves_along_the_unstable_generalised_eigenvector() -> None:
    """Example 1 at m_o = 0.5 kg, pushed, leaves along the generalised eigenvector of
    (H, M) of the negative eigenvalue, M the object's effective mass matrix of the model
    (the fingers following), compared in scaled coordinates (x, y, L zeta): |cos| >= 0.99."""
    g = load("yamada-example-1")
    a = g.evaluate()
    h = np.asarray(a.stiffness)
    length = gs._simulate.object_size(g)
    u = np.asarray(a.eigenvectors)[:, 0]
    r = gs.measure_stiffness(g, stabiliser=[(1.0, u)], contact_stiffness=(1e7,))
    lam, vecs = np.linalg.eig(np.linalg.solve(r.effective_mass, h))
    v = np.real(vecs[:, np.argmin(np.real(lam))])
    sim = gs.simulate(g, push=(1e-4, 0.0, 1e-6), seconds=1.0, stop_deviation=0.05 * length)
    assert not sim.returned
    s = np.array([1.0, 1.0, length])
    leave = sim.displacement[-1] * s
    expected = v * s
    cos = abs(leave @ expected) / (np.linalg.norm(leave) * np.linalg.norm(expected))
    assert cos >= 0.99, (cos, leave, expected)


def test_stable_grasp_pushed_settles_back() -> None:
    """Example 2 (under the palm, stable), pushed: its deviation in the last second is
    below half its peak, and it ends near where it rested."""
    g = load("yamada-example-2")
    assert g.evaluate().stable
    sim = gs.simulate(g, push=(0.5, 0.5, 0.005), push_seconds=0.01, seconds=2.0)
    assert sim.peak > 1e-5
    assert sim.returned
    assert sim.deviation[-1] < 0.1 * sim.peak


def test_what_cannot_be_exported_is_a_clear_error() -> None:
    text = (REPO / "examples" / "yamada-example-1.toml").read_text()
    concave = gs.loads(text.replace("object_curvature = 100.0", "object_curvature = -50.0", 1))
    with pytest.raises(gs.GraspError, match=r"finger 'finger-1'.*concave"):
        concave.to_mjcf()
    with pytest.raises(gs.GraspError, match="contact stiffness"):
        load("yamada-example-1").to_mjcf(contact_stiffness=-1.0)


def test_inertia_keys_reach_the_model_and_round_trip() -> None:
    text = (REPO / "examples" / "yamada-example-1.toml").read_text()
    text = text.replace("com = [0.0, 0.0]", "com = [0.0, 0.0]\ninertia = 2.5e-4", 1)
    text = text.replace("com = [0.015, 0.0]", "com = [0.015, 0.0]\n  inertia = 7e-6", 1)
    g = gs.loads(text)
    m = mujoco.MjModel.from_xml_string(g.to_mjcf())
    np.testing.assert_allclose(m.body_inertia[m.body("object").id], [2.5e-4] * 3, rtol=1e-15)
    np.testing.assert_allclose(m.body_inertia[m.body("finger-1/link1").id], [7e-6] * 3, rtol=1e-15)
    # the defaults: a disc of radius L for the object, a rod per link
    d = mujoco.MjModel.from_xml_string(load("yamada-example-1").to_mjcf())
    np.testing.assert_allclose(d.body_inertia[d.body("object").id], [0.5 * 0.5 * 0.02**2] * 3, rtol=1e-12)
    np.testing.assert_allclose(d.body_inertia[d.body("finger-1/link2").id], [0.04 * 0.03**2 / 12] * 3, rtol=1e-12)
    assert "inertia = 0.00025" in g.to_toml() and "inertia = 7e-6" in g.to_toml()
    with pytest.raises(gs.GraspError, match="inertia"):
        gs.loads(text.replace("inertia = 2.5e-4", "inertia = -1.0"))



SHAPED = [
    "yamada-example-1-stadium",
    "yamada-example-2-stadium",
    "three-finger-ellipse",
    "shape-rounded-polygon",
    "shape-concave-spline",
]


@pytest.mark.parametrize("name", SHAPED)
def test_an_object_with_a_shape_is_its_outline_in_mujoco(name: str) -> None:
    """The outline geoms load in MuJoCo (meshes included); only the fingertip-patch pairs
    touch at qpos = 0 (the outline collides with nothing of the model), and each starts
    at its equilibrium depth. (The cross-section's distance to the outline is checked in
    Rust: crates/graspstab-core/tests/export_outline.rs.)"""
    g = load(name)
    m, d = model_of(g)
    mujoco.mj_forward(m, d)
    outline = [i for i in range(m.ngeom) if m.geom(i).name.startswith("object/outline-")]
    assert outline
    assert d.ncon == len(g.evaluate().fingers)
    assert all(m.geom_bodyid[d.contact[i].geom1] != m.body("object").id or
               not m.geom(d.contact[i].geom1).name.startswith("object/outline-")
               for i in range(d.ncon))
    assert all(d.contact[i].includemargin > 0.0 for i in range(d.ncon))
    if name == "three-finger-ellipse":
        (e,) = outline
        assert m.geom_type[e] == mujoco.mjtGeom.mjGEOM_ELLIPSOID
        np.testing.assert_allclose(m.geom_size[e][[0, 2]], [0.03, 0.02], rtol=1e-15)
    if name == "shape-concave-spline":
        assert len(outline) >= 2
        assert all(m.geom_type[i] == mujoco.mjtGeom.mjGEOM_MESH for i in outline)


@pytest.mark.parametrize("name", ["yamada-example-2", "three-finger-ellipse"])
def test_the_model_starts_at_rest(name: str) -> None:
    """Each contact starts at its equilibrium depth, so the settled pose (0.3 s from
    qpos = 0) is within 0.1 of the largest depth of qpos = 0 in (x, y, L zeta). Before
    the depths, the three-finger ellipse moved 6.4 times its depth (1.1e-6 m)."""
    g = load(name)
    length = gs._simulate.object_size(g)
    m, d = model_of(g)
    mujoco.mj_forward(m, d)
    depth = max(d.contact[i].includemargin for i in range(d.ncon))
    ids = [m.joint(j).qposadr[0] for j in ("object_x", "object_y", "object_zeta")]
    mujoco.mj_step(m, d, nstep=int(0.3 / m.opt.timestep))
    moved = float(np.linalg.norm(d.qpos[ids] * np.array([1.0, 1.0, length])))
    assert moved <= 0.1 * depth, (moved, depth)


def test_stiffness_on_the_exported_ellipse_is_h() -> None:
    """The three-finger ellipse (outline: an ellipsoid; patches of the contacts'
    curvatures): MuJoCo's static stiffness at K = 1e7 is H within 1e-3 (measured 1.9e-5)."""
    g = load("three-finger-ellipse")
    h = np.asarray(g.evaluate().stiffness)
    length = gs._simulate.object_size(g)
    r = gs.measure_stiffness(g, contact_stiffness=(1e7,))
    err = np.abs(scaled(r.stiffness - h, length)).max() / np.abs(scaled(h, length)).max()
    assert err <= 1e-3, (err, r.stiffness, h)


def test_a_push_separates_stable_from_unstable_on_the_outline() -> None:
    """The stadium examples: Example 2 (stable) swings back, Example 1 (unstable) leaves."""
    stable = load("yamada-example-2-stadium")
    assert stable.evaluate().stable
    back = gs.simulate(stable, push=(0.5, 0.5, 0.005), seconds=1.0)
    assert back.returned and back.peak > 1e-5
    unstable = load("yamada-example-1-stadium")
    assert not unstable.evaluate().stable
    length = gs._simulate.object_size(unstable)
    away = gs.simulate(unstable, push=(1e-3, 0.0, 1e-5), seconds=1.0, stop_deviation=0.05 * length)
    assert not away.returned
