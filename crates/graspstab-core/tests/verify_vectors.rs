//! The exact-energy verifier against the independent reference vectors
//! (`shared/vectors/yamada`): G, H, every finger's G_k, H_k, τ_s and q_c to
//! 1e-7 · max|entry|, the finger conditions, and the energy at the initial point.

mod support {
    pub mod vectors;
}

use graspstab_core::verify::{exact_derivatives, ExactDerivatives, VerifyOptions};
use serde_json::Value;
use support::vectors::{case_names, load_case, matrix, numbers};

const TOL: f64 = 1e-7;

/// max|a − b| / max|b|.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn mat3(m: &nalgebra::Matrix3<f64>) -> Vec<f64> {
    (0..3)
        .flat_map(|r| (0..3).map(move |c| m[(r, c)]))
        .collect()
}

/// Worst relative errors of one case: (H, G, H_k, G_k, τ, q_c, condition eigenvalues).
fn compare(name: &str, exact: &ExactDerivatives, json: &Value) -> [f64; 7] {
    let out = &json["output"];
    let h = relative(
        &mat3(&exact.stiffness),
        &flat(&matrix(&out["stiffness"], "stiffness")),
    );
    // G is ~0 at equilibrium: compare it on the scale of the finger wrenches.
    let g_ref = numbers(&out["wrench"], "wrench");
    let g_scale = out["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| numbers(&f["wrench"], "wrench"))
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let g = exact
        .wrench
        .iter()
        .zip(&g_ref)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
        / g_scale;
    let mut worst = [h, g, 0.0, 0.0, 0.0, 0.0, 0.0];
    let fingers = out["fingers"].as_array().unwrap();
    assert_eq!(fingers.len(), exact.fingers.len(), "{name}");
    for (ours, reference) in exact.fingers.iter().zip(fingers) {
        let hk = relative(
            &mat3(&ours.stiffness),
            &flat(&matrix(&reference["stiffness"], "H_k")),
        );
        let gk = relative(
            ours.wrench.as_slice(),
            &numbers(&reference["wrench"], "G_k"),
        );
        let tau = relative(
            ours.joint_torques.as_slice(),
            &numbers(&reference["joint_torques"], "joint_torques"),
        );
        let qc = relative(
            ours.spring_preload.as_slice(),
            &numbers(&reference["spring_preload"], "spring_preload"),
        );
        let cond_ref = numbers(
            &reference["reduced_hessian_orthonormal_eigenvalues"],
            "reduced_hessian_orthonormal_eigenvalues",
        );
        assert_eq!(
            ours.finger_condition_eigenvalues.len(),
            cond_ref.len(),
            "{name}: finger condition size"
        );
        let cond = if cond_ref.is_empty() {
            0.0
        } else {
            relative(&ours.finger_condition_eigenvalues, &cond_ref)
        };
        let energy_ref = reference["reduced_energy_at_0"].as_f64().unwrap();
        let energy = (ours.energy - energy_ref).abs() / energy_ref.abs().max(1e-300);
        assert!(
            energy < 1e-10,
            "{name}: U_k(0) = {} vs {energy_ref}",
            ours.energy
        );
        for (i, v) in [hk, gk, tau, qc, cond].into_iter().enumerate() {
            worst[i + 2] = worst[i + 2].max(v);
        }
    }
    worst
}

#[test]
fn verifier_reproduces_every_reference_case() {
    let names = case_names();
    assert!(
        names.len() >= 40,
        "expected the Yamada vectors, found {}",
        names.len()
    );
    let labels = ["H", "G", "H_k", "G_k", "tau_s", "q_c", "condition"];
    let mut overall = [0.0_f64; 7];
    for name in &names {
        let (grasp, json) = load_case(name);
        let exact = exact_derivatives(&grasp, &VerifyOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let worst = compare(name, &exact, &json);
        eprintln!(
            "{name:32} H {:.1e} G {:.1e} H_k {:.1e} G_k {:.1e} tau {:.1e} q_c {:.1e} cond {:.1e} | est {:.1e} closure {:.1e} stat {:.1e}",
            worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6],
            exact.error_estimate.stiffness / exact.stiffness.amax(),
            exact.max_closure_residual, exact.max_stationarity_residual
        );
        for (i, label) in labels.iter().enumerate() {
            assert!(
                worst[i] <= TOL,
                "{name}: {label} differs from the reference by {:.3e} (relative to max|entry|)",
                worst[i]
            );
            overall[i] = overall[i].max(worst[i]);
        }
        assert!(exact.max_closure_residual <= 1e-14, "{name}: closure");
    }
    eprintln!(
        "max over all cases: {:?}",
        labels.iter().zip(overall).collect::<Vec<_>>()
    );
}
