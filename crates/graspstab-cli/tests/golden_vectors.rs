//! `graspstab eval --sensitivity` on every reference grasp of `shared/vectors/yamada/` and
//! `shared/vectors/yamada-sliding/` (their `.toml` files, read in place), compared number by number with the reference
//! JSON within the tolerance of `shared/vectors/README.md`: 1e-9 of the largest entry of
//! each matrix or vector.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_close, example, json_of, max_abs, numbers, vectors_dir};
use graspstab_core::verify::Worst;
use serde_json::Value;

/// The folders of Yamada-model cases: the paper's examples and variants, and sliding mixed
/// with rolling.
const CASE_FOLDERS: [&str; 2] = ["yamada", "yamada-sliding"];

/// Every case of `folder` (`njoint_*` and some `public_sliding_*` have fingers of 2 and 4
/// joints: the general n-joint path).
fn cases_of(folder: &str) -> Vec<String> {
    let dir = vectors_dir().join(folder);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".toml").map(str::to_owned))
        .collect();
    names.sort();
    names
}

/// `NAME.EXT` of a case, in whichever of [`CASE_FOLDERS`] holds it.
fn case_file(name: &str, ext: &str) -> PathBuf {
    CASE_FOLDERS
        .iter()
        .map(|f| vectors_dir().join(f).join(format!("{name}.{ext}")))
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("no case {name}.{ext} in {CASE_FOLDERS:?}"))
}

/// Asserts each comparison and keeps the worst (NaN-sticky).
trait Check {
    fn check(&mut self, ours: &Value, reference: &Value, scale: f64, what: String);
}

impl Check for Worst {
    fn check(&mut self, ours: &Value, reference: &Value, scale: f64, what: String) {
        let e = assert_close(ours, reference, scale, &what);
        self.record(e, || what);
    }
}

/// Unit eigenvectors agree up to sign, where the eigenvalue is separated from the others.
fn assert_eigenvectors(ours: &Value, reference: &Value, eigenvalues: &[f64], case: &str) {
    let scale = max_abs(eigenvalues);
    for i in 0..3 {
        let gap = (0..3)
            .filter(|&j| j != i)
            .map(|j| (eigenvalues[i] - eigenvalues[j]).abs())
            .fold(f64::INFINITY, f64::min);
        if gap < 1e-6 * scale {
            continue; // a degenerate eigenspace has no unique vectors
        }
        let (a, b) = (numbers(&ours[i]), numbers(&reference[i]));
        let plus = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let minus = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x + y).abs())
            .fold(0.0, f64::max);
        // Perturbation of a unit eigenvector: (error in H) / (eigenvalue gap).
        let tol = 1e-9 * scale / gap + 1e-12;
        assert!(
            plus.min(minus) <= tol,
            "{case}: eigenvector {i}: {a:?} vs {b:?}"
        );
    }
}

/// Poses `[x, y, angle]`: positions within 1e-9 of their scale, angles modulo 2π.
fn assert_pose(ours: &Value, reference: &Value, what: &str) {
    let (a, b) = (numbers(ours), numbers(reference));
    let scale = a[0].hypot(a[1]).max(b[0].hypot(b[1]));
    assert!(
        (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) <= 1e-9 * scale,
        "{what}: {a:?} vs {b:?}"
    );
    let turn = std::f64::consts::TAU;
    let d = (a[2] - b[2]).rem_euclid(turn);
    assert!(
        d.min(turn - d) <= 1e-9,
        "{what}: angle {} vs {}",
        a[2],
        b[2]
    );
}

/// Compares `graspstab eval --sensitivity TOML` with the reference case `vector`.
fn compare_case(toml: &Path, vector: &str, worst: &mut Worst) {
    let name = &format!(
        "{} vs {vector}",
        toml.file_name().unwrap().to_string_lossy()
    );
    let ours = json_of(&["eval", "--sensitivity", toml.to_str().unwrap()]);
    let json = case_file(vector, "json");
    let text = std::fs::read_to_string(json).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let (r, d) = (&reference["output"], &reference["derivatives"]);

    for key in ["equilibrium", "stable"] {
        assert_eq!(ours[key], r[key], "{name}: {key}");
    }
    worst.check(
        &ours["eigenvalues"],
        &r["eigenvalues"],
        0.0,
        format!("{name}: eigenvalues"),
    );
    worst.check(
        &ours["stiffness"],
        &r["stiffness"],
        0.0,
        format!("{name}: stiffness"),
    );
    assert_eigenvectors(
        &ours["eigenvectors"],
        &r["eigenvectors"],
        &numbers(&r["eigenvalues"]),
        name,
    );
    // G ≈ 0 is a sum of finger wrenches of order 10 N: compare it at their scale.
    let finger_wrench_scale = r["fingers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| max_abs(&numbers(&f["wrench"])))
        .fold(0.0, f64::max);
    worst.check(
        &ours["wrench"],
        &r["wrench"],
        finger_wrench_scale,
        format!("{name}: wrench"),
    );

    let fingers = r["fingers"].as_array().unwrap();
    assert_eq!(
        ours["fingers"].as_array().unwrap().len(),
        fingers.len(),
        "{name}: finger count"
    );
    for (k, rf) in fingers.iter().enumerate() {
        let of = &ours["fingers"][k];
        for key in ["contact", "presses", "stable"] {
            assert_eq!(of[key], rf[key], "{name}: finger {k} {key}");
        }
        let torque_scale = max_abs(&numbers(&rf["joint_torques"]));
        // For n != 3 joints the condition is given in its own eigenbasis (README): only
        // its eigenvalues are comparable.
        let three_joints = rf["n_joints"] == 3;
        let condition = if three_joints {
            "stability_condition"
        } else {
            "stability_condition_eigenvalues"
        };
        assert_eq!(
            of["stability_condition_kind"], rf["stability_condition_kind"],
            "{name}: finger {k}"
        );
        worst.check(
            &of[condition],
            &rf[condition],
            0.0,
            format!("{name}: finger {k} {condition}"),
        );
        for key in [
            "force",
            "joint_torques",
            "wrench",
            "stiffness",
            "jacobian",
            "spring_preload",
            "dalpha_deps",
        ] {
            worst.check(&of[key], &rf[key], 0.0, format!("{name}: finger {k} {key}"));
        }
        for key in ["contact_frame_base", "object_contact_frame"] {
            assert_pose(&of[key], &rf[key], &format!("{name}: finger {k} {key}"));
        }
        // Zero for massless links: compare at the scale of the joint torques (N m).
        for key in ["gravity_torque", "gravity_stiffness"] {
            worst.check(
                &of[key],
                &rf[key],
                torque_scale,
                format!("{name}: finger {k} {key}"),
            );
        }
        let (os, rs) = (&ours["sensitivity"]["fingers"][k], &d["fingers"][k]);
        let mut derivatives = vec!["d_stiffness_d_kappa_o", "d_stiffness_d_kappa_f"];
        if three_joints {
            derivatives.extend([
                "d_stability_condition_d_kappa_o",
                "d_stability_condition_d_kappa_f",
            ]);
        }
        for key in derivatives {
            worst.check(&os[key], &rs[key], 0.0, format!("{name}: finger {k} {key}"));
        }
    }
    for key in ["d_stiffness_d_object_mass", "d_stiffness_d_link_mass"] {
        if !d[key].is_null() {
            worst.check(
                &ours["sensitivity"][key],
                &d[key],
                0.0,
                format!("{name}: {key}"),
            );
        }
    }
    if let Some(diffs) = reference["contact_condition_difference"].as_array() {
        for entry in diffs {
            let k: usize = match &entry["finger"] {
                Value::String(s) => s.parse().unwrap(),
                other => other.as_u64().unwrap() as usize,
            };
            let ours_diff = &ours["sensitivity"]["fingers"][k]["contact_condition_difference"];
            worst.check(
                ours_diff,
                &entry["difference"],
                0.0,
                format!("{name}: finger {k} H_rolling - H_sliding"),
            );
        }
    }
}

#[test]
fn eval_matches_every_reference_vector() {
    let sliding = cases_of("yamada-sliding");
    assert!(
        sliding.len() >= 8,
        "only {} sliding cases found",
        sliding.len()
    );
    let cases: Vec<String> = cases_of("yamada").into_iter().chain(sliding).collect();
    assert!(cases.len() >= 50, "only {} cases found", cases.len());
    let mut worst = Worst::default();
    for name in &cases {
        compare_case(&case_file(name, "toml"), name, &mut worst);
    }
    eprintln!(
        "{} cases; largest relative error {:.3e} ({})",
        cases.len(),
        worst.value,
        worst.name
    );
}

/// The repository's paper examples (balance forces, defaulted object pose) give the
/// reference results of the same grasps.
#[test]
fn examples_match_the_reference_vectors() {
    let pairs = [
        ("yamada-example-1.toml", "yamada_ex1_mo0.50"),
        ("yamada-example-2.toml", "yamada_ex2_mo0.50"),
        ("yamada-example-3.toml", "yamada_ex3_mo0.50"),
        ("yamada-example-4.toml", "yamada_ex4_mo0.50"),
        ("yamada-example-5.toml", "yamada_ex5_mo0.50"),
        ("yamada-example-6.toml", "yamada_ex6_ml0.08"),
        ("yamada-example-1-sliding.toml", "yamada_ex1_sliding_nograv"),
    ];
    let mut worst = Worst::default();
    for (file, vector) in pairs {
        compare_case(&example(file), vector, &mut worst);
    }
    eprintln!(
        "examples: largest relative error {:.3e} ({})",
        worst.value, worst.name
    );
}
