//! The exact-energy verifier against the independent reference vectors
//! (`shared/vectors/yamada` and `yamada-sliding`, every case, any joint count): G, H, the eigenvalues, every
//! finger's G_k, H_k, τ_s, q_c, Lfk J, τ_g and its stability condition (orthonormal
//! tangent form; for three joints also over the contact parameters) within the README's
//! tolerance 1e-9 · max|entry|, and the energy at the initial point.

mod support {
    pub mod locate;
    pub mod vectors;
}

use graspstab_core::verify::{
    exact_derivatives, max_abs, max_abs_diff, nan_max, ExactDerivatives, VerifyOptions,
};
use serde_json::Value;
use support::vectors::{case_names, load_case, matrix, numbers, rows, rows3};

const TOL: f64 = 1e-9;

/// max|a − b| / max|b| (NaN-sticky).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    max_abs_diff(a, b) / nan_max(max_abs(b), f64::MIN_POSITIVE)
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Worst relative errors of one case: H, G, λ(H), H_k, G_k, τ_s, q_c, J, τ_g, the
/// condition's tangent eigenvalues and (three joints) the condition over α.
fn compare(name: &str, exact: &ExactDerivatives, json: &Value) -> [f64; 11] {
    let out = &json["output"];
    let h = relative(
        &rows3(&exact.stiffness),
        &flat(&matrix(&out["stiffness"], "stiffness")),
    );
    // G is ~0 at equilibrium: compare it on the scale of the finger wrenches.
    let g_ref = numbers(&out["wrench"], "wrench");
    let g_scale = out["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| numbers(&f["wrench"], "wrench"));
    let g = max_abs_diff(exact.wrench.as_slice(), &g_ref) / max_abs(g_scale);
    let eig = relative(
        exact.eigenvalues.as_slice(),
        &numbers(&out["eigenvalues"], "eigenvalues"),
    );
    let mut worst = [h, g, eig, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let fingers = out["fingers"].as_array().unwrap();
    assert_eq!(fingers.len(), exact.fingers.len(), "{name}");
    for (ours, reference) in exact.fingers.iter().zip(fingers) {
        let hk = relative(
            &rows3(&ours.stiffness),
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
        let jac = relative(
            &rows(&ours.jacobian),
            &flat(&matrix(&reference["jacobian"], "jacobian")),
        );
        let tau_g = relative(
            ours.gravity_torque.as_slice(),
            &numbers(&reference["gravity_torque"], "gravity_torque"),
        );
        let alpha_form = match (
            &ours.finger_condition,
            reference["stability_condition_kind"].as_str(),
        ) {
            (Some(c), Some("alpha_parametrised")) => relative(
                &rows(c),
                &flat(&matrix(
                    &reference["stability_condition"],
                    "stability_condition",
                )),
            ),
            (None, Some("orthonormal_tangent_eigenbasis")) => 0.0,
            (ours, kind) => panic!("{name}: condition form {ours:?} vs reference {kind:?}"),
        };
        let energy_ref = reference["reduced_energy_at_0"].as_f64().unwrap();
        let energy = (ours.energy - energy_ref).abs() / energy_ref.abs().max(1e-300);
        assert!(
            energy < 1e-10,
            "{name}: U_k(0) = {} vs {energy_ref}",
            ours.energy
        );
        for (i, v) in [hk, gk, tau, qc, jac, tau_g, cond, alpha_form]
            .into_iter()
            .enumerate()
        {
            worst[i + 3] = nan_max(worst[i + 3], v);
        }
    }
    worst
}

#[test]
fn verifier_reproduces_every_reference_case() {
    let names = case_names();
    assert!(
        names.len() >= 50,
        "expected the 42 + 8 Yamada vectors, found {}",
        names.len()
    );
    let labels = [
        "H",
        "G",
        "eigenvalues",
        "H_k",
        "G_k",
        "tau_s",
        "q_c",
        "J",
        "tau_g",
        "condition",
        "condition_alpha",
    ];
    let mut overall = [0.0_f64; 11];
    for name in &names {
        let (grasp, json) = load_case(name);
        let exact = exact_derivatives(&grasp, &VerifyOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let worst = compare(name, &exact, &json);
        let summary: Vec<String> = labels
            .iter()
            .zip(worst)
            .map(|(l, w)| format!("{l} {w:.1e}"))
            .collect();
        eprintln!(
            "{name:26} {} | est {:.1e}",
            summary.join(" "),
            exact.error_estimate.stiffness / max_abs(&exact.stiffness),
        );
        for (i, label) in labels.iter().enumerate() {
            assert!(
                worst[i] <= TOL,
                "{name}: {label} differs from the reference by {:.3e} (relative to max|entry|)",
                worst[i]
            );
            overall[i] = nan_max(overall[i], worst[i]);
        }
        assert!(exact.max_closure_residual <= 1e-14, "{name}: closure");
    }
    eprintln!(
        "max over all cases: {:?}",
        labels.iter().zip(overall).collect::<Vec<_>>()
    );
}
