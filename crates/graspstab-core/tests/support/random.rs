//! Seeded random grasps for the tests: 2-4 fingers around an object, mixed revolute and
//! prismatic joints, full SPD stiffness, link and object centres of mass away from the
//! frames, gravity in any direction, convex/flat/concave surfaces, rolling and sliding
//! contacts, and contact forces that hold the object (gravity part plus a grip of
//! 1-50 N, from `forces::balance`).
//!
//! Each finger is built from its contact backwards: the contact point and normal are
//! drawn on the object, the chain (offsets, joint positions, tip) is drawn, and the
//! finger base is placed so that the chain ends exactly at the contact.
#![allow(dead_code)]

use std::f64::consts::PI;

use graspstab_core::analysis::{analyse, FingerAnalysis, Options, StabilityCondition};
use graspstab_core::forces::balance;
use graspstab_core::model::{
    Contact, ContactModel, Finger, Fingertip, Grasp, Joint, JointKind, Object,
};
use graspstab_core::se2::Pose;
use nalgebra::{DMatrix, Vector2};

/// SplitMix64: a small, well-mixed, seedable generator (no dependency needed).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in lo..=hi.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// What to draw.
#[derive(Clone, Debug)]
pub struct Spec {
    /// Finger count range (inclusive).
    pub fingers: (usize, usize),
    /// Joint count range (inclusive) per finger.
    pub joints: (usize, usize),
    /// Probability that a contact is sliding.
    pub sliding: f64,
    /// Probability that a joint is prismatic (at least one revolute joint is kept).
    pub prismatic: f64,
    /// Gravity and masses on.
    pub gravity: bool,
    /// At least this many rolling contacts (sliding ones drawn beyond are made rolling,
    /// first fingers first): rolling fingers can carry the weight and the tangential
    /// load that sliding ones cannot, so a grasp with sliding contacts can balance.
    pub rolling_at_least: usize,
}

impl Default for Spec {
    fn default() -> Self {
        Spec {
            fingers: (2, 4),
            joints: (3, 3),
            sliding: 0.5,
            prismatic: 0.3,
            gravity: true,
            rolling_at_least: 0,
        }
    }
}

/// Curvatures (κ_o, κ_f): convex, flat or concave, with κ_o + κ_f ≥ 20 1/m.
fn curvatures(rng: &mut Rng) -> (f64, Option<f64>) {
    // κ_f: None = a round tip of radius 4-10 mm; otherwise an explicit curvature.
    let kappa_f = match rng.int(0, 3) {
        0 | 1 => None,
        2 => Some(0.0),
        _ => Some(rng.range(-40.0, 300.0)),
    };
    let kf = kappa_f.unwrap_or(150.0);
    let kappa_o = match rng.int(0, 3) {
        0 => rng.range(20.0, 150.0),
        1 => 0.0,
        2 => rng.range(-0.6 * kf.max(0.0), 0.0),
        _ => rng.range(-20.0, 80.0),
    };
    let kappa_o = if kappa_o + kf < 20.0 {
        20.0 - kf + rng.range(0.0, 50.0)
    } else {
        kappa_o
    };
    (kappa_o, kappa_f)
}

/// A random SPD stiffness for the joint kinds: `D^½ C D^½` with C a random
/// well-conditioned SPD matrix and D = 0.3-3 N·m/rad (revolute), 300-3000 N/m
/// (prismatic).
fn stiffness(rng: &mut Rng, kinds: &[JointKind]) -> DMatrix<f64> {
    let n = kinds.len();
    let a = DMatrix::from_fn(n, n, |_, _| rng.range(-0.5, 0.5));
    let c = &a * a.transpose() + DMatrix::identity(n, n) * 0.5;
    let d: Vec<f64> = kinds
        .iter()
        .map(|k| match k {
            JointKind::Revolute => rng.range(0.3, 3.0),
            JointKind::Prismatic => rng.range(300.0, 3000.0),
        })
        .collect();
    let s = DMatrix::from_fn(n, n, |i, j| c[(i, j)] * (d[i] * d[j]).sqrt());
    0.5 * (&s + s.transpose())
}

/// One finger ending at the object contact frame `contact_in_base` (x axis = object
/// outward normal), i.e. Σ_Lfk = contact_in_base · A_r(π).
fn finger(rng: &mut Rng, spec: &Spec, k: usize, contact_in_base: &Pose) -> Finger {
    let n = rng.int(spec.joints.0, spec.joints.1);
    let mut kinds: Vec<JointKind> = (0..n)
        .map(|_| {
            if rng.chance(spec.prismatic) {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            }
        })
        .collect();
    if !kinds.contains(&JointKind::Revolute) {
        let l = rng.int(0, n - 1);
        kinds[l] = JointKind::Revolute;
    }
    let joints: Vec<Joint> = kinds
        .iter()
        .enumerate()
        .map(|(l, &kind)| {
            let offset = if l == 0 {
                Pose::identity()
            } else {
                Pose::new(
                    rng.range(0.015, 0.04),
                    rng.range(-0.004, 0.004),
                    rng.range(-0.6, 0.6),
                )
            };
            let position = match kind {
                JointKind::Revolute => rng.range(-1.0, 1.0),
                JointKind::Prismatic => rng.range(-0.01, 0.01),
            };
            let mut j = Joint::new(kind, offset, position);
            if spec.gravity {
                j = j.with_mass(
                    rng.range(0.005, 0.05),
                    [rng.range(0.005, 0.02), rng.range(-0.003, 0.003)],
                );
            }
            j
        })
        .collect();
    let (kappa_o, kappa_f) = curvatures(rng);
    let tip_offset = Pose::new(rng.range(0.015, 0.04), rng.range(-0.003, 0.003), 0.0);
    let tip = match kappa_f {
        None => Fingertip::Round {
            offset: tip_offset,
            contact_angle: rng.range(-0.8, 0.8),
            radius: rng.range(0.004, 0.01),
        },
        Some(curvature) => Fingertip::Frame {
            frame: tip_offset * Pose::rotation_of(rng.range(-0.8, 0.8)),
            curvature,
        },
    };
    let model = if rng.chance(spec.sliding) {
        ContactModel::Sliding
    } else {
        ContactModel::Rolling
    };
    let mut f = Finger::new(
        format!("finger-{}", k + 1),
        Pose::identity(),
        joints,
        tip,
        Contact::new(model, kappa_o, [-1.0, 0.0]),
    );
    f.stiffness = stiffness(rng, &kinds);
    // Place the base so that the chain ends at the contact.
    let wanted = *contact_in_base * Pose::rotation_of(PI);
    f.base = wanted * f.contact_frame().inverse();
    f
}

/// A random grasp (not yet balanced): contacts spread around the object.
pub fn raw_grasp(rng: &mut Rng, spec: &Spec) -> Grasp {
    let count = rng.int(spec.fingers.0, spec.fingers.1);
    let object_pose = Pose::new(
        rng.range(-0.03, 0.03),
        rng.range(0.04, 0.1),
        rng.range(-PI, PI),
    );
    let start = rng.range(-PI, PI);
    let mut fingers: Vec<Finger> = (0..count)
        .map(|k| {
            let phi = start + 2.0 * PI * k as f64 / count as f64 + rng.range(-0.3, 0.3);
            let r = rng.range(0.015, 0.03);
            let normal = phi + rng.range(-0.25, 0.25);
            let contact = object_pose * Pose::new(r * phi.cos(), r * phi.sin(), normal);
            finger(rng, spec, k, &contact)
        })
        .collect();
    let rolling = |fs: &[Finger]| {
        fs.iter()
            .filter(|f| f.contact.model == ContactModel::Rolling)
            .count()
    };
    for k in 0..fingers.len() {
        if rolling(&fingers) >= spec.rolling_at_least {
            break;
        }
        fingers[k].contact.model = ContactModel::Rolling;
    }
    let (mass, com, gravity) = if spec.gravity {
        let dir = rng.range(-PI, PI);
        (
            rng.range(0.0, 0.5),
            Vector2::new(rng.range(-0.01, 0.01), rng.range(-0.01, 0.01)),
            [9.8 * dir.cos(), 9.8 * dir.sin()],
        )
    } else {
        (0.0, Vector2::zeros(), [0.0, 0.0])
    };
    let mut object = Object::new(mass, object_pose);
    object.com = com;
    Grasp::new(gravity, object, fingers)
}

/// Conditioning filter: the closed forms evaluate, every finger presses with ≥ 0.5 N,
/// the finger Jacobians are not near a singularity and no finger is so close to its
/// stability boundary that its constrained stationary point folds away within 0.2 mm
/// (where H_k blows up and no finite-difference check is meaningful).
pub fn well_posed(grasp: &Grasp) -> bool {
    let Ok(a) = analyse(grasp, &Options::default()) else {
        return false;
    };
    a.equilibrium
        && a.fingers.iter().zip(&grasp.fingers).all(|(f, finger)| {
            jacobian_condition(f, finger) < 100.0
                && f.force.x < -0.5
                && f.force.norm() < 80.0
                && fold_distance(f, finger) > 2e-4
        })
}

/// How far (m or rad of object motion) the finger's constrained stationary point is
/// estimated to persist: near a stability boundary it folds away at a distance
/// ~ c² / (U_ααα · U_εα), with c the smallest |eigenvalue| of the finger condition and the
/// third derivative estimated as (|κ_o| + |κ_f|) · max|U_αα|. A finite-difference check
/// needs steps well inside it. For n ≠ 3 joints (no α-parametrised blocks) the tangent
/// condition is only required not to be small against the joint stiffness: infinite when
/// its smallest |eigenvalue| exceeds 10 % of the smallest eigenvalue of S_k, else 0.
pub fn fold_distance(f: &FingerAnalysis, finger: &Finger) -> f64 {
    let c = f
        .condition
        .eigenvalues()
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(v.abs()));
    if let StabilityCondition::Tangent(_) = f.condition {
        let s_min = finger.stiffness.symmetric_eigenvalues().min();
        return if c > 0.1 * s_min { f64::INFINITY } else { 0.0 };
    }
    let kappa = f.object_curvature.abs() + f.finger_curvature.abs();
    let third = kappa * f.energy.alpha_alpha.amax();
    c * c / (third * f.energy.eps_alpha.amax()).max(1e-300)
}

/// The condition number of the finger's closure Jacobian, made dimensionless
/// (translation rows divided by the finger's lever length L, prismatic and arc-length
/// columns multiplied by it): for three joints Lfk J itself (eq 14, the closed forms
/// invert it); otherwise `[Lfk J, C]` with the contact columns of eq (13),
/// C = [(−u₂; κ_o), (−u₂; −κ_f)] for sliding and their difference for rolling.
pub fn jacobian_condition(f: &FingerAnalysis, finger: &Finger) -> f64 {
    let j = &f.jacobian;
    let n = j.ncols();
    let lever = |c: usize| (j[(0, c)].powi(2) + j[(1, c)].powi(2)).sqrt();
    let length = (0..n)
        .filter(|&c| finger.joints[c].kind == JointKind::Revolute)
        .map(lever)
        .fold(1e-3, f64::max);
    let (ko, kf) = (f.object_curvature, f.finger_curvature);
    let contact: Vec<[f64; 3]> = match (n, f.model) {
        (3, _) => vec![],
        (_, ContactModel::Rolling) => vec![[0.0, 0.0, ko + kf]],
        (_, ContactModel::Sliding) => vec![[0.0, -1.0, ko], [0.0, -1.0, -kf]],
    };
    let cols = n + contact.len();
    let scaled = DMatrix::from_fn(3, cols, |r, c| {
        let row = if r < 2 { 1.0 / length } else { 1.0 };
        if c < n {
            let col = match finger.joints[c].kind {
                JointKind::Revolute => 1.0,
                JointKind::Prismatic => length,
            };
            j[(r, c)] * row * col
        } else {
            contact[c - n][r] * row * length
        }
    });
    let s = scaled.singular_values();
    s.max() / s.min().max(1e-300)
}

/// A random balanced grasp: forces from `forces::balance` with a grip of 1-50 N; drawn
/// again (from the same generator) until it is well posed.
pub fn grasp(rng: &mut Rng, spec: &Spec) -> Grasp {
    grasp_counting(rng, spec).0
}

/// [`grasp`] and how many draws it took (1: the first draw was kept), so that a campaign
/// can report and guard how much its generator discards.
pub fn grasp_counting(rng: &mut Rng, spec: &Spec) -> (Grasp, usize) {
    for draw in 1..=10_000 {
        let mut g = raw_grasp(rng, spec);
        let grip = rng.range(1.0, 50.0);
        if balance(&mut g, grip).is_ok() && well_posed(&g) {
            return (g, draw);
        }
    }
    panic!("no well-posed random grasp in 10 000 draws for {spec:?}");
}

/// How many seeded grasps a campaign test runs: `default`, or `GRASPSTAB_RANDOM_CASES`
/// when set (a longer campaign; run it with `--release`).
pub fn campaign_cases(default: u64) -> u64 {
    std::env::var("GRASPSTAB_RANDOM_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(default)
}

/// The grasp of `seed`.
pub fn seeded(seed: u64, spec: &Spec) -> Grasp {
    seeded_counting(seed, spec).0
}

/// The grasp of `seed` and how many draws it took (see [`grasp_counting`]).
pub fn seeded_counting(seed: u64, spec: &Spec) -> (Grasp, usize) {
    let mut rng = Rng::new(seed);
    let (mut g, draws) = grasp_counting(&mut rng, spec);
    g.name = format!("random-seed-{seed}");
    (g, draws)
}
