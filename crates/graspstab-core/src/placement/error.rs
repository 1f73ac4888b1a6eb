//! Why a finger cannot be placed.

/// A placement that cannot be solved: every variant names the finger and the reason.
///
/// ```
/// use graspstab_core::placement::PlacementError;
/// let e = PlacementError::Unreachable { finger: "left".into(), distance: 0.004 };
/// assert!(e.to_string().contains("'left'"));
/// assert!(e.to_string().contains("4.000e-3 m"));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlacementError {
    /// No posture of the finger touches the target: the closest one found misses it by
    /// `distance` (the residual max(|p − p*|, R·|normal angle error|), in metres).
    #[error("finger '{finger}' cannot reach its placement: the closest posture found misses the target by {distance:.3e} m (contact point distance, or R times the normal angle error)")]
    Unreachable {
        /// Finger name.
        finger: String,
        /// The residual left at the closest posture found (m).
        distance: f64,
    },
    /// A number of the finger or of the target is NaN or infinite.
    #[error("finger '{finger}': {what} is not a finite number, so the finger cannot be placed")]
    NonFinite {
        /// Finger name.
        finger: String,
        /// Which number, e.g. `joint[2].position` or `target.point`.
        what: String,
    },
    /// A value outside its admissible range (the object size, a tip radius, the normal).
    #[error("finger '{finger}': {what}")]
    OutOfRange {
        /// Finger name.
        finger: String,
        /// What is wrong.
        what: String,
    },
    /// Postures touch the target, but none found has every joint within its
    /// [`crate::model::Joint::limits`]: the nearest of them has joint `joint` at
    /// `position`, outside `[lower, upper]`.
    #[error("finger '{finger}' cannot reach its placement within its joint limits: the nearest posture found that touches it has joint[{joint}] at {position:.6} (rad or m), outside its limits [{lower}, {upper}]")]
    JointLimits {
        /// Finger name.
        finger: String,
        /// The joint outside its limits, 1-based.
        joint: usize,
        /// Its position in that posture (rad or m).
        position: f64,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// `at` names no point of the outline a finger can touch.
    #[error("finger '{finger}': place.at: {source}")]
    Outline {
        /// Finger name.
        finger: String,
        /// Why the outline has no such point.
        source: crate::shape::ShapeError,
    },
    /// The placements given do not match the grasp (counts or joints).
    #[error("the placements do not match the grasp: {what}")]
    Mismatch {
        /// What differs.
        what: String,
    },
    /// θ_k was asked to be solved for a tip that has none.
    #[error("finger '{finger}': only a round tip has a tip angle θ_k to solve; a frame + curvature tip is placed with its frame as given")]
    NoTipAngle {
        /// Finger name.
        finger: String,
    },
}
