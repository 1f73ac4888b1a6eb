//! Property tests (proptest) on seeded random grasps (`support::random`): the
//! structure of H (eq 40) at equilibrium, the sign of the curvature effects (eqs 28,
//! 36), the rolling−sliding difference (eq 37), invariance under rotating the whole
//! grasp with gravity, and the zeros of a mirror-symmetric grasp (eq 44).

mod support {
    pub mod random;
}

use std::f64::consts::PI;

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::analysis::{analyse, GraspAnalysis, Options};
use graspstab_core::forces::balance;
use graspstab_core::model::{ContactModel, Finger, Fingertip, Grasp, JointKind};
use graspstab_core::se2::Pose;
use graspstab_core::verify::{
    exact_derivatives, grasp_energy_change, max_abs, nan_max, VerifyOptions,
};
use nalgebra::{DMatrix, Matrix3, Vector2, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use support::random::{raw_grasp, seeded, well_posed, Rng, Spec};

/// Random grasps with 2-4 joints per finger (closed forms and the general path).
fn any_joints() -> Spec {
    Spec {
        joints: (2, 4),
        ..Spec::default()
    }
}

proptest! {
    #![proptest_config(config(4))]

    /// The wrench stiffness K is symmetric at equilibrium; moving the grasp off
    /// equilibrium (one contact force scaled) makes K − Kᵀ exactly the bracket term
    /// of the residual wrench G: `K_xζ − K_ζx = G_y`, `K_yζ − K_ζy = −G_x`, `K_xy = K_yx`.
    #[test]
    fn wrench_stiffness_is_symmetric_exactly_at_equilibrium(seed in any::<u64>()) {
        let grasp = seeded(seed, &Spec::default());
        let Some(k) = wrench_stiffness(&grasp) else {
            return Err(TestCaseError::reject("no step size gives a converged wrench stiffness"));
        };
        let scale = max_abs(&k);
        prop_assert!(max_abs(&(k - k.transpose())) < 1e-8 * scale, "{k}");

        let mut off = grasp.clone();
        off.fingers[0].contact.force *= 1.2;
        let g = analysed(&off).wrench;
        let Some(k) = wrench_stiffness(&off) else {
            return Err(TestCaseError::reject("no step size gives a converged wrench stiffness"));
        };
        let skew = k - k.transpose();
        let force_scale = g.x.abs().max(g.y.abs());
        prop_assert!(force_scale > 1e-3);
        prop_assert!((skew[(0, 2)] - g.y).abs() < 1e-6 * force_scale + 1e-8 * scale, "{skew} G {g}");
        prop_assert!((skew[(1, 2)] + g.x).abs() < 1e-6 * force_scale + 1e-8 * scale, "{skew} G {g}");
        prop_assert!(skew[(0, 1)].abs() < 1e-6 * force_scale + 1e-8 * scale, "{skew}");
    }
}

/// `cases` cases from a fixed seed, so CI runs are reproducible; set
/// `PROPTEST_RNG_SEED` to any u64 to explore other grasps.
fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig {
        cases,
        ..ProptestConfig::default()
    };
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(2015);
    }
    c
}

fn relative(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    max_abs(&(a - b)) / nan_max(max_abs(b), f64::MIN_POSITIVE)
}

fn analysed(grasp: &Grasp) -> GraspAnalysis {
    analyse(grasp, &Options::default()).expect("well posed by construction")
}

proptest! {
    #![proptest_config(config(48))]

    /// At equilibrium H is symmetric: every three-joint finger's H_k assembled from the
    /// published blocks without symmetrising, U_εε + Q U_εαᵀ (eqs 25, 33 with Q of eqs
    /// 26, 34), is symmetric and equals the reported H_k; so is H_go (eq 39).
    #[test]
    fn stiffness_is_symmetric_at_equilibrium(seed in any::<u64>()) {
        let grasp = seeded(seed, &Spec::default());
        let a = analysed(&grasp);
        prop_assert!(a.equilibrium);
        let mut total = a.object_stiffness;
        let mut terms = max_abs(&a.object_stiffness);
        for f in &a.fingers {
            let correction = f.dalpha_deps * f.energy.eps_alpha.transpose();
            let raw = f.energy.eps_eps + correction;
            // Rounding is relative to the terms, which can cancel to a much smaller H_k
            // (large curvatures: U_εε ~ 1e9, H_k ~ 1e3).
            let scale = nan_max(max_abs(&f.energy.eps_eps), max_abs(&correction));
            terms = nan_max(terms, scale);
            prop_assert!(max_abs(&(raw - raw.transpose())) <= 1e-12 * scale, "{raw}");
            prop_assert!(max_abs(&(raw - f.stiffness)) <= 1e-12 * scale);
            total += raw;
        }
        prop_assert!(max_abs(&(total - total.transpose())) <= 1e-12 * terms);
        prop_assert!(max_abs(&(total - a.stiffness)) <= 1e-12 * terms);
    }

    /// A pressing finger gets softer on more curved surfaces: ∂H/∂κ_o and ∂H/∂κ_f are
    /// negative semidefinite (eqs 28, 36), for any joint count.
    #[test]
    fn curvature_derivatives_are_negative_semidefinite(seed in any::<u64>()) {
        let grasp = seeded(seed, &any_joints());
        let a = analysed(&grasp);
        let s = sensitivity(&grasp, &a).unwrap();
        for (fa, fs) in a.fingers.iter().zip(&s.fingers) {
            prop_assert!(fa.presses);
            for d in [fs.d_stiffness_d_object_curvature, fs.d_stiffness_d_finger_curvature] {
                let e = d.symmetric_eigenvalues();
                prop_assert!(e.max() <= 1e-10 * e.abs().max(), "{e}");
            }
        }
    }

    /// H^fd = H_rolling − H_sliding (eq 37) is positive semidefinite and of rank one — not
    /// positive definite as printed. Grasps without gravity whose fingers press along
    /// their normals only (f_y = 0, so both contact conditions carry the same forces;
    /// eq 37 needs no equilibrium), sliding and rolling twins.
    #[test]
    fn rolling_minus_sliding_is_positive_semidefinite_of_rank_one(seed in any::<u64>()) {
        let spec = Spec { sliding: 1.0, gravity: false, ..Spec::default() };
        let mut rng = Rng::new(seed);
        let mut sliding = raw_grasp(&mut rng, &spec);
        for f in &mut sliding.fingers {
            f.contact.force = Vector2::new(-rng.range(1.0, 50.0), 0.0);
        }
        let mut rolling = sliding.clone();
        for f in &mut rolling.fingers {
            f.contact.model = ContactModel::Rolling;
        }
        let (Ok(a_s), Ok(a_r)) = (
            analyse(&sliding, &Options::default()),
            analyse(&rolling, &Options::default()),
        ) else {
            return Err(TestCaseError::reject("a finger is at a singularity"));
        };
        let s = sensitivity(&sliding, &a_s).unwrap();
        for (k, fs) in s.fingers.iter().enumerate() {
            let d = fs.contact_condition_difference.expect("f_y = 0");
            let e = d.symmetric_eigenvalues();
            let mut by_size = [e[0], e[1], e[2]];
            by_size.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
            let big = by_size[2].abs();
            // Rank one: two eigenvalues vanish.
            prop_assert!(by_size[1].abs() <= 1e-9 * big, "{e}");
            // Positive semidefinite where the finger condition holds (U_αα ≻ 0, so
            // det U_αα > 0 and U^r_αα > 0 in eq 37).
            if a_s.fingers[k].condition.holds() {
                prop_assert!(by_size[2] > 0.0, "{e}");
            }
            // The rank-one form is the difference of the two stiffnesses, to rounding: of
            // the terms that cancel in them (U_εε can be ~1e6 times H_k), or of H_k
            // times the condition number of U_αα (nearly singular: H_k itself is
            // ill-conditioned in the inputs).
            let (h_r, h_s) = (a_r.fingers[k].stiffness, a_s.fingers[k].stiffness);
            let scale = nan_max(max_abs(&h_r), max_abs(&h_s));
            let terms = nan_max(max_abs(&a_s.fingers[k].energy.eps_eps), scale);
            let u = a_s.fingers[k].energy.alpha_alpha.symmetric_eigenvalues().abs();
            let cond = u.max() / u.min();
            let err = max_abs(&(h_r - h_s - d));
            prop_assert!(err < 1e-12 * terms.max(cond * scale), "{} vs {d}", h_r - h_s);
        }
    }

    /// Turning every pose and the gravity together about the base origin changes nothing
    /// in the object frame: G and H of the closed forms (and general path).
    #[test]
    fn rotating_grasp_and_gravity_leaves_g_and_h_unchanged(
        seed in any::<u64>(),
        angle in -PI..PI,
    ) {
        let grasp = seeded(seed, &any_joints());
        let (a, b) = (analysed(&grasp), analysed(&grasp.rotated(angle)));
        prop_assert!(relative(&b.stiffness, &a.stiffness) < 1e-10);
        let scale = a.fingers.iter().map(|f| max_abs(&f.wrench)).fold(0.0, nan_max);
        prop_assert!(max_abs(&(b.wrench - a.wrench)) < 1e-10 * scale);
        for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
            prop_assert!(relative(&fb.stiffness, &fa.stiffness) < 1e-10);
            prop_assert!(max_abs(&(fb.wrench - fa.wrench)) < 1e-10 * scale);
        }
    }

    /// A grasp that is its own mirror image about the object's y axis (gravity along it,
    /// centre of mass on it) has h12 = h23 = 0 (eq 44), for any fingers.
    #[test]
    fn mirror_symmetric_grasp_has_zero_h12_and_h23(seed in any::<u64>()) {
        let Some(grasp) = mirror_symmetric(seed) else {
            return Err(TestCaseError::reject("no balanced mirror grasp for this seed"));
        };
        let a = analysed(&grasp);
        let scale = a.fingers.iter().map(|f| max_abs(&f.stiffness)).fold(0.0, nan_max);
        let h = a.stiffness;
        // Each finger's H_k is full; the mirror pairs cancel h12 and h23 (to rounding
        // of the fingers' stiffness).
        prop_assert!(a.fingers.iter().any(|f| f.stiffness[(0, 1)].abs() > 1e-6 * scale));
        prop_assert!(h[(0, 1)].abs() < 1e-12 * scale && h[(1, 2)].abs() < 1e-12 * scale, "{h}");
    }
}

proptest! {
    // The exact-energy verifier costs ~50 ms a grasp: fewer cases.
    #![proptest_config(config(6))]

    /// The rotation invariance holds for the exact energy too.
    #[test]
    fn rotating_grasp_and_gravity_leaves_the_exact_g_and_h_unchanged(
        seed in any::<u64>(),
        angle in -PI..PI,
    ) {
        let grasp = seeded(seed, &Spec::default());
        let o = VerifyOptions::default();
        let (a, b) = (
            exact_derivatives(&grasp, &o).unwrap(),
            exact_derivatives(&grasp.rotated(angle), &o).unwrap(),
        );
        prop_assert!(relative(&b.stiffness, &a.stiffness) < 1e-9);
        let scale = a.fingers.iter().map(|f| max_abs(&f.wrench)).fold(0.0, nan_max);
        prop_assert!(max_abs(&(b.wrench - a.wrench)) < 1e-9 * scale);
    }

    /// And the exact Hessian of a mirror-symmetric grasp has the zeros of eq (44).
    #[test]
    fn mirror_symmetric_grasp_has_zero_exact_h12_and_h23(seed in any::<u64>()) {
        let Some(grasp) = mirror_symmetric(seed) else {
            return Err(TestCaseError::reject("no balanced mirror grasp for this seed"));
        };
        let exact = exact_derivatives(&grasp, &VerifyOptions::default()).unwrap();
        let scale = exact.fingers.iter().map(|f| max_abs(&f.stiffness)).fold(0.0, nan_max);
        let h = exact.stiffness;
        // To the verifier's accuracy: 1e-10, or three times its own error estimate.
        let tol = (1e-10 * scale).max(3.0 * exact.error_estimate.stiffness);
        prop_assert!(h[(0, 1)].abs() < tol && h[(1, 2)].abs() < tol, "{h}");
    }
}

/// The stiffness as the derivative of the object's wrench along body motions:
/// `K_ij = ∂²U(Σ_bo · E(t e_j) · E(s e_i)) / ∂t ∂s` at 0, with E(ε) = A_t A_r (eq 2) and
/// U the exact energy. Unlike the Hessian in the fixed coordinates ε, K carries the
/// bracket of the two motions acting on the wrench G, so it is symmetric exactly when G
/// is zero: `K_ij − K_ji = G · (∂²ε(t e_j, s e_i) − ∂²ε(t e_i, s e_j))`. Four-corner
/// differences at steps h and h/2, extrapolated once, for h = 4e-3 rad (and 4e-3 × the
/// grasp size), h/4, h/16, ... until two successive results agree to 1e-9: near a fold
/// of a finger's stationary point the energy is far from quadratic over the larger
/// steps, or not defined there. `None` if no two agree down to h/256.
fn wrench_stiffness(grasp: &Grasp) -> Option<Matrix3<f64>> {
    let size = grasp
        .fingers
        .iter()
        .map(|f| (f.contact_frame().translation() - grasp.object.pose.translation()).norm())
        .fold(1e-3, nan_max);
    let estimate = |h: f64| {
        let step = Vector3::new(h * size, h * size, h);
        let motion = |i: usize, a: f64| {
            let mut v = Vector3::zeros();
            v[i] = a * step[i];
            Pose::new(v.x, v.y, v.z)
        };
        let mut k = Matrix3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                let u = |t: f64, s: f64| {
                    let eps = (motion(j, t) * motion(i, s)).to_vector();
                    grasp_energy_change(grasp, eps).ok()
                };
                k[(i, j)] = (u(1.0, 1.0)? - u(1.0, -1.0)? - u(-1.0, 1.0)? + u(-1.0, -1.0)?)
                    / (4.0 * step[i] * step[j]);
            }
        }
        Some(k)
    };
    let extrapolated = |h: f64| Some((4.0 * estimate(h / 2.0)? - estimate(h)?) / 3.0);
    let mut previous: Option<Matrix3<f64>> = None;
    for h in [4e-3, 1e-3, 2.5e-4, 6.25e-5, 1.5625e-5] {
        let k = extrapolated(h);
        if let (Some(k), Some(p)) = (k, previous) {
            if max_abs(&(k - p)) <= 1e-9 * max_abs(&k) {
                return Some(k);
            }
        }
        previous = k;
    }
    None
}

/// `F A F` with F = diag(1, −1): a local transform seen in mirrored (y-flipped) frames.
fn mirror_local(p: &Pose) -> Pose {
    let t = p.translation();
    Pose::new(t.x, -t.y, -p.angle())
}

/// The mirror image of a finger about the base frame's y axis. A frame `A` becomes
/// `M A F` (M: x ↦ −x in the base, F: y ↦ −y locally, so the frame stays right-handed):
/// the base `(x, y, θ)` goes to `(−x, y, π − θ)`, local transforms to `F T F`, revolute
/// joint positions and displacements change sign (prismatic ones do not), so the
/// stiffness becomes `D S D` with D = diag(∓1).
fn mirror_finger(f: &Finger) -> Finger {
    let mut m = f.clone();
    m.name = format!("{}-mirror", f.name);
    let b = f.base.translation();
    m.base = Pose::new(-b.x, b.y, PI - f.base.angle());
    let signs: Vec<f64> = f
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => -1.0,
            JointKind::Prismatic => 1.0,
        })
        .collect();
    for (j, s) in m.joints.iter_mut().zip(&signs) {
        j.offset = mirror_local(&j.offset);
        j.position *= s;
        j.com = Vector2::new(j.com.x, -j.com.y);
    }
    m.tip = match f.tip {
        Fingertip::Round {
            offset,
            contact_angle,
            radius,
        } => Fingertip::Round {
            offset: mirror_local(&offset),
            contact_angle: -contact_angle,
            radius,
        },
        Fingertip::Frame { frame, curvature } => Fingertip::Frame {
            frame: mirror_local(&frame),
            curvature,
        },
    };
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(signs));
    m.stiffness = &d * &f.stiffness * &d;
    m.contact.force.y = -f.contact.force.y;
    m
}

/// One or two random fingers and their mirror images around an object whose frame is
/// on the mirror axis, gravity along the axis (either way), centre of mass on it,
/// forces from `forces::balance`.
fn mirror_symmetric(seed: u64) -> Option<Grasp> {
    let mut rng = Rng::new(seed);
    let spec = Spec {
        fingers: (1, 2),
        joints: (2, 4),
        ..Spec::default()
    };
    let raw = raw_grasp(&mut rng, &spec);
    // Move the object frame to (0, 0.07) with angle 0: the mirror axis is x = 0.
    let to_axis = Pose::new(0.0, 0.07, 0.0) * raw.object.pose.inverse();
    let mut fingers: Vec<Finger> = raw
        .fingers
        .iter()
        .map(|f| {
            let mut f = f.clone();
            f.base = to_axis * f.base;
            f
        })
        .collect();
    let mirrored: Vec<Finger> = fingers.iter().map(mirror_finger).collect();
    for (f, m) in fingers.iter().zip(&mirrored) {
        let (p, q) = (
            f.contact_frame().translation(),
            m.contact_frame().translation(),
        );
        assert!(
            (p.x + q.x).abs() < 1e-12 && (p.y - q.y).abs() < 1e-12,
            "mirror: {p} {q}"
        );
    }
    fingers.extend(mirrored);
    let g = if rng.chance(0.5) { -9.8 } else { 9.8 };
    let mut object = raw.object;
    object.pose = Pose::new(0.0, 0.07, 0.0);
    object.com = Vector2::new(0.0, rng.range(-0.01, 0.01));
    let mut grasp = Grasp::new([0.0, g], object, fingers);
    balance(&mut grasp, rng.range(1.0, 50.0)).ok()?;
    well_posed(&grasp).then_some(grasp)
}
