//! Rotational stability of a rigid body under constant contact forces
//! (Svinin, Kaneko, Tsuji): the stiffness tensor K, the decomposition of contact forces
//! into gravity-balancing and internal parts, the virtual-spring parameters α_ij and the
//! stability conditions in terms of them.
//!
//! | item | what | eqs |
//! |---|---|---|
//! | [`stiffness_tensor`], [`planar_stiffness`], [`finite_rotation`], [`potential`] | K and Π(θ) | (3)-(6) |
//! | [`planar_gravity_part`], [`spatial_gravity_part`], [`planar_internal_part`], [`spatial_internal_part`], [`internal_projector`] | f = f_G + f_I, P_I | (8)-(13) |
//! | [`VirtualSprings`], [`forces_from_alpha`] | α, A_o, P_Iα = A_o⁺, β, Γ_β, Γ_α | (14)-(18), (28)-(32) |
//! | [`gravity_stiffness_eq20`], [`gravity_stiffness_eq21`] | K_G closed forms | (20)-(21) |
//! | [`analyse_planar`], [`analyse_spatial`], [`ConstantForceAnalysis`], [`Verdict`] | everything, conditions (22), (27), (33) | |
//! | [`analyse_grasp_forces`], [`grasp_contact_forces`] | a Yamada [`crate::model::Grasp`] with fingers as ideal force sources | |
//! | [`ConstantForceInput`], `file` (feature `toml`) | the TOML input format | |
//!
//! Conventions: ρ_i are measured from the centre of mass, f_i act *on* the body, the
//! static equations (2) are Σ f_i = −m g, Σ ρ_i × f_i = 0, and in the plane rotations are
//! about z (the planar theory is the zz entry of the spatial one).
//!
//! Where the paper is not right as printed (checked against exact computations, see the
//! theory notes) this module implements what holds and says so where it matters:
//! (18) needs a pseudo-inverse for planar n ≥ 4, spatial n ≥ 5; λ₁ = (1/n) Σ α is an
//! eigenvalue of K_I only for coplanar contacts (tr K_I = 2λ₁ always); and for coplanar
//! contacts γ = det K_I / λ₁ = ½ βᵀ Γ_β β, not βᵀ Γ_β β.

mod analysis;
pub mod decomposition;
#[cfg(feature = "toml")]
pub mod file;
mod grasp;
mod input;
#[cfg(feature = "serde")]
mod ser;
mod springs;
mod stiffness;

pub use analysis::{
    analyse_planar, analyse_spatial, block_rows, block_vector, forces_from_alpha,
    internal_projector, Condition, ConstantForceAnalysis, Residuals, Verdict,
};
pub use decomposition::{
    planar_gravity_part, planar_internal_part, spatial_gravity_part, spatial_internal_part,
};
pub use grasp::{analyse_grasp_forces, grasp_contact_forces};
pub use input::{ConstantForceInput, Load};
pub use springs::VirtualSprings;
pub use stiffness::{
    finite_rotation, gravity_stiffness_eq20, gravity_stiffness_eq21, planar_stiffness,
    potential, skew, stiffness_tensor,
};
