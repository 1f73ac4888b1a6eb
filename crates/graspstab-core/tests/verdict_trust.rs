//! Verdicts that do not hinge on round-off or units (issue 14, items 1-4): zero normal
//! forces, friction cones, the unit-free margin and the why-breakdown of the margin.

mod file_support;

use file_support::*;
use graspstab_core::analysis::margin::{contact_length, scaled_eigenvalues};
use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::analysis::why::{breakdown, why};
use graspstab_core::analysis::{analyse, Options, Reason, Terms};
use graspstab_core::boundary::{stability_boundaries, BoundaryOptions, State};
use graspstab_core::examples::yamada_example;
use graspstab_core::file::load;
use graspstab_core::report::GraspReport;
use nalgebra::{Matrix3, Vector2, Vector3};

fn codes(a: &graspstab_core::GraspAnalysis) -> Vec<&'static str> {
    a.reasons.iter().map(|r| r.code()).collect()
}

/// The example files whose forces are balanced, i.e. have a grip.
fn balanced_examples() -> Vec<graspstab_core::file::GraspFile> {
    example_files()
        .iter()
        .map(|p| load(p).unwrap())
        .filter(|f| f.get("forces.grip").is_ok())
        .collect()
}

// Item 1: zero normal force.

#[test]
fn grip_zero_is_not_stable_in_any_example_because_no_finger_presses() {
    let files = balanced_examples();
    assert!(files.len() >= 8, "{} balanced examples", files.len());
    for mut file in files {
        file.set("forces.grip", 0.0).unwrap();
        let a = file.analyse(&Options::default()).unwrap();
        assert!(!a.stable(), "{}", file.origin);
        // Every finger: zero within 1e-9 of F, whatever the sign round-off gave it
        // (Example 1: f_x = -6.8e-16, Example 2: +6.8e-16 on the old code's verdicts).
        let none: Vec<usize> = a
            .reasons
            .iter()
            .filter_map(|r| match *r {
                Reason::NoNormalForce {
                    finger,
                    normal_force,
                    threshold,
                } => {
                    assert!(normal_force.abs() <= threshold && threshold < 1e-7);
                    Some(finger)
                }
                _ => None,
            })
            .collect();
        // Two fingers squeeze with nothing at grip 0; with three, the weight's share
        // of a finger under the object may press it.
        let expected: Vec<usize> = (0..a.fingers.len())
            .filter(|&k| a.fingers[k].force.x.abs() < 1e-12)
            .collect();
        assert_eq!(none, expected, "{}", file.origin);
        if a.fingers.len() == 2 {
            assert_eq!(none, [0, 1], "{}", file.origin);
            assert!(!codes(&a).contains(&"finger_pulls"), "{}", file.origin);
        }
        for k in none {
            assert!(!a.fingers[k].presses, "{}", file.origin);
        }
    }
}

#[test]
fn boundaries_from_grip_zero_start_unstable_for_no_normal_force() {
    // The two-finger examples stable at their own grip: the verdict changes once the
    // fingers press. (The three-finger example gives friction coefficients: at a small
    // grip its fingers are outside their cones.)
    let stable = balanced_examples()
        .into_iter()
        .filter(|f| f.grasp.fingers.len() == 2 && f.analyse(&Options::default()).unwrap().stable())
        .collect::<Vec<_>>();
    assert!(stable.len() >= 4);
    for file in stable {
        let b = stability_boundaries(&file, "forces.grip", 0.0, 10.0, &BoundaryOptions::default())
            .unwrap();
        assert_eq!(b.at_lower, State::Unstable, "{}", file.origin);
        let first = &b.boundaries[0];
        assert!(first
            .below
            .reasons
            .iter()
            .any(|r| r.code == "no_normal_force"));
        // The normal force becomes "pressing" at tau_f * F: F = m_o g + 2 |f|, grip
        // ~1e-9 * 4.9 N, far below the sample spacing (0.156 N).
        assert!(first.value < 1e-7, "{}: {}", file.origin, first.value);
    }
}

#[test]
fn a_grip_sweep_from_zero_agrees_with_single_evaluations() {
    let file = load(&example("yamada-example-2.toml")).unwrap();
    let grips = [0.0, 1e-12, 1e-3, 1.0, 10.0];
    let mut states = Vec::new();
    for g in grips {
        let mut f = file.clone();
        f.set("forces.grip", g).unwrap();
        let a = f.analyse(&Options::default()).unwrap();
        states.push((a.stable(), codes(&a)));
    }
    let none = vec!["no_normal_force", "no_normal_force"];
    assert_eq!(states[0], (false, none.clone()));
    assert_eq!(states[1], (false, none));
    assert!(states[2..].iter().all(|(s, _)| *s));
}

// Item 2: friction cones.

#[test]
fn a_contact_outside_its_friction_cone_is_not_stable() {
    // Example 2 is stable; its fingers carry |f_y|/(-f_x) = 2.45/10.
    let mut g = yamada_example(2, 0.5).unwrap();
    g.fingers[1].contact.friction = Some(0.3);
    assert!(analyse(&g, &Options::default()).unwrap().stable());
    g.fingers[1].contact.friction = Some(0.2);
    let a = analyse(&g, &Options::default()).unwrap();
    assert_eq!(codes(&a), ["outside_friction_cone"]);
    let Reason::OutsideFrictionCone {
        finger,
        ratio,
        friction,
    } = a.reasons[0]
    else {
        unreachable!()
    };
    assert_eq!((finger, friction), (1, 0.2));
    assert!((ratio - 0.245).abs() < 1e-15);
    let report = GraspReport::new(&g, &a, None);
    assert!(report.reasons[0].message.contains("finger-2"));
    assert!(report.reasons[0].message.contains("2.450000e-1"));
    assert!(report.reasons[0].message.contains("mu = 0.2"));
    assert!(report.fingers[0].friction.is_none());
    assert!(!report.fingers[1].friction.as_ref().unwrap().inside_cone);
}

#[test]
fn no_normal_force_with_friction_is_outside_the_cone_too() {
    // The case: grip 0, friction 0.5, |f_y|/|f_x| ~ 3.6e15.
    let mut file = load(&example("yamada-example-1.toml")).unwrap();
    file.set("forces.grip", 0.0).unwrap();
    for f in &mut file.grasp.fingers {
        f.contact.friction = Some(0.5);
    }
    let a = file.analyse(&Options::default()).unwrap();
    let c = codes(&a);
    assert_eq!(
        c.iter().filter(|c| **c == "outside_friction_cone").count(),
        2
    );
    assert_eq!(c.iter().filter(|c| **c == "no_normal_force").count(), 2);
}

// Item 3: the unit-free margin.

#[test]
fn scaled_eigenvalues_are_those_of_d_h_d_and_at_one_metre_those_of_h() {
    for example in 1..=6 {
        let g = yamada_example(example, 0.3).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        assert_eq!(a.length, contact_length(&g));
        let l = a.length;
        let d = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / l));
        let mut reference: Vec<f64> = (d * a.stiffness * d)
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect();
        reference.sort_by(f64::total_cmp);
        for i in 0..3 {
            assert!((a.scaled_eigenvalues[i] - reference[i]).abs() <= 1e-12 * reference[2].abs());
        }
        let one = Options {
            length: Some(1.0),
            ..Options::default()
        };
        let a1 = analyse(&g, &one).unwrap();
        assert_eq!(a1.length, 1.0);
        assert!((a1.scaled_eigenvalues - a.eigenvalues).amax() <= 1e-12 * a.eigenvalues.amax());
        assert_eq!(a1.stable(), a.stable());
        assert_eq!(scaled_eigenvalues(&a.stiffness, l), a.scaled_eigenvalues);
    }
}

#[test]
fn a_small_positive_rotational_eigenvalue_counts_as_positive() {
    // Example 1 between m_o = 0 (lambda_1 = +5.9e-4 N m/rad) and its boundary at 2.17 g:
    // find the mass where lambda_1 is about 2.4e-9 N m/rad, below 1e-12 of the largest
    // eigenvalue (2.4e3 N/m), which the unscaled test called non-positive.
    let lambda = |m: f64| {
        let a = analyse(&yamada_example(1, m).unwrap(), &Options::default()).unwrap();
        a.eigenvalues[0]
    };
    let (mut lo, mut hi) = (0.0, 0.003);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if lambda(mid) > 2.4e-9 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let a = analyse(&yamada_example(1, lo).unwrap(), &Options::default()).unwrap();
    let l1 = a.eigenvalues[0];
    assert!(l1 > 0.0 && l1 < 1e-12 * a.eigenvalues.amax(), "{l1}");
    // In N/m at L = 2 cm the margin is det(H) / (L^2 lambda~_2 lambda~_3) ~ 1e-6 N/m,
    // far above 1e-12 * 2.3e3 N/m.
    assert!(a.margin() > 100.0 * 1e-12 * a.scaled_eigenvalues.amax());
    assert!(a.stable(), "{:?}", codes(&a));
}

#[test]
fn a_positive_eigenvalue_below_the_tolerance_has_its_own_reason() {
    let g = yamada_example(2, 0.5).unwrap();
    let options = Options {
        eigen_tolerance: 0.05, // 5 % of 2554 N/m is above Example 2's margin, 87.4 N/m
        ..Options::default()
    };
    let a = analyse(&g, &options).unwrap();
    assert_eq!(codes(&a), ["eigenvalue_below_tolerance"]);
    let Reason::EigenvalueBelowTolerance {
        index,
        value,
        threshold,
        ..
    } = a.reasons[0]
    else {
        unreachable!()
    };
    assert_eq!(index, 0);
    assert!(value > 0.0 && value < threshold);
    assert!((threshold - 0.05 * a.scaled_eigenvalues[2]).abs() < 1e-12 * threshold);
    let msg = GraspReport::new(&g, &a, None).reasons[0].message.clone();
    assert!(
        msg.contains("positive, but not above the tolerance"),
        "{msg}"
    );
}

#[test]
fn the_length_key_of_a_file_and_the_option_override_it_in_that_order() {
    let text = std::fs::read_to_string(example("yamada-example-2.toml")).unwrap();
    let with_key = text.replacen("format = 1", "format = 1\nlength = 0.05", 1);
    let file = graspstab_core::file::parse_str(&with_key, "with-length.toml").unwrap();
    assert_eq!(file.grasp.length, Some(0.05));
    let a = file.analyse(&Options::default()).unwrap();
    assert_eq!(a.length, 0.05);
    let b = file
        .analyse(&Options {
            length: Some(0.5),
            ..Options::default()
        })
        .unwrap();
    assert_eq!(b.length, 0.5);
    // A bad length is an input error naming the key.
    let bad = text.replacen("format = 1", "format = 1\nlength = -1.0", 1);
    let err = graspstab_core::file::parse_str(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("length") && err.contains("> 0"), "{err}");
}

// Item 4: the why-breakdown.

#[test]
fn the_parts_add_up_to_the_margin_for_every_example_file() {
    for path in example_files() {
        let file = load(&path).unwrap();
        for terms in [Terms::Full, Terms::Structural] {
            let options = Options {
                terms,
                ..Options::default()
            };
            let a = file.analyse(&options).unwrap();
            let w = why(&file.grasp, &a, &options).unwrap();
            let scale = a.scaled_eigenvalues.amax();
            assert!(
                (w.total() - a.margin()).abs() <= 1e-9 * scale,
                "{}: parts {} margin {}",
                file.origin,
                w.total(),
                a.margin()
            );
            // Along other directions too: the parts add up to e^T H e.
            for e in [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.2, -0.7, 30.0)] {
                let b = breakdown(&file.grasp, &a, terms, &e).unwrap();
                let q = e.dot(&(a.stiffness * e));
                assert!((b.total() - q).abs() <= 1e-9 * a.stiffness.amax() * e.norm_squared());
            }
            if terms == Terms::Structural {
                assert!(w.parts.fingers.iter().all(|f| f.total() == f.joint_springs));
            }
        }
    }
}

#[test]
fn link_gravity_part_equals_the_link_mass_sensitivity_along_the_direction() {
    // S_gk is linear in the link masses and the forces are fixed: sum_l m_kl e^T dH/dm_kl e
    // (the sensitivities' own closed forms, F4) is the link-gravity part.
    for example in [1, 3, 5, 6] {
        let g = yamada_example(example, 0.4).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        let s = sensitivity(&g, &a).unwrap();
        let w = why(&g, &a, &Options::default()).unwrap();
        let e = w.parts.displacement;
        for (k, f) in w.parts.fingers.iter().enumerate() {
            let by_mass: f64 = s.fingers[k]
                .d_stiffness_d_each_link_mass
                .iter()
                .zip(&g.fingers[k].joints)
                .map(|(d, j)| j.mass * e.dot(&(d * e)))
                .sum();
            assert!(f.link_gravity != 0.0);
            assert!(
                (f.link_gravity - by_mass).abs() <= 1e-12 * a.scaled_eigenvalues.amax(),
                "example {example}, finger {k}: {} vs {by_mass}",
                f.link_gravity
            );
        }
    }
}

#[test]
fn object_gravity_part_is_eq_39_with_the_centre_of_mass_off_the_origin() {
    let mut g = yamada_example(2, 0.5).unwrap();
    g.object.com = Vector2::new(0.004, -0.003);
    let a = analyse(&g, &Options::default()).unwrap();
    let w = why(&g, &a, &Options::default()).unwrap();
    // U_go = -m_o p_go^T g with p_go = p_bo + R(zeta) c: d2/dzeta2 = m_o g^T R c = m_o
    // (g_o . c) in the object frame (axes parallel to the base here).
    let zeta = w.parts.displacement.z;
    let g_o = g.object.pose.inverse_transform_vector(&g.gravity);
    let expected = 0.5 * g_o.dot(&g.object.com) * zeta * zeta;
    assert!(
        (w.parts.object_gravity - expected).abs() < 1e-15,
        "{} {expected}",
        w.parts.object_gravity
    );
    assert!(w.parts.object_gravity != 0.0);
    assert!((w.total() - a.margin()).abs() <= 1e-9 * a.scaled_eigenvalues.amax());
}

#[test]
fn example_1_tips_over_because_its_contact_forces_soften_the_rotation() {
    let g = yamada_example(1, 0.5).unwrap();
    let a = analyse(&g, &Options::default()).unwrap();
    let w = why(&g, &a, &Options::default()).unwrap();
    assert!(w.margin < 0.0);
    let springs: f64 = w.parts.fingers.iter().map(|f| f.joint_springs).sum();
    let force: f64 = w
        .parts
        .fingers
        .iter()
        .map(|f| f.contact_force + f.contact_curvature)
        .sum();
    assert!(springs > 0.0 && force < -springs, "{springs} {force}");
}
