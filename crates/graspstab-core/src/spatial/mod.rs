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
//! | `report` (feature `serde`) | the JSON report of `graspstab eval` for format 2, directions in words |
//! | [`result`] | what an analysis returns: G (6), H (6×6), feasible and blocked directions, neutral directions, per-finger results, the verdict's reasons |
//!
//! Displacement chart (the contract): ε = (x, y, z, θ_x, θ_y, θ_z) in the initial object
//! frame Σ_bo, applied as `g_o(ε)·p = o_bo + R_bo (x + exp([θ]×) p)`: translate in the
//! initial object frame, then rotate about the object origin by the rotation vector θ. On
//! the plane (θ = θ_z e_z, z = 0) this is the planar chart `A_t(x, y) A_r(ζ)` (eq 2).

pub mod embed;
pub mod forces;
pub mod model;
#[cfg(feature = "serde")]
pub mod report;
pub mod result;

pub use model::{
    ObjectCurvature, SolidShape, SpatialContact, SpatialFinger, SpatialGrasp, SpatialJoint,
    SpatialObject, SphereTip,
};
pub use result::{NeutralDirection, SpatialAnalysis, SpatialFingerAnalysis, SpatialReason};
