//! The closed forms of `analysis` (Yamada 2015 eqs 14-41, App. A-F; the bordered n-joint
//! path for fingers with other than three joints) against every reference case of
//! `shared/vectors/yamada` and `shared/vectors/yamada-sliding`, within the README's tolerance:
//! entries to 1e-9 · max|entry| of the same matrix or vector, eigenvalues to
//! 1e-9 · max|λ|, and the verdicts exactly.
// `!(d <= tol)` is deliberate: a NaN difference must fail.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Every difference and scale goes through the NaN-sticky `max_abs`/`max_abs_diff`/`Worst`.

mod support {
    pub mod locate;
    pub mod vectors;
}

use graspstab_core::analysis::sensitivity::{sensitivity, Sensitivity};
use graspstab_core::analysis::{analyse, GraspAnalysis, Options, StabilityCondition};
use graspstab_core::model::{ContactModel, Fingertip, Grasp};
use graspstab_core::verify::{max_abs, max_abs_diff, nan_max, Worst};
use nalgebra::{DMatrix, Matrix3};
use serde_json::Value;
use support::vectors::{case_names, load_case, matrix, numbers, rows, rows3};

/// The README's tolerance.
const TOL: f64 = 1e-9;

/// Collects the relative differences of one case and the names of those over `TOL`.
#[derive(Default)]
struct Check {
    failures: Vec<String>,
    worst: Worst,
    compared: usize,
}

impl Check {
    /// `ours` against `reference`, relative to `scale` (default max|reference|).
    fn values(&mut self, what: &str, ours: &[f64], reference: &[f64], scale: Option<f64>) {
        if ours.len() != reference.len() {
            self.failures.push(format!(
                "{what}: {} values, the reference has {}",
                ours.len(),
                reference.len()
            ));
            return;
        }
        let scale = nan_max(scale.unwrap_or_else(|| max_abs(reference)), 1e-300);
        let diff = max_abs_diff(ours, reference) / scale;
        self.compared += 1;
        self.worst.record(diff, || what.to_string());
        if !(diff <= TOL) {
            self.failures.push(format!(
                "{what}: relative difference {diff:.3e}\n  ours {ours:?}\n  ref  {reference:?}"
            ));
        }
    }

    fn json(&mut self, what: &str, ours: &[f64], reference: &Value) {
        let flat = flatten(reference, what);
        self.values(what, ours, &flat, None);
    }

    fn flag(&mut self, what: &str, ours: bool, reference: &Value) {
        let want = reference
            .as_bool()
            .unwrap_or_else(|| panic!("{what}: expected a boolean, got {reference}"));
        self.compared += 1;
        if ours != want {
            self.failures
                .push(format!("{what}: ours {ours}, the reference says {want}"));
        }
    }
}

/// A JSON number, vector or matrix, flattened row by row.
fn flatten(v: &Value, what: &str) -> Vec<f64> {
    match v {
        Value::Array(items) if items.iter().all(Value::is_array) => {
            matrix(v, what).into_iter().flatten().collect()
        }
        Value::Array(_) => numbers(v, what),
        Value::Number(n) => vec![n.as_f64().unwrap_or(f64::NAN)],
        other => panic!("{what}: expected numbers, got {other}"),
    }
}

fn condition_rows(c: &StabilityCondition) -> Vec<f64> {
    c.as_rows().into_iter().flatten().collect()
}

/// A pose `[x, y, angle]` with the angle compared modulo 2π.
fn pose_values(ours: [f64; 3], reference: &Value, what: &str) -> (Vec<f64>, Vec<f64>) {
    let r = numbers(reference, what);
    let turn = std::f64::consts::TAU;
    let angle = r[2] + ((ours[2] - r[2]) / turn).round() * turn;
    (ours.to_vec(), vec![r[0], r[1], angle])
}

fn check_grasp(c: &mut Check, grasp: &Grasp, a: &GraspAnalysis, out: &Value) {
    let finger_scale = a
        .fingers
        .iter()
        .map(|f| max_abs(&f.wrench))
        .fold(0.0, nan_max);
    c.values(
        "wrench",
        a.wrench.as_slice(),
        &numbers(&out["wrench"], "wrench"),
        Some(finger_scale),
    );
    c.json("stiffness", &rows3(&a.stiffness), &out["stiffness"]);
    c.json("eigenvalues", a.eigenvalues.as_slice(), &out["eigenvalues"]);
    // eigenvectors[i] belongs to eigenvalues[i]; compare up to sign.
    let vectors = matrix(&out["eigenvectors"], "eigenvectors");
    for (i, reference) in vectors.iter().enumerate() {
        let ours = a.eigenvectors.column(i);
        let sign = if ours.dot(&nalgebra::Vector3::from_column_slice(reference)) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let ours: Vec<f64> = ours.iter().map(|v| sign * v).collect();
        c.values(&format!("eigenvectors[{i}]"), &ours, reference, Some(1.0));
    }
    c.flag("equilibrium", a.equilibrium, &out["equilibrium"]);
    c.flag("stable", a.stable(), &out["stable"]);
    c.json(
        "object.wrench",
        a.object_wrench.as_slice(),
        &out["object"]["wrench"],
    );
    // The object's own gravity stiffness is often ~0: measure it against max|H|.
    c.values(
        "object.stiffness",
        &rows3(&a.object_stiffness),
        &flatten(&out["object"]["stiffness"], "object.stiffness"),
        Some(max_abs(flatten(&out["stiffness"], "stiffness"))),
    );
    for (k, (fa, reference)) in a
        .fingers
        .iter()
        .zip(out["fingers"].as_array().expect("fingers"))
        .enumerate()
    {
        let w = |s: &str| format!("fingers[{k}].{s}");
        c.json(&w("force"), fa.force.as_slice(), &reference["force"]);
        c.json(&w("wrench"), fa.wrench.as_slice(), &reference["wrench"]);
        c.json(
            &w("stiffness"),
            &rows3(&fa.stiffness),
            &reference["stiffness"],
        );
        c.json(
            &w("joint_torques"),
            fa.joint_torques.as_slice(),
            &reference["joint_torques"],
        );
        c.json(
            &w("spring_preload"),
            fa.spring_preload.as_slice(),
            &reference["spring_preload"],
        );
        c.json(
            &w("gravity_torque"),
            fa.gravity_torque.as_slice(),
            &reference["gravity_torque"],
        );
        c.json(
            &w("gravity_stiffness"),
            &rows(&fa.gravity_stiffness),
            &reference["gravity_stiffness"],
        );
        c.json(&w("jacobian"), &rows(&fa.jacobian), &reference["jacobian"]);
        c.json(
            &w("stability_condition"),
            &condition_rows(&fa.condition),
            &reference["stability_condition"],
        );
        c.json(
            &w("stability_condition_eigenvalues"),
            &fa.condition.eigenvalues(),
            &reference["stability_condition_eigenvalues"],
        );
        let q: Vec<f64> = match fa.model {
            ContactModel::Rolling => fa.rolling_q().as_slice().to_vec(),
            ContactModel::Sliding => {
                rows(&DMatrix::from_column_slice(3, 2, fa.dalpha_deps.as_slice()))
            }
        };
        c.json(&w("dalpha_deps"), &q, &reference["dalpha_deps"]);
        // The α-parametrised energy blocks of eq (20) exist for three joints only.
        if let Some(u) = reference.get("U_derivatives") {
            c.json(&w("U_eps_eps"), &rows3(&fa.energy.eps_eps), &u["U_eps_eps"]);
            let ea: Vec<f64> = (0..3)
                .flat_map(|r| (0..2).map(move |col| fa.energy.eps_alpha[(r, col)]))
                .collect();
            c.json(&w("U_eps_alpha"), &ea, &u["U_eps_alpha"]);
            let aa = fa.energy.alpha_alpha;
            c.json(
                &w("U_alpha_alpha"),
                &[aa[(0, 0)], aa[(0, 1)], aa[(1, 0)], aa[(1, 1)]],
                &u["U_alpha_alpha"],
            );
            // [−f_y, −f_y] (eq 20) is 0 without gravity: measure it against |f|.
            c.values(
                &w("dU_dalpha"),
                fa.energy.alpha.as_slice(),
                &numbers(&reference["dU_dalpha"], "dU_dalpha"),
                Some(fa.force.norm()),
            );
        }
        let frame = fa.contact_frame.to_vector();
        let (ours, r) = pose_values(
            [frame.x, frame.y, frame.z],
            &reference["contact_frame_base"],
            "contact_frame_base",
        );
        c.values(&w("contact_frame_base"), &ours, &r, None);
        let frame = fa.object_contact_frame.to_vector();
        let (ours, r) = pose_values(
            [frame.x, frame.y, frame.z],
            &reference["object_contact_frame"],
            "object_contact_frame",
        );
        c.values(&w("object_contact_frame"), &ours, &r, None);
        if let Some(coms) = reference.get("link_com_base") {
            let ours: Vec<f64> = grasp.fingers[k]
                .link_coms()
                .iter()
                .flat_map(|p| [p.x, p.y])
                .collect();
            c.json(&w("link_com_base"), &ours, coms);
        }
        c.flag(&w("presses"), fa.presses, &reference["presses"]);
        c.flag(&w("stable"), fa.is_stable(), &reference["stable"]);
    }
}

/// Ascending eigenvalues of a symmetric 3×3 matrix.
fn sym_eigenvalues(m: &Matrix3<f64>) -> Vec<f64> {
    let mut e: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

/// The closed forms' dG_k/dκ_o (or dG_k/dκ_f) by central differences, varying only κ in
/// the contact law (the vectors' convention: contact frame and forces fixed; a round tip
/// is replaced by its contact frame so that κ_f moves alone). G_k = ᵒW_k f (eqs 24, 32)
/// does not involve κ, so this is ~0; the test is that the analysis agrees.
fn d_wrench_d_curvature(grasp: &Grasp, k: usize, fingertip: bool) -> Vec<f64> {
    let f = &grasp.fingers[k];
    let kappa = if fingertip {
        f.tip.curvature()
    } else {
        f.contact.object_curvature
    };
    let h = 1e-4 * kappa.abs().max(1.0);
    let at = |dk: f64| {
        let mut g = grasp.clone();
        let f = &mut g.fingers[k];
        if fingertip {
            f.tip = Fingertip::Frame {
                frame: f.tip.contact_frame(),
                curvature: kappa + dk,
            };
        } else {
            f.contact.object_curvature = kappa + dk;
        }
        analyse(&g, &Options::default())
            .unwrap_or_else(|e| panic!("κ {kappa} + {dk}: {e}"))
            .fingers[k]
            .wrench
    };
    ((at(h) - at(-h)) / (2.0 * h)).as_slice().to_vec()
}

/// H_k and the finger condition of finger `k` with the other contact model (same
/// forces; f_y = 0 where the vectors give both).
fn with_other_model(grasp: &Grasp, k: usize) -> (Matrix3<f64>, Vec<f64>) {
    let mut g = grasp.clone();
    let c = &mut g.fingers[k].contact;
    c.model = match c.model {
        ContactModel::Rolling => ContactModel::Sliding,
        ContactModel::Sliding => ContactModel::Rolling,
    };
    let a = analyse(&g, &Options::default()).unwrap_or_else(|e| panic!("model switched: {e}"));
    let f = &a.fingers[k];
    (f.stiffness, condition_rows(&f.condition))
}

fn check_derivatives(
    c: &mut Check,
    grasp: &Grasp,
    a: &GraspAnalysis,
    s: &Sensitivity,
    json: &Value,
) {
    let Some(d) = json.get("derivatives") else {
        return;
    };
    for (k, (fs, reference)) in s
        .fingers
        .iter()
        .zip(d["fingers"].as_array().expect("derivatives.fingers"))
        .enumerate()
    {
        let w = |x: &str| format!("derivatives.fingers[{k}].{x}");
        c.json(
            &w("d_stiffness_d_kappa_o"),
            &rows3(&fs.d_stiffness_d_object_curvature),
            &reference["d_stiffness_d_kappa_o"],
        );
        c.json(
            &w("d_stiffness_d_kappa_f"),
            &rows3(&fs.d_stiffness_d_finger_curvature),
            &reference["d_stiffness_d_kappa_f"],
        );
        for (key, m) in [
            (
                "d_stiffness_d_kappa_o_eigenvalues",
                &fs.d_stiffness_d_object_curvature,
            ),
            (
                "d_stiffness_d_kappa_f_eigenvalues",
                &fs.d_stiffness_d_finger_curvature,
            ),
        ] {
            if let Some(r) = reference.get(key) {
                c.json(&w(key), &sym_eigenvalues(m), r);
            }
        }
        // dG_k/dκ is ~0: measure it against |G_k| / κ_max, the change of G_k that a
        // change of κ by its own size would make.
        let f = &grasp.fingers[k];
        let kappa_max = f
            .contact
            .object_curvature
            .abs()
            .max(f.tip.curvature().abs())
            .max(1.0);
        let scale = max_abs(&a.fingers[k].wrench) / kappa_max;
        for (key, fingertip) in [("d_wrench_d_kappa_o", false), ("d_wrench_d_kappa_f", true)] {
            if let Some(r) = reference.get(key) {
                let ours = d_wrench_d_curvature(grasp, k, fingertip);
                c.values(&w(key), &ours, &numbers(r, key), Some(scale));
            }
        }
        c.json(
            &w("d_stability_condition_d_kappa_o"),
            &condition_rows(&fs.d_condition_d_object_curvature),
            &reference["d_stability_condition_d_kappa_o"],
        );
        c.json(
            &w("d_stability_condition_d_kappa_f"),
            &condition_rows(&fs.d_condition_d_finger_curvature),
            &reference["d_stability_condition_d_kappa_f"],
        );
    }
    if let Some(reference) = d.get("d_stiffness_d_object_mass") {
        let ours = s
            .d_stiffness_d_object_mass
            .expect("the paper examples have balancing forces");
        c.json("d_stiffness_d_object_mass", &rows3(&ours), reference);
        for (k, fs) in s.fingers.iter().enumerate() {
            let dtau = fs
                .d_joint_torques_d_object_mass
                .as_ref()
                .expect("object-mass torques");
            c.json(
                &format!("d_joint_torques_d_object_mass[{k}]"),
                dtau.as_slice(),
                &d["d_joint_torques_d_object_mass"][k],
            );
            let dcond = fs.d_condition_d_object_mass.clone().expect("condition");
            c.json(
                &format!("d_stability_condition_d_object_mass[{k}]"),
                &condition_rows(&dcond),
                &d["d_stability_condition_d_object_mass"][k],
            );
        }
    }
    if let Some(reference) = d.get("d_stiffness_d_link_mass") {
        c.json(
            "d_stiffness_d_link_mass",
            &rows3(&s.d_stiffness_d_link_mass),
            reference,
        );
        for (k, fs) in s.fingers.iter().enumerate() {
            c.json(
                &format!("d_joint_torques_d_link_mass[{k}]"),
                fs.d_joint_torques_d_link_mass.as_slice(),
                &d["d_joint_torques_d_link_mass"][k],
            );
            c.json(
                &format!("d_stability_condition_d_link_mass[{k}]"),
                &condition_rows(&fs.d_condition_d_link_mass),
                &d["d_stability_condition_d_link_mass"][k],
            );
        }
    }
    if let Some(entries) = json
        .get("contact_condition_difference")
        .and_then(Value::as_array)
    {
        for entry in entries {
            let k = entry["finger"].as_u64().expect("finger index") as usize;
            let ours = s.fingers[k]
                .contact_condition_difference
                .expect("f_y = 0: H^fd exists");
            let w = |x: &str| format!("contact_condition_difference[{k}].{x}");
            c.json(&w("difference"), &rows3(&ours), &entry["difference"]);
            let eig = sym_eigenvalues(&ours);
            c.json(
                &w("difference_eigenvalues"),
                &eig,
                &entry["difference_eigenvalues"],
            );
            if let Some(psd) = entry.get("psd") {
                // Positive semi-definite to 1e-9 of its largest eigenvalue (rank-1: the
                // others are 0 up to round-off).
                let floor = -1e-9 * max_abs(&eig);
                c.flag(&w("psd"), eig.iter().all(|e| *e >= floor), psd);
            }
            // The finger under the other contact model, analysed afresh.
            let (h_other, cond_other) = with_other_model(grasp, k);
            let (h_own, cond_own) = (
                a.fingers[k].stiffness,
                condition_rows(&a.fingers[k].condition),
            );
            let ((h_r, u_r), (h_s, u_s)) = match a.fingers[k].model {
                ContactModel::Rolling => ((h_own, cond_own), (h_other, cond_other)),
                ContactModel::Sliding => ((h_other, cond_other), (h_own, cond_own)),
            };
            c.json(
                &w("stiffness_rolling"),
                &rows3(&h_r),
                &entry["stiffness_rolling"],
            );
            c.json(
                &w("stiffness_sliding"),
                &rows3(&h_s),
                &entry["stiffness_sliding"],
            );
            c.json(&w("stability_rolling"), &u_r, &entry["stability_rolling"]);
            c.json(&w("stability_sliding"), &u_s, &entry["stability_sliding"]);
        }
    }
}

#[test]
fn closed_forms_reproduce_every_reference_case() {
    let mut report = Vec::new();
    let mut failures = Vec::new();
    let mut joint_counts = std::collections::BTreeSet::new();
    let names = case_names();
    for name in &names {
        let (grasp, json) = load_case(name);
        joint_counts.extend(grasp.fingers.iter().map(|f| f.joint_count()));
        // Three joints: the closed forms; any other count: the bordered (KKT) path.
        let a = analyse(&grasp, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = sensitivity(&grasp, &a).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut c = Check::default();
        check_grasp(&mut c, &grasp, &a, &json["output"]);
        check_derivatives(&mut c, &grasp, &a, &s, &json);
        report.push(format!(
            "{name:30} {:4} blocks, worst {:.1e} ({})",
            c.compared, c.worst.value, c.worst.name
        ));
        failures.extend(c.failures.into_iter().map(|f| format!("{name}: {f}")));
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        names.len() >= 50,
        "expected the 42 + 8 reference cases, found {}",
        names.len()
    );
    let sliding = support::vectors::folder_case_names("yamada-sliding").len();
    assert!(
        sliding >= 8,
        "expected the 8 yamada-sliding cases, found {sliding}"
    );
    assert_eq!(joint_counts.into_iter().collect::<Vec<_>>(), vec![2, 3, 4]);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
