//! # graspstab-core
//!
//! Is a grasp stable, how stiff is it in each direction, and how does that change with
//! mass, curvature, contact condition and grip force?
//!
//! This crate implements the potential-energy analysis of a planar object grasped by
//! spring-loaded fingers of Yamada, Johansson, Robertsson and Yamamoto (2015), and the
//! constant-force rotational stability analysis of Svinin, Kaneko and Tsuji.
//!
//! | module | what lives there | paper |
//! |---|---|---|
//! | [`se2`] | planar frames, A_t, A_r, B, W | Yamada eq (1) |
//! | [`shape`] | object outlines: circle, ellipse, stadium, rounded rectangle and polygon, spline | |
//! | [`model`] | object, fingers, joints, tips, contacts | Section 2 |
//! | [`placement`] | finger placement: joint positions that put a fingertip on a target point, normals opposed; the geometry checks of a grasp with an object outline | eq (3), (12) |
//! | [`analysis`] | G, H, finger conditions, verdict | eqs (14)-(41), App. A-D |
//! | `plan` (feature `plan`) | the grasp planner: sampled placements ranked by the stability margin, Ferrari-Canny ε, σ_min of the grasp matrix | eqs (21), (30), (40) |
//! | [`batch`] | many variants of a grasp at once, on all cores (feature `parallel`) | |
//! | `boundary` (feature `toml`) | where the verdict changes as one file parameter varies | Section 4 |
//! | [`analysis::sensitivity`] | ∂H/∂κ, H_rolling − H_sliding, ∂H/∂m | eqs (28), (36), (37), App. E, F |
//! | [`forces`] | balancing contact forces (grip + weight) | Svinin eqs (12), (13) |
//! | [`constant_force`] | constant-force rotational stability | Svinin et al. |
//! | `report` (feature `serde`) | the JSON report of `graspstab eval` | eq (40), docs/grasp-files.md |
//! | [`examples`] | the paper's Examples 1-6 | Section 4, Table 2 |
//! | [`export`] | the grasp as a MuJoCo model (MJCF) | eqs (2), (4)-(7), (41) |
//! | [`verify`] | exact-energy verifier: G, H by differentiating the exact energy numerically | eqs (2)-(12), (38)-(40) |
//! | `draw` (feature `draw`) | SVG grasp pictures and sweep plots | Figs 3-7 |
//! | [`spatial`] | spatial (3-D) grasps: the same model in space (format 2) | Section 2 in 3-D |
//!
//! ```
//! use graspstab_core::{analysis::{analyse, Options}, examples::yamada_example};
//! let grasp = yamada_example(2, 0.5).unwrap(); // Example 2: grasped under the palm
//! let a = analyse(&grasp, &Options::default()).unwrap();
//! assert!(a.stable());
//! println!("eigenvalues of H: {:?}", a.eigenvalues);
//! ```
#![warn(missing_docs)]
// `!(x > tol)` is deliberate throughout: it is also true for NaN, which must fail a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod batch;
#[cfg(feature = "toml")]
pub mod boundary;
pub mod constant_force;
#[cfg(feature = "draw")]
pub mod draw;
pub mod error;
pub mod examples;
pub mod export;
#[cfg(feature = "toml")]
pub mod file;
pub mod forces;
mod linalg;
pub mod model;
#[cfg(feature = "optimize")]
pub mod optimize;
pub mod placement;
#[cfg(feature = "plan")]
pub mod plan;
#[cfg(feature = "serde")]
pub mod report;
pub mod se2;
pub mod shape;
pub mod spatial;
pub mod verify;

pub use analysis::{analyse, Evaluator, GraspAnalysis, Options, Terms};
pub use error::{GraspError, Result};
pub use model::{Contact, ContactModel, Finger, Fingertip, Grasp, Joint, JointKind, Object};
pub use se2::Pose;
