//! Finger placement on seeded random fingers, checked against an independent forward
//! kinematics (a chain of 3×3 homogeneous matrices written here, eq 3 / Table 2) and an
//! independent multi-start solver (finite-difference Jacobians, Levenberg-Marquardt, and
//! projected-gradient descent along the closure for redundant fingers).
//!
//! Reachable cases are built backwards from a random posture: the contact frame there
//! gives the target point and normal. θ_k is kept (given) in half of the round-tip cases,
//! solved in the others. Every placed posture must put the contact on the target with
//! the normals opposed (residual ≤ 1e-12 m), be the nearest posture by the metric
//! Σ((x − x⁰)/w)² (no posture found by the independent search is nearer), and unreachable
//! targets must give the error, never a posture. `GRASPSTAB_RANDOM_CASES=N` runs N
//! reachable cases instead of 520.

#[path = "support/placement.rs"]
mod support;

use std::f64::consts::PI;

use graspstab::placement::{PlaceOptions, PlacementError, Placer, Target, TipAngle};
use nalgebra::Vector2;
use support::*;

#[test]
fn random_placements_touch_the_target_and_are_the_nearest_posture() {
    let mut rng = Rng(20_260_013);
    let mut placer = Placer::new(PlaceOptions::default());
    let (mut cases, mut redundant, mut short, mut solved_tip, mut prismatic) = (0, 0, 0, 0, 0);
    let (mut independent_found, mut worst_residual) = (0, 0.0_f64);
    // Postures nearer than the placement: the built one, or one of the independent search.
    let mut misses: Vec<String> = Vec::new();
    let wanted = std::env::var("GRASPSTAB_RANDOM_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(520);
    while cases < wanted {
        let (spec, truth, guess) = random_case(&mut rng, false);
        let n = spec.joints.len();
        let target = target_of(&spec, &truth);
        // A kept θ_k is the posture's own; a solved one starts from the guess.
        let theta = if spec.free_tip { guess[n] } else { truth[n] };
        let finger = spec.finger(&guess, theta);
        let tip = if spec.free_tip {
            TipAngle::Solve
        } else {
            TipAngle::Keep
        };
        let placed = placer
            .place(&finger, &target, tip)
            .unwrap_or_else(|e| panic!("case {cases}: {spec:?} from {guess:?}: {e}"));
        worst_residual = worst_residual.max(placed.residual);
        let x = check_placement(&spec, &placed, &guess, theta, &target);
        let ours = spec.metric(&x, &guess);
        // The posture the case was built from touches too: it cannot be nearer.
        let m = spec.unknowns();
        let built = spec.metric(&truth[..m], &guess);
        if built < ours - 1e-9 * (1.0 + ours) {
            misses.push(format!("case {cases}: {spec:?} from {guess:?}: the built posture {truth:?} (metric {built}) is nearer than {x:?} ({ours})"));
        }
        let starts = if m > 3 { 12 } else { 40 };
        if let Some((theirs, y)) =
            independent_nearest(&spec, &guess, theta, &target, &mut rng, starts)
        {
            independent_found += 1;
            if theirs < ours - 1e-8 * (1.0 + ours) {
                misses.push(format!("case {cases}: {spec:?} from {guess:?}: independent posture {y:?} (metric {theirs}) is nearer than {x:?} ({ours})"));
            }
        }
        cases += 1;
        redundant += usize::from(m > 3);
        short += usize::from(m < 3);
        solved_tip += usize::from(spec.free_tip);
        prismatic += usize::from(spec.joints.iter().any(|j| j.0));
    }
    println!(
        "{cases} cases: {redundant} redundant, {short} with fewer than 3 unknowns, {solved_tip} with θ_k solved, \
         {prismatic} with a prismatic joint; independent search found a posture in {independent_found}; \
         worst residual {worst_residual:e} m"
    );
    assert!(
        misses.is_empty(),
        "{} of {cases} placements are not the nearest posture; the first: {}",
        misses.len(),
        misses[0]
    );
    assert!(redundant > 100 && short > 20 && solved_tip > 100 && prismatic > 100);
    assert!(independent_found > 400);
}

#[test]
fn targets_beyond_reach_give_the_error_with_the_distance_left() {
    let mut rng = Rng(13_000_002);
    let mut placer = Placer::new(PlaceOptions::default());
    for case in 0..100 {
        let (spec, truth, guess) = random_case(&mut rng, true);
        let n = spec.joints.len();
        let base = Vector2::new(spec.base[0], spec.base[1]);
        let reach = spec.reach();
        let direction = rng.uniform(-PI, PI);
        let distance = reach + rng.uniform(0.001, 0.05);
        let target = Target {
            point: base + distance * Vector2::new(direction.cos(), direction.sin()),
            normal: Vector2::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)),
            size: spec.size,
        };
        let theta = if spec.free_tip { guess[n] } else { truth[n] };
        let finger = spec.finger(&guess, theta);
        let tip = if spec.free_tip {
            TipAngle::Solve
        } else {
            TipAngle::Keep
        };
        match placer.place(&finger, &target, tip) {
            Err(PlacementError::Unreachable {
                finger,
                distance: left,
            }) => {
                assert_eq!(finger, "random");
                assert!(
                    left >= distance - reach - 1e-12 && left.is_finite(),
                    "case {case}: distance left {left} below the bound {}",
                    distance - reach
                );
            }
            other => panic!(
                "case {case}: a target {distance} m away with reach {reach} m gave {other:?}"
            ),
        }
    }
}

#[test]
fn perturbed_targets_of_short_fingers_are_errors_or_true_placements() {
    // Two joints and a kept θ_k (or a frame tip): 2 unknowns for 3 conditions. Turning the
    // normal of a reachable target makes it unreachable except by coincidence; whatever
    // the answer, a posture must touch, and an error must agree with the independent search.
    let mut rng = Rng(13_000_003);
    let mut placer = Placer::new(PlaceOptions::default());
    let (mut errors, mut placed_count) = (0, 0);
    let mut case = 0;
    while errors + placed_count < 100 {
        let (mut spec, truth, guess) = random_case(&mut rng, false);
        spec.joints.truncate(2);
        spec.free_tip = false;
        let n = 2;
        let truth = [truth[0], truth[1], truth[truth.len() - 1]];
        let mut target = target_of(&spec, &truth);
        let turn = rng.uniform(0.05, 0.5) * if rng.chance(0.5) { 1.0 } else { -1.0 };
        let (s, c) = turn.sin_cos();
        target.normal = Vector2::new(
            c * target.normal.x - s * target.normal.y,
            s * target.normal.x + c * target.normal.y,
        );
        let finger = spec.finger(&guess[..n], truth[n]);
        match placer.place(&finger, &target, TipAngle::Keep) {
            Ok(placed) => {
                check_placement(&spec, &placed, &guess, truth[n], &target);
                placed_count += 1;
            }
            Err(PlacementError::Unreachable { distance, .. }) => {
                assert!(distance > 1e-12 && distance.is_finite());
                let found =
                    independent_nearest(&spec, &guess[..n], truth[n], &target, &mut rng, 40);
                assert!(
                    found.is_none(),
                    "case {case}: the independent search places {spec:?}: {found:?}"
                );
                errors += 1;
            }
            Err(e) => panic!("case {case}: {e}"),
        }
        case += 1;
    }
    println!("{errors} unreachable, {placed_count} placed");
    assert!(errors > 80);
}
