"""Issue 28: the setters check values as the file reader does; joint limits and torque
limits in the Joint builder, the placement and the planner's reasons."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import graspstab as gs
from conftest import REPO

EXAMPLES = REPO / "examples"


def test_setters_refuse_what_the_reader_refuses() -> None:
    g = gs.load(EXAMPLES / "yamada-example-1.toml")
    with pytest.raises(gs.GraspError) as e:
        g.grip = -1.0
    assert e.value.key == "forces.grip"
    assert e.value.reason == "the grip must be >= 0 N (got -1)"
    with pytest.raises(gs.GraspError) as e:
        g.set("forces.grip", -2.0)
    assert e.value.reason == "the grip must be >= 0 N (got -2)"
    with pytest.raises(gs.GraspError) as e:
        g.set("finger[1].joint[1].stiffness", 0.0)
    assert e.value.reason == "a joint stiffness must be > 0 (got 0)"
    # Nothing changed, and what is written reads back.
    assert g.grip == 10.0
    assert gs.loads(g.to_toml()).grip == 10.0
    # The same reason as the reader's.
    text = (EXAMPLES / "yamada-example-1.toml").read_text().replace("grip = 10.0", "grip = -1.0", 1)
    with pytest.raises(gs.GraspError) as e:
        gs.loads(text)
    assert (e.value.key, e.value.reason) == ("forces.grip", "the grip must be >= 0 N (got -1)")


def _stadium(limits_deg: tuple[float, float], marker: str) -> str:
    text = (EXAMPLES / "yamada-example-1-stadium.toml").read_text()
    line = next(l for l in text.splitlines() if marker in l)
    return text.replace(line, f"{line}\n  limits_deg = [{limits_deg[0]}, {limits_deg[1]}]", 1)


def test_joint_limits_in_builders_placement_and_files() -> None:
    joint = gs.Joint("revolute", 0.5, stiffness=1.0, limits=(-1.0, 1.0), torque_limit=0.8)
    assert joint._table()["limits"] == [-1.0, 1.0]
    assert joint._table()["torque_limit"] == 0.8
    # finger-2's joint 2 limited to [0, 180] degrees: the other elbow branch is placed.
    g = gs.loads(_stadium((0.0, 180.0), "position_deg = -60.0"))
    q22 = g.joint_positions[1][1]
    assert 0.0 <= q22 <= math.pi
    assert "limits = [0.0, 3.141592653589793]" in g.to_toml()
    assert gs.loads(g.to_toml()).joint_positions[1][1] == q22
    with pytest.raises(gs.GraspError) as e:
        gs.loads(_stadium((-10.0, 10.0), "position_deg = 150.0"))
    assert e.value.key == "finger[2].joint[1].limits_deg"
    assert "cannot reach its placement within its joint limits" in e.value.reason
    text = (EXAMPLES / "yamada-example-1.toml").read_text().replace(
        "position_deg = 45.0", "position_deg = 45.0\n  limits = [1.0, -1.0]", 1
    )
    with pytest.raises(gs.GraspError) as e:
        gs.loads(text)
    assert e.value.key == "finger[1].joint[1].limits"


def test_the_planner_counts_joint_limit_and_torque_rejections(tmp_path: Path) -> None:
    assert gs.REJECTIONS[-2:] == ("joint_limit", "torque")
    plan_text = (EXAMPLES / "plan" / "yamada-example-1-plan.toml").read_text()
    line = next(l for l in plan_text.splitlines() if "position_deg = 30.0" in l)

    def plan(extra: str) -> gs.PlanResult:
        path = tmp_path / "plan.toml"
        path.write_text(plan_text.replace(line, f"{line}\n  {extra}", 1))
        return gs.plan(path, samples=16, top=1)

    limited = plan("limits_deg = [40.0, 50.0]")
    assert limited.counts["joint_limit"] > 0
    assert int(limited.rejected("joint_limit").sum()) == limited.counts["joint_limit"]
    torque = plan("torque_limit = 1e-6")
    assert torque.counts["torque"] > 0 and torque.accepted == 0


def _measured_on_stadium(snap: bool) -> str:
    """Example 1 held on Table 2's stadium, finger-1's joint angles typed to 4 decimals."""
    text = (EXAMPLES / "yamada-example-1.toml").read_text()
    text = text.replace(
        "[forces]",
        "pose = { x = 0.0, y = 0.07242640687119285 }\n"
        '  [object.shape]\n  type = "stadium"\n  length = 0.02\n  radius = 0.01\n\n[forces]',
        1,
    )
    text = text.replace("position_deg = 45.0", "position = 0.7854")
    if snap:
        text = text.replace('name = "finger-1"', 'name = "finger-1"\nsnap = true', 1)
    return text


def test_a_measured_posture_is_snapped_onto_the_shape() -> None:
    with pytest.raises(gs.GraspError) as e:
        gs.loads(_measured_on_stadium(False))
    assert e.value.key == "finger[1]" and "`snap = true`" in e.value.reason
    g = gs.loads(_measured_on_stadium(True))
    q = g.joint_positions[0]
    assert all(abs(v - 0.7854) < 1e-4 for v in q) and any(v != 0.7854 for v in q)
    again = gs.loads(g.to_toml())
    assert again.joint_positions[0].tolist() == q.tolist()
    assert "snap = true" in g.to_toml()
