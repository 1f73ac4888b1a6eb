//! The trends of Yamada 2015, Sections 4.1-4.6, that hold for the model (see
//! `docs/theory.md`, "Claims that do hold"), one test per trend; and, named
//! `paper_claim_*`, the claims the notes list as false, each documenting how it fails.
//!
//! Masses are swept over 0-1 kg (object) as in Figs 3-7, with the paper's forces
//! `Lf1 f = [−10, s m_o g/2]`, `Lf2 f = [−10, −s m_o g/2]` (`examples::yamada_example`).

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::analysis::{analyse, GraspAnalysis, Options, StabilityCondition};
use graspstab_core::examples::{yamada_example, yamada_example_with};
use graspstab_core::forces::balance;
use graspstab_core::model::ContactModel;
use nalgebra::{Matrix3, Vector3};

const MASSES: [f64; 11] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

fn analysis(example: u8, mass: f64) -> GraspAnalysis {
    let g = yamada_example(example, mass).unwrap();
    analyse(&g, &Options::default()).unwrap()
}

fn rolling_condition(a: &GraspAnalysis, finger: usize) -> f64 {
    match a.fingers[finger].condition {
        StabilityCondition::Rolling(v) => v,
        ref other => panic!("expected a rolling condition, got {other:?}"),
    }
}

/// `values[i]` against `values[i + 1]` for every consecutive pair: strictly smaller
/// (`falling`) or strictly larger.
fn monotone(values: &[f64], falling: bool) -> bool {
    values
        .windows(2)
        .all(|w| if falling { w[1] < w[0] } else { w[1] > w[0] })
}

fn eigenvalue_series(example: u8, index: usize) -> Vec<f64> {
    MASSES
        .iter()
        .map(|&m| analysis(example, m).eigenvalues[index])
        .collect()
}

/// The eigenvalue whose eigenvector points mostly along x (0), y (1) or ζ (2).
fn eigenvalue_along(a: &GraspAnalysis, axis: usize) -> f64 {
    (0..3)
        .find(|&i| a.eigenvectors.column(i).iamax() == axis)
        .map(|i| a.eigenvalues[i])
        .expect("one eigenvector per axis in the paper's symmetric examples")
}

fn definite(m: &Matrix3<f64>, negative: bool) -> bool {
    let e = m.symmetric_eigenvalues();
    if negative {
        e.max() < 0.0
    } else {
        e.min() > 0.0
    }
}

#[test]
fn eigenvalues_decrease_with_object_mass_in_examples_1_3_4_5() {
    for example in [1, 3, 4, 5] {
        for i in 0..3 {
            let series = eigenvalue_series(example, i);
            assert!(
                monotone(&series, true),
                "Example {example}, λ{}: {series:?}",
                i + 1
            );
        }
        // Eq (46): ∂H/∂m_o is negative definite.
        for &m in &MASSES {
            let g = yamada_example(example, m).unwrap();
            let a = analyse(&g, &Options::default()).unwrap();
            let dh = sensitivity(&g, &a)
                .unwrap()
                .d_stiffness_d_object_mass
                .unwrap();
            assert!(definite(&dh, true), "Example {example}, m_o = {m}: {dh}");
        }
    }
}

#[test]
fn eigenvalues_increase_with_object_mass_in_example_2_under_the_palm() {
    for i in 0..3 {
        let series = eigenvalue_series(2, i);
        assert!(
            monotone(&series, false),
            "Example 2, λ{}: {series:?}",
            i + 1
        );
    }
    // Eq (47): ∂H/∂m_o is positive definite.
    for &m in &MASSES {
        let g = yamada_example(2, m).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        let dh = sensitivity(&g, &a)
            .unwrap()
            .d_stiffness_d_object_mass
            .unwrap();
        assert!(definite(&dh, false), "Example 2, m_o = {m}: {dh}");
    }
}

#[test]
fn finger_condition_moves_with_object_mass_like_the_eigenvalues_eq_43() {
    for (example, falling) in [(1, true), (2, false), (3, true), (4, true), (5, true)] {
        for finger in 0..2 {
            let series: Vec<f64> = MASSES
                .iter()
                .map(|&m| rolling_condition(&analysis(example, m), finger))
                .collect();
            assert!(
                monotone(&series, falling),
                "Example {example}, finger {finger}: U^r_αα = {series:?}"
            );
        }
    }
}

fn torque_series(example: u8, finger: usize, joint: usize) -> Vec<f64> {
    MASSES
        .iter()
        .map(|&m| analysis(example, m).fingers[finger].joint_torques[joint].abs())
        .collect()
}

#[test]
fn joint_torques_shrink_with_object_mass_in_examples_1_3_4_and_grow_in_example_2() {
    for (example, falling) in [(1, true), (3, true), (4, true), (2, false)] {
        for finger in 0..2 {
            for joint in 0..3 {
                let series = torque_series(example, finger, joint);
                assert!(
                    monotone(&series, falling),
                    "Example {example}, finger {finger}, |τ_{}|: {series:?}",
                    joint + 1
                );
            }
        }
    }
}

#[test]
fn example_5_torques_1_and_3_shrink_and_torque_2_grows_with_object_mass_eq_42() {
    for finger in 0..2 {
        assert!(monotone(&torque_series(5, finger, 0), true));
        assert!(monotone(&torque_series(5, finger, 1), false));
        assert!(monotone(&torque_series(5, finger, 2), true));
    }
}

#[test]
fn symmetric_examples_have_the_stiffness_structure_of_eq_44() {
    for example in 1..=6 {
        for &m in &MASSES {
            let h = analysis(example, m).stiffness;
            // h12 (N/m) and h23 (N) against the geometric means of their diagonals.
            let h12 = h[(0, 1)].abs() / (h[(0, 0)] * h[(1, 1)]).abs().sqrt();
            let h23 = h[(1, 2)].abs() / (h[(1, 1)] * h[(2, 2)]).abs().sqrt();
            assert!(
                h12 < 1e-12 && h23 < 1e-12,
                "Example {example}, m_o = {m}: {h}"
            );
            assert!(h[(0, 2)].abs() > 1e-6, "h13 couples x and ζ: {h}");
        }
    }
}

#[test]
fn link_mass_softens_example_6_and_stiffens_the_grasp_under_the_palm_eq_48() {
    for (example, negative) in [(6, true), (2, false)] {
        for link_mass in [0.0, 0.02, 0.04, 0.08] {
            let g = yamada_example_with(example, 0.5, link_mass, ContactModel::Rolling).unwrap();
            let a = analyse(&g, &Options::default()).unwrap();
            let dh = sensitivity(&g, &a).unwrap().d_stiffness_d_link_mass;
            assert!(
                definite(&dh, negative),
                "Example {example}, m_kl = {link_mass}: ∂H/∂m_kl = {dh}"
            );
        }
    }
}

#[test]
fn balancing_contact_forces_do_not_depend_on_link_mass() {
    for example in 1..=5 {
        let forces = |link_mass: f64| {
            let mut g =
                yamada_example_with(example, 0.4, link_mass, ContactModel::Rolling).unwrap();
            balance(&mut g, 10.0).unwrap();
            g.fingers
                .iter()
                .map(|f| f.contact.force)
                .collect::<Vec<_>>()
        };
        let (light, heavy) = (forces(0.0), forces(0.08));
        for (a, b) in light.iter().zip(&heavy) {
            assert!((a - b).norm() < 1e-12, "Example {example}: {a} vs {b}");
        }
    }
}

#[test]
fn finger_wrench_is_the_contact_force_seen_from_the_object_and_ignores_curvature_eqs_24_27_32_35() {
    for example in 1..=5 {
        for model in [ContactModel::Rolling, ContactModel::Sliding] {
            let mass = if model == ContactModel::Rolling {
                0.3
            } else {
                0.0
            };
            let g = yamada_example_with(example, mass, 0.04, model).unwrap();
            let a = analyse(&g, &Options::default()).unwrap();
            for (finger, fa) in g.fingers.iter().zip(&a.fingers) {
                // G_k = oW_Lfk Lfk f (eqs 24, 32).
                let in_object = g.object.pose.inverse() * fa.contact_frame;
                let expected = in_object.w_matrix() * finger.contact.force;
                assert!((fa.wrench - expected).norm() < 1e-12 * expected.norm());
            }
            // ∂G_k/∂κ = 0 (eqs 27, 35).
            let mut curved = g.clone();
            for f in &mut curved.fingers {
                f.contact.object_curvature *= 0.5;
            }
            let b = analyse(&curved, &Options::default()).unwrap();
            for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
                assert_eq!(fa.wrench, fb.wrench);
            }
        }
    }
}

#[test]
fn curvature_derivatives_are_fx_q_qt_and_negative_semidefinite_eqs_28_36() {
    for example in 1..=5 {
        for model in [ContactModel::Rolling, ContactModel::Sliding] {
            let g = yamada_example_with(example, 0.0, 0.04, model).unwrap();
            let a = analyse(&g, &Options::default()).unwrap();
            let s = sensitivity(&g, &a).unwrap();
            for (k, (fa, fs)) in a.fingers.iter().zip(&s.fingers).enumerate() {
                let fx = fa.force.x;
                let (q_o, q_f): (Vector3<f64>, Vector3<f64>) = match model {
                    ContactModel::Rolling => (fa.rolling_q(), fa.rolling_q()),
                    ContactModel::Sliding => (
                        fa.dalpha_deps.column(0).into_owned(),
                        fa.dalpha_deps.column(1).into_owned(),
                    ),
                };
                let want_o = fx * q_o * q_o.transpose();
                let want_f = fx * q_f * q_f.transpose();
                let scale = want_o.amax();
                assert!((fs.d_stiffness_d_object_curvature - want_o).amax() < 1e-12 * scale);
                assert!((fs.d_stiffness_d_finger_curvature - want_f).amax() < 1e-12 * scale);
                for d in [want_o, want_f] {
                    assert!(d.symmetric_eigenvalues().max() <= 1e-12 * scale);
                }
                // And it is the derivative of the closed-form H (central difference in κ_o).
                let h = 1e-3 * fa.object_curvature;
                let at = |dk: f64| {
                    let mut moved = g.clone();
                    moved.fingers[k].contact.object_curvature += dk;
                    analyse(&moved, &Options::default()).unwrap().fingers[k].stiffness
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                assert!(
                    (fd - want_o).amax() < 1e-5 * scale,
                    "Example {example} {model:?} finger {k}: {fd} vs {want_o}"
                );
            }
        }
    }
}

#[test]
fn frictionless_examples_are_unstable_while_their_rolling_twins_are_stable() {
    for example in 1..=5 {
        let twin = |model| {
            let g = yamada_example_with(example, 0.0, 0.0, model).unwrap();
            analyse(&g, &Options::default()).unwrap()
        };
        assert!(
            twin(ContactModel::Rolling).stable(),
            "Example {example} rolling"
        );
        assert!(
            !twin(ContactModel::Sliding).stable(),
            "Example {example} sliding"
        );
    }
}

// ---- Claims of the paper that do not hold (docs/theory.md) ----

#[test]
fn paper_claim_example_1_is_stable_fails_above_about_2_grams() {
    // The paper presents Example 1 as a stable grasp whose eigenvalues decrease with m_o.
    // With Table 2 as printed the rotational eigenvalue is +5.9e-4 N·m/rad at m_o = 0
    // and turns negative near m_o = 2.2 g.
    let light = analysis(1, 0.0);
    assert!(light.stable());
    assert!(
        (light.eigenvalues[0] - 5.9e-4).abs() < 0.1e-4,
        "{}",
        light.eigenvalues
    );
    assert!(analysis(1, 0.002).eigenvalues[0] > 0.0);
    assert!(analysis(1, 0.0025).eigenvalues[0] < 0.0);
    assert!(!analysis(1, 0.1).stable());
}

#[test]
fn paper_claim_example_3_has_larger_lambda1_lambda2_smaller_lambda3_than_example_1_fails() {
    // Only the y eigenvalue is larger; the x one is smaller and the rotational one larger,
    // already without any force.
    for &m in &[0.0, 0.5] {
        let (one, three) = (analysis(1, m), analysis(3, m));
        let along = |a: &GraspAnalysis, axis| eigenvalue_along(a, axis);
        assert!(along(&three, 1) > along(&one, 1), "m_o = {m}: y");
        assert!(
            along(&three, 0) < along(&one, 0),
            "m_o = {m}: x (the claim fails)"
        );
        assert!(
            along(&three, 2) > along(&one, 2),
            "m_o = {m}: ζ (the claim fails)"
        );
    }
}

#[test]
fn paper_claim_example_2_needs_larger_torques_holds_for_joint_1_only_above_0_63_kg() {
    for joint in [1, 2] {
        for &m in &MASSES[1..] {
            let (one, two) = (analysis(1, m), analysis(2, m));
            assert!(
                two.fingers[0].joint_torques[joint].abs()
                    > one.fingers[0].joint_torques[joint].abs()
            );
        }
    }
    // Joint 1: smaller under the palm for light objects, larger only for heavy ones. The
    // theory notes quote m_o ≈ 0.63 kg for the crossing; the torques of the reference
    // vectors (reproduced to ~1e-14 by `closed_form_vectors`) put it at ≈ 0.68 kg.
    let joint1 = |m: f64| {
        analysis(2, m).fingers[0].joint_torques[0].abs()
            - analysis(1, m).fingers[0].joint_torques[0].abs()
    };
    assert!(joint1(0.0) < 0.0 && joint1(1.0) > 0.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if joint1(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(lo > 0.6 && lo < 0.75, "crossing at {lo} kg");
}

#[test]
fn paper_claim_example_4_torques_larger_than_example_1_holds_for_joint_3_only() {
    let m = 0.5;
    let (one, four) = (analysis(1, m), analysis(4, m));
    let larger: Vec<bool> = (0..3)
        .map(|j| four.fingers[0].joint_torques[j].abs() > one.fingers[0].joint_torques[j].abs())
        .collect();
    assert_eq!(larger, vec![false, false, true]);
}
