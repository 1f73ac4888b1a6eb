//! Shared by the placement tests: seeded random fingers as plain numbers, an independent
//! forward kinematics (3×3 homogeneous matrices, eq 3 / Table 2), the contract's metric,
//! and an independent multi-start placement solver (finite-difference Jacobians).
#![allow(dead_code)]

use std::f64::consts::{PI, TAU};

use graspstab::model::{Contact, ContactModel, Finger, Fingertip, Joint, JointKind};
use graspstab::placement::{Placement, Target};
use graspstab::Pose;
use nalgebra::{Matrix3, Vector2, Vector3};

/// SplitMix64: a small seeded generator, so the cases are the same on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
}

pub type M3 = [[f64; 3]; 3];

pub fn hom(x: f64, y: f64, a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]]
}

pub fn mul(a: &M3, b: &M3) -> M3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

#[derive(Clone, Copy, Debug)]
pub enum TipSpec {
    Round { offset: [f64; 3], radius: f64 },
    Frame { frame: [f64; 3], curvature: f64 },
}

/// A finger as plain numbers, independent of the library's types.
#[derive(Clone, Debug)]
pub struct Spec {
    pub base: [f64; 3],
    /// (prismatic, offset x, y, angle)
    pub joints: Vec<(bool, [f64; 3])>,
    pub tip: TipSpec,
    /// θ_k is an unknown.
    pub free_tip: bool,
    pub size: f64,
}

impl Spec {
    pub fn unknowns(&self) -> usize {
        self.joints.len() + usize::from(self.free_tip)
    }
    pub fn is_angle(&self, i: usize) -> bool {
        self.joints.get(i).is_none_or(|j| !j.0)
    }
    pub fn weight(&self, i: usize) -> f64 {
        if self.is_angle(i) {
            1.0
        } else {
            self.size
        }
    }

    /// The contact frame Σ_Lfk in the base frame, from the joint positions and θ_k.
    pub fn contact_frame(&self, q: &[f64], theta: f64) -> M3 {
        let [x, y, a] = self.base;
        let mut t = hom(x, y, a);
        for ((prismatic, [ox, oy, oa]), q) in self.joints.iter().zip(q) {
            t = mul(&t, &hom(*ox, *oy, *oa));
            let motion = if *prismatic {
                hom(*q, 0.0, 0.0)
            } else {
                hom(0.0, 0.0, *q)
            };
            t = mul(&t, &motion);
        }
        match self.tip {
            TipSpec::Round {
                offset: [x, y, a],
                radius,
            } => {
                let t = mul(&t, &hom(x, y, a));
                let t = mul(&t, &hom(0.0, 0.0, theta));
                mul(&t, &hom(radius, 0.0, 0.0))
            }
            TipSpec::Frame {
                frame: [x, y, a], ..
            } => mul(&t, &hom(x, y, a)),
        }
    }

    /// (|p − p*|, R·|angle between Σ_Lfk's x axis and −n|) at unknowns `x`.
    pub fn misses(&self, x: &[f64], theta_kept: f64, target: &Target) -> (f64, f64) {
        let n = self.joints.len();
        let theta = if self.free_tip { x[n] } else { theta_kept };
        let t = self.contact_frame(&x[..n], theta);
        let d = Vector2::new(t[0][2] - target.point.x, t[1][2] - target.point.y);
        let axis = Vector2::new(t[0][0], t[1][0]);
        let minus_n = -target.normal.normalize();
        let angle = (axis.x * minus_n.y - axis.y * minus_n.x).atan2(axis.dot(&minus_n));
        (d.norm(), self.size * angle.abs())
    }

    /// The residual vector c = (p − p*, R·angle) used by the independent solver.
    pub fn closure(&self, x: &[f64], theta_kept: f64, target: &Target) -> Vector3<f64> {
        let n = self.joints.len();
        let theta = if self.free_tip { x[n] } else { theta_kept };
        let t = self.contact_frame(&x[..n], theta);
        let axis = Vector2::new(t[0][0], t[1][0]);
        let minus_n = -target.normal.normalize();
        let angle = (minus_n.x * axis.y - minus_n.y * axis.x).atan2(axis.dot(&minus_n));
        Vector3::new(
            t[0][2] - target.point.x,
            t[1][2] - target.point.y,
            self.size * angle,
        )
    }

    /// Σ((x − x⁰)/w)², revolute and θ_k differences wrapped into (−π, π].
    pub fn metric(&self, x: &[f64], guess: &[f64]) -> f64 {
        (0..self.unknowns())
            .map(|i| {
                let d = x[i] - guess[i];
                let d = if self.is_angle(i) { wrap(d) } else { d };
                (d / self.weight(i)).powi(2)
            })
            .sum()
    }

    pub fn finger(&self, guess: &[f64], theta: f64) -> Finger {
        let [x, y, a] = self.base;
        let joints = self
            .joints
            .iter()
            .zip(guess)
            .map(|((prismatic, [ox, oy, oa]), q)| {
                let kind = if *prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                };
                Joint::new(kind, Pose::new(*ox, *oy, *oa), *q)
            })
            .collect();
        let tip = match self.tip {
            TipSpec::Round {
                offset: [x, y, a],
                radius,
            } => Fingertip::Round {
                offset: Pose::new(x, y, a),
                contact_angle: theta,
                radius,
            },
            TipSpec::Frame {
                frame: [x, y, a],
                curvature,
            } => Fingertip::Frame {
                frame: Pose::new(x, y, a),
                curvature,
            },
        };
        Finger::new(
            "random",
            Pose::new(x, y, a),
            joints,
            tip,
            Contact::new(ContactModel::Rolling, 0.0, [-1.0, 0.0]),
        )
    }

    /// An upper bound of how far the contact point can be from the base.
    pub fn reach(&self) -> f64 {
        let links: f64 = self.joints.iter().map(|(_, [x, y, _])| x.hypot(*y)).sum();
        links
            + match self.tip {
                TipSpec::Round {
                    offset: [x, y, _],
                    radius,
                } => x.hypot(y) + radius,
                TipSpec::Frame {
                    frame: [x, y, _], ..
                } => x.hypot(y),
            }
    }
}

pub fn wrap(a: f64) -> f64 {
    let w = a - TAU * (a / TAU).round();
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// A random finger of 2-5 joints (prismatic mixed in), its posture `truth` (joints, then
/// θ_k) and the guesses.
pub fn random_case(rng: &mut Rng, all_revolute: bool) -> (Spec, Vec<f64>, Vec<f64>) {
    let n = 2 + (rng.next() % 4) as usize;
    let joints = (0..n)
        .map(|l| {
            let prismatic = !all_revolute && rng.chance(0.3);
            let offset = if l == 0 {
                [rng.uniform(0.0, 0.01), 0.0, rng.uniform(-0.5, 0.5)]
            } else {
                [
                    rng.uniform(0.015, 0.04),
                    rng.uniform(-0.005, 0.005),
                    rng.uniform(-0.3, 0.3),
                ]
            };
            (prismatic, offset)
        })
        .collect();
    let round = rng.chance(0.7);
    let tip = if round {
        TipSpec::Round {
            offset: [
                rng.uniform(0.01, 0.03),
                rng.uniform(-0.003, 0.003),
                rng.uniform(-0.3, 0.3),
            ],
            radius: rng.uniform(0.003, 0.01),
        }
    } else {
        TipSpec::Frame {
            frame: [
                rng.uniform(0.01, 0.03),
                rng.uniform(-0.005, 0.005),
                rng.uniform(-0.5, 0.5),
            ],
            curvature: rng.uniform(-50.0, 200.0),
        }
    };
    let spec = Spec {
        base: [
            rng.uniform(-0.05, 0.05),
            rng.uniform(-0.05, 0.05),
            rng.uniform(-PI, PI),
        ],
        joints,
        tip,
        free_tip: round && rng.chance(0.5),
        size: rng.uniform(0.01, 0.05),
    };
    let truth: Vec<f64> = (0..n + 1)
        .map(|i| match spec.joints.get(i) {
            Some((true, _)) => rng.uniform(0.0, 0.03),
            Some((false, _)) => rng.uniform(-PI, PI),
            None => rng.uniform(-1.5, 1.5),
        })
        .collect();
    let near = rng.chance(0.5);
    let guess = (0..n + 1)
        .map(|i| {
            let w = spec.weight(i);
            if near {
                truth[i] + w * rng.uniform(-0.4, 0.4)
            } else if spec.is_angle(i) {
                rng.uniform(-PI, PI)
            } else {
                rng.uniform(-0.02, 0.04)
            }
        })
        .collect();
    (spec, truth, guess)
}

/// The target the posture `truth` touches.
pub fn target_of(spec: &Spec, truth: &[f64]) -> Target {
    let n = spec.joints.len();
    let t = spec.contact_frame(&truth[..n], truth[n]);
    Target {
        point: Vector2::new(t[0][2], t[1][2]),
        normal: Vector2::new(-t[0][0], -t[1][0]),
        size: spec.size,
    }
}

/// Levenberg-Marquardt on |c|² in the scaled unknowns with a central-difference
/// Jacobian; returns the residual max(|p − p*|, R·|angle|) reached.
pub fn independent_reach(spec: &Spec, x: &mut [f64], theta: f64, target: &Target) -> f64 {
    let m = spec.unknowns();
    let jacobian = |x: &[f64]| -> Vec<Vector3<f64>> {
        (0..m)
            .map(|i| {
                let h = 1e-6 * spec.weight(i);
                let mut a = x.to_vec();
                let mut b = x.to_vec();
                a[i] += h;
                b[i] -= h;
                (spec.closure(&a, theta, target) - spec.closure(&b, theta, target))
                    * (spec.weight(i) / (2.0 * h))
            })
            .collect()
    };
    let mut c = spec.closure(x, theta, target);
    let mut mu = 1e-3;
    for _ in 0..200 {
        if c.xy().norm().max(c.z.abs()) < 1e-16 {
            break;
        }
        let j = jacobian(x);
        let a = j
            .iter()
            .fold(Matrix3::zeros(), |a, col| a + col * col.transpose());
        let scale = a.trace() / 3.0;
        let Some(y) = (a + Matrix3::identity() * (mu * scale)).lu().solve(&c) else {
            break;
        };
        let trial: Vec<f64> = (0..m)
            .map(|i| x[i] - spec.weight(i) * j[i].dot(&y))
            .collect();
        let ct = spec.closure(&trial, theta, target);
        if ct.norm() < c.norm() {
            x.copy_from_slice(&trial);
            c = ct;
            mu = (mu * 0.1).max(1e-14);
        } else {
            mu *= 10.0;
            if mu > 1e10 {
                break;
            }
        }
    }
    c.xy().norm().max(c.z.abs())
}

/// From a posture on the closure, projected-gradient descent of the metric along it
/// (finite-difference Jacobian, backtracking, re-projection by the solver above).
pub fn independent_descend(spec: &Spec, x: &mut [f64], theta: f64, target: &Target, guess: &[f64]) {
    let m = spec.unknowns();
    let mut f = spec.metric(x, guess);
    for _ in 0..60 {
        // Scaled offsets from the guess (wrapped) and the scaled Jacobian.
        let z: Vec<f64> = (0..m)
            .map(|i| {
                let d = x[i] - guess[i];
                (if spec.is_angle(i) { wrap(d) } else { d }) / spec.weight(i)
            })
            .collect();
        let j: Vec<Vector3<f64>> = (0..m)
            .map(|i| {
                let h = 1e-6 * spec.weight(i);
                let mut a = x.to_vec();
                let mut b = x.to_vec();
                a[i] += h;
                b[i] -= h;
                (spec.closure(&a, theta, target) - spec.closure(&b, theta, target))
                    * (spec.weight(i) / (2.0 * h))
            })
            .collect();
        let jjt = j
            .iter()
            .fold(Matrix3::zeros(), |a, col| a + col * col.transpose());
        let jz = (0..m).fold(Vector3::zeros(), |s, i| s + j[i] * z[i]);
        let Some(y) = jjt.lu().solve(&jz) else { return };
        let g: Vec<f64> = (0..m).map(|i| z[i] - j[i].dot(&y)).collect();
        let mut step = 1.0;
        let mut improved = false;
        for _ in 0..20 {
            let mut trial: Vec<f64> = (0..m)
                .map(|i| x[i] - step * spec.weight(i) * g[i])
                .collect();
            let r = independent_reach(spec, &mut trial, theta, target);
            if r < 1e-12 && spec.metric(&trial, guess) < f {
                f = spec.metric(&trial, guess);
                x.copy_from_slice(&trial);
                improved = true;
                break;
            }
            step *= 0.5;
        }
        if !improved {
            return;
        }
    }
}

/// The nearest posture the independent search finds from `starts` random starts (and the
/// guess), or None.
pub fn independent_nearest(
    spec: &Spec,
    guess: &[f64],
    theta: f64,
    target: &Target,
    rng: &mut Rng,
    starts: usize,
) -> Option<(f64, Vec<f64>)> {
    let m = spec.unknowns();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for s in 0..starts {
        let mut x: Vec<f64> = (0..m)
            .map(|i| {
                if s == 0 {
                    guess[i]
                } else if spec.is_angle(i) {
                    guess[i] + rng.uniform(-PI, PI)
                } else {
                    guess[i] + spec.size * rng.uniform(-3.0, 3.0)
                }
            })
            .collect();
        if independent_reach(spec, &mut x, theta, target) > 1e-12 {
            continue;
        }
        if m > 3 {
            independent_descend(spec, &mut x, theta, target, guess);
        }
        let f = spec.metric(&x, guess);
        if best.as_ref().is_none_or(|b| f < b.0) {
            best = Some((f, x));
        }
    }
    best
}

/// Checks a placement with the independent kinematics; returns its unknowns.
pub fn check_placement(
    spec: &Spec,
    placed: &Placement,
    guess: &[f64],
    theta: f64,
    target: &Target,
) -> Vec<f64> {
    let n = spec.joints.len();
    let mut x = placed.joint_positions.to_vec();
    assert_eq!(x.len(), n);
    match (spec.tip, placed.tip_angle) {
        (TipSpec::Round { .. }, Some(t)) => {
            if spec.free_tip {
                x.push(t);
            } else {
                assert_eq!(t, theta, "a kept tip angle is reported unchanged");
            }
        }
        (TipSpec::Frame { .. }, None) => {}
        other => panic!("tip angle reported for the wrong tip: {other:?}"),
    }
    let (dp, da) = spec.misses(&x, theta, target);
    assert!(
        dp <= 1e-12 && da <= 1e-12,
        "contact misses the target by {dp:e} m, normal by {da:e} m"
    );
    assert!(placed.residual <= 1e-12, "residual {:e}", placed.residual);
    assert!(
        (placed.residual - dp.max(da)).abs() <= 1e-14,
        "residual {:e} vs {:e}",
        placed.residual,
        dp.max(da)
    );
    let metric = spec.metric(&x, guess);
    assert!(
        (metric - placed.metric).abs() <= 1e-12 * (1.0 + metric),
        "metric {metric} vs {}",
        placed.metric
    );
    // Reported revolute positions are the guess plus the wrapped difference.
    for (i, xi) in x.iter().enumerate() {
        if spec.is_angle(i) {
            let d = xi - guess[i];
            assert!(
                d > -PI - 1e-12 && d <= PI + 1e-12,
                "unknown {i}: difference {d} not wrapped"
            );
        }
    }
    x
}
