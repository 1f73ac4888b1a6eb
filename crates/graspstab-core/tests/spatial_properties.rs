//! Properties of the spatial stiffness (spatial-model §5, §6.1 "Property tests"): the
//! rolling term matters, chart independence at equilibrium, invariance under a rotation of
//! the whole grasp, units, and G_k, τ_s against the finger statics computed independently
//! (finite differences of the forward kinematics).

mod support {
    pub mod spatial;
}

use graspstab_core::analysis::Options;
use graspstab_core::examples::yamada_example;
use graspstab_core::spatial::model::*;
use graspstab_core::spatial::{self, SpatialEvaluator};
use graspstab_core::{ContactModel, JointKind};
use nalgebra::{
    DVector, Isometry3, Matrix3, Matrix6, Point3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use support::spatial::{ellipsoid_grasp, embed, rotation_from, OddJoint};

fn example1(mass: f64) -> SpatialGrasp {
    let odd = OddJoint {
        axis: [1.0, 0.0, 0.0],
        stiffness: 1.0,
    };
    embed(&yamada_example(1, mass).unwrap(), None, Some(odd)).unwrap()
}

#[test]
fn the_rolling_term_moves_h_xx_of_example_1_from_434_5_to_365_5() {
    let g = example1(0.5);
    let mut ev = SpatialEvaluator::new(Options::default());
    let with = ev.evaluate(&g).unwrap().stiffness[(0, 0)];
    ev.rolling_term = false;
    let without = ev.evaluate(&g).unwrap().stiffness[(0, 0)];
    assert!((with - 365.52).abs() < 0.01, "{with}");
    assert!((without - 434.55).abs() < 0.01, "{without}");
}

fn rel(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    (a - b).amax() / b.amax()
}

/// ξ = T ξ' between the chart about the object origin and the chart about c:
/// x = x' + c × θ.
fn shift(c: &Vector3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::identity();
    let h = Matrix3::new(0.0, -c.z, c.y, c.z, 0.0, -c.x, -c.y, c.x, 0.0);
    t.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
    t
}

/// The same grasp with its object frame moved to `c` (object coordinates).
fn moved_origin(g: &SpatialGrasp, c: &Vector3<f64>) -> SpatialGrasp {
    let mut m = g.clone();
    m.object.pose = g.object.pose * Isometry3::translation(c.x, c.y, c.z);
    m.object.com -= c;
    m
}

#[test]
fn the_total_stiffness_is_chart_independent_at_equilibrium() {
    let g = example1(0.5);
    let a = spatial::analyse(&g, &Options::default()).unwrap();
    assert!(a.equilibrium);
    // Rotation about the contact centroid (object frame) instead of the object origin.
    let fr = g.object.pose.inverse();
    let c = g
        .fingers
        .iter()
        .map(|f| (fr * Point3::from(f.contact_frame().translation.vector)).coords)
        .sum::<Vector3<f64>>()
        / g.fingers.len() as f64;
    let c = c + Vector3::new(0.0, 0.004, 0.0);
    let b = spatial::analyse(&moved_origin(&g, &c), &Options::default()).unwrap();
    let t = shift(&c);
    let back = t.transpose() * a.stiffness * t;
    assert!(
        rel(&b.stiffness, &back) < 1e-12,
        "{}",
        rel(&b.stiffness, &back)
    );
    // Per-finger H_k are chart dependent (G_k ≠ 0): they must differ.
    let hk = t.transpose() * a.fingers[0].stiffness * t;
    assert!(rel(&b.fingers[0].stiffness, &hk) > 1e-6);
}

#[test]
fn the_stiffness_transforms_as_a_tensor_under_a_rotation_of_everything() {
    for model in [ContactModel::Rolling, ContactModel::Sliding] {
        let g = ellipsoid_grasp(model);
        let a = spatial::analyse(&g, &Options::default()).unwrap();
        for u in [[0.3, 0.7, 0.1], [0.9, 0.2, 0.55]] {
            let q = rotation_from(u);
            let qi = Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_rotation_matrix(&q),
            );
            let mut r = g.clone();
            r.gravity = q * g.gravity;
            for f in &mut r.fingers {
                f.base = qi * f.base;
            }
            // The object frame turns with the body: H, G in Σ_bo are unchanged.
            r.object.pose = qi * g.object.pose;
            let b = spatial::analyse(&r, &Options::default()).unwrap();
            // With Σ_bo turned with the body, H in Σ_bo is unchanged.
            assert!(
                rel(&b.stiffness, &a.stiffness) < 1e-11,
                "{model:?}: {}",
                rel(&b.stiffness, &a.stiffness)
            );
            assert!((b.wrench - a.wrench).amax() < 1e-11 * a.wrench.amax());
        }
    }
}

#[test]
fn the_stiffness_rotates_with_the_object_frame() {
    // The embedded Example 1 (object curvatures given per contact, no shape): keep the
    // body, turn only its frame by Q. Then ξ = P ξ', P = diag(Q, Q), and H' = Pᵀ H P.
    let g = example1(0.5);
    let a = spatial::analyse(&g, &Options::default()).unwrap();
    let q = rotation_from([0.21, 0.64, 0.37]);
    let qi = UnitQuaternion::from_rotation_matrix(&q);
    let mut r = g.clone();
    r.object.pose.rotation *= qi;
    r.object.com = q.transpose() * g.object.com;
    for f in &mut r.fingers {
        if let Some(ObjectCurvature::Principal { direction, .. }) = &mut f.contact.object_curvature
        {
            *direction = q.transpose() * *direction;
        }
    }
    let b = spatial::analyse(&r, &Options::default()).unwrap();
    let mut p = Matrix6::zeros();
    p.fixed_view_mut::<3, 3>(0, 0).copy_from(q.matrix());
    p.fixed_view_mut::<3, 3>(3, 3).copy_from(q.matrix());
    let want = p.transpose() * a.stiffness * p;
    assert!(
        rel(&b.stiffness, &want) < 1e-11,
        "{}",
        rel(&b.stiffness, &want)
    );
    assert_eq!(a.free_dimension, b.free_dimension);
}

/// The grasp in millimetres (and tonnes, so that forces stay in N).
fn in_millimetres(g: &SpatialGrasp) -> SpatialGrasp {
    let k = 1000.0;
    let scale_iso = |i: &Isometry3<f64>| {
        Isometry3::from_parts(Translation3::from(i.translation.vector * k), i.rotation)
    };
    let mut m = g.clone();
    m.gravity *= k;
    m.object.mass /= k;
    m.object.com *= k;
    m.object.pose = scale_iso(&g.object.pose);
    m.object.shape = g.object.shape.as_ref().map(|s| match s {
        SolidShape::Sphere { radius } => SolidShape::Sphere { radius: radius * k },
        SolidShape::Ellipsoid { semi_axes } => SolidShape::Ellipsoid {
            semi_axes: semi_axes * k,
        },
        SolidShape::Cylinder { radius, length } => SolidShape::Cylinder {
            radius: radius * k,
            length: length.map(|l| l * k),
        },
    });
    m.length = g.length.map(|l| l * k);
    for f in &mut m.fingers {
        f.base = scale_iso(&f.base);
        for j in f.joints.iter_mut() {
            j.offset = scale_iso(&j.offset);
            j.com *= k;
            j.mass /= k;
            if j.kind == JointKind::Prismatic {
                j.position *= k;
            }
        }
        let n = f.joints.len();
        for r in 0..n {
            for c in 0..n {
                // Revolute: N·mm/rad (×1000); prismatic: N/mm (×1e-3); mixed: N (×1).
                f.stiffness[(r, c)] *= match (f.joints[r].kind, f.joints[c].kind) {
                    (JointKind::Revolute, JointKind::Revolute) => k,
                    (JointKind::Prismatic, JointKind::Prismatic) => 1.0 / k,
                    _ => 1.0,
                };
            }
        }
        f.tip.center *= k;
        f.tip.radius *= k;
        if let Some(c) = &mut f.contact.object_curvature {
            *c = match c {
                ObjectCurvature::Umbilic(v) => ObjectCurvature::Umbilic(*v / k),
                ObjectCurvature::Principal { k1, k2, direction } => ObjectCurvature::Principal {
                    k1: *k1 / k,
                    k2: *k2 / k,
                    direction: *direction,
                },
            };
        }
    }
    m
}

#[test]
fn millimetres_give_the_same_stiffness_and_verdict() {
    for g in [
        example1(0.5),
        ellipsoid_grasp(ContactModel::Rolling),
        ellipsoid_grasp(ContactModel::Sliding),
    ] {
        let a = spatial::analyse(&g, &Options::default()).unwrap();
        let b = spatial::analyse(&in_millimetres(&g), &Options::default()).unwrap();
        // H_mm = 1000 S⁻¹ H S⁻¹, S = diag(1000, 1000, 1000, 1, 1, 1).
        let s = Vector6::new(1e-3, 1e-3, 1e-3, 1.0, 1.0, 1.0);
        let want = Matrix6::from_fn(|r, c| 1000.0 * a.stiffness[(r, c)] * s[r] * s[c]);
        let err = Matrix6::from_fn(|r, c| {
            (b.stiffness[(r, c)] - want[(r, c)]).abs() / (s[r] * s[c] * 1000.0)
        });
        assert!(
            err.amax() < 1e-10 * a.stiffness.amax(),
            "{}",
            err.amax() / a.stiffness.amax()
        );
        assert_eq!(a.stable(), b.stable());
        assert_eq!(a.free_dimension, b.free_dimension);
        assert_eq!(a.neutral_directions.len(), b.neutral_directions.len());
        let codes =
            |x: &spatial::SpatialAnalysis| x.reasons.iter().map(|r| r.code()).collect::<Vec<_>>();
        assert_eq!(codes(&a), codes(&b));
        // Scaled eigenvalues are in N/m: ×1e-3 in N/mm.
        for (x, y) in a.scaled_eigenvalues.iter().zip(&b.scaled_eigenvalues) {
            assert!(
                (y - 1e-3 * x).abs()
                    < 1e-9
                        * a.scaled_eigenvalues
                            .iter()
                            .fold(0.0_f64, |m, v| m.max(v.abs()))
            );
        }
    }
}

#[test]
fn wrenches_and_torques_are_the_finger_statics() {
    for model in [ContactModel::Rolling, ContactModel::Sliding] {
        let g = ellipsoid_grasp(model);
        let a = spatial::analyse(&g, &Options::default()).unwrap();
        for (f, fa) in g.fingers.iter().zip(&a.fingers) {
            let frame = f.contact_frame();
            let fw = frame.rotation * f.contact.force;
            // G_k: the force at the contact point, in Σ_bo.
            let inv = g.object.pose.inverse();
            let p = (inv * Point3::from(frame.translation.vector)).coords;
            let fo = inv.rotation * fw;
            let m = p.cross(&fo);
            let want = Vector6::new(fo.x, fo.y, fo.z, m.x, m.y, m.z);
            assert!(
                (fa.wrench - want).amax() < 1e-12 * want.amax(),
                "{} {}",
                fa.wrench,
                want
            );
            // τ_s = Jᵀ f − τ_g by central differences of the forward kinematics: J of the
            // material contact point, τ_g of the links' weight.
            let n = f.joint_count();
            let h = 1e-6;
            let local = f.last_link_frame().inverse() * Point3::from(frame.translation.vector);
            let weight = |q: &[f64]| {
                let frames = f.link_frames(q);
                frames
                    .iter()
                    .zip(&f.joints)
                    .map(|(fr, j)| -j.mass * g.gravity.dot(&(fr * Point3::from(j.com)).coords))
                    .sum::<f64>()
            };
            let mut want = DVector::zeros(n);
            for i in 0..n {
                let mut qp = vec![0.0; n];
                let mut qm = vec![0.0; n];
                qp[i] = h;
                qm[i] = -h;
                let pp = f.link_frames(&qp).last().unwrap() * local;
                let pm = f.link_frames(&qm).last().unwrap() * local;
                let ji = (pp - pm) / (2.0 * h);
                let tg = (weight(&qp) - weight(&qm)) / (2.0 * h);
                want[i] = ji.dot(&fw) - tg;
            }
            let err = (&fa.joint_torques - &want).amax();
            assert!(
                err < 1e-7 * want.amax(),
                "{model:?}: {} vs {}",
                fa.joint_torques,
                want
            );
        }
    }
}

#[test]
fn the_analysis_is_symmetric_and_finite_on_a_skewed_grasp() {
    for model in [ContactModel::Rolling, ContactModel::Sliding] {
        let a = spatial::analyse(&ellipsoid_grasp(model), &Options::default()).unwrap();
        assert_eq!(a.free_dimension, 6);
        assert!((a.stiffness - a.stiffness.transpose()).amax() <= 1e-14 * a.stiffness.amax());
        assert_eq!(a.scaled_eigenvalues.len(), 6);
        assert!(a
            .fingers
            .iter()
            .all(|f| f.stability_condition.nrows()
                == if model == ContactModel::Rolling { 0 } else { 2 }));
    }
}

/// Eigenvalues of a symmetric 6×6 matrix, ascending.
fn eig(m: &Matrix6<f64>) -> Vec<f64> {
    let mut v: Vec<f64> = m.symmetric_eigen().eigenvalues.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The grasp with finger k's object curvature given explicitly as K + δ·ΔK (principal
/// form from the shape's K at the contact plus a positive semidefinite change).
fn with_curvature(g: &SpatialGrasp, k: usize, k1: f64, k2: f64, dir: Vector3<f64>) -> SpatialGrasp {
    let mut m = g.clone();
    m.fingers[k].contact.object_curvature = Some(ObjectCurvature::Principal {
        k1,
        k2,
        direction: dir,
    });
    m
}

/// The largest eigenvalue of ∂H/∂K_o[ΔK] relative to the largest |eigenvalue|, over the
/// three fingers and ΔK ∈ {diag(1, 0), diag(0, 1), I} (central differences of the exact H
/// in K on explicit patches).
fn curvature_claim(model: ContactModel, tangential: bool) -> f64 {
    let mut g = ellipsoid_grasp(model);
    g.object.shape = None;
    if !tangential {
        for f in &mut g.fingers {
            f.contact.force.y = 0.0;
            f.contact.force.z = 0.0;
        }
    }
    let base_k = [(30.0, 12.0), (25.0, 40.0), (18.0, 22.0)];
    let dirs = [
        Vector3::new(0.0, 1.0, 0.2),
        Vector3::new(1.0, 0.0, 0.3),
        Vector3::new(0.2, 0.3, 1.0),
    ];
    for k in 0..3 {
        g.fingers[k].contact.object_curvature = Some(ObjectCurvature::Principal {
            k1: base_k[k].0,
            k2: base_k[k].1,
            direction: dirs[k],
        });
    }
    let mut worst = f64::NEG_INFINITY;
    for k in 0..3 {
        for (d1, d2) in [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let h = 1e-3;
            let (k1, k2) = base_k[k];
            let plus = with_curvature(&g, k, k1 + h * d1, k2 + h * d2, dirs[k]);
            let minus = with_curvature(&g, k, k1 - h * d1, k2 - h * d2, dirs[k]);
            let hp = spatial::analyse(&plus, &Options::default())
                .unwrap()
                .stiffness;
            let hm = spatial::analyse(&minus, &Options::default())
                .unwrap()
                .stiffness;
            let ev = eig(&((hp - hm) / (2.0 * h)));
            let scale = ev.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            worst = worst.max(ev[5] / scale);
        }
    }
    worst
}

#[test]
fn claim_more_convex_contacts_soften_the_grasp() {
    // The seed's ∂H/∂κ ⪯ 0 carried to 3-D (spatial-model §1.7: a claim to test): for
    // pressing fingers and ΔK ⪰ 0, is ξᵀ ∂H/∂K_o[ΔK] ξ ≤ 0? It holds without tangential
    // forces, rolling or sliding (the largest eigenvalue is at the finite-difference level,
    // ~6e-7 and ~1e-10 of the largest |eigenvalue|); with tangential forces on rolling
    // contacts it does not: ∂H/∂K then has positive eigenvalues as large as its negative
    // ones on this grasp (the rolling term depends on K).
    let rolling_t = curvature_claim(ContactModel::Rolling, true);
    let rolling_0 = curvature_claim(ContactModel::Rolling, false);
    let sliding = curvature_claim(ContactModel::Sliding, false);
    println!("largest relative eigenvalue of dH/dK: rolling with tangential force {rolling_t:e}, rolling without {rolling_0:e}, sliding {sliding:e}");
    assert!(rolling_t > 0.1, "{rolling_t}");
    assert!(rolling_0 < 1e-5, "{rolling_0}");
    assert!(sliding < 1e-5, "{sliding}");
}

#[test]
fn claim_rolling_is_stiffer_than_sliding_at_zero_tangential_force() {
    // H_rolling − H_sliding ⪰ 0 with rank ≤ 2 at λ = 0 (normal forces only; spatial-model
    // §1.7: a claim to test) holds when the sliding finger's condition holds (the sliding
    // reduction is then a minimum over a larger set); without it the difference is
    // indefinite. Soft fingers (the grasp as built) and stiff ones (S × 1000).
    for stiff in [1.0, 1000.0] {
        let mut g = ellipsoid_grasp(ContactModel::Rolling);
        for f in &mut g.fingers {
            f.contact.force.y = 0.0;
            f.contact.force.z = 0.0;
            f.stiffness *= stiff;
        }
        let hr = spatial::analyse(&g, &Options::default()).unwrap().stiffness;
        for k in 0..3 {
            let mut s = g.clone();
            s.fingers[k].contact.model = ContactModel::Sliding;
            let a = spatial::analyse(&s, &Options::default()).unwrap();
            let ev = eig(&(hr - a.stiffness));
            let scale = ev.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            println!("S x {stiff}, finger {k}: sliding condition holds: {}, eigenvalues of H_r - H_s: {ev:?}", a.fingers[k].stable);
            if a.fingers[k].stable {
                assert!(ev[0] >= -1e-9 * scale, "finger {k}: {ev:?}");
                let rank = ev.iter().filter(|v| v.abs() > 1e-9 * scale).count();
                assert!(rank <= 2, "finger {k}: rank {rank}: {ev:?}");
            }
            if stiff > 1.0 {
                assert!(
                    a.fingers[k].stable,
                    "S x 1000: the sliding finger condition should hold"
                );
            }
        }
    }
}

#[test]
fn the_parts_of_why_add_up_to_the_margin() {
    for g in [
        example1(0.5),
        ellipsoid_grasp(ContactModel::Rolling),
        ellipsoid_grasp(ContactModel::Sliding),
    ] {
        let a = spatial::analyse(&g, &Options::default()).unwrap();
        let w = spatial::why::why(&g, &Options::default()).unwrap();
        let scale = a
            .scaled_eigenvalues
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(w.margin, a.margin());
        assert!(
            (w.total() - w.margin).abs() <= 1e-9 * scale,
            "{} vs {}",
            w.total(),
            w.margin
        );
    }
    // Example 1 embedded: the rolling term is part of its margin.
    let w = spatial::why::why(&example1(0.5), &Options::default()).unwrap();
    assert!(w.fingers.iter().any(|f| f.rolling.abs() > 0.0));
}

#[test]
fn the_second_order_energy_is_path_independent() {
    // Along any admissible path ë(0) = żᵀWż + G·ε̈(0) (eq 1.7): a straight ray and a curved
    // path ε = t d + t² c with the same initial velocity d give the same second-order form
    // once G·ε̈ = 2 G·c is taken off, although rolling is nonholonomic. Measured by the
    // exact energy (the fingers rolled along each path), on the three-finger ellipsoid
    // grasp (off equilibrium: G ≠ 0) and on the same grasp balanced.
    let options = spatial::verify::VerifyOptions::default();
    let mut balanced = ellipsoid_grasp(ContactModel::Rolling);
    spatial::forces::balance(&mut balanced, 5.0).unwrap();
    for g in [ellipsoid_grasp(ContactModel::Rolling), balanced] {
        let a = spatial::analyse(&g, &Options::default()).unwrap();
        let l = a.length;
        let d = Vector6::new(0.4 * l, -0.3 * l, 0.2 * l, 0.5, -0.2, 0.3);
        let c = Vector6::new(-0.6 * l, 0.2 * l, 0.5 * l, 0.3, 0.7, -0.4);
        let along = |c: &Vector6<f64>| {
            spatial::verify::energy_derivatives_along(&g, &d, c, &options).unwrap()
        };
        let (g_straight, straight) = along(&Vector6::zeros());
        let (g_curved, curved) = along(&c);
        let form = d.dot(&(a.stiffness * d));
        let scale = form.abs().max(a.wrench.dot(&c).abs());
        // ė(0) = G·d on both paths, to the scale of the finger wrenches.
        let gscale = a
            .fingers
            .iter()
            .map(|f| f.wrench.norm())
            .fold(0.0, f64::max)
            * d.norm();
        assert!(
            (g_straight - a.wrench.dot(&d)).abs() < 1e-8 * gscale,
            "{g_straight}"
        );
        assert!((g_curved - g_straight).abs() < 1e-8 * gscale, "{g_curved}");
        let curved_form = curved - 2.0 * a.wrench.dot(&c);
        assert!(
            (curved_form - straight).abs() < 1e-6 * scale,
            "straight {straight}, curved {curved} − 2G·c = {curved_form}"
        );
        assert!(
            (straight - form).abs() < 1e-6 * scale,
            "{straight} vs dᵀHd = {form}"
        );
        eprintln!(
            "equilibrium {}: straight {straight:.9e}, curved − 2G·c {curved_form:.9e}, dᵀHd {form:.9e}",
            a.equilibrium
        );
    }
}

#[test]
fn a_reused_evaluator_gives_what_a_fresh_one_gives() {
    // Grasps of other sizes and contact laws in turn through one evaluator: no buffer of a
    // previous grasp shows in the next result.
    let mut pinch = example1(0.5);
    pinch.fingers.truncate(2);
    let grasps = [
        ellipsoid_grasp(ContactModel::Rolling),
        ellipsoid_grasp(ContactModel::Sliding),
        example1(0.5),
        ellipsoid_grasp(ContactModel::Rolling),
        pinch,
        ellipsoid_grasp(ContactModel::Sliding),
    ];
    let mut ev = SpatialEvaluator::new(Options::default());
    for (i, g) in grasps.iter().enumerate() {
        let fresh = spatial::analyse(g, &Options::default());
        let reused = ev.evaluate(g).cloned();
        assert_eq!(
            format!("{reused:?}"),
            format!("{fresh:?}"),
            "grasp {i}: the reused evaluator differs"
        );
    }
}
