//! Stability boundaries (`boundary::stability_boundaries`): the limits that docs/theory.md
//! gives for the paper's examples, the eigenvalue crossing zero there, agreement with a
//! fine sweep, invalid ranges, three verdicts within one sample spacing, bad arguments,
//! and on seeded random grasps every boundary against evaluations of its two sides.

mod file_support;
mod support {
    pub mod random;
}

use graspstab_core::boundary::{stability_boundaries, Boundaries, BoundaryOptions, State};
use graspstab_core::file::{grasp_to_toml, load, parse_str, ForcesMode, GraspFile};
use graspstab_core::Options;
use support::random::{campaign_cases, seeded, Spec};

fn example(name: &str) -> GraspFile {
    load(&file_support::example(name)).unwrap()
}

fn search(file: &GraspFile, key: &str, from: f64, to: f64) -> Boundaries {
    stability_boundaries(file, key, from, to, &BoundaryOptions::default()).unwrap()
}

/// At a stable/unstable boundary the smallest *scaled* eigenvalue crosses the verdict's
/// threshold (a scaled eigenvalue counts as positive above `eigen_tolerance · max|λ̃|`):
/// above it on the stable side, not above it on the other, and equal to it within the
/// bracket.
fn assert_eigenvalue_crosses_the_threshold(b: &Boundaries) {
    let tol = Options::default().eigen_tolerance;
    for edge in &b.boundaries {
        let (lo, hi) = (
            edge.below.scaled_eigenvalues.unwrap(),
            edge.above.scaled_eigenvalues.unwrap(),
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
    // docs/theory.md: the rotational eigenvalue turns negative above m_o ≈ 2.2 g.
    let b = search(&example("yamada-example-1.toml"), "object.mass", 0.0, 0.01);
    assert_eq!((b.at_lower, b.at_upper), (State::Stable, State::Unstable));
    assert_eq!(b.boundaries.len(), 1);
    let edge = &b.boundaries[0];
    assert!((edge.value - 0.0022).abs() < 0.0001, "{}", edge.value);
    assert!(edge.above.value - edge.below.value <= 0.01 * 1e-12 * 1.01);
    assert_eq!(edge.below.state, State::Stable);
    assert!(edge.below.reasons.is_empty());
    assert_eq!(edge.above.state, State::Unstable);
    // Within the bracket the margin is at the threshold: positive but below it, or <= 0.
    assert!(
        ["non_positive_eigenvalue", "eigenvalue_below_tolerance"]
            .contains(&edge.above.reasons[0].code),
        "{:?}",
        edge.above.reasons
    );
    assert_eigenvalue_crosses_the_threshold(&b);
}

#[test]
fn examples_3_and_4_fail_near_0_93_and_0_78_kilograms() {
    // docs/theory.md: Examples 3 and 4 become unstable near 0.93 kg and 0.78 kg.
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
    // docs/theory.md: the critical grip at m_o = 0 is ≈ 10.01 N.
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

/// The verdict of `file` with `key` set to `value`, evaluated on its own.
fn state_at(file: &GraspFile, key: &str, value: f64) -> State {
    let mut f = file.clone();
    if f.set(key, value).is_err() {
        return State::Invalid;
    }
    match f.analyse(&Options::default()) {
        Ok(a) if a.stable() => State::Stable,
        Ok(_) => State::Unstable,
        Err(_) => State::Invalid,
    }
}

/// On random 2-4 finger grasps in balance mode (100 by default, `GRASPSTAB_RANDOM_CASES`
/// for more; 400 gave 800 searches and 751 boundaries), over the object mass and the
/// grip: the boundaries are ordered, each side's state is what evaluating that side's
/// value alone gives, the states chain from `at_lower` to `at_upper`, and each boundary
/// lies within its bracket.
#[test]
fn boundaries_of_random_grasps_agree_with_evaluations_of_their_sides() {
    let mut boundaries = 0;
    for seed in 0..campaign_cases(100) {
        let grasp = seeded(seed, &Spec::default());
        let text = grasp_to_toml(&grasp, ForcesMode::Balance { grip: 10.0 });
        let file = parse_str(&text, "random.toml").unwrap();
        for (key, from, to) in [("object.mass", 0.0, 3.0), ("forces.grip", 0.5, 60.0)] {
            let b = search(&file, key, from, to);
            let mut state = b.at_lower;
            let mut last = f64::NEG_INFINITY;
            for edge in &b.boundaries {
                let what = format!("seed {seed}, {key} = {}", edge.value);
                assert!(edge.value >= last, "{what}: out of order");
                assert!(edge.below.value <= edge.value && edge.value <= edge.above.value);
                assert_eq!(edge.below.state, state, "{what}");
                assert_ne!(edge.below.state, edge.above.state, "{what}");
                assert_eq!(
                    state_at(&file, key, edge.below.value),
                    edge.below.state,
                    "{what}"
                );
                assert_eq!(
                    state_at(&file, key, edge.above.value),
                    edge.above.state,
                    "{what}"
                );
                (state, last) = (edge.above.state, edge.value);
                boundaries += 1;
            }
            assert_eq!(state, b.at_upper, "seed {seed}, {key}");
        }
    }
    assert!(boundaries > 0);
}

#[test]
fn intervals_near_the_largest_float_stay_inside_their_ends() {
    // Found by the fuzzer: the width (finite) times the sample index overflowed to inf,
    // and so did the bisection's `below + above` for two ends near -f64::MAX.
    let file = example("yamada-example-1.toml");
    let options = BoundaryOptions {
        samples: 8,
        tolerance: 1e-3,
        ..BoundaryOptions::default()
    };
    for (from, to) in [
        (-1.7e308, 0.04),
        (-f64::MAX, -0.5 * f64::MAX),
        (0.9 * f64::MAX, f64::MAX),
    ] {
        let b = stability_boundaries(&file, "object.mass", from, to, &options).unwrap();
        for edge in &b.boundaries {
            for v in [edge.value, edge.below.value, edge.above.value] {
                assert!(
                    v.is_finite() && from <= v && v <= to,
                    "{v} in [{from}, {to}]"
                );
            }
            assert_ne!(edge.below.state, edge.above.state);
        }
    }
    // The negative masses are invalid, the small positive ones stable: one boundary, at 0
    // within the bracket's width (1e-3 of 1.7e308).
    let b = stability_boundaries(&file, "object.mass", -1.7e308, 0.002, &options).unwrap();
    assert_eq!((b.at_lower, b.at_upper), (State::Invalid, State::Stable));
    assert_eq!(b.boundaries.len(), 1);
    assert!(b.boundaries[0].value.abs() <= 1.7e305);
}
