"""A typed use of the whole public API: `mypy --strict` checks it against the stubs
(test_typing.py). It is also run, so the stubs cannot drift from the module."""

from __future__ import annotations

import math
import pickle
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import graspstab as gs


def finger(side: float) -> gs.Finger:
    q = math.pi / 4 if side > 0 else 3 * math.pi / 4
    s = 1.0 if side > 0 else -1.0
    joints: List[gs.Joint] = [
        gs.Joint("revolute", q, stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
        gs.Joint("revolute", s * math.pi / 4, offset=gs.Pose(0.03), stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
        gs.Joint("revolute", s * math.pi / 4, offset={"x": 0.03}, stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
    ]
    tip = gs.Tip(offset=(0.03, 0.0), contact_angle=s * math.pi / 4, radius=0.005)
    return gs.Finger(joints, tip, gs.Contact("rolling", 100.0), base=(side * 0.025, 0.0))


def run() -> Dict[str, float]:
    grasp: gs.Grasp = gs.Grasp([finger(1.0), finger(-1.0)], gravity=(0.0, -9.8), object=gs.Object(0.5), grip=10.0)
    analysis: gs.Analysis = grasp.evaluate(sensitivity=True, terms="full")
    h: npt.NDArray[np.float64] = analysis.stiffness
    lam: npt.NDArray[np.float64] = analysis.eigenvalues
    stable: bool = analysis.stable
    reasons: List[Dict[str, str]] = analysis.reasons
    torques = [f.joint_torques for f in analysis.fingers]
    report = analysis.to_dict()
    sens: Optional[Dict[str, object]] = analysis.sensitivity
    grasp.object_mass = 0.25
    grasp.grip = 12.0
    grasp.joint_positions = grasp.joint_positions + 0.01
    grip: Optional[float] = grasp.grip
    n: int = grasp.set("finger[*].joint[*].mass", 0.03)
    again = gs.loads(grasp.to_toml())
    same: bool = pickle.loads(pickle.dumps(again)) == again
    batch: gs.BatchResult = gs.evaluate_batch(grasp, object_mass=np.linspace(0.0, 1.0, 5), grip=[10.0] * 5)
    study: gs.BatchResult = gs.sweep(grasp, "object.mass", np.linspace(0.0, 1.0, 5), on_error="mask")
    errors = study.errors
    pulls: npt.NDArray[np.bool_] = batch.reason("finger_pulls") & batch.equilibrium
    counts: Dict[str, int] = batch.reason_counts()
    flags: npt.NDArray[np.uint8] = batch.reason_flags
    codes: Tuple[str, ...] = gs.REASONS
    edges: Dict[str, Any] = gs.boundaries(grasp, "object.mass", 0.0, 1.0, samples=9)
    cf: gs.ConstantForceAnalysis = gs.constant_force([[0.02, 0.0], [-0.02, 0.0]], [[-10.0, 0.0], [10.0, 0.0]])
    k: npt.NDArray[np.float64] = cf.stiffness
    svg: str = grasp.draw(stiffness=True) + gs.sweep_plot(grasp, "object.mass", [0.0, 0.5], unit="kg")
    svg += gs.sweep_plot(grasp, "object.mass", np.linspace(0.0, 0.5, 3), font_size=18)
    examples = Path(__file__).resolve().parents[3] / "examples"
    stadium = gs.load(examples / "yamada-example-1-stadium.toml")
    assert isinstance(stadium, gs.Grasp)  # load gives a SpatialGrasp for format 2
    pinch = gs.load(examples / "spatial" / "sphere-pinch.toml")
    assert isinstance(pinch, gs.SpatialGrasp)
    spatial: gs.SpatialAnalysis = pinch.evaluate(length=0.02)
    h6: npt.NDArray[np.float64] = spatial.stiffness
    neutral: List[Dict[str, Any]] = spatial.neutral_directions
    spatial_why: Optional[Dict[str, Any]] = spatial.why
    plan: gs.PlanResult = gs.plan(examples / "plan" / "yamada-example-1-plan.toml", samples=4, top=1, refine=0)
    planner = gs.Planner(stadium, {"forces.grip": (5.0, 15.0)}, samples=4, top=1, refine=0, rank="epsilon")
    parts: List[gs.PlanSamples] = [planner.sample(0, 2), planner.sample(2)]
    finished: gs.PlanResult = planner.finish(parts)
    best: gs.PlannedGrasp = plan.top[0]
    margins: npt.NDArray[np.float64] = plan.margin
    rejection: npt.NDArray[np.uint8] = plan.rejection
    plan_counts: Dict[str, int] = plan.counts
    planned = float(best.grasp.evaluate().margin > 0) + len(margins) + len(rejection) + len(finished) + sum(plan_counts.values()) + plan.accepted
    try:
        grasp.set("object.mas", 1.0)
        key = ""
    except gs.GraspError as e:
        key = e.key
    return {
        "h00": float(h[0, 0]),
        "spatial": float(h6[0, 0]) + len(neutral) + float(spatial_why is not None),
        "lam0": float(lam[0]),
        "stable": float(stable),
        "reasons": float(len(reasons)),
        "torques": float(len(torques)),
        "report": float(len(report)),
        "sens": float(sens is not None),
        "grip": float(grip or 0.0),
        "n": float(n),
        "same": float(same),
        "batch": float(batch.eigenvalues.shape[0]),
        "study": float(len(study)),
        "errors": float(len(errors)),
        "pulls": float(pulls.sum()),
        "counts": float(sum(counts.values()) + flags.sum() + len(codes)),
        "key": float(key == "object.mas"),
        "cf": float(k[0, 0]),
        "svg": float(svg.startswith("<svg")),
        "planned": planned,
    }


if __name__ == "__main__":
    print(run())
