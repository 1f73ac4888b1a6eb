//! Rotational stability of a rigid body under constant contact forces
//! (Svinin, Kaneko, Tsuji): the stiffness tensor K, the decomposition of contact forces
//! into gravity-balancing and internal parts, the virtual-spring parameters α_ij and the
//! stability conditions in terms of them.
//!
//! | item | what | eqs |
//! |---|---|---|
//! | [`stiffness_tensor`], [`planar_stiffness`], [`finite_rotation`], [`potential`] | K and Π(θ) | (3)-(6) |
//! | [`grasp_matrix`], [`centred_grasp_matrices`], [`centred_pseudo_inverse`] | B_o, B_oc, B_c, J_c, B_c⁺ | (9)-(10) |
//! | [`planar_gravity_part`], [`spatial_gravity_part`], [`planar_internal_part`], [`spatial_internal_part`], [`internal_projector`] | f = f_G + f_I, P_I | (8)-(13) |
//! | [`VirtualSprings`], [`forces_from_alpha`] | α, A_o, P_Iα = A_o⁺, β, Γ_β, Γ_α | (14)-(18), (28)-(33) |
//! | [`gravity_stiffness_eq20`], [`gravity_stiffness_eq21`], [`gravity_stiffness_parts`], [`eq25_eigenvalues`] | K_G closed forms | (20)-(26) |
//! | [`analyse_planar`], [`analyse_spatial`], [`analyse_rows`], [`ConstantForceAnalysis`], [`Verdict`] | everything, conditions (22), (27), (33) | |
//! | [`analyse_grasp_forces`], [`ConstantForceSummary`] | a Yamada [`crate::model::Grasp`] with fingers as ideal force sources | |
//! | [`ConstantForceInput`], `analyse_toml` (feature `toml`) | the TOML input format (docs/constant-force.md) | |
//!
//! Conventions: ρ_i are measured from the centre of mass, f_i act *on* the body, the
//! static equations (2) are Σ f_i = −m g, Σ ρ_i × f_i = 0, and in the plane rotations are
//! about z (the planar theory is the zz entry of the spatial one).
//!
//! Where the paper is not right as printed (checked against exact computations, see the
//! theory notes) this module implements what holds and says so where it matters:
//! (18) needs a pseudo-inverse for planar n ≥ 4, spatial n ≥ 5; λ₁ = (1/n) Σ α is an
//! eigenvalue of K_I only for coplanar contacts (tr K_I = 2λ₁ always); for coplanar
//! contacts γ = det K_I / λ₁ = ½ βᵀ Γ_β β, not βᵀ Γ_β β; and for contacts that are not
//! coplanar (30)-(33) are replaced by det K_I = λ₁ · ½ βᵀ Γ_β β − det M.
//!
//! ```
//! use graspstab_core::constant_force::analyse_spatial;
//! use nalgebra::Vector3;
//! // Three fingers squeezing a 0.2 kg body horizontally while holding it up.
//! let pts = [Vector3::new(0.03, 0.0, 0.0), Vector3::new(-0.015, 0.026, 0.0), Vector3::new(-0.015, -0.026, 0.0)];
//! let w = 0.2 * 9.81 / 3.0;
//! let f: Vec<_> = pts.iter().map(|p| -p * 100.0 + Vector3::new(0.0, 0.0, w)).collect();
//! let a = analyse_spatial(&pts, &f, 0.2, Vector3::new(0.0, 0.0, -9.81)).unwrap();
//! assert!(a.verdict.equilibrium && !a.verdict.stable); // compression destabilises (eq 7)
//! assert!((a.k_internal.trace() - 2.0 * a.lambda1).abs() < 1e-12);
//! ```

mod analysis;
mod checks;
pub mod decomposition;
#[cfg(feature = "toml")]
pub(crate) mod file;
mod grasp;
mod grasp_matrix;
mod input;
#[cfg(feature = "serde")]
mod report;
#[cfg(feature = "serde")]
mod ser;
mod springs;
mod stiffness;
mod verdict;

pub use analysis::{
    analyse_planar, analyse_rows, analyse_spatial, block_rows, block_vector, forces_from_alpha,
    forces_from_alpha_with_pairs, internal_projector, ConstantForceAnalysis, Residuals,
};
pub use decomposition::{
    planar_gravity_part, planar_internal_part, spatial_gravity_part, spatial_internal_part,
};
#[cfg(feature = "toml")]
pub use file::{analyse_toml, is_constant_force_text, parse_toml, ConstantForceFileError};
pub use grasp::{analyse_grasp_forces, grasp_contact_forces, ConstantForceSummary};
pub use grasp_matrix::{centred_grasp_matrices, centred_pseudo_inverse, grasp_matrix};
pub use input::{ConstantForceInput, Load};
#[cfg(feature = "serde")]
pub use report::ConstantForceReport;
pub use springs::VirtualSprings;
pub use stiffness::{
    eq25_eigenvalues, finite_rotation, gravity_stiffness_eq20, gravity_stiffness_eq21,
    gravity_stiffness_parts, planar_stiffness, potential, skew, stiffness_tensor,
};
pub use verdict::{Condition, Role, Verdict};
