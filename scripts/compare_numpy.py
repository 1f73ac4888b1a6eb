#!/usr/bin/env python3
"""graspstab against a straightforward NumPy implementation of the same closed forms.

This is the code a user would otherwise write: the three-joint closed forms of
Yamada et al. 2015 (eqs 14-41 with Appendices A, B and D; rolling contacts) for the
paper's Example 1, one grasp at a time, with 3×3 homogeneous matrices, ``np.linalg.inv``
and ``np.linalg.eigh``. The script

1. evaluates Example 1 for a list of object masses in NumPy,
2. checks the NumPy numbers against the independent reference of
   ``tests/vectors/yamada/yamada_ex1_mo0.50.json`` (hard-coded below) and against
   graspstab's output for every mass (``cargo run --release --example time_evaluate``),
3. times both in the same run and prints the ratio.

Usage (from the repository root; needs numpy):

    python3 scripts/compare_numpy.py [--masses 0,0.1,0.25,0.5,1] [--repeats 2000]

Exit status 1 if any number disagrees by more than 1e-9 of the largest entry (the
tolerance of the reference vectors' README).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

G = 9.8  # Table 2
LINK = 0.03  # link length l_kl (m)
LINK_MASS = 0.04  # m_kl (kg)
KAPPA_O = 100.0  # object curvature (1/m)
RADIUS = 0.005  # fingertip radius, kappa_f = 200 1/m
GRIP = 10.0  # N
OMEGA = np.array([[0.0, -1.0], [1.0, 0.0]])
TOLERANCE = 1e-9

# Example 1 at m_o = 0.5 kg: stiffness H, its eigenvalues and finger 1's joint torques, from
# tests/vectors/yamada/yamada_ex1_mo0.50.json (computed independently of the closed forms,
# at 50 digits).
REFERENCE_MASS = 0.5
REFERENCE_STIFFNESS = np.array(
    [
        [365.5224714032764, 1.1947621438716054e-13, -17.265379234024703],
        [1.1947621438716054e-13, 2329.0787052020833, 1.2775041674610226e-14],
        [-17.265379234024703, 1.2775041674610226e-14, 0.6612391273468995],
    ]
)
REFERENCE_EIGENVALUES = np.array([-0.15394420788810675, 366.33765473851145, 2329.0787052020833])
REFERENCE_TORQUES_FINGER_1 = np.array(
    [-0.7286452202054361, -0.44375189806537607, -0.14375189806537608]
)


# --- planar frames (eq 1) -------------------------------------------------------------


def pose(x: float, y: float, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def b_matrix(a: np.ndarray) -> np.ndarray:
    """B of eq (1): [[R, -Omega p], [0, 1]]."""
    b = np.eye(3)
    b[:2, :2] = a[:2, :2]
    b[:2, 2] = -OMEGA @ a[:2, 2]
    return b


def cross(a: np.ndarray, b: np.ndarray) -> float:
    return a[0] * b[1] - a[1] * b[0]


def add_pattern(s: np.ndarray, l: int, c: float, omega: np.ndarray) -> None:
    """s += c E_l, the sparsity pattern of (A4), (B6)."""
    for m in range(l):
        s[m, l] += c * omega[m]
        s[l, m] += c * omega[m]
    s[l, l] += c * omega[l]


# --- Example 1 (Table 2) --------------------------------------------------------------


def example1(object_mass: float) -> dict:
    q4 = math.pi / 4
    fy = object_mass * G / 2
    base_x = 0.02 + RADIUS

    def finger(x, q, theta, fy):
        return {
            "base": pose(x, 0.0, 0.0),
            "offsets": [pose(0, 0, 0), pose(LINK, 0, 0), pose(LINK, 0, 0)],
            "q": np.array(q),
            "revolute": np.array([1.0, 1.0, 1.0]),  # omega_kl; v_kl = 1 - omega_kl
            "mass": np.full(3, LINK_MASS),
            "com": [np.array([LINK / 2, 0.0])] * 3,
            "stiffness": np.eye(3),
            "tip": pose(LINK, 0, 0) @ pose(0, 0, theta) @ pose(RADIUS, 0, 0),
            "kappa_o": KAPPA_O,
            "kappa_f": 1.0 / RADIUS,
            "force": np.array([-GRIP, fy]),
        }

    fingers = [
        finger(base_x, [q4, q4, q4], q4, fy),
        finger(-base_x, [3 * q4, -q4, -q4], -q4, -fy),
    ]
    tips = [forward_kinematics(f)[1][:2, 2] for f in fingers]
    centroid = (tips[0] + tips[1]) / 2
    return {
        "gravity": np.array([0.0, -G]),
        "mass": object_mass,
        "com": np.zeros(2),
        "pose": pose(centroid[0], centroid[1], 0.0),
        "fingers": fingers,
    }


# --- the closed forms -----------------------------------------------------------------


def forward_kinematics(f: dict):
    """Link frames Sigma_kl and the contact frame Sigma_Lfk in the base frame (eq 3)."""
    frames = []
    a = f["base"]
    for l in range(3):
        motion = pose(0, 0, f["q"][l]) if f["revolute"][l] else pose(f["q"][l], 0, 0)
        a = a @ f["offsets"][l] @ motion
        frames.append(a)
    return frames, a @ f["tip"]


def analyse_finger(f: dict, object_pose: np.ndarray, gravity: np.ndarray) -> dict:
    frames, contact = forward_kinematics(f)
    contact_inv = np.linalg.inv(contact)
    omega = f["revolute"]
    v = 1.0 - omega
    # Eq (14): column l is Lfk B_kl [v u1; omega].
    jac = np.column_stack(
        [b_matrix(contact_inv @ frames[l]) @ np.array([v[l], 0.0, omega[l]]) for l in range(3)]
    )
    jac_inv = np.linalg.inv(jac)
    # Gravity torque and stiffness of the links (A2, A4).
    coms = [frames[i][:2, :2] @ f["com"][i] + frames[i][:2, 2] for i in range(3)]
    tau_g = np.zeros(3)
    s_g = np.zeros((3, 3))
    for lp in range(3):
        r, origin = frames[lp][:2, :2], frames[lp][:2, 2]
        g_l = r.T @ gravity
        t = c = 0.0
        for i in range(lp, 3):
            p = r.T @ (coms[i] - origin)
            t += f["mass"][i] * (v[lp] * g_l[0] + omega[lp] * cross(p, g_l))
            c += f["mass"][i] * (v[lp] * g_l[1] - omega[lp] * p @ g_l)
        tau_g[lp] = -t
        add_pattern(s_g, lp, -c, omega)
    # The contact-force term S_Lfk (B6).
    force = f["force"]
    s_lf = np.zeros((3, 3))
    for l in range(3):
        a = contact_inv @ frames[l]
        c = v[l] * (a[:2, :2].T @ force)[1] + omega[l] * (a[:2, 2] @ force)
        add_pattern(s_lf, l, -c, omega)
    wrench = np.array([force[0], force[1], 0.0])
    torques = jac.T @ wrench - tau_g  # eq (41)
    # Eq (19) and the energy derivatives of eq (20).
    lf_s = jac_inv.T @ (f["stiffness"] + s_g + s_lf) @ jac_inv
    object_in_lf = contact_inv @ object_pose
    b_o = b_matrix(object_in_lf)
    p_o = object_in_lf[:2, 2]
    ko, kf = f["kappa_o"], f["kappa_f"]
    cm = np.array([[0.0, 0.0], [-1.0, -1.0], [ko, -kf]])
    u_ee = b_o.T @ lf_s @ b_o
    u_ee[2, 2] += p_o @ force
    u_ea = b_o.T @ lf_s @ cm
    u_ea[2, :] += force[0]
    u_aa = cm.T @ lf_s @ cm + force[0] * np.array([[ko, ko], [ko, -kf]])
    # Rolling (eqs 32-34, D2): alpha = z alpha_o.
    z = np.array([1.0, -1.0])
    u = u_ea @ z
    condition = z @ u_aa @ z
    q = -u / condition
    h = u_ee + np.outer(q, u)
    return {
        "wrench": b_o.T @ wrench,
        "stiffness": 0.5 * (h + h.T),
        "torques": torques,
        "condition": condition,
    }


def analyse(grasp: dict) -> dict:
    r = grasp["pose"][:2, :2]
    g_o = r.T @ grasp["gravity"]
    m = grasp["mass"]
    wrench = np.array([*(-m * g_o), -m * g_o @ (OMEGA @ grasp["com"])])  # eq (39)
    stiffness = np.zeros((3, 3))
    stiffness[2, 2] = m * g_o @ grasp["com"]
    torques, conditions = [], []
    for f in grasp["fingers"]:
        fa = analyse_finger(f, grasp["pose"], grasp["gravity"])
        wrench = wrench + fa["wrench"]
        stiffness = stiffness + fa["stiffness"]
        torques.append(fa["torques"])
        conditions.append(fa["condition"])
    eigenvalues, eigenvectors = np.linalg.eigh(stiffness)  # eq (40)
    return {
        "wrench": wrench,
        "stiffness": stiffness,
        "eigenvalues": eigenvalues,
        "eigenvectors": eigenvectors,
        "torques": np.concatenate(torques),
        "conditions": np.array(conditions),
    }


# --- comparison -----------------------------------------------------------------------


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def run_graspstab(masses: list[float], repeats: int, sensitivity: bool) -> dict:
    root = Path(__file__).resolve().parent.parent
    cmd = [
        "cargo", "run", "--quiet", "--release", "--example", "time_evaluate", "--",
        "--masses", ",".join(repr(m) for m in masses),
        "--repeats", str(repeats),
    ]
    if sensitivity:
        cmd.append("--sensitivity")
    out = subprocess.run(cmd, cwd=root, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def time_numpy(grasps: list[dict], repeats: int, rounds: int) -> tuple[float, float]:
    """Median (wall, on-CPU) seconds per analysis over `rounds` rounds of `repeats`."""
    wall, cpu = [], []
    for _ in range(rounds):
        start, start_cpu = time.perf_counter(), time.thread_time()
        for i in range(repeats):
            analyse(grasps[i % len(grasps)])
        wall.append((time.perf_counter() - start) / repeats)
        cpu.append((time.thread_time() - start_cpu) / repeats)
    return float(np.median(wall)), float(np.median(cpu))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--masses", default="0,0.1,0.25,0.5,1", help="object masses (kg)")
    parser.add_argument("--repeats", type=int, default=2000, help="NumPy analyses per round")
    parser.add_argument("--rounds", type=int, default=5, help="NumPy timing rounds")
    args = parser.parse_args()
    masses = [float(m) for m in args.masses.split(",")]

    grasps = [example1(m) for m in masses]
    ours = [analyse(g) for g in grasps]
    failures = 0

    ref = analyse(example1(REFERENCE_MASS))
    for name, got, want in [
        ("stiffness", ref["stiffness"], REFERENCE_STIFFNESS),
        ("eigenvalues", ref["eigenvalues"], REFERENCE_EIGENVALUES),
        ("joint torques of finger 1", ref["torques"][:3], REFERENCE_TORQUES_FINGER_1),
    ]:
        err = relative_error(got, want)
        failures += err > TOLERANCE
        print(f"NumPy vs reference vectors (m_o = {REFERENCE_MASS}): {name:27s} {err:.1e}")

    rust = run_graspstab(masses, repeats=max(20 * args.repeats, 20000), sensitivity=False)
    worst = {"stiffness": 0.0, "wrench": 0.0, "eigenvalues": 0.0, "torques": 0.0, "conditions": 0.0}
    for a, b in zip(ours, rust["analyses"]):
        h = np.array(b["stiffness"]).reshape(3, 3)
        worst["stiffness"] = max(worst["stiffness"], relative_error(a["stiffness"], h))
        # G is ~0 at equilibrium: compare it to the size of the forces instead.
        worst["wrench"] = max(worst["wrench"], float(np.max(np.abs(a["wrench"] - b["wrench"]))) / GRIP)
        worst["eigenvalues"] = max(worst["eigenvalues"], relative_error(a["eigenvalues"], b["eigenvalues"]))
        worst["torques"] = max(worst["torques"], relative_error(a["torques"], b["joint_torques"]))
        worst["conditions"] = max(
            worst["conditions"], relative_error(a["conditions"], b["finger_conditions"])
        )
    for name, err in worst.items():
        failures += err > TOLERANCE
        print(f"NumPy vs graspstab ({len(masses)} masses): {name:22s} {err:.1e}")

    numpy_wall, numpy_cpu = time_numpy(grasps, args.repeats, args.rounds)
    rust_wall, rust_cpu = rust["ns_per_evaluation"] * 1e-9, rust["cpu_ns_per_evaluation"] * 1e-9
    print()
    print("one analysis of Example 1       wall (median)   on-CPU (median)")
    print(f"NumPy {np.__version__:24s} {numpy_wall * 1e6:9.2f} µs   {numpy_cpu * 1e6:9.2f} µs")
    print(f"graspstab Evaluator::evaluate  {rust_wall * 1e6:9.3f} µs   {rust_cpu * 1e6:9.3f} µs")
    print(f"ratio NumPy / graspstab        {numpy_wall / rust_wall:9.0f} x    {numpy_cpu / rust_cpu:9.0f} x")
    if failures:
        print(f"{failures} comparison(s) above {TOLERANCE:g}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
