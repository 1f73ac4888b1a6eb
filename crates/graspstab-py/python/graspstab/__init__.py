"""graspstab: static stability of planar grasps (Yamada et al. 2015) from Python.

Read a grasp file, or build a grasp from Python objects, and analyse it::

    import graspstab as gs
    g = gs.load("examples/yamada-example-1.toml")
    a = g.evaluate()
    a.stable, a.eigenvalues          # verdict, eigenvalues of H (ascending)
    g.object_mass = 1.0              # change values in place (forces re-balanced)
    r = gs.sweep(g, "object.mass", [0.0, 0.5, 1.0])   # stacked arrays
    r.eigenvalues.shape              # (3, 3)
    gs.boundaries(g, "object.mass", 0.0, 0.01)["boundaries"][0]["value"]  # ~0.00217 kg
    gs.constant_force([[0.02, 0.0], [-0.02, 0.0]], [[-10.0, 0.0], [10.0, 0.0]])  # Svinin et al.
    svg = g.draw(stiffness=True)     # SVG text; notebooks show grasps by themselves
    p = gs.plan("examples/plan/yamada-example-1-plan.toml", samples=400)  # where to put the fingers
    p.top[0].grasp.evaluate().margin, p.margin, p.counts  # best grasp, landscape, rejections

Units are SI (m, kg, N, rad). Results are in the object frame Σ_bo, for the displacement
ε_o = (x_o, y_o, ζ_o); grasp inputs are in the base frame Σ_b, as in the grasp file
(docs/grasp-files.md of the repository). The analysis itself is the Rust crate ``graspstab-core``.
"""

from __future__ import annotations

from typing import Any, Dict, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._errors import GraspError
from ._simulate import Simulation, StiffnessMeasurement, measure_stiffness, simulate
from ._graspstab import (
    Analysis,
    BatchResult,
    ConstantForceAnalysis,
    FingerResult,
    ForceOptimum,
    Grasp,
    PlannedGrasp,
    PlanResult,
    PlanSamples,
    Planner,
    DEFAULT_FRICTION,
    REASONS,
    REJECTIONS,
    REQUIRED_FRICTION_WARNING,
    Shape,
    SpatialAnalysis,
    SpatialGrasp,
    __version__,
    boundaries,
    constant_force,
    constant_force_load,
    constant_force_loads,
    evaluate_batch,
    from_dict,
    load,
    loads,
    plan,
    sweep,
    sweep_plot,
)

# Names for annotations, the same at run time as in the stubs.
FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
ArrayLike = npt.ArrayLike
Terms = Literal["full", "structural"]
OnError = Literal["raise", "mask"]

__all__ = [
    "Simulation",
    "StiffnessMeasurement",
    "measure_stiffness",
    "simulate",
    "Analysis",
    "ArrayLike",
    "BatchResult",
    "BoolArray",
    "ConstantForceAnalysis",
    "Contact",
    "Finger",
    "FingerResult",
    "FloatArray",
    "ForceOptimum",
    "Grasp",
    "Shape",
    "SpatialAnalysis",
    "SpatialGrasp",
    "GraspError",
    "Joint",
    "Object",
    "OnError",
    "PlanResult",
    "PlanSamples",
    "PlannedGrasp",
    "Planner",
    "Pose",
    "DEFAULT_FRICTION",
    "REASONS",
    "REJECTIONS",
    "REQUIRED_FRICTION_WARNING",
    "Terms",
    "Tip",
    "__version__",
    "boundaries",
    "constant_force",
    "constant_force_load",
    "constant_force_loads",
    "evaluate_batch",
    "from_dict",
    "load",
    "loads",
    "plan",
    "sweep",
    "sweep_plot",
]

PoseLike = Union["Pose", Mapping[str, float], Sequence[float]]


def _drop_none(d: Dict[str, Any]) -> Dict[str, Any]:
    return {k: v for k, v in d.items() if v is not None}


class Pose:
    """A planar pose A_t([x, y]) · A_r(angle): translate (m), then rotate (rad).

    Wherever a builder takes a pose, a dict ``{"x": .., "y": .., "angle": ..}`` (or
    ``angle_deg``) or a tuple ``(x, y)`` / ``(x, y, angle)`` works too.
    """

    def __init__(self, x: float = 0.0, y: float = 0.0, angle: float = 0.0) -> None:
        self.x = x
        self.y = y
        self.angle = angle

    def _table(self) -> Dict[str, Any]:
        return {"x": self.x, "y": self.y, "angle": self.angle}

    def __repr__(self) -> str:
        return f"Pose(x={self.x!r}, y={self.y!r}, angle={self.angle!r})"


def _pose(p: Optional[PoseLike]) -> Any:
    if p is None or isinstance(p, (Pose, Mapping)):
        return p
    values = list(p)
    if len(values) not in (2, 3):
        raise ValueError(f"a pose is (x, y) or (x, y, angle); got {len(values)} numbers")
    return Pose(*values)


class _Table:
    """A table of the grasp file: keys left as None take the file format's default."""

    _keys: Dict[str, Any]

    def _table(self) -> Dict[str, Any]:
        return _drop_none(dict(self._keys))

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self._table().items())
        return f"{type(self).__name__}({inner})"


class Joint(_Table):
    """One joint of a finger (a ``[[finger.joint]]`` table), from the base outwards.

    type: ``"revolute"`` or ``"prismatic"``.
    position: joint position q (rad, or m for prismatic); or give ``position_deg``.
    offset: fixed pose from the previous frame (Σ_k0 for the first joint) to this joint.
    stiffness: diagonal entry of S_k (N·m/rad or N/m), > 0 (unless the finger gives a
        full ``stiffness`` matrix).
    mass: link mass m_kl (kg), default 0. com: link centre of mass in the link frame (m).
    limits: ``(lower, upper)`` joint limits (rad, or m for prismatic), lower < upper; or
        ``limits_deg`` in degrees. A placement picks the nearest posture within them, the
        planner rejects candidates outside them (reason ``"joint_limit"``), and a position
        at or past one is a warning of ``graspstab check``, not an error.
    torque_limit: the largest spring torque |τ_s| (N·m, or N for prismatic), > 0: a
        constraint of ``Grasp.optimize_forces`` and of the planner (reason ``"torque"``).
    Further keys of the file format (e.g. ``position_deg``) pass through as keywords.
    """

    def __init__(
        self,
        type: str,
        position: Optional[float] = None,
        *,
        offset: Optional[PoseLike] = None,
        stiffness: Optional[float] = None,
        mass: Optional[float] = None,
        com: Optional[Sequence[float]] = None,
        limits: Optional[Sequence[float]] = None,
        torque_limit: Optional[float] = None,
        **extra: Any,
    ) -> None:
        self._keys = dict(
            type=type,
            offset=_pose(offset),
            position=position,
            stiffness=stiffness,
            mass=mass,
            com=com,
            limits=None if limits is None else list(limits),
            torque_limit=torque_limit,
            **extra,
        )


class Tip(_Table):
    """Where the finger touches the object (``[finger.tip]``).

    Round form: ``offset`` (pose from the last link frame to the fingertip centre),
    ``contact_angle`` θ_k (rad; or ``contact_angle_deg``) and ``radius`` = 1/κ_f (m).
    Frame form: ``frame`` (Σ_Lfk in the last link frame, x axis = outward normal) and
    ``curvature`` κ_f (1/m: > 0 convex, 0 flat, < 0 concave).
    """

    def __init__(
        self,
        offset: Optional[PoseLike] = None,
        contact_angle: Optional[float] = None,
        radius: Optional[float] = None,
        *,
        frame: Optional[PoseLike] = None,
        curvature: Optional[float] = None,
        **extra: Any,
    ) -> None:
        self._keys = dict(
            offset=_pose(offset),
            contact_angle=contact_angle,
            radius=radius,
            frame=_pose(frame),
            curvature=curvature,
            **extra,
        )


class Contact(_Table):
    """The contact with the object (``[finger.contact]``).

    model: ``"rolling"`` (pure rolling) or ``"sliding"`` (frictionless).
    object_curvature: κ_o of the object surface at the contact (1/m).
    force: Lfk f = [f_x, f_y] (N), the force of the object on the finger in Σ_Lfk (f_x < 0
        presses); required unless the grasp gives ``grip`` (balance mode).
    friction: optional Coulomb coefficient (reported, not used by the model).
    """

    def __init__(
        self,
        model: str,
        object_curvature: float,
        *,
        force: Optional[Sequence[float]] = None,
        friction: Optional[float] = None,
        **extra: Any,
    ) -> None:
        self._keys = dict(model=model, object_curvature=object_curvature, force=force, friction=friction, **extra)


class Finger(_Table):
    """One finger (a ``[[finger]]`` table): a chain of spring-loaded joints and a tip.

    joints: the `Joint` list, from the base outwards.
    tip: the `Tip`. contact: the `Contact`.
    base: the finger base frame Σ_k0 in the base frame (pose).
    name: default ``"finger-1"``, ``"finger-2"``, ...
    stiffness: optional full joint stiffness matrix S_k (symmetric positive definite),
        overriding the joints' ``stiffness``.
    """

    def __init__(
        self,
        joints: Sequence[Joint],
        tip: Tip,
        contact: Contact,
        *,
        base: Optional[PoseLike] = None,
        name: Optional[str] = None,
        stiffness: Optional[Sequence[Sequence[float]]] = None,
        **extra: Any,
    ) -> None:
        self._keys = dict(
            name=name,
            base=_pose(base),
            stiffness=stiffness,
            joint=list(joints),
            tip=tip,
            contact=contact,
            **extra,
        )


class Object(_Table):
    """The grasped object (``[object]``).

    mass: m_o (kg), >= 0. com: centre of mass in the object frame (m), default [0, 0].
    pose: the object frame Σ_bo in the base frame; default: the centroid of the contact
        points with axes parallel to the base. Results are expressed in Σ_bo.
    """

    def __init__(
        self,
        mass: float,
        *,
        com: Optional[Sequence[float]] = None,
        pose: Optional[PoseLike] = None,
        **extra: Any,
    ) -> None:
        self._keys = dict(mass=mass, com=com, pose=_pose(pose), **extra)


