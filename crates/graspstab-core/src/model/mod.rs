//! The grasp as data: object, fingers, joints, fingertips, contacts (paper Section 2).
//!
//! These are plain values. Build a [`Grasp`] once, change positions, forces or masses in
//! place, and evaluate it again with [`crate::analysis::Evaluator`].

mod contact;
mod finger;
mod grasp;
mod joint;

pub use contact::{Contact, ContactModel, Fingertip, DEFAULT_FRICTION};
pub use finger::Finger;
pub use grasp::{Grasp, Object};
pub use joint::{Joint, JointKind, LimitState, LIMIT_TOLERANCE};
