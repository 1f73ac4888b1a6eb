use nalgebra::Vector2;

use crate::se2::Pose;

/// The kind of a finger joint (eqs 4-6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// A revolute joint: `M(q) = A_r(q)`; ω = 1, v = 0 in eq (6).
    Revolute,
    /// A prismatic joint along the x axis of its frame: `M(q) = A_t(q u₁)`; ω = 0, v = 1.
    Prismatic,
}

impl JointKind {
    /// ω_kl of eq (6): 1 for a revolute joint, 0 for a prismatic one.
    #[inline]
    pub fn omega(self) -> f64 {
        match self {
            JointKind::Revolute => 1.0,
            JointKind::Prismatic => 0.0,
        }
    }

    /// v_kl of eq (6): 0 for a revolute joint, 1 for a prismatic one.
    #[inline]
    pub fn v(self) -> f64 {
        1.0 - self.omega()
    }

    /// The joint motion `M(q)`: `A_r(q)` (revolute) or `A_t(q u₁)` (prismatic), eqs (4), (5).
    ///
    /// ```
    /// use graspstab_core::model::JointKind;
    /// let m = JointKind::Prismatic.motion(0.02);
    /// assert_eq!(m.translation().x, 0.02);
    /// ```
    #[inline]
    pub fn motion(self, q: f64) -> Pose {
        self.motion_with(q, Pose::rotation_of)
    }

    /// [`JointKind::motion`] with `A_r(q)` of a revolute joint from `rotation(q)` (which
    /// may return a cached `Pose::rotation_of(q)`).
    #[inline]
    pub(crate) fn motion_with(self, q: f64, rotation: impl FnOnce(f64) -> Pose) -> Pose {
        match self {
            JointKind::Revolute => rotation(q),
            JointKind::Prismatic => Pose::translation_of(Vector2::new(q, 0.0)),
        }
    }

    /// The lower-case name used in grasp files and reports.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// One joint of a finger and the link it moves.
///
/// The link frame is `Σ_kl = Σ_k,l−1 · offset · M(position)`; the small displacement
/// q_d of the stability analysis is applied after it in the same way (eqs 4, 5).
///
/// ```
/// use graspstab_core::model::{Joint, JointKind};
/// use graspstab_core::se2::Pose;
/// let j = Joint::new(JointKind::Revolute, Pose::new(0.03, 0.0, 0.0), 0.5)
///     .with_mass(0.04, [0.015, 0.0]);
/// assert_eq!(j.mass, 0.04);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Fixed transform from the previous frame (Σ_k0 for the first joint) to this joint.
    pub offset: Pose,
    /// Joint position q_kl = q_nkl + q_ckl (rad or m).
    pub position: f64,
    /// Link mass m_kl (kg).
    pub mass: f64,
    /// Link centre of mass in the link frame Σ_kl (m).
    pub com: Vector2<f64>,
    /// Link moment of inertia about its centre of mass (kg·m²), file key
    /// `finger[k].joint[l].inertia`. Not used by the statics; the MuJoCo export
    /// ([`crate::export`]) takes a default when `None`.
    pub inertia: Option<f64>,
    /// Optional limit τ_max > 0 of the spring torque |τ_s| (N·m revolute, N prismatic):
    /// a constraint of the force optimiser, not part of the stability analysis.
    pub torque_limit: Option<f64>,
    /// Optional joint limits `[lower, upper]` (rad revolute, m prismatic; finite, lower <
    /// upper), file key `finger[k].joint[l].limits` (or `limits_deg`). Not part of the
    /// stability analysis: a placement picks the nearest posture within them, the planner
    /// rejects candidates outside them (`joint_limit`), and `graspstab check` warns about a
    /// position at or past one ([`Joint::limit_state`]).
    pub limits: Option<[f64; 2]>,
}

/// Where a joint's position stands against its [`Joint::limits`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitState {
    /// Strictly between the limits (farther than the tolerance from both).
    Within,
    /// At the lower limit, within the tolerance.
    AtLower,
    /// At the upper limit, within the tolerance.
    AtUpper,
    /// Below the lower limit by more than the tolerance.
    BelowLower,
    /// Above the upper limit by more than the tolerance.
    AboveUpper,
}

impl LimitState {
    /// At or past a limit.
    pub fn is_at_or_past(self) -> bool {
        self != LimitState::Within
    }

    /// Past a limit (by more than the tolerance).
    pub fn is_past(self) -> bool {
        matches!(self, LimitState::BelowLower | LimitState::AboveUpper)
    }
}

/// A position within this fraction of the limits' span (upper − lower) of a limit is at
/// it ([`Joint::limit_state`]): round-off of a position solved or typed at the limit.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

impl Joint {
    /// A massless joint.
    pub fn new(kind: JointKind, offset: Pose, position: f64) -> Self {
        Joint {
            kind,
            offset,
            position,
            mass: 0.0,
            com: Vector2::zeros(),
            inertia: None,
            torque_limit: None,
            limits: None,
        }
    }

    /// Where `position` stands against the joint's limits (`None` without limits), a
    /// position within [`LIMIT_TOLERANCE`] · (upper − lower) of a limit counting as at it.
    /// A revolute position is compared as it is, not modulo 2π: the limits of a joint are
    /// about its actual travel.
    ///
    /// ```
    /// use graspstab_core::model::{Joint, JointKind, LimitState};
    /// use graspstab_core::se2::Pose;
    /// let mut j = Joint::new(JointKind::Revolute, Pose::identity(), 0.5);
    /// assert_eq!(j.limit_state(0.5), None);
    /// j.limits = Some([-1.0, 1.0]);
    /// assert_eq!(j.limit_state(0.5), Some(LimitState::Within));
    /// assert_eq!(j.limit_state(1.0), Some(LimitState::AtUpper));
    /// assert_eq!(j.limit_state(-1.5), Some(LimitState::BelowLower));
    /// ```
    pub fn limit_state(&self, position: f64) -> Option<LimitState> {
        let [lower, upper] = self.limits?;
        let tol = LIMIT_TOLERANCE * (upper - lower);
        Some(if position < lower - tol {
            LimitState::BelowLower
        } else if position > upper + tol {
            LimitState::AboveUpper
        } else if position <= lower + tol {
            LimitState::AtLower
        } else if position >= upper - tol {
            LimitState::AtUpper
        } else {
            LimitState::Within
        })
    }

    /// The same joint with a link mass and centre of mass (in the link frame).
    pub fn with_mass(mut self, mass: f64, com: [f64; 2]) -> Self {
        self.mass = mass;
        self.com = Vector2::new(com[0], com[1]);
        self
    }

    /// `Σ_k,l−1 → Σ_kl` at the joint position plus a displacement `q_d`.
    #[inline]
    pub fn transform(&self, q_d: f64) -> Pose {
        self.transform_with(q_d, Pose::rotation_of)
    }

    /// [`Joint::transform`] with the rotation `A_r` from `rotation` (see
    /// [`JointKind::motion_with`]).
    #[inline]
    pub(crate) fn transform_with(&self, q_d: f64, rotation: impl FnOnce(f64) -> Pose) -> Pose {
        self.offset * self.kind.motion_with(self.position + q_d, rotation)
    }
}
