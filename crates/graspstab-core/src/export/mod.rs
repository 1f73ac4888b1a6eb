//! Export of a grasp as a MuJoCo model (MJCF XML), so that a prediction can be watched:
//! pushed, a stable grasp settles back and an unstable one tips over.
//!
//! The model is planar in MuJoCo's x-z plane: a grasp point (x, y) is MuJoCo (x, 0, y),
//! gravity (g_x, g_y) is (g_x, 0, g_y), and every hinge turns about (0, −1, 0), so that a
//! positive angle is counter-clockwise as in the grasp file. It starts in the file's
//! equilibrium:
//!
//! * Each finger is a chain of bodies, one per joint, placed at the file's joint positions,
//!   so `qpos` = 0 is the file's configuration and a joint's `qpos` is its displacement
//!   q_d (paper eqs 4, 5). Revolute joints are hinges, prismatic joints slides along the
//!   link's x axis.
//! * The springs give the analysis's joint torques τ_sk (eq 41) at `qpos` = 0: with the
//!   spring preload q_ck = S_k⁻¹ τ_sk (eq 7), the spring energy ½ (q_c + q_d)ᵀ S_k (q_c + q_d)
//!   is a joint spring of stiffness S_k,ll and `springref` −q_c,l for a diagonal S_k, and one
//!   fixed tendon spring per eigenvector v of a full S_k (coefficients v, stiffness the
//!   eigenvalue, `springlength` −vᵀ q_c), which reproduces S_k exactly.
//! * The object is one body `object` at Σ_bo with the joints `object_x`, `object_y` (slides
//!   along the object frame's axes) and `object_zeta` (a hinge), in this order, so that its
//!   `qpos` is the paper's displacement ε_o = (x_o, y_o, ζ_o), applied as
//!   A_t([x_o, y_o]) A_r(ζ_o) after Σ_bo (eq 2): the stiffness of the model in these
//!   coordinates is H (eq 40).
//! * Contacts are explicit `<pair>`s between each fingertip and its object patch (every
//!   other collision is off): pure rolling is sticking friction (`condim` 3, MuJoCo's
//!   `noslip` iterations on, since its soft friction creeps) with the contact's `friction`,
//!   else [`MjcfOptions::friction`] (a force outside that cone is an error), frictionless
//!   sliding is
//!   `condim` 1. Their `solref` is a direct stiffness and damping (negative values), see
//!   [`MjcfOptions::contact_stiffness`].
//!
//! * Each contact starts at its equilibrium depth: the pair's `margin` is the penetration
//!   at which MuJoCo's soft contact carries the analysis's normal force at rest,
//!   −f_x (1 − d) Â / K, Â the two bodies' inverse weights (MuJoCo's `body_invweight0`,
//!   [`inertia::object_inverse_weight`], [`inertia::link_inverse_weight`]).
//!
//! Masses sit at their centres of mass with the inertias of [`inertia`]; what is massless
//! in the file gets a small placeholder mass with `gravcomp` = 1 (weightless, so the statics
//! are the file's). What meets the fingertips is local ([`patch`]): a round fingertip is a
//! sphere (a circle in the plane), a curved object patch the sphere of radius 1/κ_o tangent
//! at the contact, a flat patch or flat fingertip a box. With an object shape the object's
//! body is its outline ([`outline`]: primitives where they are exact in the plane, convex
//! mesh pieces otherwise), the patches are hidden (geom group 3) and a concave object patch
//! is its tangent plane; without one, a concave patch is an error naming the finger, as is
//! a concave fingertip.
//!
//! ```
//! use graspstab_core::export::{to_mjcf, MjcfOptions};
//! let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! let xml = to_mjcf(&grasp, &MjcfOptions::default()).unwrap();
//! assert!(xml.starts_with("<mujoco"));
//! assert!(xml.contains(r#"<joint name="object_zeta" type="hinge""#));
//! ```

pub mod inertia;
mod mjcf;
pub mod outline;
pub mod patch;

pub use mjcf::to_mjcf;

/// Settings of the exported model. The defaults are documented field by field.
///
/// ```
/// use graspstab_core::export::MjcfOptions;
/// let o = MjcfOptions { damping_ratio: 1.0, ..MjcfOptions::default() };
/// assert_eq!(o.contact_stiffness, MjcfOptions::default().contact_stiffness);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MjcfOptions {
    /// ζ: each finger joint's damping is ζ times the critical damping 2 √(S_ll I_l) of its
    /// own spring, I_l the inertia (or mass, for a slide) of everything beyond the joint
    /// about its axis with the finger alone at the file's configuration; each object joint's
    /// is ζ times 2 √(|H_ii| m_i), H the analysis's stiffness and m_i the object's mass (its
    /// inertia about the object origin for ζ_o). Default 0.5.
    pub damping_ratio: f64,
    /// K of the contacts' `solref` = (−K, −B) (MuJoCo's direct stiffness, per unit effective
    /// mass of the contact, 1/s²). MuJoCo's contact force for a penetration r is then about
    /// K r / ((1 − d) Â), d the impedance [`MjcfOptions::contact_impedance`] and Â MuJoCo's
    /// estimate of the contact's inverse mass, so the physical stiffness grows with the
    /// masses at the contact. Default 1e7: Example 1 then settles with 1.4e-7 m of
    /// penetration under its 10 N (about 7e7 N/m), the massless sliding variant with
    /// 1.1e-6 m (about 9e6 N/m); the measured stiffness then differs from H by 1e-5 to
    /// 6e-4 relative, falling like 1/K (extrapolate from two values for the rigid limit).
    pub contact_stiffness: f64,
    /// B = 2 ζ_c √K of the contacts' `solref` from this damping ratio ζ_c. Default 1.
    pub contact_damping_ratio: f64,
    /// d of the contacts' `solimp` = (d, d, ...): the same impedance at every penetration,
    /// so the contact is a linear spring. Default 0.99.
    pub contact_impedance: f64,
    /// Simulation time step (s); `None` (the default) takes 0.2/√K, a fifth of the
    /// contact's time constant 1/√K (6.3e-5 s for K = 1e7). The statics do not depend on
    /// it: MuJoCo's measured stiffness is the same to 1e-8 relative from 0.05/√K to 0.4/√K.
    pub timestep: Option<f64>,
    /// μ (finite, ≥ 0) of the rolling contacts whose `friction` is not given (a
    /// contact's own `friction` wins). A rolling contact whose force needs more,
    /// |f_y|/(−f_x) > μ, would slip at once, and is an error naming the finger.
    /// Default [`crate::model::DEFAULT_FRICTION`].
    pub friction: f64,
}

impl Default for MjcfOptions {
    fn default() -> Self {
        MjcfOptions {
            damping_ratio: 0.5,
            contact_stiffness: 1e7,
            contact_damping_ratio: 1.0,
            contact_impedance: 0.99,
            timestep: None,
            friction: crate::model::DEFAULT_FRICTION,
        }
    }
}
