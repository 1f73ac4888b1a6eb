//! The stability analysis of a grasp: wrench G, stiffness H (eq 40), their eigen-structure,
//! the finger conditions and a verdict that says why.
//!
//! ```
//! use graspstab_core::analysis::{analyse, Options};
//! use graspstab_core::examples::yamada_example;
//! let grasp = yamada_example(1, 0.0).unwrap();
//! let a = analyse(&grasp, &Options::default()).unwrap();
//! assert!(a.equilibrium);
//! assert_eq!(a.eigenvalues.len(), 3);
//! ```

pub mod advice;
mod chain;
mod finger;
pub mod general;
mod grasp;
pub(crate) mod lanes;
pub mod margin;
pub mod sensitivity;
pub(crate) mod validate;
pub mod why;

pub use finger::{EnergyDerivatives, FingerAnalysis, StabilityCondition, SINGULAR_RCOND};
pub use grasp::{analyse, object_gravity_terms, Evaluator, GraspAnalysis, Reason, ReasonCodes};
pub use validate::validate;

pub(crate) use chain::Chain3;
// The force optimiser's per-finger pieces (optimize::pieces) analyse fingers one by one.
#[cfg(feature = "optimize")]
pub(crate) use finger::analyse_finger3;
pub(crate) use finger::{
    b_transpose_times, contact_matrix_transpose_times, curvature_block, times_b,
    times_contact_matrix,
};
pub(crate) use validate::{overflow_error, sample_values_pass};

/// Which terms enter the stiffness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Terms {
    /// The complete model of Yamada 2015: joint springs, link and object gravity, contact
    /// force and curvature terms.
    #[default]
    Full,
    /// Joint springs and kinematics only (no force- or gravity-dependent terms): the
    /// springs-in-series model of SynGrasp-like tools, for comparison.
    Structural,
}

impl Terms {
    /// The lower-case name used on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Terms::Full => "full",
            Terms::Structural => "structural",
        }
    }
}

/// Options of an evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Full or structural stiffness.
    pub terms: Terms,
    /// Relative tolerance of the equilibrium test: |G_force| ≤ tol · F and
    /// |G_moment| ≤ tol · F · L, with F the sum of force magnitudes (contact forces and
    /// the object's weight) and L the largest object-to-contact distance.
    pub equilibrium_tolerance: f64,
    /// τ_f: a finger presses only when −f_x > `normal_force_tolerance · F`, F = m_o|g| +
    /// Σ|f_k| the force scale of the equilibrium test; |f_x| ≤ τ_f·F is "no normal
    /// force". 1e-9 by default, like the equilibrium test: the round-off of solved forces
    /// (~1e-16·F) never passes it.
    pub normal_force_tolerance: f64,
    /// τ: a *scaled* eigenvalue (of D H D, [`margin`]) counts as positive only above
    /// `eigen_tolerance · max|λ̃|`, all of them in N/m.
    pub eigen_tolerance: f64,
    /// The length L (m, > 0) of the scaled eigenvalues, overriding the grasp's
    /// [`Grasp::length`](crate::model::Grasp::length) (the command line's `--length`);
    /// `None`: see [`margin::resolve_length`].
    pub length: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            terms: Terms::Full,
            equilibrium_tolerance: 1e-9,
            normal_force_tolerance: 1e-9,
            eigen_tolerance: 1e-12,
            length: None,
        }
    }
}
