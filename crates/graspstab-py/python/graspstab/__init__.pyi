"""Type stubs of graspstab (the compiled part is graspstab._graspstab)."""

from dataclasses import dataclass
from os import PathLike
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Analysis",
    "ArrayLike",
    "BatchResult",
    "BoolArray",
    "ConstantForceAnalysis",
    "DEFAULT_FRICTION",
    "Contact",
    "Finger",
    "FingerResult",
    "FloatArray",
    "ForceOptimum",
    "Grasp",
    "GraspError",
    "Joint",
    "Object",
    "OnError",
    "PlanResult",
    "PlanSamples",
    "PlannedGrasp",
    "Planner",
    "Pose",
    "REASONS",
    "REJECTIONS",
    "REQUIRED_FRICTION_WARNING",
    "Shape",
    "Simulation",
    "SpatialAnalysis",
    "SpatialGrasp",
    "StiffnessMeasurement",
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
    "measure_stiffness",
    "plan",
    "simulate",
    "sweep",
    "sweep_plot",
]

__version__: str

REASONS: Tuple[str, ...]
"""The codes of `Analysis.reasons`, in the bit order of `BatchResult.reason_flags`."""

DEFAULT_FRICTION: float
"""The friction coefficient (0.5) assumed at rolling contacts without `friction` by
`Grasp.optimize`, `plan` and `Grasp.to_mjcf` (their `mu` argument's default)."""

REQUIRED_FRICTION_WARNING: float
"""`Analysis.warnings` warns when a rolling contact without `friction` needs more (1.0)."""

REJECTIONS: Tuple[str, ...]
"""The planner's rejection reasons in order: `PlanResult.rejection` holds i + 1 for
`REJECTIONS[i]` (0: a stable grasp)."""

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
ArrayLike = npt.ArrayLike
Terms = Literal["full", "structural"]
OnError = Literal["raise", "mask"]

class GraspError(ValueError):
    """An invalid grasp, grasp file, key or batch row: `key`, `reason`, `file`, `line`, `column`."""

    key: str
    reason: str
    file: str
    line: Optional[int]
    column: Optional[int]
    def __init__(
        self,
        message: str,
        key: str = ...,
        reason: str = ...,
        file: str = ...,
        line: Optional[int] = ...,
        column: Optional[int] = ...,
    ) -> None: ...

class Pose:
    """A planar pose A_t([x, y]) A_r(angle) (m, m, rad)."""

    x: float
    y: float
    angle: float
    def __init__(self, x: float = ..., y: float = ..., angle: float = ...) -> None: ...

PoseLike = Union[Pose, Mapping[str, float], Sequence[float]]

class Joint:
    """A `[[finger.joint]]` table: type, position (rad or m), offset, stiffness, mass, com,
    limits (lower, upper), torque_limit."""

    def __init__(
        self,
        type: Literal["revolute", "prismatic"],
        position: Optional[float] = ...,
        *,
        offset: Optional[PoseLike] = ...,
        stiffness: Optional[float] = ...,
        mass: Optional[float] = ...,
        com: Optional[Sequence[float]] = ...,
        limits: Optional[Sequence[float]] = ...,
        torque_limit: Optional[float] = ...,
        **extra: Any,
    ) -> None: ...

class Tip:
    """A `[finger.tip]` table: offset + contact_angle + radius, or frame + curvature."""

    def __init__(
        self,
        offset: Optional[PoseLike] = ...,
        contact_angle: Optional[float] = ...,
        radius: Optional[float] = ...,
        *,
        frame: Optional[PoseLike] = ...,
        curvature: Optional[float] = ...,
        **extra: Any,
    ) -> None: ...

class Contact:
    """A `[finger.contact]` table: model, object_curvature (1/m), force (N), friction."""

    def __init__(
        self,
        model: Literal["rolling", "sliding"],
        object_curvature: float,
        *,
        force: Optional[Sequence[float]] = ...,
        friction: Optional[float] = ...,
        **extra: Any,
    ) -> None: ...

class Finger:
    """A `[[finger]]` table: joints, tip, contact, base pose, name, full stiffness matrix."""

    def __init__(
        self,
        joints: Sequence[Joint],
        tip: Tip,
        contact: Contact,
        *,
        base: Optional[PoseLike] = ...,
        name: Optional[str] = ...,
        stiffness: Optional[Sequence[Sequence[float]]] = ...,
        **extra: Any,
    ) -> None: ...

class Object:
    """The `[object]` table: mass (kg), com (m), pose (default: contact centroid)."""

    def __init__(
        self,
        mass: float,
        *,
        com: Optional[Sequence[float]] = ...,
        pose: Optional[PoseLike] = ...,
        **extra: Any,
    ) -> None: ...


@final
class FingerResult:
    """One finger's results; frames as in the grasp file."""

    @property
    def name(self) -> str: ...
    @property
    def contact(self) -> Literal["rolling", "sliding"]: ...
    @property
    def force(self) -> FloatArray:
        """Lfk f = [f_x, f_y] (N) in Σ_Lfk, shape (2,)."""
    @property
    def joint_torques(self) -> FloatArray:
        """τ_sk (eq 41), shape (joints,)."""
    @property
    def stability_condition(self) -> FloatArray:
        """(1, 1) rolling U^r_αα or (2, 2) sliding U_αα."""
    @property
    def stability_condition_eigenvalues(self) -> FloatArray: ...
    @property
    def presses(self) -> bool: ...
    @property
    def stable(self) -> bool: ...
    @property
    def wrench(self) -> FloatArray:
        """G_k, shape (3,), in Σ_bo."""
    @property
    def stiffness(self) -> FloatArray:
        """H_k, shape (3, 3), in Σ_bo."""
    @property
    def jacobian(self) -> FloatArray:
        """Lfk J (eq 14), shape (3, joints)."""
    @property
    def gravity_torque(self) -> FloatArray: ...
    @property
    def gravity_stiffness(self) -> FloatArray: ...
    @property
    def spring_preload(self) -> FloatArray: ...
    @property
    def contact_frame(self) -> FloatArray:
        """Σ_Lfk in the base frame, [x, y, angle]."""
    @property
    def object_contact_frame(self) -> FloatArray:
        """Σ_Lok in the object frame, [x, y, angle]."""
    @property
    def kappa_o(self) -> float: ...
    @property
    def kappa_f(self) -> float: ...

@final
class Analysis:
    """The analysis of a grasp, in the object frame Σ_bo (eigenvectors as columns)."""

    @property
    def placement(self) -> List[Optional[Dict[str, Any]]]:
        """Per finger the placement record of a placed finger (as `graspstab eval`), else None."""
    @property
    def wrench(self) -> FloatArray:
        """G (eq 40), shape (3,): N, N, N·m."""
    @property
    def stiffness(self) -> FloatArray:
        """H (eq 40), shape (3, 3)."""
    @property
    def eigenvalues(self) -> FloatArray:
        """Eigenvalues of H ascending, shape (3,)."""
    @property
    def eigenvectors(self) -> FloatArray:
        """Unit eigenvectors as COLUMNS, shape (3, 3) (the JSON lists rows)."""
    @property
    def length(self) -> float:
        """The length L (m) of the scaled eigenvalues."""
    @property
    def scaled_eigenvalues(self) -> FloatArray:
        """Eigenvalues of D H D, D = diag(1, 1, 1/L), ascending, shape (3,), N/m."""
    @property
    def margin(self) -> float:
        """The smallest scaled eigenvalue (N/m): the unit-free stability margin."""
    @property
    def why(self) -> Dict[str, Any]:
        """The margin split by finger and by term (the `why` object of the JSON)."""
    @property
    def object_wrench(self) -> FloatArray: ...
    @property
    def object_stiffness(self) -> FloatArray: ...
    @property
    def equilibrium(self) -> bool: ...
    @property
    def stable(self) -> bool: ...
    @property
    def reasons(self) -> List[Dict[str, str]]:
        """`{"code": ..., "message": ...}` for each reason the grasp is not stable."""
    @property
    def warnings(self) -> List[Dict[str, str]]:
        """`{"code", "key", "message"}` for each plausibility warning (unit slips, friction)."""
    @property
    def terms(self) -> Terms: ...
    @property
    def fingers(self) -> List[FingerResult]: ...
    @property
    def sensitivity(self) -> Optional[Dict[str, Any]]: ...
    @property
    def constant_force(self) -> Optional[Dict[str, Any]]:
        """The `constant_force` object of the JSON (fingers as ideal force sources)."""
    def to_dict(self) -> Dict[str, Any]:
        """The content of the JSON of `graspstab eval`."""
    def to_json(self, pretty: bool = ...) -> str: ...
    def _repr_html_(self) -> str: ...

@final
class SpatialAnalysis:
    """The analysis of a spatial (format 2) grasp, in the initial object frame Σ_bo for
    ε = (x, y, z, θ_x, θ_y, θ_z); sets of 6-vectors as COLUMNS (the JSON lists rows)."""

    @property
    def wrench(self) -> FloatArray:
        """G, shape (6,): N, N, N, N·m, N·m, N·m."""
    @property
    def stiffness(self) -> FloatArray:
        """H on the feasible directions, zero on the blocked ones, shape (6, 6)."""
    @property
    def eigenvalues(self) -> FloatArray:
        """Eigenvalues of H on the feasible directions, ascending, shape (free_dimension,)."""
    @property
    def eigenvectors(self) -> FloatArray:
        """Their unit eigenvectors in ε coordinates as columns, shape (6, free_dimension)."""
    @property
    def scaled_eigenvalues(self) -> FloatArray:
        """Eigenvalues of D H D, D = diag(1, 1, 1, 1/L, 1/L, 1/L), ascending, N/m."""
    @property
    def scaled_eigenvectors(self) -> FloatArray:
        """Their unit eigenvectors, D-scaled, as columns, shape (6, free_dimension)."""
    @property
    def margin(self) -> float:
        """The smallest scaled eigenvalue (N/m); inf when the object is held rigidly."""
    @property
    def length(self) -> float:
        """The length L (m) of D."""
    @property
    def free_dimension(self) -> int:
        """The dimension of the feasible subspace (≤ 6)."""
    @property
    def feasible_basis(self) -> FloatArray:
        """An orthonormal D-scaled basis of the feasible subspace, columns, (6, free_dimension)."""
    @property
    def blocked_directions(self) -> FloatArray:
        """An orthonormal D-scaled basis of the blocked directions, columns, (6, 6 - free_dimension)."""
    @property
    def neutral_directions(self) -> List[Dict[str, Any]]:
        """`{"direction": (6,), "scaled_eigenvalue": float, "name": str}` per neutral direction."""
    @property
    def stable(self) -> bool: ...
    @property
    def equilibrium(self) -> bool: ...
    @property
    def reasons(self) -> List[Dict[str, str]]:
        """`{"code": ..., "message": ...}` for each reason the grasp is not stable."""
    @property
    def warnings(self) -> List[Dict[str, str]]:
        """`{"code", "key", "message"}` for each plausibility warning (friction, unit slips)."""
    @property
    def why(self) -> Optional[Dict[str, Any]]:
        """The margin split by finger and by term (None when held rigidly)."""
    @property
    def forces(self) -> FloatArray:
        """(fingers, 3): each finger's contact force in its contact frame (N)."""
    @property
    def joint_torques(self) -> List[FloatArray]:
        """Per finger, the joint spring torques (n,)."""
    @property
    def fingers(self) -> List[Dict[str, Any]]:
        """Per finger: name, contact, force, joint_torques, stability_condition, wrench, stiffness, ..."""
    def to_dict(self) -> Dict[str, Any]:
        """The content of the JSON of `graspstab eval`."""
    def to_json(self, pretty: bool = ...) -> str: ...

@final
class SpatialGrasp:
    """A spatial grasp (grasp file format 2) in memory, SI units, poses in the base frame."""

    def evaluate(self, length: Optional[float] = ..., terms: Terms = ...) -> SpatialAnalysis: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def finger_names(self) -> List[str]: ...
    @property
    def file_warnings(self) -> List[str]:
        """The file's own warnings, as `file:line:column: key: reason`."""

@final
class BatchResult:
    """Stacked results of `evaluate_batch` / `sweep` (N rows, F fingers, J joints)."""

    @property
    def stiffness(self) -> FloatArray:
        """(N, 3, 3)."""
    @property
    def wrench(self) -> FloatArray:
        """(N, 3)."""
    @property
    def eigenvalues(self) -> FloatArray:
        """(N, 3), ascending."""
    @property
    def eigenvectors(self) -> FloatArray:
        """(N, 3, 3), eigenvectors as columns."""
    @property
    def stable(self) -> BoolArray: ...
    @property
    def equilibrium(self) -> BoolArray:
        """(N,): G = 0 within the tolerance."""
    @property
    def reason_flags(self) -> npt.NDArray[np.uint8]:
        """(N,): bit i set when the row's verdict gives reason `REASONS[i]`."""
    def reason(self, code: str) -> BoolArray:
        """(N,): the rows whose verdict gives reason `code` (one of `REASONS`)."""
    def reason_counts(self) -> Dict[str, int]:
        """How many rows give each reason of `REASONS`."""
    @property
    def ok(self) -> BoolArray: ...
    @property
    def joint_torques(self) -> FloatArray:
        """(N, F, J)."""
    @property
    def condition_min_eigenvalue(self) -> FloatArray: ...
    @property
    def forces(self) -> FloatArray:
        """(N, F, 2): each finger's contact force in its contact frame (N)."""
    @property
    def errors(self) -> List[Tuple[int, str, str]]:
        """(row, key, reason) of every row that could not be evaluated."""
    @property
    def key(self) -> Optional[str]: ...
    @property
    def parameter(self) -> Optional[FloatArray]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...

@final
class ConstantForceAnalysis:
    """Constant-force rotational stability (Svinin et al.); eigenvectors as columns."""

    @property
    def dim(self) -> int: ...
    @property
    def stiffness(self) -> FloatArray:
        """K: (1, 1) planar (eq 6), (3, 3) spatial (eq 5), N·m/rad."""
    @property
    def eigenvalues(self) -> FloatArray: ...
    @property
    def eigenvectors(self) -> FloatArray: ...
    @property
    def forces(self) -> FloatArray: ...
    @property
    def f_gravity(self) -> FloatArray: ...
    @property
    def f_internal(self) -> FloatArray: ...
    @property
    def alpha(self) -> FloatArray: ...
    @property
    def pairs(self) -> List[Tuple[int, int]]: ...
    @property
    def k_gravity(self) -> FloatArray: ...
    @property
    def k_internal(self) -> FloatArray: ...
    @property
    def lambda1(self) -> float: ...
    @property
    def gamma(self) -> Optional[float]: ...
    @property
    def stable(self) -> bool: ...
    @property
    def equilibrium(self) -> bool: ...
    @property
    def verdict(self) -> Dict[str, Any]: ...
    def to_dict(self) -> Dict[str, Any]:
        """The JSON of `graspstab forces`."""

@final
class ForceOptimum:
    """The optimal contact forces of `Grasp.optimize` and what they give."""

    @property
    def forces(self) -> FloatArray: ...
    @property
    def margin(self) -> float: ...
    @property
    def solver_margin(self) -> Optional[float]: ...
    @property
    def length(self) -> float: ...
    @property
    def total_normal_force(self) -> float: ...
    @property
    def file_margin(self) -> Optional[float]: ...
    @property
    def least_squeeze(self) -> bool: ...
    @property
    def active(self) -> List[Dict[str, Any]]: ...
    @property
    def mu(self) -> float:
        """The friction coefficient assumed at rolling contacts without `friction`."""
    @property
    def binding(self) -> List[Dict[str, Any]]:
        """Per finger on a force bound: `{"finger", "bound"}`."""
    @property
    def bounds_decide(self) -> Optional[str]:
        """A sentence when every finger sits on a force bound, else None."""
    @property
    def solver(self) -> Dict[str, Any]: ...
    @property
    def grasp(self) -> Grasp: ...
    @property
    def analysis(self) -> Analysis: ...

@final
class Shape:
    """An object outline in the object frame (metres), counter-clockwise around its interior."""
    @staticmethod
    def circle(radius: float) -> Shape:
        """A circle of `radius` centred on the origin."""
    @staticmethod
    def ellipse(a: float, b: float) -> Shape:
        """An ellipse with semi-axes `a` (x) and `b` (y), centred on the origin."""
    @staticmethod
    def stadium(length: float, radius: float) -> Shape:
        """Semicircles of `radius` at (+-length/2, 0) joined by flat faces."""
    @staticmethod
    def rectangle(w: float, h: float, corner_radius: float = ...) -> Shape:
        """A `w` x `h` rectangle centred on the origin with rounded corners."""
    @staticmethod
    def polygon(points: ArrayLike, corner_radius: float = ...) -> Shape:
        """A simple counter-clockwise polygon with filleted vertices."""
    @staticmethod
    def spline(points: ArrayLike) -> Shape:
        """The closed periodic C2 cubic spline through `points`."""
    def at_s(self, s: float) -> Dict[str, Any]:
        """The outline point at parameter `s` in [0, 1)."""
    def at_angle(self, phi: float) -> Dict[str, Any]:
        """Where the ray from the origin at angle `phi` crosses the outline."""
    @property
    def perimeter(self) -> float:
        """The perimeter (m)."""
    @property
    def size(self) -> float:
        """The largest distance from the origin to the outline (m)."""
    def signed_distance(self, x: float, y: float) -> float:
        """The signed distance from (x, y) to the outline (m), < 0 inside."""
    def polyline(self, n: int = ...) -> FloatArray:
        """About `n` points along the outline as an (N, 2) array."""

@final
class Grasp:
    """A planar grasp (a grasp file in memory), SI units, poses in the base frame."""

    def __new__(
        cls,
        fingers: Sequence[Union[Finger, Mapping[str, Any]]],
        *,
        gravity: Sequence[float],
        object: Union[Object, Mapping[str, Any]],
        grip: Optional[float] = ...,
        name: Optional[str] = ...,
    ) -> Grasp: ...
    def to_toml(self) -> str: ...
    def get(self, key: str) -> FloatArray: ...
    def set(self, key: str, value: float) -> int: ...
    def keys(self) -> List[str]: ...
    def evaluate(
        self, sensitivity: bool = ..., terms: Terms = ..., length: Optional[float] = ...
    ) -> Analysis: ...
    def optimize(
        self,
        *,
        f_min: float = ...,
        f_max: float = ...,
        min_grip: Optional[float] = ...,
        length: Optional[float] = ...,
        mu: float = ...,
    ) -> ForceOptimum:
        """The contact forces that make the grasp most stable (or the least squeeze)."""
    def draw(
        self,
        *,
        stiffness: bool = ...,
        width: int = ...,
        height: int = ...,
        labels: bool = ...,
        title: Optional[str] = ...,
        force_scale: Optional[float] = ...,
        font_size: int = ...,
        zoom: Literal["auto", "on", "off"] = ...,
    ) -> str:
        """The grasp as SVG text (metres, base frame)."""
    def place(
        self,
        finger: int,
        *,
        angle: Optional[float] = ...,
        angle_deg: Optional[float] = ...,
        s: Optional[float] = ...,
        tip_angle: Optional[float] = ...,
    ) -> Grasp:
        """A copy with finger `finger` (1-based) placed on the object's outline."""
    @property
    def placements(self) -> List[Optional[Dict[str, Any]]]:
        """Per finger its placement record, or None when not placed."""
    def to_mjcf(
        self,
        *,
        damping: Optional[float] = ...,
        contact_stiffness: Optional[float] = ...,
        timestep: Optional[float] = ...,
        mu: Optional[float] = ...,
    ) -> str:
        """The grasp as a MuJoCo model (MJCF XML) starting in its equilibrium."""
    def _repr_svg_(self) -> Optional[str]: ...
    def copy(self) -> Grasp: ...
    def __copy__(self) -> Grasp: ...
    def __deepcopy__(self, _memo: Optional[Dict[int, Any]] = ...) -> Grasp: ...
    @property
    def name(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def forces_mode(self) -> Literal["explicit", "balance"]: ...
    @property
    def finger_names(self) -> List[str]: ...
    @property
    def n_joints(self) -> List[int]: ...
    @property
    def gravity(self) -> FloatArray: ...
    @gravity.setter
    def gravity(self, value: ArrayLike) -> None: ...
    @property
    def object_mass(self) -> float: ...
    @object_mass.setter
    def object_mass(self, value: float) -> None: ...
    @property
    def grip(self) -> Optional[float]: ...
    @grip.setter
    def grip(self, value: float) -> None: ...
    @property
    def joint_positions(self) -> FloatArray: ...
    @joint_positions.setter
    def joint_positions(self, value: ArrayLike) -> None: ...
    @property
    def link_masses(self) -> FloatArray: ...
    @link_masses.setter
    def link_masses(self, value: ArrayLike) -> None: ...
    @property
    def forces(self) -> FloatArray: ...
    @forces.setter
    def forces(self, value: ArrayLike) -> None: ...
    @property
    def object_curvatures(self) -> FloatArray: ...
    @object_curvatures.setter
    def object_curvatures(self, value: ArrayLike) -> None: ...
    @property
    def finger_curvatures(self) -> FloatArray: ...
    @finger_curvatures.setter
    def finger_curvatures(self, value: ArrayLike) -> None: ...

@final
class PlannedGrasp:
    """One of the best grasps of a plan (`PlanResult.top[i]`), after refinement."""

    @property
    def rank(self) -> int:
        """1 for the best."""
    @property
    def sample(self) -> int:
        """The candidate it was refined from (a row of `PlanResult.values`)."""
    @property
    def values(self) -> Dict[str, float]:
        """Every parameter's value by key (fixed ones included; rad, N)."""
    @property
    def metrics(self) -> Dict[str, float]:
        """`margin` (N/m), `finger_margin`, `epsilon` (N), `sigma_min` (N)."""
    @property
    def sampled(self) -> Dict[str, float]:
        """The metrics of the sampled candidate, before refinement."""
    @property
    def gain(self) -> float:
        """Refined minus sampled value of the ranking metric."""
    @property
    def evaluations(self) -> int:
        """The candidate evaluations of the refinement."""
    @property
    def converged(self) -> bool:
        """Whether the refinement converged within its budget (False without refinement)."""
    @property
    def at_bounds(self) -> List[Dict[str, Any]]:
        """The searched parameters at a bound of their range: `{"key", "bound", "value"}`."""
    @property
    def fragile(self) -> List[Dict[str, Any]]:
        """The contacts with kappa_o L > 10: `{"finger", "object_curvature", "curvature_length"}`."""
    @property
    def grasp(self) -> Grasp:
        """The explicit grasp (`rank-K.toml` of `graspstab plan --out`); its `evaluate()`
        reproduces `metrics["margin"]`."""
    @property
    def analysis(self) -> Analysis: ...
    @property
    def placements(self) -> List[Optional[Dict[str, Any]]]: ...

@final
class PlanSamples:
    """Candidates start..stop of a plan, evaluated (`Planner.sample`); pickles."""

    @property
    def start(self) -> int: ...
    @property
    def stop(self) -> int: ...
    @property
    def values(self) -> FloatArray:
        """(n, d) searched parameters' values (rad, N)."""
    @property
    def rejection(self) -> npt.NDArray[np.uint8]:
        """(n,): 0 stable, i + 1 for `REJECTIONS[i]`."""
    @property
    def margin(self) -> FloatArray:
        """(n,) N/m, NaN where rejected."""
    @property
    def finger_margin(self) -> FloatArray:
        """(n,), NaN where rejected."""
    @property
    def epsilon(self) -> FloatArray:
        """(n,) N, NaN where rejected."""
    @property
    def sigma_min(self) -> FloatArray:
        """(n,) N, NaN where rejected."""
    def __len__(self) -> int: ...

@final
class PlanResult:
    """The landscape of a plan (N candidates, d searched parameters) and its best grasps.

    `values` (N, d); `rejection` (N,) uint8 (0 stable, i + 1 for `REJECTIONS[i]`);
    `margin`, `finger_margin`, `epsilon`, `sigma_min` (N,), NaN exactly where
    `rejection != 0`. `to_dict()` is the JSON of `graspstab plan`."""

    @property
    def values(self) -> FloatArray: ...
    @property
    def rejection(self) -> npt.NDArray[np.uint8]: ...
    @property
    def margin(self) -> FloatArray: ...
    @property
    def finger_margin(self) -> FloatArray: ...
    @property
    def epsilon(self) -> FloatArray: ...
    @property
    def sigma_min(self) -> FloatArray: ...
    @property
    def candidates(self) -> int: ...
    @property
    def accepted(self) -> int: ...
    @property
    def sampling(self) -> Dict[str, Any]:
        """`{"kind": "single" | "grid" | "kronecker", "per_axis": ..., "seed": ...}`."""
    @property
    def length(self) -> float: ...
    @property
    def rank(self) -> str: ...
    @property
    def mu(self) -> float: ...
    @property
    def keys(self) -> List[str]:
        """The key of each column of `values`."""
    @property
    def parameters(self) -> List[Dict[str, Any]]:
        """`{"key", "low", "high"}` of each searched parameter."""
    @property
    def stable(self) -> BoolArray: ...
    def rejected(self, code: str) -> BoolArray:
        """(N,): the candidates rejected for `code` (one of `REJECTIONS`)."""
    @property
    def counts(self) -> Dict[str, int]:
        """The candidates rejected for each of `REJECTIONS`."""
    @property
    def top(self) -> List[PlannedGrasp]: ...
    def to_dict(self) -> Dict[str, Any]:
        """The content of the JSON of `graspstab plan`."""
    def to_json(self, pretty: bool = ...) -> str: ...
    def __len__(self) -> int: ...

@final
class Planner:
    """`plan` in steps: `sample(start, stop)` parts (on other processes or machines),
    `finish(parts)` equal to `run()`; pickles."""

    def __new__(
        cls,
        grasp: Union[Grasp, str, PathLike[str]],
        ranges: Optional[Mapping[str, Union[float, Sequence[float]]]] = ...,
        *,
        samples: int = ...,
        top: int = ...,
        seed: int = ...,
        length: Optional[float] = ...,
        mu: float = ...,
        rank: Literal["margin", "finger_margin", "epsilon", "sigma_min"] = ...,
        refine: int = ...,
        distinct: float = ...,
        sampling: Literal["auto", "grid", "kronecker"] = ...,
    ) -> Planner: ...
    @property
    def candidates(self) -> int: ...
    @property
    def keys(self) -> List[str]: ...
    @property
    def parameters(self) -> List[Dict[str, Any]]: ...
    @property
    def sampling(self) -> Dict[str, Any]: ...
    @property
    def length(self) -> float: ...
    def sample(self, start: int = ..., stop: Optional[int] = ...) -> PlanSamples:
        """Evaluates candidates start..stop (clamped to 0..candidates)."""
    def finish(self, parts: Sequence[PlanSamples]) -> PlanResult:
        """Ranks and refines parts covering every candidate once: equal to `run()`."""
    def run(self) -> PlanResult: ...

def plan(
    grasp: Union[Grasp, str, PathLike[str]],
    ranges: Optional[Mapping[str, Union[float, Sequence[float]]]] = ...,
    *,
    samples: int = ...,
    top: int = ...,
    seed: int = ...,
    length: Optional[float] = ...,
    mu: float = ...,
    rank: Literal["margin", "finger_margin", "epsilon", "sigma_min"] = ...,
    refine: int = ...,
    distinct: float = ...,
    sampling: Literal["auto", "grid", "kronecker"] = ...,
) -> PlanResult:
    """Where to put the fingers: samples the ranges of a plan file or a `Grasp` with placed
    fingers, keeps the stable grasps, ranks and refines the best (`graspstab plan`)."""

def load(path: Union[str, PathLike[str]]) -> Union[Grasp, SpatialGrasp]:
    """A `Grasp` for a format 1 file, a `SpatialGrasp` for a format 2 one."""
def loads(text: str, origin: str = ...) -> Union[Grasp, SpatialGrasp]:
    """A `Grasp` for format 1 text, a `SpatialGrasp` for format 2."""
def from_dict(table: Mapping[str, Any]) -> Grasp: ...
def evaluate_batch(
    grasp: Grasp,
    *,
    joint_positions: Optional[ArrayLike] = ...,
    object_mass: Optional[ArrayLike] = ...,
    link_masses: Optional[ArrayLike] = ...,
    grip: Optional[ArrayLike] = ...,
    forces: Optional[ArrayLike] = ...,
    terms: Terms = ...,
    on_error: OnError = ...,
    out: Optional[BatchResult] = ...,
) -> BatchResult: ...
def sweep(
    grasp: Grasp,
    key: str,
    values: ArrayLike,
    *,
    terms: Terms = ...,
    on_error: OnError = ...,
) -> BatchResult: ...
def boundaries(
    grasp: Grasp,
    key: str,
    lower: float,
    upper: float,
    *,
    samples: int = ...,
    tolerance: float = ...,
    terms: Terms = ...,
) -> Dict[str, Any]:
    """Where the verdict changes (stable / unstable / invalid) as `key` goes from `lower`
    to `upper`: sampled at `samples` values, each change narrowed by bisection to
    `tolerance` times the width. The dict of `graspstab boundary`'s JSON."""

def constant_force(
    points: ArrayLike,
    forces: Optional[ArrayLike] = ...,
    *,
    alpha: Optional[ArrayLike] = ...,
    pairs: Optional[Sequence[Tuple[int, int]]] = ...,
    mass: float = ...,
    gravity: Optional[ArrayLike] = ...,
    name: Optional[str] = ...,
) -> ConstantForceAnalysis: ...
def constant_force_loads(text: str, origin: str = ...) -> ConstantForceAnalysis: ...
def constant_force_load(path: Union[str, PathLike[str]]) -> ConstantForceAnalysis: ...
def sweep_plot(
    grasp: Grasp,
    key: str,
    values: Union[Sequence[float], FloatArray],
    *,
    unit: Optional[str] = ...,
    title: Optional[str] = ...,
    terms: Terms = ...,
    font_size: int = ...,
) -> str: ...

@dataclass
class StiffnessMeasurement:
    """The static stiffness of the exported MuJoCo model, measured on the object."""

    stiffness: FloatArray
    by_contact_stiffness: FloatArray
    contact_stiffness: FloatArray
    following: FloatArray
    mass_matrix: FloatArray
    effective_mass: FloatArray
    penetration: float
    simulated_seconds: float

@dataclass
class Simulation:
    """A pushed grasp, simulated in MuJoCo."""

    time: FloatArray
    displacement: FloatArray
    length: float
    deviation: FloatArray
    peak: float
    returned: bool
    stiffness: Optional[StiffnessMeasurement]

def measure_stiffness(
    grasp: Grasp,
    *,
    contact_stiffness: Sequence[float] = ...,
    stabiliser: Optional[Sequence[Tuple[float, Sequence[float]]]] = ...,
    load: Optional[float] = ...,
    damping: float = ...,
    settle_tolerance: float = ...,
    timestep_factor: float = ...,
    max_seconds: float = ...,
) -> StiffnessMeasurement:
    """Static stiffness of the exported model: +-loads on the object, settled, central
    differences, extrapolated to rigid contacts (needs `mujoco`)."""

def simulate(
    grasp: Grasp,
    push: Sequence[float] = ...,
    *,
    push_seconds: float = ...,
    seconds: float = ...,
    damping: Optional[float] = ...,
    contact_stiffness: Optional[float] = ...,
    stop_deviation: Optional[float] = ...,
    measure: bool = ...,
) -> Simulation:
    """Pushes the object of the exported model and simulates it (needs `mujoco`)."""
