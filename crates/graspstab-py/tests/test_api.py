"""Reading, building, writing, changing and evaluating grasps; the report; pickling."""

from __future__ import annotations

import copy
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO, yamada_finger


def test_load_and_loads_agree(example1_file: Path) -> None:
    a = gs.load(example1_file)
    b = gs.loads(example1_file.read_text(), str(example1_file))
    assert a == b
    assert a.origin == str(example1_file)
    assert a.n_joints == [3, 3]
    assert a.forces_mode == "explicit"
    assert a.grip is None


def test_to_toml_round_trips(example1_file: Path, balanced: gs.Grasp) -> None:
    for g in (gs.load(example1_file), balanced):
        text = g.to_toml()
        again = gs.loads(text)
        assert again == g
        assert again.to_toml() == text
        np.testing.assert_array_equal(again.evaluate().stiffness, g.evaluate().stiffness)


def test_built_grasp_uses_the_file_defaults(balanced: gs.Grasp) -> None:
    assert balanced.finger_names == ["right", "left"]
    assert balanced.forces_mode == "balance"
    assert balanced.grip == 10.0
    # Balance: Lf1 f = [-grip, m_o g / 2], Lf2 f = [-grip, -m_o g / 2] (grasp-format.md).
    np.testing.assert_allclose(balanced.forces, [[-10.0, 2.45], [-10.0, -2.45]], atol=1e-12)
    # The default object pose is the contact centroid.
    a = balanced.evaluate()
    assert a.equilibrium
    # Names default to finger-k; the dict route is the same as the objects.
    d = {
        "gravity": [0.0, -9.8],
        "object": {"mass": 0.5},
        "forces": {"mode": "balance", "grip": 10.0},
        "finger": [yamada_finger(1.0, "right")._table(), yamada_finger(-1.0, "left")._table()],
    }
    g2 = gs.from_dict(d)
    np.testing.assert_array_equal(g2.evaluate().stiffness, a.stiffness)


def test_built_example1_equals_the_reference_file(example1_file: Path, balanced: gs.Grasp) -> None:
    ref = gs.load(example1_file).evaluate()
    got = balanced.evaluate()
    np.testing.assert_allclose(got.stiffness, ref.stiffness, rtol=0, atol=1e-9 * np.abs(ref.stiffness).max())
    np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=0, atol=1e-9 * np.abs(ref.eigenvalues).max())


def test_analysis_arrays_and_conventions(example1_file: Path) -> None:
    a = gs.load(example1_file).evaluate()
    assert a.stiffness.shape == (3, 3) and a.stiffness.dtype == np.float64
    assert a.wrench.shape == (3,)
    assert np.all(np.diff(a.eigenvalues) >= 0)
    # Columns are eigenvectors: H v_i = λ_i v_i, like numpy.linalg.eigh.
    for i in range(3):
        v = a.eigenvectors[:, i]
        np.testing.assert_allclose(a.stiffness @ v, a.eigenvalues[i] * v, atol=1e-9 * np.abs(a.stiffness).max())
    w, _ = np.linalg.eigh(0.5 * (a.stiffness + a.stiffness.T))
    np.testing.assert_allclose(a.eigenvalues, w, atol=1e-9 * np.abs(w).max())
    # The JSON lists the same vectors as rows.
    np.testing.assert_array_equal(np.array(a.to_dict()["eigenvectors"]), a.eigenvectors.T)
    f = a.fingers[0]
    assert f.stability_condition.shape == (1, 1)
    assert f.jacobian.shape == (3, 3)
    assert f.joint_torques.shape == (3,)
    assert f.contact == "rolling" and f.presses
    np.testing.assert_allclose(sum(x.stiffness for x in a.fingers) + a.object_stiffness, a.stiffness, atol=1e-12 * np.abs(a.stiffness).max())


def test_to_dict_is_the_report_json(example1_file: Path) -> None:
    a = gs.load(example1_file).evaluate(sensitivity=True)
    d = a.to_dict()
    assert d == json.loads(a.to_json())
    assert d == json.loads(a.to_json(pretty=True))
    for key in ("name", "terms", "wrench", "equilibrium", "stiffness", "eigenvalues", "eigenvectors", "stable", "reasons", "object", "fingers", "sensitivity"):
        assert key in d
    assert d["stiffness"] == a.stiffness.tolist()
    assert d["eigenvalues"] == a.eigenvalues.tolist()
    assert d["stable"] == a.stable
    assert d["reasons"] == a.reasons
    for fd, f in zip(d["fingers"], a.fingers):
        assert fd["name"] == f.name
        assert fd["force"] == f.force.tolist()
        assert fd["joint_torques"] == f.joint_torques.tolist()
        assert fd["stability_condition"] == f.stability_condition.tolist()
        assert fd["stiffness"] == f.stiffness.tolist()
        assert fd["n_joints"] == 3 and isinstance(fd["n_joints"], int)
    assert "sensitivity" not in gs.load(example1_file).evaluate().to_dict()
    assert gs.load(example1_file).evaluate(terms="structural").to_dict()["terms"] == "structural"


def test_reprs_are_informative(example1_file: Path) -> None:
    g = gs.load(example1_file)
    a = g.evaluate()
    assert "fingers=2" in repr(g) and "explicit" in repr(g)
    r = repr(a)
    assert r.startswith("Analysis(stable=False") and "eigenvalues=[" in r and "eigenvalue 1 of H" in r
    html = a._repr_html_()
    assert "<table>" in html and "not stable" in html and "finger-1" in html
    assert "rolling" in repr(a.fingers[0])


def test_unstable_grasp_explains_why(example1_file: Path) -> None:
    a = gs.load(example1_file).evaluate()  # Example 1 at m_o = 0.5: rotationally unstable
    assert not a.stable
    assert [r["code"] for r in a.reasons] == ["non_positive_eigenvalue"]


def test_structural_terms_drop_force_terms(balanced: gs.Grasp) -> None:
    full = balanced.evaluate()
    structural = balanced.evaluate(terms="structural")
    assert structural.terms == "structural"
    assert not np.allclose(full.stiffness, structural.stiffness)
    with pytest.raises(ValueError, match="terms must be one of"):
        balanced.evaluate(terms="nope")  # type: ignore[arg-type]


class TestSetters:
    def test_object_mass_rebalances(self, balanced: gs.Grasp) -> None:
        balanced.object_mass = 1.0
        assert balanced.object_mass == 1.0
        np.testing.assert_allclose(balanced.forces[:, 1], [4.9, -4.9], atol=1e-12)
        assert balanced.get("object.mass").tolist() == [1.0]

    def test_grip(self, balanced: gs.Grasp) -> None:
        balanced.grip = 5.0
        np.testing.assert_allclose(balanced.forces[:, 0], [-5.0, -5.0], atol=1e-12)

    def test_joint_positions_and_link_masses(self, balanced: gs.Grasp) -> None:
        q = balanced.joint_positions
        assert q.shape == (2, 3)
        q2 = q + 0.01
        balanced.joint_positions = q2
        np.testing.assert_array_equal(balanced.joint_positions, q2)
        assert balanced.get("finger[*].joint[*].position").tolist() == q2.ravel().tolist()
        balanced.link_masses = np.zeros((2, 3))
        assert balanced.get("finger[*].joint[*].mass").tolist() == [0.0] * 6
        with pytest.raises(ValueError, match=r"expected shape \(2, 3\) = \(fingers, joints\)"):
            balanced.joint_positions = np.zeros(6)

    def test_curvatures(self, balanced: gs.Grasp) -> None:
        balanced.object_curvatures = [50.0, 60.0]
        np.testing.assert_array_equal(balanced.object_curvatures, [50.0, 60.0])
        balanced.finger_curvatures = [100.0, 400.0]
        np.testing.assert_allclose(balanced.get("finger[*].tip.radius"), [0.01, 0.0025])
        np.testing.assert_allclose(balanced.finger_curvatures, [100.0, 400.0])
        with pytest.raises(gs.GraspError) as e:
            balanced.finger_curvatures = [0.0, 100.0]
        assert e.value.key == "finger[1].tip.radius"

    def test_explicit_forces_and_gravity(self, example1_file: Path) -> None:
        g = gs.load(example1_file)
        g.forces = [[-12.0, 2.45], [-12.0, -2.45]]
        np.testing.assert_array_equal(g.forces, [[-12.0, 2.45], [-12.0, -2.45]])
        g.gravity = (0.0, -9.81)
        assert g.gravity.tolist() == [0.0, -9.81]
        assert not g.evaluate().equilibrium  # the weight changed, the forces did not

    def test_set_is_atomic(self, balanced: gs.Grasp) -> None:
        before = balanced.to_toml()
        with pytest.raises(gs.GraspError) as e:
            balanced.link_masses = [[0.1, 0.1, -1.0], [0.1, 0.1, 0.1]]
        assert e.value.key == "finger[1].joint[3].mass" and ">= 0" in e.value.reason, e.value
        assert balanced.to_toml() == before

    def test_set_and_keys(self, balanced: gs.Grasp) -> None:
        assert "finger[2].joint[3].position" in balanced.keys()
        assert balanced.set("finger[*].joint[*].mass", 0.02) == 6
        assert balanced.get("finger[*].joint[*].mass").tolist() == [0.02] * 6

    def test_copy_is_independent(self, balanced: gs.Grasp) -> None:
        for other in (balanced.copy(), copy.copy(balanced), copy.deepcopy(balanced)):
            other.object_mass = 0.1
            assert balanced.object_mass == 0.5


class TestErrors:
    def test_unknown_key_in_file_names_line_and_suggests(self, example1_file: Path) -> None:
        text = example1_file.read_text().replace("object_curvature = 100.0", "object_curvatur = 100.0", 1)
        with pytest.raises(gs.GraspError) as e:
            gs.loads(text, "bad.toml")
        err = e.value
        assert isinstance(err, ValueError)
        assert err.key == "finger[1].contact.object_curvatur"
        assert "did you mean `object_curvature`?" in err.reason
        assert err.file == "bad.toml" and err.line is not None and err.column is not None
        assert str(err).startswith(f"bad.toml:{err.line}:{err.column}: finger[1].contact.object_curvatur: ")

    def test_missing_file(self, tmp_path: Path) -> None:
        with pytest.raises(gs.GraspError, match="cannot read the file"):
            gs.load(tmp_path / "none.toml")

    @pytest.mark.parametrize(
        "change, key, reason",
        [
            ({"object": gs.Object(-1.0)}, "object.mass", ">= 0"),
            ({"gravity": (0.0, float("nan"))}, "gravity", "finite"),
            ({"object": gs.Object(0.5, masss=1.0)}, "object.masss", "did you mean `mass`?"),
        ],
    )
    def test_built_grasp_errors_name_keys(self, change: dict, key: str, reason: str) -> None:
        kwargs = dict(gravity=(0.0, -9.8), object=gs.Object(0.5), grip=10.0)
        kwargs.update(change)
        with pytest.raises(gs.GraspError) as e:
            gs.Grasp([yamada_finger(1.0, "r"), yamada_finger(-1.0, "l")], **kwargs)  # type: ignore[arg-type]
        assert e.value.key.startswith(key), e.value
        assert reason in e.value.reason
        assert e.value.file == "<python>" and e.value.line is None

    def test_joint_errors_name_the_joint(self) -> None:
        f = yamada_finger(1.0, "r")
        f._keys["joint"][1] = gs.Joint("revolute", 0.78, offset=(0.03, 0.0), stiffness=-1.0)
        with pytest.raises(gs.GraspError) as e:
            gs.Grasp([f, yamada_finger(-1.0, "l")], gravity=(0, -9.8), object=gs.Object(0.5), grip=10.0)
        assert e.value.key.startswith("finger[1]")

    def test_curvature_sum_and_singular_finger_name_the_finger(self, balanced: gs.Grasp) -> None:
        with pytest.raises(gs.GraspError) as e:
            balanced.object_curvatures = [-300.0, 100.0]
        assert e.value.key.startswith("finger[1]")
        # A straight finger (all joints at 0, tip normal along the links): nearly singular.
        g = balanced.copy()
        g.joint_positions = [[math.pi / 4] * 3, [1e-9, 0.0, 0.0]]
        g.set("finger[2].tip.contact_angle", 0.0)
        with pytest.raises(gs.GraspError) as e2:
            g.evaluate()
        assert e2.value.key.startswith("finger[2]"), e2.value
        assert "singular" in e2.value.reason

    def test_exactly_singular_finger_is_an_error(self, balanced: gs.Grasp) -> None:
        g = balanced.copy()
        g.joint_positions = [[math.pi / 4] * 3, [0.0, 0.0, 0.0]]
        g.set("finger[2].tip.contact_angle", 0.0)
        with pytest.raises(gs.GraspError, match="singular"):
            g.evaluate()

    def test_bad_values_and_types(self, balanced: gs.Grasp, example1_file: Path) -> None:
        with pytest.raises(gs.GraspError, match="did you mean"):
            balanced.get("object.mas")
        with pytest.raises(gs.GraspError) as e:
            balanced.object_mass = float("inf")
        assert e.value.key == "object.mass" and "finite" in e.value.reason, e.value
        with pytest.raises(gs.GraspError) as e:
            gs.load(example1_file).grip = 3.0
        assert e.value.key == "forces.grip"
        with pytest.raises(TypeError, match="object"):
            gs.Grasp([yamada_finger(1.0, "r")], gravity=(0, -9.8), object=object(), grip=1.0)  # type: ignore[arg-type]
        with pytest.raises(TypeError, match="dtype"):
            balanced.joint_positions = np.zeros((2, 3), dtype=complex)
        with pytest.raises(TypeError, match=r"forces: expected a float64 array of shape \(2, 2\)"):
            balanced.forces = "no"

    def test_error_pickles(self) -> None:
        try:
            gs.loads("format = 2")
        except gs.GraspError as e:
            again = pickle.loads(pickle.dumps(e))
            assert (again.key, again.reason, again.line, str(again)) == (e.key, e.reason, e.line, str(e))
        else:
            raise AssertionError("format = 2 must be rejected")


def test_grasp_pickles(balanced: gs.Grasp, example1_file: Path) -> None:
    for g in (balanced, gs.load(example1_file)):
        again = pickle.loads(pickle.dumps(g))
        assert again == g
        assert again.origin == g.origin
        np.testing.assert_array_equal(again.evaluate().stiffness, g.evaluate().stiffness)


def test_analysis_pickles_with_the_same_numbers(balanced: gs.Grasp, example1_file: Path) -> None:
    # Dask and multiprocessing return results from workers by pickling them.
    built = balanced
    built.object_mass = 0.123  # changed in place: the pickle must carry the changed grasp
    for a in (
        gs.load(example1_file).evaluate(sensitivity=True),
        built.evaluate(),
        gs.load(example1_file).evaluate(terms="structural"),
    ):
        again = pickle.loads(pickle.dumps(a))
        assert isinstance(again, gs.Analysis)
        assert again.to_dict() == a.to_dict()
        np.testing.assert_array_equal(again.stiffness, a.stiffness)
        np.testing.assert_array_equal(again.eigenvectors, a.eigenvectors)
        assert again.reasons == a.reasons and repr(again) == repr(a)


def test_pose_helpers() -> None:
    assert gs.Pose(1.0, 2.0)._table() == {"x": 1.0, "y": 2.0, "angle": 0.0}
    with pytest.raises(ValueError, match="a pose is"):
        gs.Finger([], gs.Tip(), gs.Contact("rolling", 1.0), base=(1.0,))
    assert math.isclose(gs.Joint("revolute", position_deg=90.0)._table()["position_deg"], 90.0)


def test_plausibility_warnings_name_their_keys() -> None:
    """Unit slips (issue 28): warnings in `Analysis.warnings` and in `to_dict()`."""
    text = open(REPO / "examples" / "yamada-example-1.toml").read()
    text = text.replace("position_deg = 45.0 ", "position = 45.0 ", 1)
    text = text.replace("gravity = [0.0, -9.8]", "gravity = [0.0, -9800.0]")
    a = gs.loads(text).evaluate()
    keys = {(w["code"], w["key"]) for w in a.warnings}
    assert ("joint_position_turns", "finger[1].joint[1].position") in keys
    assert ("gravity_magnitude", "gravity") in keys
    assert a.to_dict()["warnings"] == a.warnings
    assert gs.load(str(REPO / "examples" / "yamada-example-1.toml")).evaluate().warnings == []


def test_friction_on_a_sliding_contact_is_ignored_with_a_warning() -> None:
    text = open(REPO / "examples" / "yamada-example-1-sliding.toml").read()
    text = text.replace('  model = "sliding"', '  model = "sliding"\n  friction = 0.5')
    a = gs.loads(text).evaluate()
    assert [w["code"] for w in a.warnings] == ["friction_ignored", "friction_ignored"]
    assert "friction" not in a.to_dict()["fingers"][0]
    assert a.to_dict()["fingers"][0]["required_friction"] is None
