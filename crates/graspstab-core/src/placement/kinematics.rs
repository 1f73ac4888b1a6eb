//! The closure of a placement and its derivatives: forward kinematics of the finger (eq 3)
//! at trial unknowns, the residual `c(z) = (p − p*, R·(ψ − ψ*))` and its first and second
//! derivatives in the scaled unknowns `z_i = (x_i − x⁰_i) / w_i`.
//!
//! The unknowns `x` are the joint positions from the base outwards, then θ_k of a round tip
//! when it is solved. With `o_i` the origin of the frame a joint moves (the frame after
//! its `offset`; for θ_k the tip centre) and `a_i` that frame's x axis, the contact point
//! `p` moves as `∂p/∂x_i = Ω (p − o_i)` for an angle and `a_i` for a prismatic joint, and
//! the contact frame angle ψ is linear in the angles. For i proximal to j (i ≤ j):
//! `∂²p/∂x_i∂x_j = −(p − o_j)` (two angles), `Ω a_j` (angle i, prismatic j), 0 (prismatic i).

use nalgebra::{UnitComplex, Vector2, Vector3};

use crate::model::{Finger, Fingertip, JointKind};
use crate::se2::{Pose, OMEGA};

/// What one unknown of a placement is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Unknown {
    /// A revolute joint position (rad, weight 1 rad).
    Revolute,
    /// A prismatic joint position (m, weight R).
    Prismatic,
    /// θ_k of a round tip (rad, weight 1 rad).
    TipAngle,
}

impl Unknown {
    /// True for a revolute joint and θ_k: the unknowns compared modulo 2π.
    #[inline]
    pub fn is_angle(self) -> bool {
        !matches!(self, Unknown::Prismatic)
    }
}

/// One placement problem: a finger (whose positions are the guesses x⁰), where its
/// contact frame must end up, and the object size R that weighs prismatic joints and
/// turns the frame's angle error into metres.
#[derive(Clone, Copy, Debug)]
pub(super) struct Problem<'a> {
    pub finger: &'a Finger,
    /// p*, the target contact point in the base frame.
    pub point: Vector2<f64>,
    /// The target rotation of Σ_Lfk: its x axis is minus the outward normal.
    pub rotation: UnitComplex<f64>,
    /// R (m), > 0.
    pub size: f64,
    /// θ_k is an unknown (round tips only).
    pub free_tip: bool,
}

impl Problem<'_> {
    /// The number of unknowns m: the joints, plus θ_k when solved.
    #[inline]
    pub fn unknowns(&self) -> usize {
        self.finger.joints.len() + usize::from(self.free_tip)
    }

    /// What unknown `i` is.
    #[inline]
    pub fn kind(&self, i: usize) -> Unknown {
        match self.finger.joints.get(i) {
            Some(joint) if joint.kind == JointKind::Prismatic => Unknown::Prismatic,
            Some(_) => Unknown::Revolute,
            None => Unknown::TipAngle,
        }
    }

    /// x⁰_i, the initial guess of unknown `i`.
    #[inline]
    pub fn guess(&self, i: usize) -> f64 {
        match (self.finger.joints.get(i), &self.finger.tip) {
            (Some(joint), _) => joint.position,
            (None, Fingertip::Round { contact_angle, .. }) => *contact_angle,
            (None, Fingertip::Frame { .. }) => 0.0,
        }
    }

    /// w_i: R for a prismatic joint, 1 rad otherwise.
    #[inline]
    pub fn weight(&self, i: usize) -> f64 {
        match self.kind(i) {
            Unknown::Prismatic => self.size,
            _ => 1.0,
        }
    }

    /// `x_i = x⁰_i + w_i z_i`.
    #[inline]
    pub fn value(&self, i: usize, z: f64) -> f64 {
        self.guess(i) + self.weight(i) * z
    }

    /// The size of the numbers forward kinematics adds up (m): base, offsets, tip, target
    /// and R. Round-off in `c` is a few ulps of this.
    pub fn length_scale(&self) -> f64 {
        let f = self.finger;
        let tip = match f.tip {
            Fingertip::Round { offset, radius, .. } => offset.translation().norm() + radius,
            Fingertip::Frame { frame, .. } => frame.translation().norm(),
        };
        f.base.translation().norm()
            + f.joints
                .iter()
                .map(|j| j.offset.translation().norm())
                .sum::<f64>()
            + tip
            + self.point.norm()
            + self.size
    }
}

/// Workspace of the closure: the moving frames' origins and axes at the last evaluation
/// and the Jacobian of `c` in the scaled unknowns, one column per unknown.
#[derive(Clone, Debug, Default)]
pub(super) struct Kinematics {
    origins: Vec<Vector2<f64>>,
    axes: Vec<Vector2<f64>>,
    /// Column i: ∂c/∂z_i.
    pub jacobian: Vec<Vector3<f64>>,
    /// The contact point p at the last evaluation.
    pub contact: Vector2<f64>,
}

impl Kinematics {
    /// Sizes the buffers for `m` unknowns (allocates only when `m` grows).
    pub fn resize(&mut self, m: usize) {
        self.origins.resize(m, Vector2::zeros());
        self.axes.resize(m, Vector2::zeros());
        self.jacobian.resize(m, Vector3::zeros());
    }

    /// Σ_Lfk in the base frame at `x = x⁰ + w z` (eq 3), recording each unknown's origin
    /// and axis.
    fn contact_frame(&mut self, problem: &Problem, z: &[f64]) -> Pose {
        let finger = problem.finger;
        let mut frame = finger.base;
        for (l, joint) in finger.joints.iter().enumerate() {
            frame = frame * joint.offset;
            self.origins[l] = frame.translation();
            self.axes[l] = frame.rotation().column(0).into_owned();
            frame = frame * joint.kind.motion(problem.value(l, z[l]));
        }
        let n = finger.joints.len();
        match finger.tip {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => {
                let centre = frame * offset;
                let theta = if problem.free_tip {
                    self.origins[n] = centre.translation();
                    problem.value(n, z[n])
                } else {
                    contact_angle
                };
                centre * Pose::rotation_of(theta) * Pose::translation_of(Vector2::new(radius, 0.0))
            }
            Fingertip::Frame { frame: tip, .. } => frame * tip,
        }
    }

    /// `c(z) = (p − p*, R·(ψ − ψ*))` with the angle difference in (−π, π], and its
    /// Jacobian into [`Kinematics::jacobian`].
    pub fn evaluate(&mut self, problem: &Problem, z: &[f64]) -> Vector3<f64> {
        let frame = self.contact_frame(problem, z);
        let p = frame.translation();
        self.contact = p;
        let r = problem.size;
        for i in 0..problem.unknowns() {
            self.jacobian[i] = match problem.kind(i) {
                Unknown::Prismatic => {
                    let a = self.axes[i] * r;
                    Vector3::new(a.x, a.y, 0.0)
                }
                _ => {
                    let d = OMEGA * (p - self.origins[i]);
                    Vector3::new(d.x, d.y, r)
                }
            };
        }
        let angle = (problem.rotation.inverse() * frame.unit_complex()).angle();
        let d = p - problem.point;
        Vector3::new(d.x, d.y, r * angle)
    }

    /// `∂²p/∂z_i∂z_j` at the last evaluation (the angle row of `c` is linear).
    #[inline]
    pub fn second_derivative(&self, problem: &Problem, i: usize, j: usize) -> Vector2<f64> {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        match (problem.kind(a), problem.kind(b)) {
            (Unknown::Prismatic, _) => Vector2::zeros(),
            (_, Unknown::Prismatic) => OMEGA * self.axes[b] * problem.size,
            _ => self.origins[b] - self.contact,
        }
    }
}

/// max(|p − p*|, R·|ψ − ψ*|) of a closure residual `c` (m).
#[inline]
pub(super) fn residual(c: &Vector3<f64>) -> f64 {
    c.xy().norm().max(c.z.abs())
}
