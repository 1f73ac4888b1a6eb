//! Spatial (3-D) grasps: the potential-energy model of Yamada et al. 2015 carried to
//! space (grasp file format 2, docs/grasp-files.md).
//!
//! The planar model (`model`, `analysis`) is untouched; the spatial model reproduces it
//! exactly through the planar embedding (a tested contract: the (x, y, θ_z) block of the
//! 6×6 stiffness equals the planar H).
//!
//! | module | what lives there |
//! |---|---|
//! | [`embed`] | the planar embedding: a format 1 grasp as the spatial grasp in the plane z = 0 |
//! | [`forces`] | `forces.mode = "balance"` in space: minimum-norm gravity part plus the internal squeeze |
//! | [`model`] | the spatial grasp as data: object (with an optional solid shape), fingers of URDF-style joints, sphere fingertips, contacts |
//! | [`se3`] | the chart (1.1), exp and the left Jacobian of SO(3) with stable coefficients, generic over dual numbers |
//! | [`surface`] | sphere, ellipsoid, cylinder side: normal, shape operator K_o (1.3), nearest point; the contact patch |
//! | [`advice`] | plausibility warnings: the friction a rolling contact needs, a sliding contact's ignored friction, unit slips |
//! | [`analysis`] | G, H = H_go + Σ H_k (1.6)-(1.8), feasible/blocked/neutral directions, the verdict |
//! | [`why`] | the margin split into object gravity and, per finger, springs, link gravity, contact force (finger / object side), curvature, rolling |
//! | `report` (feature `serde`) | the JSON report of `graspstab eval` for format 2, directions in words |
//! | [`verify`] | the exact-energy verifier: Newton on the closure (sliding), the no-slip ODE along rays (rolling), Richardson-extrapolated differences of the energy |
//! | [`result`] | what an analysis returns: G (6), H (6×6), feasible and blocked directions, neutral directions, per-finger results, the verdict's reasons |
//!
//! Displacement chart (the contract): ε = (x, y, z, θ_x, θ_y, θ_z) in the initial object
//! frame Σ_bo, applied as `g_o(ε)·p = o_bo + R_bo (x + exp([θ]×) p)`: translate in the
//! initial object frame, then rotate about the object origin by the rotation vector θ. On
//! the plane (θ = θ_z e_z, z = 0) this is the planar chart `A_t(x, y) A_r(ζ)` (eq 2).

// Equation numbers (1.1)-(1.8) and section numbers (§) are those of the design note of the
// spatial model, summarised in docs/theory.md ("Spatial grasps").
pub mod advice;
pub mod analysis;
pub mod embed;
pub(crate) mod finger;
pub mod forces;
pub mod model;
mod overflow;
#[cfg(feature = "serde")]
pub mod report;
pub mod result;
pub mod se3;
pub mod surface;
pub mod verify;
pub mod why;

pub use analysis::{analyse, validate, SpatialEvaluator, CHART};
pub use finger::{object_gravity, SPATIAL_RANK_TOLERANCE};
pub use model::{
    ObjectCurvature, SolidShape, SpatialContact, SpatialFinger, SpatialGrasp, SpatialJoint,
    SpatialObject, SphereTip,
};
pub use result::{NeutralDirection, SpatialAnalysis, SpatialFingerAnalysis, SpatialReason};
