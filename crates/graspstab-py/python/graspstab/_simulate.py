"""Watching a grasp hold or fall in MuJoCo: the exported model (``Grasp.to_mjcf``) pushed
and simulated, and its static stiffness measured (docs/mujoco.md).

Needs the ``mujoco`` package (``pip install mujoco``), imported only when these functions
run. Object coordinates are the model's ``qpos`` of ``object_x``, ``object_y``,
``object_zeta``: the displacement (x_o, y_o, zeta_o) of the analysis, in the object frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

OBJECT_JOINTS = ("object_x", "object_y", "object_zeta")


def _mujoco() -> Any:
    try:
        import mujoco  # type: ignore[import-untyped]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "graspstab.simulate and graspstab.measure_stiffness need MuJoCo: pip install mujoco"
        ) from e
    return mujoco


def object_size(grasp: Any) -> float:
    """L (m): the largest distance from the object-frame origin to a contact point; the
    length that makes (x, y, L*zeta) and D H D, D = diag(1, 1, 1/L), unit-free."""
    a = grasp.evaluate()
    return float(max(np.linalg.norm(np.asarray(f.object_contact_frame)[:2]) for f in a.fingers))


Stabiliser = Sequence[Tuple[float, Sequence[float]]]


def spring_matrix(springs: Stabiliser) -> FloatArray:
    """Sum of k u u^T (u normalised) over the springs (k, u): their stiffness in
    (x_o, y_o, zeta_o)."""
    out = np.zeros((3, 3))
    for k, direction in springs:
        u = np.asarray(direction, dtype=float)
        u = u / np.linalg.norm(u)
        out += float(k) * np.outer(u, u)
    return out


def with_object_springs(xml: str, springs: Stabiliser) -> str:
    """The model `xml` with springs (k, u) on the object: each a fixed tendon of
    coefficients u / |u| over object_x, object_y, object_zeta and rest length 0, which
    adds k u u^T to the stiffness in (x_o, y_o, zeta_o)."""
    tendons = []
    for j, (k, direction) in enumerate(springs):
        u = np.asarray(direction, dtype=float)
        u = u / np.linalg.norm(u)
        joints = "".join(
            f'<joint joint="{n}" coef="{float(c)!r}"/>' for n, c in zip(OBJECT_JOINTS, u)
        )
        tendons.append(
            f'<fixed name="object/spring{j + 1}" stiffness="{float(k)!r}" '
            f'springlength="0">{joints}</fixed>'
        )
    if not tendons:
        return xml
    return xml.replace("</mujoco>", "  <tendon>" + "".join(tendons) + "</tendon>\n</mujoco>")


def _load(xml: str) -> Tuple[Any, Any, Any, List[int]]:
    mujoco = _mujoco()
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    dofs = [int(model.jnt_dofadr[model.joint(n).id]) for n in OBJECT_JOINTS]
    return mujoco, model, data, dofs


def _damping_tendons(lam: FloatArray, vec: FloatArray, scale: FloatArray, mass: float,
                     ratio: float) -> str:
    """Fixed tendons with damping along the scaled eigenvectors `vec` (columns) of the
    scaled stiffness: tendon length u . (x, y, L zeta), damping ratio * 2 sqrt(|lam| mass)."""
    out = ["  <tendon>"]
    for j in range(3):
        coef = vec[:, j] * scale
        c = float(ratio * 2.0 * np.sqrt(abs(float(lam[j])) * mass))
        joints = "".join(
            f'<joint joint="{n}" coef="{float(x)!r}"/>' for n, x in zip(OBJECT_JOINTS, coef)
        )
        out.append(f'    <fixed name="object/damper{j + 1}" damping="{c!r}">{joints}</fixed>')
    out.append("  </tendon>\n")
    return "\n".join(out)


@dataclass
class StiffnessMeasurement:
    """The static stiffness of the MuJoCo model, measured on the object.

    stiffness: 3x3, extrapolated to rigid contacts; by_contact_stiffness: the measured
    matrices, one per contact stiffness in `contact_stiffness`; following: (nv, 3), how the
    whole model's qpos follows a static object displacement (x, y, zeta); mass_matrix:
    (nv, nv) at the settled state; effective_mass: following^T M following, the object's
    effective 3x3 mass matrix with the fingers following; penetration: the largest contact
    penetration (m) at the softest contacts; simulated_seconds: model time spent settling.
    """

    stiffness: FloatArray
    by_contact_stiffness: FloatArray
    contact_stiffness: FloatArray
    following: FloatArray
    mass_matrix: FloatArray
    effective_mass: FloatArray
    penetration: float
    simulated_seconds: float


def _settle(
    mujoco: Any,
    model: Any,
    data: Any,
    dofs: List[int],
    load: FloatArray,
    max_seconds: float,
    rel_tol: float,
    ref: FloatArray,
    scale: FloatArray,
) -> float:
    """Steps with the generalised force `load` on the object until its velocity, over the
    time constant of a chunk, moves it less than `rel_tol` of its displacement from `ref`
    (scaled coordinates); returns the model time spent."""
    data.qfrc_applied[:] = 0.0
    data.qfrc_applied[dofs] = load
    chunk = max(1, int(round(0.01 / model.opt.timestep)))
    t0 = data.time
    while data.time - t0 < max_seconds:
        mujoco.mj_step(model, data, nstep=chunk)
        disp = float(np.linalg.norm((data.qpos[dofs] - ref) * scale))
        motion = float(np.linalg.norm(data.qvel[dofs] * scale)) * 0.1
        if motion <= rel_tol * max(disp, 1e-300) and data.time - t0 > 0.05:
            break
    return float(data.time - t0)


def measure_stiffness(
    grasp: Any,
    *,
    contact_stiffness: Sequence[float] = (1e7, 4e7),
    stabiliser: Optional[Stabiliser] = None,
    load: Optional[float] = None,
    damping: float = 1.0,
    settle_tolerance: float = 1e-5,
    timestep_factor: float = 0.2,
    max_seconds: float = 5.0,
) -> StiffnessMeasurement:
    """Measures the static stiffness of the exported model on the object: small loads
    +-load (N on x, y; N m as load*L on zeta) on each object joint, settled, central
    differences, at each of the contact stiffnesses K (`solref` = (-K, -B)); the matrices
    are extrapolated to rigid contacts assuming the contact compliance enters as 1/K.

    stabiliser: springs [(k, u), ...], k u u^T on the object (`with_object_springs`),
        that make an unstable grasp measurable; they are subtracted from the result.
    load: N, default 1e-4 of the sum of the contact-force magnitudes and the weight.
    damping: fraction of critical damping of the joint springs (does not change the
        statics; it sets how fast they settle). The object joints get the same fraction of
        the critical damping of the analysis's |H_ii| with the model's whole mass, for the
        same reason only.
    """
    mujoco = _mujoco()
    a = grasp.evaluate()
    length = object_size(grasp)
    scale = np.array([1.0, 1.0, length])
    if load is None:
        total = sum(float(np.linalg.norm(f.force)) for f in a.fingers)
        total += grasp.object_mass * float(np.linalg.norm(grasp.gravity))
        load = 1e-4 * total
    loads = np.array([load, load, load * length])
    measured = []
    following = None
    mass = None
    penetration = 0.0
    seconds = 0.0
    for k in contact_stiffness:
        xml = grasp.to_mjcf(damping=damping, contact_stiffness=float(k),
                            timestep=timestep_factor / np.sqrt(float(k)))
        if stabiliser is not None:
            xml = with_object_springs(xml, stabiliser)
        _, model, data, dofs = _load(xml)
        # Damping on the object, only so that it settles sooner (the statics do not depend
        # on it): a damping tendon along each eigenvector u of the analysis's H (with the
        # stabiliser), critical for its |eigenvalue| and the model's whole mass (L^2 times
        # it for the rotation).
        total_mass = float(np.sum(model.body_mass))
        h_known = np.asarray(a.stiffness, dtype=float)
        if stabiliser is not None:
            h_known = h_known + spring_matrix(stabiliser)
        scaled = h_known / np.outer(scale, scale)
        lam, vec = np.linalg.eigh(scaled)
        xml = xml.replace("</mujoco>", _damping_tendons(lam, vec, scale, total_mass, damping) + "</mujoco>")
        _, model, data, dofs = _load(xml)
        model.dof_damping[dofs] = 0.0  # the tendons above damp the object instead
        zero = np.zeros(3)
        seconds += _settle(mujoco, model, data, dofs, zero, max_seconds, 1e-3, zero, scale)
        base_q = data.qpos.copy()
        base_v = data.qvel.copy()
        if data.ncon:
            penetration = max(penetration, max(-data.contact[i].dist for i in range(data.ncon)))
        compliance = np.zeros((3, 3))
        full = np.zeros((model.nq, 3))
        for i in range(3):
            ends = []
            for sign in (1.0, -1.0):
                data.qpos[:] = base_q
                data.qvel[:] = base_v
                f = np.zeros(3)
                f[i] = sign * loads[i]
                seconds += _settle(mujoco, model, data, dofs, f, max_seconds, settle_tolerance,
                                   base_q[dofs], scale)
                ends.append(data.qpos.copy())
            compliance[:, i] = (ends[0][dofs] - ends[1][dofs]) / (2.0 * loads[i])
            full[:, i] = (ends[0] - ends[1]) / (2.0 * loads[i])
        h = np.linalg.inv(compliance)
        if stabiliser is not None:
            h = h - spring_matrix(stabiliser)
        measured.append(h)
        if following is None:
            # qpos displacement per unit object displacement: full = following @ compliance
            following = full @ np.linalg.inv(compliance)
            data.qpos[:] = base_q
            mujoco.mj_forward(model, data)
            mass = np.zeros((model.nv, model.nv))
            try:  # mujoco >= 4: (model, data, dst); before: (model, dst, qM)
                mujoco.mj_fullM(model, data, mass)
            except TypeError:
                mujoco.mj_fullM(model, mass, data.qM)
    ks = np.asarray(contact_stiffness, dtype=float)
    hs = np.asarray(measured)
    if len(ks) >= 2:
        k1, k2 = ks[0], ks[-1]
        rigid = (k2 * hs[-1] - k1 * hs[0]) / (k2 - k1)
    else:
        rigid = hs[0]
    assert following is not None and mass is not None
    return StiffnessMeasurement(
        stiffness=rigid,
        by_contact_stiffness=hs,
        contact_stiffness=ks,
        following=following,
        mass_matrix=mass,
        effective_mass=following.T @ mass @ following,
        penetration=float(penetration),
        simulated_seconds=seconds,
    )


@dataclass
class Simulation:
    """A pushed grasp, simulated.

    time: (n,) s; displacement: (n, 3) the object's (x_o, y_o, zeta_o) from where it
    rested; length: L (m); deviation: (n,) |(x, y, L zeta)| (m); peak: its largest value;
    returned: whether the deviation over the last second (the last third when shorter) stayed
    below half its peak; stiffness: the measured static stiffness when asked for.
    """

    time: FloatArray
    displacement: FloatArray
    length: float
    deviation: FloatArray
    peak: float
    returned: bool
    stiffness: Optional[StiffnessMeasurement]


def simulate(
    grasp: Any,
    push: Sequence[float] = (0.0, 0.0, 0.0),
    *,
    push_seconds: float = 0.01,
    seconds: float = 2.0,
    damping: Optional[float] = None,
    contact_stiffness: Optional[float] = None,
    stop_deviation: Optional[float] = None,
    measure: bool = False,
) -> Simulation:
    """Pushes the object of the exported model and simulates it: a generalised force `push`
    (N, N, N m on x_o, y_o, zeta_o, object frame) for `push_seconds`, then `seconds` free.

    A stable grasp settles back (returned = True); an unstable one leaves. stop_deviation
    (m, scaled coordinates) ends the run early once the object is that far away (default
    L/4). measure: also measure the static stiffness (`measure_stiffness`).
    """
    mujoco = _mujoco()
    length = object_size(grasp)
    scale = np.array([1.0, 1.0, length])
    xml = grasp.to_mjcf(damping=damping, contact_stiffness=contact_stiffness)
    _, model, data, dofs = _load(xml)
    stop = 0.25 * length if stop_deviation is None else stop_deviation
    chunk = max(1, int(round(0.001 / model.opt.timestep)))
    times = [0.0]
    disps = [np.zeros(3)]
    data.qfrc_applied[dofs] = np.asarray(push, dtype=float)
    while data.time < push_seconds + seconds:
        if data.time >= push_seconds:
            data.qfrc_applied[:] = 0.0
        mujoco.mj_step(model, data, nstep=chunk)
        times.append(float(data.time))
        disps.append(data.qpos[dofs].copy())
        if np.linalg.norm(disps[-1] * scale) > stop:
            break
    t = np.asarray(times)
    x = np.asarray(disps)
    dev = np.linalg.norm(x * scale, axis=1)
    peak = float(dev.max())
    window = min(1.0, (t[-1] - push_seconds) / 3.0)
    last = dev[t >= t[-1] - window]
    returned = bool(t[-1] >= push_seconds + seconds - 1e-9 and last.max() < 0.5 * peak)
    return Simulation(
        time=t,
        displacement=x,
        length=length,
        deviation=dev,
        peak=peak,
        returned=returned,
        stiffness=measure_stiffness(grasp) if measure else None,
    )
