//! What a spatial analysis returns (format 2 output, docs/grasp-files.md): G (6), H (6×6)
//! in the chart of [`crate::spatial`], the feasible and blocked directions, the neutral
//! directions, per-finger results and the verdict's reasons.
//!
//! Vectors of 6 are ordered (x, y, z, θ_x, θ_y, θ_z): force then moment for wrenches,
//! translation then rotation vector for displacements, all in Σ_bo. "D-scaled" directions
//! are unit vectors in (x, y, z, Lθ_x, Lθ_y, Lθ_z), D = diag(1, 1, 1, 1/L, 1/L, 1/L).

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

use crate::model::ContactModel;

/// Why a spatial grasp is not stable. A grasp may have several reasons at once.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpatialReason {
    /// G ≠ 0: the forces do not hold the object.
    NotInEquilibrium {
        /// The residual wrench G (force, moment) in Σ_bo.
        residual: Vector6<f64>,
    },
    /// A scaled eigenvalue of the stiffness form on the feasible subspace is below
    /// −τ·max|λ̃| (τ = [`crate::analysis::Options::eigen_tolerance`]).
    NonPositiveEigenvalue {
        /// Index in the ascending scaled eigenvalues.
        index: usize,
        /// The scaled eigenvalue (N/m).
        value: f64,
        /// Its unit eigenvector, D-scaled.
        direction: Vector6<f64>,
    },
    /// A scaled eigenvalue with |λ̃| ≤ τ·max|λ̃|: the grasp does not resist (to second
    /// order) a displacement along `direction`, e.g. the spin about the line through two
    /// point contacts.
    NeutralDirection {
        /// Index in the ascending scaled eigenvalues.
        index: usize,
        /// The scaled eigenvalue (N/m).
        value: f64,
        /// τ·max|λ̃| (N/m).
        threshold: f64,
        /// Its unit eigenvector, D-scaled.
        direction: Vector6<f64>,
        /// A name for the direction where a rule applies (e.g. "rotation about the line
        /// through the contacts of thumb and index").
        name: Option<String>,
    },
    /// A finger's stability condition (its energy over its free motions at a fixed object)
    /// is not positive definite.
    FingerConditionFails {
        /// Finger index.
        finger: usize,
        /// The smallest eigenvalue of the condition.
        min_eigenvalue: f64,
    },
    /// A finger pulls on the object (f_x > τ_f·F) instead of pressing.
    FingerPulls {
        /// Finger index.
        finger: usize,
        /// Its normal force f_x (N).
        normal_force: f64,
    },
    /// A finger's normal force is zero within the tolerance of the forces: |f_x| ≤ τ_f·F.
    NoNormalForce {
        /// Finger index.
        finger: usize,
        /// Its normal force f_x (N).
        normal_force: f64,
        /// τ_f·F (N).
        threshold: f64,
    },
    /// A contact with a friction coefficient μ is outside its circular cone:
    /// √(f_y² + f_z²) > μ(−f_x) + τ_f·F.
    OutsideFrictionCone {
        /// Finger index.
        finger: usize,
        /// √(f_y² + f_z²)/(−f_x) (f64::MAX when the finger does not press).
        ratio: f64,
        /// μ.
        friction: f64,
    },
}

impl SpatialReason {
    /// The reason's code in the JSON report (format 1's codes plus `neutral_direction`).
    ///
    /// ```
    /// use graspstab_core::spatial::SpatialReason;
    /// let r = SpatialReason::FingerPulls { finger: 0, normal_force: 1.0 };
    /// assert_eq!(r.code(), "finger_pulls");
    /// ```
    pub fn code(&self) -> &'static str {
        match self {
            SpatialReason::NotInEquilibrium { .. } => "not_in_equilibrium",
            SpatialReason::NonPositiveEigenvalue { .. } => "non_positive_eigenvalue",
            SpatialReason::NeutralDirection { .. } => "neutral_direction",
            SpatialReason::FingerConditionFails { .. } => "finger_condition_fails",
            SpatialReason::FingerPulls { .. } => "finger_pulls",
            SpatialReason::NoNormalForce { .. } => "no_normal_force",
            SpatialReason::OutsideFrictionCone { .. } => "outside_friction_cone",
        }
    }
}

/// A direction along which the scaled stiffness form is zero within the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct NeutralDirection {
    /// Unit direction, D-scaled (sign arbitrary).
    pub direction: Vector6<f64>,
    /// Its scaled eigenvalue (N/m), |v| ≤ τ·max|λ̃|.
    pub scaled_eigenvalue: f64,
    /// A name where a rule applies, e.g. "rotation about the line through the contacts of
    /// finger-1 and finger-2".
    pub name: Option<String>,
}

/// Per-finger results of a spatial analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialFingerAnalysis {
    /// The contact law.
    pub contact: ContactModel,
    /// The force of the object on the finger in Σ_Lfk (N).
    pub force: Vector3<f64>,
    /// The joint spring torques τ_s = Jᵀ f − τ_g (n).
    pub joint_torques: DVector<f64>,
    /// The finger stability condition: the Hessian of the finger's energy over its free
    /// motions at a fixed object (m×m, m the number of free motions, 0×0 when none), in an
    /// orthonormal basis of those motions in joint coordinates: only its signs count.
    pub stability_condition: DMatrix<f64>,
    /// Eigenvalues of `stability_condition`, ascending.
    pub condition_eigenvalues: Vec<f64>,
    /// The condition is positive definite (true when there are no free motions).
    pub stable: bool,
    /// G_k: the wrench of the object on the finger at the object origin, Σ_bo (6).
    pub wrench: Vector6<f64>,
    /// H_k: the finger's part of the stiffness on the feasible subspace (6×6).
    pub stiffness: Matrix6<f64>,
    /// √(f_y² + f_z²)/(−f_x): the friction the contact needs (f64::MAX when it does not
    /// press).
    pub friction_ratio: f64,
}

/// The analysis of a spatial grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialAnalysis {
    /// G = G_go + Σ G_k (6, Σ_bo).
    pub wrench: Vector6<f64>,
    /// G_go: the object's weight as a wrench.
    pub object_wrench: Vector6<f64>,
    /// True when G is zero within [`crate::analysis::Options::equilibrium_tolerance`].
    pub equilibrium: bool,
    /// H: the stiffness form on the feasible subspace, extended by zero on the blocked
    /// directions (6×6, Σ_bo, chart of [`crate::spatial`]).
    pub stiffness: Matrix6<f64>,
    /// H_go: the object gravity's part of H.
    pub object_stiffness: Matrix6<f64>,
    /// The length L (m) of the scaling D.
    pub length: f64,
    /// Dimension of the feasible subspace F (≤ 6).
    pub free_dimension: usize,
    /// An orthonormal basis of F, D-scaled.
    pub feasible_basis: Vec<Vector6<f64>>,
    /// An orthonormal basis of the D-orthogonal complement of F, D-scaled.
    pub blocked_directions: Vec<Vector6<f64>>,
    /// Eigenvalues of H's form on F (in an ε-orthonormal basis of F), ascending.
    pub eigenvalues: Vec<f64>,
    /// Their unit eigenvectors in ε coordinates.
    pub eigenvectors: Vec<Vector6<f64>>,
    /// Eigenvalues of D H D's form on F (in a D-orthonormal basis), ascending, N/m: the
    /// verdict is on these.
    pub scaled_eigenvalues: Vec<f64>,
    /// Their unit eigenvectors, D-scaled.
    pub scaled_eigenvectors: Vec<Vector6<f64>>,
    /// Scaled eigenvalues with |v| ≤ τ·max|λ̃|.
    pub neutral_directions: Vec<NeutralDirection>,
    /// Per-finger results, in the order of the grasp's fingers.
    pub fingers: Vec<SpatialFingerAnalysis>,
    /// Why the grasp is not stable (empty when it is).
    pub reasons: Vec<SpatialReason>,
}

impl SpatialAnalysis {
    /// Stable: no reasons against it.
    pub fn stable(&self) -> bool {
        self.reasons.is_empty()
    }

    /// The unit-free margin: the smallest scaled eigenvalue on F (N/m); +∞ when the
    /// object is held rigidly (`free_dimension = 0`).
    pub fn margin(&self) -> f64 {
        self.scaled_eigenvalues
            .first()
            .copied()
            .unwrap_or(f64::INFINITY)
    }
}
