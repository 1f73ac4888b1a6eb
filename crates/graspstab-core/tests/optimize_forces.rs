//! The force optimiser (`graspstab_core::optimize`): its optimum is feasible by the
//! analysis' own tests, no feasible point nearby is better, the min-grip mode finds the
//! least squeeze, interior optima are found, and infeasible problems name the binding
//! constraint.
#![cfg(all(feature = "optimize", feature = "toml"))]

mod file_support;
#[path = "support/random.rs"]
mod random;

use file_support::example;
use graspstab_core::analysis::{analyse, Options};
use graspstab_core::file::load;
use graspstab_core::forces::balance;
use graspstab_core::model::{ContactModel, Grasp};
use graspstab_core::optimize::pieces::FingerPieces;
use graspstab_core::optimize::{
    margin_at_own_forces, optimize, ForceOptimum, Objective, OptimizeError, OptimizeOptions,
    DEFAULT_FRICTION,
};
use nalgebra::{DMatrix, DVector, Vector2};
use random::Rng;

fn grasp(name: &str) -> Grasp {
    load(&example(name)).unwrap().grasp
}

/// The grasps every property is checked on: the paper's Examples 1-6 and the repository's
/// other examples (three joints, n joints, three fingers with friction).
const EXAMPLES: [&str; 9] = [
    "yamada-example-1.toml",
    "yamada-example-2.toml",
    "yamada-example-3.toml",
    "yamada-example-4.toml",
    "yamada-example-5.toml",
    "yamada-example-6.toml",
    "three-finger-prismatic.toml",
    "four-joint-redundant.toml",
    "two-joint-fingers.toml",
];

/// The options of these tests: the defaults without friction cones where a contact gives
/// no `friction` (μ = ∞, the paper's rolling contact), so that they test the SDP of the
/// paper's model; the cones of the default μ are tested on their own below.
fn unconstrained() -> OptimizeOptions {
    OptimizeOptions {
        friction: f64::INFINITY,
        ..OptimizeOptions::default()
    }
}

/// What "to solver tolerance" means for a margin: the solver's relative tolerance (1e-8)
/// is relative to the size of the matrix inequality, whose scale is the largest scaled
/// eigenvalue; 1e-6 of that leaves room for the polish.
fn margin_tolerance(r: &ForceOptimum) -> f64 {
    1e-6 * r.analysis.scaled_eigenvalues.amax().max(1.0)
}

/// Bounds, cones and torque limits at `forces`, each within `slack` (N, or N·m for
/// torques); the first violation.
fn violation(
    g: &Grasp,
    forces: &[Vector2<f64>],
    o: &OptimizeOptions,
    slack: f64,
) -> Option<String> {
    let mut t = g.clone();
    for (f, v) in t.fingers.iter_mut().zip(forces) {
        f.contact.force = *v;
    }
    let a = analyse(&t, &Options::default()).unwrap();
    for (k, (f, v)) in g.fingers.iter().zip(forces).enumerate() {
        if -v.x < o.f_min - slack || -v.x > o.f_max + slack {
            return Some(format!("finger {k}: normal force {}", -v.x));
        }
        if f.contact.model == ContactModel::Sliding && v.y != 0.0 {
            return Some(format!("finger {k}: sliding with f_y = {}", v.y));
        }
        if let Some(mu) = f.contact.friction {
            if v.y.abs() > mu * -v.x + slack {
                return Some(format!("finger {k}: outside its cone"));
            }
        }
        for (j, joint) in f.joints.iter().enumerate() {
            if let Some(limit) = joint.torque_limit {
                if a.fingers[k].joint_torques[j].abs() > limit + slack {
                    return Some(format!("finger {k} joint {j}: torque"));
                }
            }
        }
    }
    None
}

/// The margin at `forces` (the analysis' own), and whether the analysis says equilibrium.
fn margin_at(g: &Grasp, forces: &[Vector2<f64>], length: f64) -> (f64, bool) {
    let mut t = g.clone();
    for (f, v) in t.fingers.iter_mut().zip(forces) {
        f.contact.force = *v;
    }
    let a = analyse(
        &t,
        &Options {
            length: Some(length),
            ..Options::default()
        },
    )
    .unwrap();
    (a.margin(), a.equilibrium)
}

/// An orthonormal basis of the force changes that keep the object in equilibrium (the
/// null space of Σ_k G_k(Δf_k) = 0, sliding f_y fixed at 0), one column per direction,
/// with the variable layout (f_x, f_y per rolling finger) mapped back to forces.
fn equilibrium_directions(g: &Grasp) -> (DMatrix<f64>, Vec<(usize, Option<usize>)>) {
    let mut layout = Vec::new();
    let mut n = 0;
    for f in &g.fingers {
        let iy = (f.contact.model == ContactModel::Rolling).then_some(n + 1);
        layout.push((n, iy));
        n += 1 + iy.is_some() as usize;
    }
    let mut e = DMatrix::zeros(3, n);
    for (k, f) in g.fingers.iter().enumerate() {
        let p = FingerPieces::new(g, f).unwrap();
        let (ix, iy) = layout[k];
        for r in 0..3 {
            e[(r, ix)] = p.wrench[1][r];
            if let Some(iy) = iy {
                e[(r, iy)] = p.wrench[2][r];
            }
        }
    }
    // Householder QR of Eᵀ padded to n × n: the last n − 3 columns of Q span the null
    // space of E (E has rank 3 on every grasp here).
    let mut padded = DMatrix::zeros(n, n);
    padded.view_mut((0, 0), (n, 3)).copy_from(&e.transpose());
    let q = padded.qr().q();
    let null = q.columns(3, n - 3).into_owned();
    assert!((&e * &null).amax() < 1e-12 * e.amax());
    (null, layout)
}

fn moved(
    base: &[Vector2<f64>],
    layout: &[(usize, Option<usize>)],
    delta: &DVector<f64>,
) -> Vec<Vector2<f64>> {
    base.iter()
        .zip(layout)
        .map(|(f, (ix, iy))| f + Vector2::new(delta[*ix], iy.map_or(0.0, |i| delta[i])))
        .collect()
}

#[test]
fn the_optimum_is_feasible_by_the_analysis_own_tests_and_its_margin_is_the_solvers() {
    let o = unconstrained();
    for name in EXAMPLES {
        let g = grasp(name);
        let r = optimize(&g, &o).unwrap();
        assert_eq!(r.solver.status, "solved", "{name}");
        assert!(
            r.analysis.equilibrium,
            "{name}: not in equilibrium by eval's test"
        );
        assert_eq!(violation(&g, &r.forces, &o, 1e-9), None, "{name}");
        let tol = margin_tolerance(&r);
        assert!(
            (r.margin - r.solver_margin).abs() <= tol,
            "{name}: eval margin {} vs solver {} (tol {tol:e})",
            r.margin,
            r.solver_margin
        );
        // The written-back grasp is the one analysed.
        let again = analyse(
            &r.grasp,
            &Options {
                length: Some(r.length),
                ..Options::default()
            },
        )
        .unwrap();
        assert_eq!(again.margin(), r.margin, "{name}");
        assert!(
            r.margin > 0.0 && r.analysis.stable(),
            "{name}: {:?}",
            r.analysis.reasons
        );
        // Never worse than the file's own forces (which lie within the default bounds).
        let own = margin_at_own_forces(&g, r.length).unwrap();
        assert!(r.margin >= own - tol, "{name}: {} < file {own}", r.margin);
    }
}

#[test]
fn no_feasible_point_nearby_raises_the_margin() {
    let mut rng = Rng::new(16);
    let o = unconstrained();
    for name in [
        "yamada-example-1.toml",
        "three-finger-prismatic.toml",
        "four-joint-redundant.toml",
    ] {
        let g = grasp(name);
        let r = optimize(&g, &o).unwrap();
        let tol = margin_tolerance(&r);
        let (dirs, layout) = equilibrium_directions(&g);
        let (mut tried, mut feasible) = (0, 0);
        let mut best = f64::NEG_INFINITY;
        while feasible < 1000 {
            tried += 1;
            assert!(tried < 100_000, "{name}: too few feasible perturbations");
            let size = 10f64.powf(rng.range(-4.0, 0.0));
            let c = DVector::from_fn(dirs.ncols(), |_, _| rng.range(-1.0, 1.0));
            let delta = &dirs * c.normalize() * size;
            let forces = moved(&r.forces, &layout, &delta);
            if violation(&g, &forces, &o, 0.0).is_some() {
                continue;
            }
            feasible += 1;
            let (m, eq) = margin_at(&g, &forces, r.length);
            assert!(eq, "{name}: a perturbation left equilibrium");
            best = best.max(m);
            assert!(
                m <= r.margin + tol,
                "{name}: {m} > optimum {} at {forces:?}",
                r.margin
            );
        }
        eprintln!(
            "{name}: 1000 feasible of {tried} perturbations, best {best:.9e} <= optimum {:.9e}",
            r.margin
        );
    }
}

#[test]
fn a_fine_grip_scan_of_example_1_is_never_better_than_the_optimum() {
    let g = grasp("yamada-example-1.toml");
    let o = unconstrained();
    let r = optimize(&g, &o).unwrap();
    let tol = margin_tolerance(&r);
    let mut best = (f64::NEG_INFINITY, 0.0);
    for i in 0..=2000 {
        let grip = o.f_min + (o.f_max - o.f_min) * i as f64 / 2000.0;
        let mut t = g.clone();
        balance(&mut t, grip).unwrap();
        let m = analyse(
            &t,
            &Options {
                length: Some(r.length),
                ..Options::default()
            },
        )
        .unwrap()
        .margin();
        if m > best.0 {
            best = (m, grip);
        }
        assert!(m <= r.margin + tol, "grip {grip}: {m} > {}", r.margin);
    }
    // The scan's best is the least grip, and the optimum is that point.
    assert_eq!(best.1, o.f_min);
    assert!((best.0 - r.margin).abs() <= tol, "{best:?} vs {}", r.margin);
}

#[test]
fn three_fingers_have_an_interior_optimum_on_the_friction_cones() {
    // Friction cones bind (fingers 1, 2) and the flat contact of finger 2 is pressed above
    // f_min: the most stable forces are not the least squeeze.
    let g = grasp("three-finger-prismatic.toml");
    let o = unconstrained();
    let r = optimize(&g, &o).unwrap();
    let codes: Vec<_> = r.active.iter().map(|a| a.code()).collect();
    assert!(codes.contains(&"friction_cone"), "{codes:?}");
    assert!(
        r.forces.iter().any(|f| -f.x > o.f_min + 0.1),
        "{:?}",
        r.forces
    );
    let least = optimize(
        &g,
        &OptimizeOptions {
            objective: Objective::MinGrip { margin: f64::MIN },
            ..o
        },
    )
    .unwrap();
    assert!(least.least_squeeze);
    eprintln!(
        "three fingers: optimum {:.6e} N/m at total {:.4} N; least squeeze {:.6e} N/m at {:.4} N",
        r.margin, r.total_normal_force, least.margin, least.total_normal_force
    );
    assert!(
        r.margin > least.margin + 100.0 * margin_tolerance(&r),
        "{} vs {}",
        r.margin,
        least.margin
    );
}

#[test]
fn min_grip_finds_the_least_squeeze_with_the_margin() {
    let g = grasp("three-finger-prismatic.toml");
    let o = unconstrained();
    let best = optimize(&g, &o).unwrap();
    let least = optimize(
        &g,
        &OptimizeOptions {
            objective: Objective::MinGrip { margin: f64::MIN },
            ..o
        },
    )
    .unwrap();
    // Binding: a margin between the least squeeze's and the best.
    let want = 0.5 * (least.margin + best.margin);
    let r = optimize(
        &g,
        &OptimizeOptions {
            objective: Objective::MinGrip { margin: want },
            ..o
        },
    )
    .unwrap();
    assert!(!r.least_squeeze);
    assert!(
        r.active.contains(&graspstab_core::optimize::Active::Margin),
        "{:?}",
        r.active
    );
    // The polish moves the forces onto the active bounds by up to 1e-6 of f_max, which
    // moves this steep margin (≈ 60 N/m per N here) by up to ~1e-5 of its scale.
    let polish_tolerance = 10.0 * margin_tolerance(&r);
    eprintln!(
        "min grip: margin {} for {want} (tolerance {polish_tolerance:e})",
        r.margin
    );
    assert!(
        (r.margin - want).abs() <= polish_tolerance,
        "{} vs {want}",
        r.margin
    );
    assert!(r.analysis.equilibrium);
    assert_eq!(violation(&g, &r.forces, &o, 1e-9), None);
    assert!(r.total_normal_force > least.total_normal_force);
    // No feasible forces with less total normal force reach the margin. Sampled in the
    // lighter part of the feasible set: points between the least squeeze and the result
    // (feasible by convexity, and lighter), moved a little along the equilibrium directions.
    let (dirs, layout) = equilibrium_directions(&g);
    let mut rng = Rng::new(3);
    let mut lighter = 0;
    for _ in 0..20_000 {
        let s = rng.range(0.0, 1.0);
        let base: Vec<Vector2<f64>> = least
            .forces
            .iter()
            .zip(&r.forces)
            .map(|(a, b)| a + (b - a) * s)
            .collect();
        let c = DVector::from_fn(dirs.ncols(), |_, _| rng.range(-1.0, 1.0));
        let delta = &dirs * c.normalize() * 10f64.powf(rng.range(-7.0, -2.0));
        let forces = moved(&base, &layout, &delta);
        let total: f64 = forces.iter().map(|f| -f.x).sum();
        if total >= r.total_normal_force || violation(&g, &forces, &o, 0.0).is_some() {
            continue;
        }
        lighter += 1;
        let (m, _) = margin_at(&g, &forces, r.length);
        assert!(
            m < want + polish_tolerance,
            "{m} >= {want} with {total} < {}",
            r.total_normal_force
        );
    }
    assert!(lighter >= 1000, "only {lighter} lighter feasible samples");
    // Not binding: Example 1 is most stable at the least squeeze, so any margin below its
    // optimum is met by the least-squeeze forces (a linear program), and says so.
    let g1 = grasp("yamada-example-1.toml");
    let best1 = optimize(&g1, &o).unwrap();
    let r1 = optimize(
        &g1,
        &OptimizeOptions {
            objective: Objective::MinGrip {
                margin: 0.5 * best1.margin,
            },
            ..o
        },
    )
    .unwrap();
    assert!(r1.least_squeeze);
    assert!(!r1
        .active
        .contains(&graspstab_core::optimize::Active::Margin));
    assert!(
        (r1.total_normal_force - 2.0 * o.f_min).abs() < 1e-9,
        "{}",
        r1.total_normal_force
    );
    assert!(r1.margin >= 0.5 * best1.margin);
    // Unreachable: more than the best margin.
    let err = optimize(
        &g1,
        &OptimizeOptions {
            objective: Objective::MinGrip {
                margin: 2.0 * best1.margin,
            },
            ..o
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            OptimizeError::Infeasible {
                constraint: "margin",
                ..
            }
        ),
        "{err}"
    );
}

fn infeasible(g: &Grasp, o: &OptimizeOptions) -> (&'static str, String) {
    match optimize(g, o) {
        Err(OptimizeError::Infeasible {
            constraint,
            message,
        }) => (constraint, message),
        other => panic!("expected an infeasible problem, got {other:?}"),
    }
}

#[test]
fn infeasible_problems_name_the_binding_constraint() {
    let o = unconstrained();
    // Sliding fingers under gravity.
    let mut g = grasp("yamada-example-1-sliding.toml");
    g.object.mass = 0.5;
    let (c, m) = infeasible(&g, &o);
    assert_eq!(c, "sliding_fingers", "{m}");
    assert!(m.contains("sliding fingers cannot hold the weight"), "{m}");
    // A cone too narrow: f_y = 2.45 N needs -f_x >= 24.5 N at mu = 0.1, above f_max.
    let mut g = grasp("yamada-example-1.toml");
    for f in &mut g.fingers {
        f.contact.friction = Some(0.1);
    }
    let (c, m) = infeasible(&g, &OptimizeOptions { f_max: 20.0, ..o });
    assert_eq!(c, "friction_cone", "{m}");
    assert!(m.contains("friction cones"), "{m}");
    // ... which a larger f_max allows.
    let r = optimize(&g, &OptimizeOptions { f_max: 30.0, ..o }).unwrap();
    assert!(
        r.forces.iter().all(|f| -f.x >= 24.5 - 1e-9),
        "{:?}",
        r.forces
    );
    assert!(r.active.iter().any(|a| a.code() == "friction_cone"));
    // A torque limit: finger-2's first joint holds at most 1 mN·m.
    let mut g = grasp("yamada-example-1.toml");
    g.fingers[1].joints[0].torque_limit = Some(1e-3);
    let (c, m) = infeasible(&g, &o);
    assert_eq!(c, "torque_limit", "{m}");
    assert!(m.contains("torque limit of finger-2 joint 1"), "{m}");
}

#[test]
fn a_torque_limit_that_binds_is_active_and_held() {
    // Limit each joint of the three-finger grasp in turn to 97 % of what the free optimum
    // needs there: where forces exist (the problem is convex and the free optimum cuts
    // the limit), the new optimum sits on it, within it, in equilibrium, and no better.
    let g0 = grasp("three-finger-prismatic.toml");
    let o = unconstrained();
    let free = optimize(&g0, &o).unwrap();
    let mut solved = 0;
    for k in 0..g0.fingers.len() {
        for j in 0..g0.fingers[k].joints.len() {
            let tau = free.analysis.fingers[k].joint_torques[j];
            let mut g = g0.clone();
            g.fingers[k].joints[j].torque_limit = Some(0.97 * tau.abs());
            let r = match optimize(&g, &o) {
                Ok(r) => r,
                Err(OptimizeError::Infeasible {
                    constraint,
                    message,
                }) => {
                    assert_eq!(constraint, "torque_limit", "{message}");
                    assert!(
                        message.contains(&format!("{} joint {}", g.fingers[k].name, j + 1)),
                        "{message}"
                    );
                    continue;
                }
                Err(e) => panic!("{e}"),
            };
            let side = if tau > 0.0 { 1 } else { -1 };
            let limit = 0.97 * tau.abs();
            let torque = r.analysis.fingers[k].joint_torques[j].abs();
            // On the limit: reported active (the polish then holds it exactly), or within
            // the interior-point solver's slack of it. A weakly binding row (a small
            // multiplier) keeps a slack of several 1e-6 of its scale at tolerance 1e-8,
            // depending on the rounding of the LAPACK kernels (2.4e-6 seen, above the
            // optimiser's 1e-6 activity threshold; 1.08e-5 with the default friction
            // cones in the problem): 1e-4 of the limit counts as on it.
            let active = r
                .active
                .contains(&graspstab_core::optimize::Active::TorqueLimit {
                    finger: k,
                    joint: j,
                    side,
                });
            let on_limit = active || torque >= (1.0 - 1e-4) * limit;
            // Off the limit only where the free optimum was not unique: as good as it.
            assert!(
                on_limit || (r.margin - free.margin).abs() <= margin_tolerance(&free),
                "finger {k} joint {j}: {:?}, torque {torque} of {limit}, {} vs {}",
                r.active,
                r.margin,
                free.margin
            );
            solved += on_limit as usize;
            assert!(torque <= limit + 1e-9);
            assert!(r.analysis.equilibrium);
            assert!(r.margin <= free.margin + margin_tolerance(&free));
        }
    }
    assert!(solved >= 3, "only {solved} joints had an active limit");
}

#[test]
fn a_concave_contact_has_an_interior_optimum_above_the_least_squeeze() {
    // Example 1 holding a concave object (κ_o = −108 1/m at both contacts, 5 mm tips):
    // squeezing first stiffens the rotation, then the translations soften; the optimum is
    // inside the bounds with no constraint active, found without a grip scan.
    let mut g = grasp("yamada-example-1.toml");
    for f in &mut g.fingers {
        f.contact.object_curvature = -108.0;
    }
    let o = unconstrained();
    let r = optimize(&g, &o).unwrap();
    assert!(r.active.is_empty(), "{:?}", r.active);
    let grip = -r.forces[0].x;
    assert!(grip > 2.0 * o.f_min && grip < 0.5 * o.f_max, "{grip}");
    let tol = margin_tolerance(&r);
    let mut best = f64::NEG_INFINITY;
    for i in 0..=1000 {
        let grip = o.f_min + (o.f_max - o.f_min) * i as f64 / 1000.0;
        let mut t = g.clone();
        balance(&mut t, grip).unwrap();
        let m = analyse(
            &t,
            &Options {
                length: Some(r.length),
                ..Options::default()
            },
        )
        .unwrap()
        .margin();
        assert!(m <= r.margin + tol, "grip {grip}: {m} > {}", r.margin);
        best = best.max(m);
    }
    let least = optimize(
        &g,
        &OptimizeOptions {
            objective: Objective::MinGrip { margin: f64::MIN },
            ..o
        },
    )
    .unwrap();
    eprintln!("concave Example 1: optimum {:.6e} N/m at {grip:.4} N; scan best {best:.6e}; least squeeze {:.6e}", r.margin, least.margin);
    assert!(r.margin - best <= tol && best > r.margin - 1e-3 * r.margin);
    assert!(r.margin > 1.02 * least.margin);
}

#[test]
fn bad_options_are_named() {
    let g = grasp("yamada-example-1.toml");
    for (o, name) in [
        (
            OptimizeOptions {
                f_min: 0.0,
                ..Default::default()
            },
            "f_min",
        ),
        (
            OptimizeOptions {
                f_max: 0.5,
                ..Default::default()
            },
            "f_max",
        ),
        (
            OptimizeOptions {
                f_max: f64::INFINITY,
                ..Default::default()
            },
            "f_max",
        ),
        (
            OptimizeOptions {
                length: Some(-1.0),
                ..Default::default()
            },
            "length",
        ),
        (
            OptimizeOptions {
                objective: Objective::MinGrip { margin: f64::NAN },
                ..Default::default()
            },
            "min_grip",
        ),
        (
            OptimizeOptions {
                friction: -0.1,
                ..Default::default()
            },
            "friction",
        ),
        (
            OptimizeOptions {
                friction: f64::NAN,
                ..Default::default()
            },
            "friction",
        ),
    ] {
        match optimize(&g, &o) {
            Err(OptimizeError::InvalidOption { option, .. }) => assert_eq!(option, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn the_default_friction_keeps_every_rolling_force_inside_its_cone() {
    let o = OptimizeOptions::default();
    assert_eq!(o.friction, DEFAULT_FRICTION);
    for name in EXAMPLES {
        let g = grasp(name);
        let r = optimize(&g, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (f, force) in g.fingers.iter().zip(&r.forces) {
            let Some(mu) = f.contact.friction_or(DEFAULT_FRICTION) else {
                continue;
            };
            // The polish puts an active cone row to 1e-11 of f_max (1 + mu).
            assert!(
                force.y.abs() <= mu * -force.x + 1e-9,
                "{name} {}: {force:?} outside mu = {mu}",
                f.name
            );
        }
        assert!(r.analysis.equilibrium, "{name}");
    }
    // Example 1: the weight 4.9 N is carried by f_y = +-2.45 N, so mu = 0.5 needs
    // -f_x >= 4.9 N; the margin falls with the squeeze, so both fingers sit on the cone.
    let g = grasp("yamada-example-1.toml");
    let r = optimize(&g, &o).unwrap();
    for (f, fy) in r.forces.iter().zip([2.45, -2.45]) {
        assert!((f.x + 4.9).abs() < 1e-9 && (f.y - fy).abs() < 1e-9, "{f:?}");
    }
    let note = r.bounds_decide(&g).unwrap();
    assert!(
        note.contains("friction cone") && note.contains("finger-1"),
        "{note}"
    );
    // Without cones the same grasp sits at f_min, and says so.
    let free = optimize(&g, &unconstrained()).unwrap();
    assert!(free.margin > r.margin);
    let note = free.bounds_decide(&g).unwrap();
    assert!(note.contains("your f_min decides"), "{note}");
    // A concave object (the test above) has an interior optimum, inside the cones of
    // mu = 0.5 too (2.45 N over 18 N): no finger on a bound, no sentence.
    let mut g = grasp("yamada-example-1.toml");
    for f in &mut g.fingers {
        f.contact.object_curvature = -108.0;
    }
    let r = optimize(&g, &o).unwrap();
    assert_eq!(r.finger_bounds(), [None, None]);
    assert_eq!(r.bounds_decide(&g), None);
    // Three fingers, friction 0.8 given: right and left on their cones, the thumb on a
    // bound too: said so, naming each finger and its bound.
    let g = grasp("three-finger-prismatic.toml");
    let r = optimize(&g, &o).unwrap();
    let note = r.bounds_decide(&g).unwrap_or_default();
    assert!(
        note.starts_with("every finger sits"),
        "{note} {:?}",
        r.active
    );
    for name in [
        "right on its friction cone",
        "left on its friction cone",
        "thumb",
    ] {
        assert!(note.contains(name), "{note}");
    }
}

#[test]
fn a_mass_typed_in_grams_is_infeasible_inside_the_cones_and_the_error_says_why() {
    let mut g = grasp("yamada-example-1.toml");
    g.object.mass = 500.0;
    let (c, m) = infeasible(&g, &OptimizeOptions::default());
    assert_eq!(c, "friction_cone", "{m}");
    // The weight, the mu assumed and the normal force needed (2450 N / 0.5 = 4900 N).
    for needle in [
        "4.9000e3 N",
        "object.mass = 500 kg",
        "finger-1 mu = 0.5 (assumed)",
        "normal force of 4.9000e3 N",
        "f_max = 100 N",
    ] {
        assert!(m.contains(needle), "missing `{needle}` in {m}");
    }
}
