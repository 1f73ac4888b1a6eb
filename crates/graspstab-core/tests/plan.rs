//! The grasp planner (`graspstab_core::plan`).
//!
//! - Ferrari-Canny ε against hand-computed values: three frictionless fingers on a circle
//!   (ε = 0), three fingers with friction μ on the faces of an equilateral triangle and two
//!   antipodal fingers with friction μ (closed forms derived in the tests), and against a
//!   brute-force facet enumeration on random wrench sets; σ of the grasp matrix against
//!   nalgebra's SVD of the explicit matrix.
//! - On a small grid the plan's best is the best of evaluating every candidate one by one
//!   by an independent route (placement, full geometry check, balance, `analyse`).
//! - The rejection counts add up to the candidates, and each reason comes from a
//!   constructed case.
//! - Example 1's stadium with the tip angles searched finds a margin at least Table 2's
//!   θ = ±45°; refinement never loses.
//! - One and two threads give identical results, with and without a progress hook; the
//!   hook's counts rise to the number of candidates.
//! - What a ranked grasp says of itself: the keys at a bound of their range (Example 1's
//!   corner θ = ±90°), whether its refinement converged, its fragile contacts (a tight
//!   fillet); `distinct` keeps the top list apart.
//! - The planner finds the best grasp of its box: on seeded two-finger problems (Example
//!   1's three-joint fingers on an ellipse or a stadium, each finger's contact ray angle
//!   and tip angle searched: 4-D), `plan`'s best with the default refinement budget is at
//!   least 0.99 of a brute-force search of the same box (a dense grid, then finer grids
//!   around its best three points), and every ranked refinement converged. The optima lie
//!   on a ridge between rejections — a finger's elbow straight (the edge of its reach) and
//!   a finger on its friction cone — which the test checks at the brute-force optimum:
//!   there a compass search along the axes stalls.
#![cfg(all(feature = "plan", feature = "parallel"))]

use std::f64::consts::{FRAC_PI_4, PI};

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::examples::yamada_example;
use graspstab_core::forces;
use graspstab_core::model::{ContactModel, Fingertip, Grasp};
use graspstab_core::placement::geometry::check_geometry;
use graspstab_core::placement::grasp::FingerPlace;
use graspstab_core::placement::outline::OutlineAt;
use graspstab_core::placement::{PlaceOptions, Placer};
use graspstab_core::plan::collision::{first_collision, segment_distance, FingerOutline};
use graspstab_core::plan::flags::{Bound, FRAGILE_CURVATURE};
use graspstab_core::plan::quality::{ferrari_canny, grasp_singular_values, ContactWrench};
use graspstab_core::plan::{
    FingerSearch, ParamKind, PlanError, PlanOptions, PlanResult, PlanSamples, PlannedGrasp,
    Planner, PositionSpan, Rank, Rejection, Sampling, SamplingKind, SearchSpace, Span,
};
use graspstab_core::shape::Shape;
use graspstab_core::Pose;
use nalgebra::{DMatrix, Vector2, Vector3};

const DEG: f64 = PI / 180.0;

/// A small deterministic generator (SplitMix64), for random test data.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn contact(point: [f64; 2], normal_angle: f64, friction: f64) -> ContactWrench {
    ContactWrench {
        point: Vector2::new(point[0], point[1]),
        normal: Vector2::new(normal_angle.cos(), normal_angle.sin()),
        friction,
        tangential: true,
    }
}

/// ε by brute force: every plane through three wrenches that has all wrenches on one
/// side is a supporting plane; ε is the smallest distance of the origin to one, 0 when the
/// origin is outside one (or the set is flat).
fn brute_force_epsilon(contacts: &[ContactWrench], length: f64) -> f64 {
    let mut w = Vec::new();
    for c in contacts {
        let t = Vector2::new(-c.normal.y, c.normal.x);
        let sides: &[f64] = if c.friction > 0.0 {
            &[1.0, -1.0]
        } else {
            &[0.0]
        };
        for &s in sides {
            let f = c.normal + s * c.friction * t;
            w.push(Vector3::new(
                f.x,
                f.y,
                (c.point.x * f.y - c.point.y * f.x) / length,
            ));
        }
    }
    let scale = w.iter().map(|v| v.amax()).fold(0.0, f64::max);
    if w.len() < 4 {
        return 0.0; // no volume
    }
    let mut best = f64::INFINITY;
    let mut facets = 0;
    for i in 0..w.len() {
        for j in i + 1..w.len() {
            for k in j + 1..w.len() {
                let n = (w[j] - w[i]).cross(&(w[k] - w[i]));
                if n.norm() < 1e-12 * scale * scale {
                    continue;
                }
                let n = n / n.norm();
                let d: Vec<f64> = w.iter().map(|p| n.dot(&(p - w[i]))).collect();
                let tol = 1e-12 * scale;
                if d.iter().all(|x| x.abs() <= tol) {
                    return 0.0; // every wrench on one plane: no volume
                }
                // The hull is on one side: the outward normal points away from it, and
                // the origin's distance inside the facet is outward · w_i (< 0 outside).
                let outward = if d.iter().all(|&x| x <= tol) {
                    n
                } else if d.iter().all(|&x| x >= -tol) {
                    -n
                } else {
                    continue;
                };
                facets += 1;
                best = best.min(outward.dot(&w[i]));
            }
        }
    }
    if facets == 0 || best <= 1e-12 * scale || best.is_nan() {
        0.0
    } else {
        best
    }
}

#[test]
fn epsilon_of_three_frictionless_fingers_on_a_circle_is_zero() {
    let r = 0.02;
    let contacts: Vec<ContactWrench> = [90.0, 210.0, 330.0]
        .iter()
        .map(|&a: &f64| {
            let a = a * DEG;
            ContactWrench {
                point: Vector2::new(r * a.cos(), r * a.sin()),
                normal: -Vector2::new(a.cos(), a.sin()),
                friction: 0.0,
                tangential: false,
            }
        })
        .collect();
    // Every normal passes through the centre: no torque at all, a flat wrench set.
    assert_eq!(ferrari_canny(&contacts, r), 0.0);
    // With friction the same fingers do resist torques.
    let with_friction: Vec<_> = contacts
        .iter()
        .map(|c| ContactWrench {
            friction: 0.3,
            ..*c
        })
        .collect();
    assert!(ferrari_canny(&with_friction, r) > 0.0);
}

#[test]
fn epsilon_of_two_antipodal_fingers_with_friction_is_the_closed_form() {
    // Contacts (±r, 0) pushing inwards; wrenches (∓1, ∓μ, ∓c) and (±1, ±μ, ∓c)... with
    // c = μ r / L form a tetrahedron centred on the origin; each facet is at
    // μ c / √(μ² c² + c² + μ²) (derived in the module's doc example for L = r).
    for (mu, r, l) in [
        (0.5, 0.01, 0.01),
        (0.2, 0.03, 0.05),
        (1.0, 0.02, 0.01),
        (0.05, 1.0, 2.0),
    ] {
        let contacts = [contact([r, 0.0], PI, mu), contact([-r, 0.0], 0.0, mu)];
        let c = mu * r / l;
        let expected = mu * c / (mu * mu * c * c + c * c + mu * mu).sqrt();
        let eps = ferrari_canny(&contacts, l);
        assert!(
            (eps - expected).abs() <= 1e-12 * expected,
            "μ {mu}: {eps} vs {expected}"
        );
        assert!((brute_force_epsilon(&contacts, l) - expected).abs() <= 1e-12 * expected);
    }
    // Frictionless antipodal fingers: two wrenches, no interior.
    assert_eq!(
        ferrari_canny(
            &[
                contact([0.01, 0.0], PI, 0.0),
                contact([-0.01, 0.0], 0.0, 0.0)
            ],
            0.01
        ),
        0.0
    );
}

#[test]
fn epsilon_of_three_fingers_on_the_faces_of_an_equilateral_triangle_is_the_closed_form() {
    // Contacts at the face midpoints (inradius r, at 90°, 210°, 330°), inward normals, μ.
    // The wrenches are n_k ± μ t_k with torque ∓μ r / L: two equilateral triangles of
    // circumradius ρ = √(1 + μ²) at heights ±c, c = μ r / L, turned by ±β = ±atan μ
    // from the normals. Their hull has two end facets at distance c and six side facets;
    // in a frame where a side facet's upper edge joins the points at angles ±60°, its
    // lower vertex is at 2β − 60°, and with κ = cos(2β − 60°) the facet plane
    // x + b z = d has b = ρ (κ − ½) / (2c), d = ρ (1 + 2κ) / 4, distance d / √(1 + b²).
    // ε = min(c, that).
    for (mu, r, l) in [
        (0.5, 0.01, 0.02),
        (0.2, 0.01, 0.01),
        (0.9, 0.02, 0.01),
        (0.3, 0.01, 0.1),
    ] {
        let contacts: Vec<_> = [90.0, 210.0, 330.0]
            .iter()
            .map(|&a: &f64| {
                let a = a * DEG;
                contact([r * a.cos(), r * a.sin()], a + PI, mu)
            })
            .collect();
        let rho = (1.0 + mu * mu).sqrt();
        let beta = mu.atan();
        let c = mu * r / l;
        let kappa = (2.0 * beta - PI / 3.0).cos();
        let b = rho * (kappa - 0.5) / (2.0 * c);
        let d = rho * (1.0 + 2.0 * kappa) / 4.0;
        let expected = c.min(d / (1.0 + b * b).sqrt());
        let eps = ferrari_canny(&contacts, l);
        assert!(
            (eps - expected).abs() <= 1e-12 * expected,
            "μ {mu} r/L {}: {eps} vs {expected}",
            r / l
        );
        assert!((brute_force_epsilon(&contacts, l) - expected).abs() <= 1e-12 * expected);
    }
}

#[test]
fn epsilon_agrees_with_a_brute_force_facet_enumeration_on_random_contacts() {
    let mut rng = Rng(7);
    let mut inside = 0;
    for case in 0..300 {
        let n = 2 + case % 4;
        let contacts: Vec<_> = (0..n)
            .map(|_| {
                let a = rng.range(-PI, PI);
                let r = rng.range(0.5, 1.5);
                let mu = if rng.next() < 0.2 {
                    0.0
                } else {
                    rng.range(0.05, 1.0)
                };
                contact(
                    [r * a.cos(), r * a.sin()],
                    a + PI + rng.range(-0.6, 0.6),
                    mu,
                )
            })
            .collect();
        let l = rng.range(0.5, 2.0);
        let (eps, brute) = (
            ferrari_canny(&contacts, l),
            brute_force_epsilon(&contacts, l),
        );
        assert!((eps - brute).abs() <= 1e-9, "case {case}: {eps} vs {brute}");
        if eps > 0.0 {
            inside += 1;
        }
    }
    assert!(inside > 30, "only {inside} cases had the origin inside");
}

#[test]
fn grasp_matrix_singular_values_match_nalgebra_svd() {
    let mut rng = Rng(11);
    for case in 0..200 {
        let n = 1 + case % 5;
        let contacts: Vec<_> = (0..n)
            .map(|_| {
                let a = rng.range(-PI, PI);
                let mut c = contact([rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)], a, 0.0);
                c.tangential = rng.next() < 0.7;
                c
            })
            .collect();
        let l = rng.range(0.2, 3.0);
        let mut columns = Vec::new();
        for c in &contacts {
            let t = Vector2::new(-c.normal.y, c.normal.x);
            let mut dirs = vec![c.normal];
            if c.tangential {
                dirs.push(t);
            }
            for f in dirs {
                columns.push(Vector3::new(
                    f.x,
                    f.y,
                    (c.point.x * f.y - c.point.y * f.x) / l,
                ));
            }
        }
        let g = DMatrix::from_fn(3, columns.len(), |i, j| columns[j][i]);
        let mut reference: Vec<f64> = g
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .collect();
        reference.sort_by(|a, b| b.total_cmp(a));
        reference.resize(3, 0.0);
        let s = grasp_singular_values(&contacts, l);
        for i in 0..3 {
            // Below 1e-7 σ_max the documented cut reports 0.
            let cut = reference[i] < 2e-7 * reference[0] && s[i] == 0.0;
            assert!(
                (s[i] - reference[i]).abs() <= 1e-9 * reference[0] || cut,
                "case {case} σ{i}: {} vs {}",
                s[i],
                reference[i]
            );
        }
    }
}

#[test]
fn segment_distance_matches_dense_sampling() {
    let mut rng = Rng(3);
    for _ in 0..300 {
        let p: Vec<Vector2<f64>> = (0..4)
            .map(|_| Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)))
            .collect();
        let d = segment_distance(&p[0], &p[1], &p[2], &p[3]);
        let mut sampled = f64::INFINITY;
        let steps = 400;
        for i in 0..=steps {
            let a = p[0] + (p[1] - p[0]) * (i as f64 / steps as f64);
            for j in 0..=steps {
                let b = p[2] + (p[3] - p[2]) * (j as f64 / steps as f64);
                sampled = sampled.min((a - b).norm());
            }
        }
        // Sampling overestimates by at most about one step of each segment.
        assert!(
            d <= sampled + 1e-12 && sampled - d <= 2.0 * 2.0 * 2f64.sqrt() / steps as f64,
            "{d} vs {sampled}"
        );
    }
}

#[test]
fn discs_and_links_of_different_fingers_collide_and_shared_bases_do_not() {
    let v = Vector2::new;
    let finger = |points: Vec<Vector2<f64>>, disc: Option<(Vector2<f64>, f64)>| FingerOutline {
        points,
        disc,
    };
    // Two discs 1.9 apart with radii 1: overlap.
    let a = finger(vec![v(0.0, -5.0), v(0.0, 0.0)], Some((v(0.0, 0.0), 1.0)));
    let b = finger(vec![v(1.9, -5.0), v(1.9, 0.0)], Some((v(1.9, 0.0), 1.0)));
    assert_eq!(first_collision(&[a.clone(), b], 1.0), Some((0, 1)));
    let c = finger(vec![v(2.1, -5.0), v(2.1, 0.0)], Some((v(2.1, 0.0), 1.0)));
    assert_eq!(first_collision(&[a.clone(), c], 1.0), None);
    // A link through the other's disc.
    let d = finger(vec![v(-3.0, 0.5), v(-1.5, 0.5), v(3.0, 0.5)], None);
    assert_eq!(first_collision(&[d, a.clone()], 1.0), Some((0, 1)));
    // Two fingers from one base point, spreading apart: no collision.
    let e = finger(vec![v(0.0, -5.0), v(-1.0, -4.0), v(-3.0, -3.0)], None);
    let f = finger(vec![v(0.0, -5.0), v(1.0, -4.0), v(3.0, -3.0)], None);
    assert_eq!(first_collision(&[e, f], 1.0), None);
}

// ---- plans on Example 1 ----

fn example_1(mass: f64) -> Grasp {
    let mut g = yamada_example(1, mass).unwrap();
    g.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    g
}

fn placed(at: PositionSpan, tip: Option<Span>) -> Option<FingerSearch> {
    Some(FingerSearch { at, tip_angle: tip })
}

fn fixed_angle(a: f64) -> PositionSpan {
    PositionSpan::Angle(Span::Fixed(a))
}

fn range(lo: f64, hi: f64) -> Span {
    Span::Range { lo, hi }
}

fn no_refine(samples: usize) -> PlanOptions {
    PlanOptions {
        samples,
        top: 3,
        refine_evaluations: 0,
        ..PlanOptions::default()
    }
}

/// The plan of `grasp` with one candidate (every value fixed): its rejection.
fn single(grasp: &Grasp, space: &SearchSpace) -> Option<Rejection> {
    let planner = Planner::new(grasp, space, no_refine(1)).unwrap();
    assert_eq!(planner.candidates(), 1);
    assert_eq!(planner.sampling(), SamplingKind::Single);
    let r = planner.run();
    assert_eq!(r.candidates, 1);
    assert_eq!(r.counts.iter().sum::<usize>() + r.accepted(), 1);
    r.rejections[0]
}

fn table_2_space(grip: f64) -> SearchSpace {
    SearchSpace {
        fingers: vec![
            placed(fixed_angle(0.0), Some(Span::Fixed(FRAC_PI_4))),
            placed(fixed_angle(PI), Some(Span::Fixed(-FRAC_PI_4))),
        ],
        grip: Span::Fixed(grip),
    }
}

/// Evaluates the candidate with parameter `values` (one per planner param) independently:
/// placement with a fresh placer, the full geometry check, the collision test, the
/// balance and `analyse`. `Some(margin)` when stable.
fn independent(planner: &Planner, template: &Grasp, values: &[f64]) -> Option<f64> {
    let mut places: Vec<Option<FingerPlace>> = vec![None; template.fingers.len()];
    let mut grip = f64::NAN;
    for (p, &v) in planner.params().iter().zip(values) {
        match p.kind {
            ParamKind::Angle(k) => {
                let e = places[k].get_or_insert(FingerPlace {
                    at: OutlineAt::Angle(v),
                    tip_angle: None,
                });
                e.at = OutlineAt::Angle(v);
            }
            ParamKind::S(k) => {
                let e = places[k].get_or_insert(FingerPlace {
                    at: OutlineAt::S(v),
                    tip_angle: None,
                });
                e.at = OutlineAt::S(v);
            }
            ParamKind::TipAngle(k) => places[k].as_mut().unwrap().tip_angle = Some(v),
            ParamKind::Grip => grip = v,
        }
    }
    let shape = template.object.shape.clone().unwrap();
    let mut grasp = template.clone();
    let mut records = Vec::new();
    Placer::new(PlaceOptions::default())
        .place_grasp(template, &shape, &places, &mut grasp, &mut records)
        .ok()?;
    check_geometry(&grasp).ok()?;
    let outlines: Vec<FingerOutline> = grasp
        .fingers
        .iter()
        .map(|f| {
            let mut o = FingerOutline::default();
            o.update(f);
            o
        })
        .collect();
    if first_collision(&outlines, shape.size()).is_some() {
        return None;
    }
    forces::balance(&mut grasp, grip).ok()?;
    let a = analyse(
        &grasp,
        &Options {
            length: Some(planner.length()),
            ..Options::default()
        },
    )
    .ok()?;
    // The plan's friction rule: a rolling contact without `friction` stays inside the cone
    // of the plan's mu (the default here), |f_y| <= mu (-f_x) + 1e-9 F.
    let mu = graspstab_core::model::DEFAULT_FRICTION;
    let scale = grasp.object.mass * grasp.gravity.norm()
        + a.fingers.iter().map(|f| f.force.norm()).sum::<f64>();
    let inside = grasp.fingers.iter().zip(&a.fingers).all(|(finger, f)| {
        finger.contact.friction.is_some()
            || finger.contact.model != graspstab_core::ContactModel::Rolling
            || f.force.y.abs() <= mu * -f.force.x + 1e-9 * scale
    });
    (a.stable() && inside).then(|| a.margin())
}

/// Example 1's fingers, each one's outline position searched around its end of the
/// stadium (finger-1 −40°..40°, finger-2 150°..210°), θ_k solved, grip 10 N.
fn two_positions() -> SearchSpace {
    SearchSpace {
        fingers: vec![
            placed(PositionSpan::Angle(range(-40.0 * DEG, 40.0 * DEG)), None),
            placed(PositionSpan::Angle(range(150.0 * DEG, 210.0 * DEG)), None),
        ],
        grip: Span::Fixed(10.0),
    }
}

#[test]
fn the_best_of_a_small_grid_is_the_best_of_every_candidate_evaluated_alone() {
    let template = example_1(0.0);
    let space = two_positions();
    let planner = Planner::new(&template, &space, no_refine(49)).unwrap();
    assert_eq!(planner.sampling(), SamplingKind::Grid { per_axis: 7 });
    let result = planner.run();
    assert_eq!(result.candidates, 49);
    let mut best: Option<(f64, usize)> = None;
    let mut stable = 0;
    let mut values = Vec::new();
    for i in 0..result.candidates {
        planner.candidate_values(i, &mut values);
        let alone = independent(&planner, planner.template(), &values);
        assert_eq!(
            alone.is_some(),
            result.rejections[i].is_none(),
            "candidate {i}: {:?}",
            result.rejections[i]
        );
        if let Some(m) = alone {
            stable += 1;
            assert_eq!(m, result.metrics[i].margin, "candidate {i}");
            if best.is_none_or(|(b, _)| m > b) {
                best = Some((m, i));
            }
        }
    }
    assert!(stable > 3, "only {stable} stable candidates");
    let (margin, index) = best.unwrap();
    assert_eq!(result.top[0].sample, index);
    assert_eq!(result.top[0].metrics.margin, margin);
    assert!(result
        .top
        .windows(2)
        .all(|w| w[0].metrics.margin >= w[1].metrics.margin));
}

#[test]
fn each_rejection_reason_comes_from_a_constructed_case() {
    // Stable: Table 2's Example 1 holds a massless object and tips over with 0.5 kg
    // (Section 4.1).
    assert_eq!(single(&example_1(0.0), &table_2_space(10.0)), None);
    assert_eq!(
        single(&example_1(0.5), &table_2_space(10.0)),
        Some(Rejection::Unstable)
    );
    // Friction μ = 0.1 on finger-1: |f_y| / (−f_x) = (m g / 2) / grip = 0.245.
    let mut slippery = example_1(0.5);
    slippery.fingers[0].contact.friction = Some(0.1);
    assert_eq!(
        single(&slippery, &table_2_space(10.0)),
        Some(Rejection::OutsideFrictionCone)
    );
    // Unreachable: the object 30 cm up.
    let mut far = example_1(0.0);
    far.object.pose = Pose::new(0.0, 0.3, 0.0);
    assert_eq!(
        single(&far, &table_2_space(10.0)),
        Some(Rejection::Unreachable)
    );
    // Frictionless sliding contacts at the ends cannot hold a weight.
    let mut sliding = example_1(0.3);
    for f in &mut sliding.fingers {
        f.contact.model = ContactModel::Sliding;
    }
    assert_eq!(
        single(&sliding, &table_2_space(10.0)),
        Some(Rejection::NoBalancingForces)
    );
    // Penetration: finger-1 reaching over the top of the stadium (s = 0.2, θ_1 solved),
    // its links through the object.
    let mut through = table_2_space(10.0);
    through.fingers[0] = placed(PositionSpan::S(Span::Fixed(0.2)), None);
    through.fingers[1] = placed(PositionSpan::S(Span::Fixed(0.3)), None);
    assert_eq!(
        single(&example_1(0.0), &through),
        Some(Rejection::Penetration)
    );
    // Finger collision: both fingertips under the stadium, side by side.
    let mut crowded = table_2_space(10.0);
    crowded.fingers[0] = placed(PositionSpan::S(Span::Fixed(0.75)), None);
    crowded.fingers[1] = placed(PositionSpan::S(Span::Fixed(0.77)), None);
    assert_eq!(
        single(&example_1(0.0), &crowded),
        Some(Rejection::FingerCollision)
    );
    // Not analysable: a flat frame tip pressed into a concave fillet (κ_o + κ_f < 0).
    let (notched, notch) = notched_grasp();
    let mut space = table_2_space(10.0);
    space.fingers[0] = placed(PositionSpan::S(Span::Fixed(notch)), None);
    assert_eq!(single(&notched, &space), Some(Rejection::NotAnalysable));
}

/// Example 1 with finger-1's tip flat (a frame tip) and the object a polygon with a
/// concave rounded corner on its right side; the perimeter fraction of that fillet's
/// middle.
fn notched_grasp() -> (Grasp, f64) {
    let mut g = example_1(0.0);
    // A stadium-sized polygon whose right side has a notch: ( 0.02, ±0.01) → (0.012, 0).
    let points = [
        [-0.02, -0.01],
        [0.02, -0.01],
        [0.012, 0.0],
        [0.02, 0.01],
        [-0.02, 0.01],
    ];
    let shape = Shape::polygon(&points, 0.002).unwrap();
    // The fillet of vertex 2 (the notch): the outline point nearest to (0.012, 0)... the
    // fillet's middle is where the ray at angle 0 meets it.
    let notch = shape.at_angle(0.0).unwrap();
    assert!(notch.curvature < 0.0, "{notch:?}");
    g.object.shape = Some(shape);
    let f = &mut g.fingers[0];
    f.tip = Fingertip::Frame {
        frame: Pose::new(0.03, 0.0, FRAC_PI_4),
        curvature: 0.0,
    };
    (g, notch.s)
}

#[test]
fn example_1_with_the_tip_angles_searched_is_at_least_table_2() {
    for grip in [10.0, 4.0] {
        let template = example_1(0.0);
        let space = SearchSpace {
            fingers: vec![
                placed(fixed_angle(0.0), Some(range(0.0, 90.0 * DEG))),
                placed(fixed_angle(PI), Some(range(-90.0 * DEG, 0.0))),
            ],
            grip: Span::Fixed(grip),
        };
        let options = PlanOptions {
            samples: 400,
            top: 3,
            ..PlanOptions::default()
        };
        let planner = Planner::new(&template, &space, options).unwrap();
        let result = planner.run();
        // Table 2: θ = ±45°, at the same L (R = 0.02 m of the stadium).
        let table2 = Planner::new(&template, &table_2_space(grip), no_refine(1))
            .unwrap()
            .run();
        let reference = table2.metrics[0].margin;
        assert!(reference > 0.0);
        let best = &result.top[0];
        assert!(
            best.metrics.margin >= reference,
            "grip {grip}: {} < {reference}",
            best.metrics.margin
        );
        // Refinement never loses, and the grasp reported is the one analysed.
        for g in &result.top {
            assert!(g.metrics.margin >= g.sampled.margin);
            assert_eq!(g.analysis.margin(), g.metrics.margin);
            assert_eq!(g.grasp.length, Some(result.length));
        }
        let again = analyse(&best.grasp, &Options::default()).unwrap();
        assert_eq!(again.margin(), best.metrics.margin);
    }
}

#[test]
fn a_grid_plan_equals_every_candidate_judged_by_a_fresh_workspace() {
    // The planner reuses a finger's placement across the candidates that share its place
    // (a grid repeats each finger's values): every candidate's rejection and metrics are
    // exactly those of a fresh workspace (nothing cached), rejections of every kind the
    // grid meets included.
    let template = example_1(0.0);
    let space = SearchSpace {
        fingers: vec![
            placed(PositionSpan::Angle(range(-70.0 * DEG, 70.0 * DEG)), None),
            placed(fixed_angle(PI), Some(range(-80.0 * DEG, 10.0 * DEG))),
        ],
        grip: Span::Fixed(10.0),
    };
    let planner = Planner::new(&template, &space, no_refine(144)).unwrap();
    assert_eq!(planner.sampling(), SamplingKind::Grid { per_axis: 12 });
    let result = planner.run();
    let mut values = Vec::new();
    let mut kinds = std::collections::BTreeSet::new();
    for i in 0..result.candidates {
        planner.candidate_values(i, &mut values);
        let fresh = planner.workspace().evaluate(&planner, &values);
        match fresh {
            Ok(m) => assert_eq!(
                format!("{m:?}"),
                format!("{:?}", result.metrics[i]),
                "candidate {i}"
            ),
            Err(why) => {
                kinds.insert(why);
                assert_eq!(Some(why), result.rejections[i], "candidate {i}");
            }
        }
    }
    assert!(result.accepted() > 0 && !kinds.is_empty(), "{kinds:?}");
}

fn fingerprint(r: &PlanResult) -> String {
    format!("{r:?}")
}

#[test]
fn one_and_two_threads_give_identical_results() {
    let template = example_1(0.0);
    let space = SearchSpace {
        fingers: vec![
            placed(
                PositionSpan::Angle(range(-30.0 * DEG, 30.0 * DEG)),
                Some(range(20.0 * DEG, 70.0 * DEG)),
            ),
            placed(PositionSpan::S(range(0.4, 0.6)), None),
        ],
        grip: range(5.0, 15.0),
    };
    let options = PlanOptions {
        samples: 300,
        top: 3,
        seed: 9,
        refine_evaluations: 30,
        rank: Rank::Epsilon,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&template, &space, options).unwrap();
    assert_eq!(planner.sampling(), SamplingKind::Kronecker { seed: 9 });
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| planner.run())
    };
    let (one, two) = (run(1), run(2));
    assert!(one.accepted() > 0);
    assert_eq!(fingerprint(&one), fingerprint(&two));

    // The progress hook sees every candidate once, and changes nothing.
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let reports = std::sync::Mutex::new(Vec::new());
        let hooked =
            pool.install(|| planner.run_with_progress(&|done| reports.lock().unwrap().push(done)));
        assert_eq!(fingerprint(&hooked), fingerprint(&one), "{threads} threads");
        let mut reports = reports.into_inner().unwrap();
        // One report per chunk of 64 candidates, each a running total (the threads may
        // report out of order); the last total is every candidate.
        assert_eq!(
            reports.len(),
            planner.candidates().div_ceil(64),
            "{threads} threads"
        );
        reports.sort_unstable();
        reports.dedup();
        assert_eq!(
            reports.len(),
            planner.candidates().div_ceil(64),
            "distinct totals"
        );
        assert_eq!(reports.last(), Some(&planner.candidates()));
    }
}

#[test]
fn bad_search_spaces_are_errors_naming_the_key() {
    let template = example_1(0.0);
    let err = |space: &SearchSpace| {
        Planner::new(&template, space, PlanOptions::default())
            .unwrap_err()
            .to_string()
    };
    let mut s = table_2_space(10.0);
    s.fingers[1] = placed(PositionSpan::Angle(range(1.0, 0.0)), None);
    assert!(
        err(&s).contains("finger[2].place.at.angle") && err(&s).contains("reversed"),
        "{}",
        err(&s)
    );
    s.fingers[1] = placed(PositionSpan::S(range(0.2, 1.5)), None);
    assert!(err(&s).contains("finger[2].place.at.s"), "{}", err(&s));
    s.fingers[1] = placed(fixed_angle(PI), Some(range(0.0, 7.0)));
    assert!(err(&s).contains("finger[2].place.tip_angle"), "{}", err(&s));
    let s = table_2_space(0.0);
    assert!(err(&s).contains("forces.grip"), "{}", err(&s));
    let mut no_shape = template.clone();
    no_shape.object.shape = None;
    let e = Planner::new(&no_shape, &table_2_space(10.0), PlanOptions::default()).unwrap_err();
    assert!(e.to_string().contains("object.shape"), "{e}");
}

#[test]
fn a_plan_split_into_parts_in_any_order_is_the_whole_plan_and_bad_parts_are_refused() {
    let template = example_1(0.0);
    let space = SearchSpace {
        fingers: vec![
            placed(fixed_angle(0.0), Some(range(20.0 * DEG, 90.0 * DEG))),
            placed(fixed_angle(PI), Some(range(-90.0 * DEG, -20.0 * DEG))),
        ],
        grip: range(5.0, 15.0),
    };
    let options = PlanOptions {
        samples: 150,
        top: 2,
        seed: 4,
        refine_evaluations: 15,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&template, &space, options).unwrap();
    assert_eq!(planner.sampling(), SamplingKind::Kronecker { seed: 4 });
    let whole = planner.run();
    assert!(whole.accepted() > 0 && whole.top.len() == 2);
    // Chunks of 64 (the planner's own) and of other sizes, an empty one, out of order.
    let parts = vec![
        planner.sample(97..150),
        planner.sample(0..1),
        planner.sample(150..150),
        planner.sample(64..97),
        planner.sample(1..64),
    ];
    let part = &parts[3];
    assert_eq!(
        (part.first, part.rejections.len(), part.values.len()),
        (64, 33, 99)
    );
    assert_eq!(part.values[..], whole.values[64 * 3..97 * 3]);
    assert_eq!(
        fingerprint(&planner.finish(parts).unwrap()),
        fingerprint(&whole)
    );
    // The range is clamped to the candidates.
    assert_eq!(planner.sample(140..usize::MAX).rejections.len(), 10);

    let reason = |parts: Vec<PlanSamples>| match planner.finish(parts) {
        Err(PlanError::Invalid { key, reason }) => {
            assert_eq!(key, "parts");
            reason
        }
        other => panic!("{other:?}"),
    };
    let r = reason(vec![planner.sample(0..100)]);
    assert!(
        r.contains("cover candidates 0..100, the plan has 150"),
        "{r}"
    );
    let r = reason(vec![planner.sample(0..100), planner.sample(90..150)]);
    assert!(r.contains("repeat candidates from 90"), "{r}");
    let r = reason(vec![planner.sample(0..100), planner.sample(110..150)]);
    assert!(r.contains("leave out candidates from 100"), "{r}");
    let mut short = planner.sample(100..150);
    short.metrics.pop();
    let r = reason(vec![planner.sample(0..100), short]);
    assert!(r.contains("50 rejections, 49 metrics"), "{r}");
    // A part of another plan (another seed: other candidates) is not this plan's.
    let other = Planner::new(&template, &space, PlanOptions { seed: 5, ..options }).unwrap();
    let r = reason(vec![planner.sample(0..100), other.sample(100..150)]);
    assert!(r.contains("is not of this plan"), "{r}");
}

#[test]
fn a_best_grasp_on_a_range_bound_says_so_and_its_refinement_converges() {
    // Example 1's tip angles: the best is the corner θ_1 = 90°, θ_2 = −90° (the upper
    // bound of θ_1's range, the lower of θ_2's); the grip is fixed, so it is not listed.
    let template = example_1(0.0);
    let space = SearchSpace {
        fingers: vec![
            placed(fixed_angle(0.0), Some(range(0.0, 90.0 * DEG))),
            placed(fixed_angle(PI), Some(range(-90.0 * DEG, 0.0))),
        ],
        grip: Span::Fixed(10.0),
    };
    let options = PlanOptions {
        samples: 49,
        top: 3,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&template, &space, options).unwrap();
    let result = planner.run();
    let best = &result.top[0];
    assert!(best.converged && best.evaluations > 0, "{best:?}");
    let bounds: Vec<(ParamKind, Bound)> = best
        .at_bounds
        .iter()
        .map(|b| (planner.params()[b.param].kind, b.bound))
        .collect();
    assert_eq!(
        bounds,
        [
            (ParamKind::TipAngle(0), Bound::High),
            (ParamKind::TipAngle(1), Bound::Low)
        ]
    );
    // Five evaluations are not enough to converge; no refinement never converges.
    let short = PlanOptions {
        refine_evaluations: 5,
        ..options
    };
    let r = Planner::new(&template, &space, short).unwrap().run();
    assert!(r.top.iter().all(|g| !g.converged && g.evaluations == 5));
    let r = Planner::new(&template, &space, no_refine(49))
        .unwrap()
        .run();
    assert!(r.top.iter().all(|g| !g.converged && g.evaluations == 0));
}

#[test]
fn the_top_list_is_kept_apart_by_distinct() {
    let template = example_1(0.0);
    let space = two_positions();
    let width = [80.0 * DEG, 60.0 * DEG];
    let gap = |a: &[f64], b: &[f64]| {
        (0..2)
            .map(|j| (a[j] - b[j]).abs() / width[j])
            .fold(0.0, f64::max)
    };
    let mut sizes = Vec::new();
    for distinct in [0.0, 0.05, 0.3] {
        let options = PlanOptions {
            distinct,
            top: 6,
            ..no_refine(400)
        };
        let result = Planner::new(&template, &space, options).unwrap().run();
        let top = &result.top;
        for (i, a) in top.iter().enumerate() {
            for b in &top[..i] {
                assert!(gap(&a.values, &b.values) >= distinct, "{distinct}");
                assert!(rank_margin(b) >= rank_margin(a));
            }
        }
        if distinct == 0.0 {
            // Without the constraint the top is the six best samples of the 20 × 20 grid,
            // neighbours included.
            let min = (0..top.len())
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .map(|(i, j)| gap(&top[i].values, &top[j].values))
                .fold(f64::INFINITY, f64::min);
            assert!(min <= 1.0 / 19.0 + 1e-12, "{min}"); // grid neighbours
        }
        sizes.push(top.len());
    }
    assert_eq!(sizes[0], 6);
    // Refined, the top grasps are apart too (the samples near a better refined grasp are
    // not refined, so the list fills up with other hills).
    let options = PlanOptions {
        top: 4,
        refine_evaluations: 60,
        ..no_refine(400)
    };
    let result = Planner::new(&template, &space, options).unwrap().run();
    for (i, a) in result.top.iter().enumerate() {
        for b in &result.top[..i] {
            assert!(gap(&a.values, &b.values) >= 0.05);
        }
    }
    let bad = PlanOptions {
        distinct: 1.5,
        ..PlanOptions::default()
    };
    match Planner::new(&template, &space, bad) {
        Err(PlanError::Invalid { key, .. }) => assert_eq!(key, "distinct"),
        other => panic!("{other:?}"),
    }
}

fn rank_margin(g: &PlannedGrasp) -> f64 {
    g.metrics.margin
}

#[test]
fn a_contact_on_a_tight_fillet_is_fragile() {
    // A 40 × 20 mm rectangle with 1.5 mm fillets: finger-1 on the upper right fillet
    // (κ_o = 667 1/m, κ_o L ≈ 14 with L = R ≈ 21 mm), finger-2 on the flat left side.
    let mut template = example_1(0.0);
    let points = [[-0.02, -0.01], [0.02, -0.01], [0.02, 0.01], [-0.02, 0.01]];
    template.object.shape = Some(Shape::polygon(&points, 0.0015).unwrap());
    let corner = (0.0085_f64).atan2(0.0185);
    let space = SearchSpace {
        fingers: vec![
            placed(fixed_angle(corner), None),
            placed(fixed_angle(PI), None),
        ],
        grip: Span::Fixed(10.0),
    };
    let planner = Planner::new(&template, &space, no_refine(1)).unwrap();
    let result = planner.run();
    assert_eq!(result.rejections[0], None, "{:?}", result.rejections[0]);
    let fragile = &result.top[0].fragile;
    assert_eq!(fragile.len(), 1, "{fragile:?}");
    let f = fragile[0];
    assert_eq!(f.finger, 0);
    assert!((f.object_curvature - 1.0 / 0.0015).abs() < 1e-6, "{f:?}");
    assert_eq!(f.curvature_length, f.object_curvature * result.length);
    assert!(f.curvature_length > FRAGILE_CURVATURE);
    // Example 1's stadium: κ_o L = 100 · 0.02 = 2, not fragile.
    let stadium = Planner::new(&example_1(0.0), &table_2_space(10.0), no_refine(1))
        .unwrap()
        .run();
    assert!(stadium.top[0].fragile.is_empty());
}

// ---- the best of the box: against a brute-force search ----

/// The problem of `seed`: an ellipse (even seeds) or a stadium (odd), the object 7 to
/// 9.5 cm over the palm (so that the best grasps stretch a finger straight), friction μ
/// from 0.2 to 0.5 at both contacts; finger 1's ray angle in [−40°, 40°] and tip angle
/// in [−20°, 160°], finger 2's in [140°, 220°] and [−160°, 20°].
fn problem(seed: u64) -> (Grasp, SearchSpace) {
    let mut r = Rng(seed);
    let mut g = yamada_example(1, 0.0).unwrap();
    g.object.shape = Some(if seed % 2 == 0 {
        Shape::ellipse(r.range(0.016, 0.024), r.range(0.008, 0.014)).unwrap()
    } else {
        Shape::stadium(r.range(0.01, 0.03), r.range(0.007, 0.012)).unwrap()
    });
    g.object.pose = Pose::new(0.0, r.range(0.07, 0.095), 0.0);
    let mu = r.range(0.2, 0.5);
    for f in &mut g.fingers {
        f.contact.friction = Some(mu);
    }
    let finger = |at: (f64, f64), tip: (f64, f64)| {
        Some(FingerSearch {
            at: PositionSpan::Angle(Span::Range {
                lo: at.0 * DEG,
                hi: at.1 * DEG,
            }),
            tip_angle: Some(Span::Range {
                lo: tip.0 * DEG,
                hi: tip.1 * DEG,
            }),
        })
    };
    let space = SearchSpace {
        fingers: vec![
            finger((-40.0, 40.0), (-20.0, 160.0)),
            finger((140.0, 220.0), (-160.0, 20.0)),
        ],
        grip: Span::Fixed(10.0),
    };
    (g, space)
}

/// Fewer placement starts than the default, to keep the test short (the same for the
/// plan and the brute force).
fn place() -> PlaceOptions {
    PlaceOptions {
        starts: 8,
        ..PlaceOptions::default()
    }
}

/// The space with each searched range narrowed to `centre ± half` (within the range).
fn around(space: &SearchSpace, centre: &[f64], half: &[f64], bounds: &[(f64, f64)]) -> SearchSpace {
    let mut s = space.clone();
    let narrow = |j: usize| Span::Range {
        lo: (centre[j] - half[j]).max(bounds[j].0),
        hi: (centre[j] + half[j]).min(bounds[j].1),
    };
    let mut j = 0;
    for f in s.fingers.iter_mut().flatten() {
        f.at = PositionSpan::Angle(narrow(j));
        f.tip_angle = Some(narrow(j + 1));
        j += 2;
    }
    s
}

/// A brute-force search of the box: a 12⁴ grid, then around each of its best three
/// points (at least 15 % of a range apart) seven finer 9⁴ grids, each over 0.3 of the
/// last one's extent around its best point. A grid shares each finger's placements
/// between candidates, so this is cheap. The best grasp found.
fn brute_force(g: &Grasp, space: &SearchSpace) -> PlannedGrasp {
    let grid = |space: &SearchSpace, per_axis: usize, top: usize| {
        let options = PlanOptions {
            samples: per_axis.pow(4),
            top,
            refine_evaluations: 0,
            distinct: 0.15,
            sampling: Sampling::Grid,
            place: place(),
            ..PlanOptions::default()
        };
        Planner::new(g, space, options).unwrap().run().top
    };
    let planner = Planner::new(g, space, PlanOptions::default()).unwrap();
    let bounds: Vec<(f64, f64)> = planner.dims().map(|p| p.span.bounds()).collect();
    let values = |t: &PlannedGrasp| -> Vec<f64> { t.values[..4].to_vec() };
    let mut best: Option<PlannedGrasp> = None;
    for start in grid(space, 12, 3) {
        let mut here = start;
        let mut half: Vec<f64> = bounds.iter().map(|(lo, hi)| (hi - lo) / 11.0).collect();
        for _ in 0..7 {
            let finer = grid(&around(space, &values(&here), &half, &bounds), 9, 1);
            if let Some(t) = finer.into_iter().next() {
                if t.metrics.margin > here.metrics.margin {
                    here = t;
                }
            }
            half.iter_mut().for_each(|h| *h *= 0.3);
        }
        if best
            .as_ref()
            .is_none_or(|b| here.metrics.margin > b.metrics.margin)
        {
            best = Some(here);
        }
    }
    best.expect("the box holds a stable grasp")
}

#[test]
fn the_plan_is_within_one_percent_of_a_brute_force_search_of_its_box() {
    let mut ridges = 0;
    for seed in [0, 2, 5, 6] {
        let (g, space) = problem(seed);
        let options = PlanOptions {
            samples: 1024,
            place: place(),
            ..PlanOptions::default()
        };
        let result = Planner::new(&g, &space, options).unwrap().run();
        let best = &result.top[0];
        let reference = brute_force(&g, &space);
        let (found, optimum) = (best.metrics.margin, reference.metrics.margin);
        assert!(
            found >= 0.99 * optimum,
            "seed {seed}: plan {found} < 0.99 × brute force {optimum} ({:?} vs {:?})",
            best.values,
            reference.values
        );
        assert!(
            result.top.iter().all(|t| t.converged),
            "seed {seed}: {:?}",
            result
                .top
                .iter()
                .map(|t| (t.evaluations, t.converged))
                .collect::<Vec<_>>()
        );
        // The ridge: a finger's elbow (its second joint) straight, and a finger's
        // tangential force on its friction cone, at the box's optimum.
        let grasp = &reference.grasp;
        let straight = grasp
            .fingers
            .iter()
            .any(|f| f.joints[1].position.abs() < 1.0 * DEG);
        let on_cone = grasp.fingers.iter().any(|f| {
            let (fx, fy) = (f.contact.force[0], f.contact.force[1]);
            (fy / -fx).abs() > 0.98 * f.contact.friction.unwrap()
        });
        if straight && on_cone {
            ridges += 1;
        }
    }
    assert!(ridges >= 2, "{ridges} ridge cases");
}
