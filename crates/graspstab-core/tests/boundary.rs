//! Stability boundaries (`boundary::stability_boundaries`): the limits that theory-notes
//! gives for the paper's examples, the eigenvalue crossing zero there, agreement with a
//! fine sweep, invalid ranges, three verdicts within one sample spacing, bad arguments.

mod file_support;

use graspstab_core::boundary::{stability_boundaries, Boundaries, BoundaryOptions, State};
use graspstab_core::file::{load, GraspFile};
use graspstab_core::Options;

fn example(name: &str) -> GraspFile {
    load(&file_support::example(name)).unwrap()
}

fn search(file: &GraspFile, key: &str, from: f64, to: f64) -> Boundaries {
    stability_boundaries(file, key, from, to, &BoundaryOptions::default()).unwrap()
}

/// At a stable/unstable boundary the smallest eigenvalue of H crosses the verdict's
/// threshold (an eigenvalue counts as positive above `eigen_tolerance · max|λ|`): above it
/// on the stable side, not above it on the other, and equal to it within the bracket.
fn assert_eigenvalue_crosses_the_threshold(b: &Boundaries) {
    let tol = Options::default().eigen_tolerance;
    for edge in &b.boundaries {
        let (lo, hi) = (
            edge.below.eigenvalues.unwrap(),
            edge.above.eigenvalues.unwrap(),
        );
        let margin = |l: [f64; 3]| l[0] - tol * l[2].abs();
        assert!((margin(lo) > 0.0) != (margin(hi) > 0.0), "{lo:?} {hi:?}");
        assert!(margin(lo).abs() < 1e-11 * lo[2], "{lo:?}");
        assert!(margin(hi).abs() < 1e-11 * hi[2], "{hi:?}");
        let stable_side = if edge.below.state == State::Stable {
            lo
        } else {
            hi
        };
        assert!(margin(stable_side) > 0.0);
    }
}

#[test]
fn example_1_holds_objects_up_to_about_2_2_grams() {
    // theory-notes: the rotational eigenvalue turns negative above m_o ≈ 2.2 g.
    let b = search(&example("yamada-example-1.toml"), "object.mass", 0.0, 0.01);
    assert_eq!((b.at_lower, b.at_upper), (State::Stable, State::Unstable));
    assert_eq!(b.boundaries.len(), 1);
    let edge = &b.boundaries[0];
    assert!((edge.value - 0.0022).abs() < 0.0001, "{}", edge.value);
    assert!(edge.above.value - edge.below.value <= 0.01 * 1e-12 * 1.01);
    assert_eq!(edge.below.state, State::Stable);
    assert!(edge.below.reasons.is_empty());
    assert_eq!(edge.above.state, State::Unstable);
    assert_eq!(edge.above.reasons[0].code, "non_positive_eigenvalue");
    assert_eigenvalue_crosses_the_threshold(&b);
}

#[test]
fn examples_3_and_4_fail_near_the_masses_of_the_theory_notes() {
    // theory-notes: Examples 3 and 4 become unstable near 0.93 kg and 0.78 kg.
    for (name, limit) in [
        ("yamada-example-3.toml", 0.93),
        ("yamada-example-4.toml", 0.78),
    ] {
        let b = search(&example(name), "object.mass", 0.0, 2.0);
        assert_eq!(b.boundaries.len(), 1, "{name}");
        let edge = &b.boundaries[0];
        assert!((edge.value - limit).abs() < 0.01, "{name}: {}", edge.value);
        assert_eq!(edge.below.state, State::Stable, "{name}");
        assert_eq!(edge.above.state, State::Unstable, "{name}");
        assert_eigenvalue_crosses_the_threshold(&b);
    }
}

#[test]
fn example_1_without_gravity_is_stable_below_a_grip_of_about_10_01_newtons() {
    // theory-notes: the critical grip at m_o = 0 is ≈ 10.01 N.
    let mut file = example("yamada-example-1.toml");
    file.set("object.mass", 0.0).unwrap();
    let b = search(&file, "forces.grip", 5.0, 15.0);
    assert_eq!(b.boundaries.len(), 1);
    let edge = &b.boundaries[0];
    assert!((edge.value - 10.01).abs() < 0.005, "{}", edge.value);
    assert_eq!(
        (edge.below.state, edge.above.state),
        (State::Stable, State::Unstable)
    );
    assert_eigenvalue_crosses_the_threshold(&b);
}

#[test]
fn the_boundary_lies_where_a_fine_sweep_changes_its_verdict() {
    let file = example("yamada-example-3.toml");
    let b = search(&file, "object.mass", 0.0, 2.0);
    let x = b.boundaries[0].value;
    let mut probe = file.clone();
    for (value, stable) in [(x - 1e-9, true), (x + 1e-9, false)] {
        probe.set("object.mass", value).unwrap();
        let a = probe.analyse(&Options::default()).unwrap();
        assert_eq!(a.stable(), stable, "{value}");
    }
    // Searching the interval the other way round gives the same boundary.
    let back = search(&file, "object.mass", 2.0, 0.0);
    assert_eq!(back.boundaries.len(), 1);
    assert!((back.boundaries[0].value - x).abs() <= 2e-12 * 2.0);
}

#[test]
fn a_stable_interval_has_no_boundary() {
    let b = search(&example("yamada-example-2.toml"), "object.mass", 0.0, 1.0);
    assert_eq!((b.at_lower, b.at_upper), (State::Stable, State::Stable));
    assert!(b.boundaries.is_empty());
    assert_eq!(b.evaluations, BoundaryOptions::default().samples);
}

#[test]
fn invalid_values_are_a_state_with_their_own_boundary() {
    // Negative masses are invalid: the boundary sits at 0 and says why.
    let b = search(
        &example("yamada-example-1.toml"),
        "object.mass",
        -0.001,
        0.001,
    );
    assert_eq!((b.at_lower, b.at_upper), (State::Invalid, State::Stable));
    assert_eq!(b.boundaries.len(), 1);
    let edge = &b.boundaries[0];
    assert!(edge.value.abs() < 1e-14, "{}", edge.value);
    assert_eq!(edge.below.state, State::Invalid);
    assert!(edge.below.eigenvalues.is_none());
    assert!(edge.below.reasons[0]
        .message
        .contains("object mass must be >= 0"));
}

#[test]
fn three_verdicts_between_two_samples_give_two_boundaries() {
    // With only the two ends sampled, the bisection meets the stable range between the
    // invalid negative masses and the unstable heavy ones, and locates both ends of it.
    let options = BoundaryOptions {
        samples: 2,
        ..BoundaryOptions::default()
    };
    let file = example("yamada-example-1.toml");
    let b = stability_boundaries(&file, "object.mass", -0.004, 0.01, &options).unwrap();
    let states: Vec<(State, State)> = b
        .boundaries
        .iter()
        .map(|e| (e.below.state, e.above.state))
        .collect();
    assert_eq!(
        states,
        [
            (State::Invalid, State::Stable),
            (State::Stable, State::Unstable)
        ]
    );
    assert!(b.boundaries[0].value.abs() < 1e-13);
    let reference = search(&file, "object.mass", 0.0, 0.01).boundaries[0].value;
    assert!((b.boundaries[1].value - reference).abs() < 1e-13);
}

#[test]
fn bad_arguments_are_errors_naming_the_key() {
    let file = example("yamada-example-1.toml");
    let run = |key: &str, from: f64, to: f64, samples: usize, tolerance: f64| {
        let options = BoundaryOptions {
            samples,
            tolerance,
            ..BoundaryOptions::default()
        };
        stability_boundaries(&file, key, from, to, &options).unwrap_err()
    };
    let e = run("object.mas", 0.0, 1.0, 65, 1e-12);
    assert_eq!(e.key, "object.mas");
    assert!(e.reason.contains("did you mean `mass`"), "{}", e.reason);
    for (from, to) in [(1.0, 1.0), (f64::NAN, 1.0), (0.0, f64::INFINITY)] {
        let e = run("object.mass", from, to, 65, 1e-12);
        assert!(
            e.reason.contains("two different finite ends"),
            "{}",
            e.reason
        );
    }
    for samples in [0, 1, graspstab_core::boundary::MAX_SAMPLES + 1] {
        assert!(run("object.mass", 0.0, 1.0, samples, 1e-12)
            .reason
            .contains("the samples must be from 2 to"));
    }
    assert!(run("object.mass", -1e308, 1e308, 65, 1e-12)
        .reason
        .contains("too wide"));
    assert!(run("object.mass", 0.0, 1.0, 65, 0.0)
        .reason
        .contains("tolerance"));
}
