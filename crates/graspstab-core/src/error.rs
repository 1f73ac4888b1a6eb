//! Why a grasp cannot be analysed.

/// An invalid grasp: every variant names the finger (or key) it is about and why.
///
/// The core never panics on bad input: every check that could otherwise produce a
/// NaN or divide by zero returns one of these.
///
/// ```
/// use graspstab_core::GraspError;
/// let e = GraspError::CurvatureSum { finger: "left".into(), object: -300.0, finger_curvature: 200.0 };
/// assert!(e.to_string().contains("left"));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GraspError {
    /// The grasp has no fingers.
    #[error("the grasp has no fingers")]
    NoFingers,
    /// A finger with a joint count this path cannot analyse.
    #[error("finger '{finger}' has {joints} joints; the closed forms of Yamada 2015 need exactly 3 (use the general n-joint path)")]
    UnsupportedJointCount {
        /// Finger name.
        finger: String,
        /// Its number of joints.
        joints: usize,
    },
    /// Too few joints plus free contact parameters to close the chain.
    #[error("finger '{finger}' has {joints} joints and {contact_freedom} free contact parameter(s): at least 3 together are needed to follow the object")]
    TooFewJoints {
        /// Finger name.
        finger: String,
        /// Joints.
        joints: usize,
        /// 1 for rolling, 2 for sliding.
        contact_freedom: usize,
    },
    /// The finger Jacobian Lfk J (eq 14) is singular: the finger cannot follow the object.
    #[error("finger '{finger}': the finger Jacobian (eq 14) is singular (reciprocal condition number {rcond:.3e}); the finger is at a kinematic singularity")]
    SingularJacobian {
        /// Finger name.
        finger: String,
        /// Reciprocal condition estimate.
        rcond: f64,
    },
    /// κ_o + κ_f ≤ 0: the surfaces interpenetrate and no contact law exists.
    #[error("finger '{finger}': object curvature {object} + fingertip curvature {finger_curvature} must be > 0 (κ_o + κ_f > 0)")]
    CurvatureSum {
        /// Finger name.
        finger: String,
        /// κ_o.
        object: f64,
        /// κ_f.
        finger_curvature: f64,
    },
    /// The joint stiffness matrix is not symmetric positive definite.
    #[error("finger '{finger}': the joint stiffness matrix must be symmetric positive definite ({reason})")]
    StiffnessNotSpd {
        /// Finger name.
        finger: String,
        /// What failed.
        reason: String,
    },
    /// The stiffness matrix has the wrong shape for the joints.
    #[error("finger '{finger}': the joint stiffness matrix is {rows}×{cols} but the finger has {joints} joints")]
    StiffnessShape {
        /// Finger name.
        finger: String,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
        /// Joints.
        joints: usize,
    },
    /// A NaN or an infinity in the input.
    #[error("{key}: the value is not a finite number ({value})")]
    NonFinite {
        /// Key path, e.g. `finger[2].joint[1].position`.
        key: String,
        /// The offending value.
        value: f64,
    },
    /// A value outside its admissible range (a negative mass, a zero radius, ...).
    #[error("{key}: {reason}")]
    OutOfRange {
        /// Key path.
        key: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A frictionless sliding contact cannot carry a tangential force (eq 22).
    #[error("finger '{finger}': a frictionless sliding contact cannot carry the tangential force f_y = {tangential} N (eq 22); give f_y = 0 or use a rolling contact")]
    SlidingTangentialForce {
        /// Finger name.
        finger: String,
        /// The tangential component f_y.
        tangential: f64,
    },
    /// The finger's contact-parameter Hessian is singular, so the reduced stiffness is
    /// undefined (a boundary of the finger stability condition).
    #[error("finger '{finger}': the contact-parameter Hessian U_αα is singular ({value:.3e}); the finger is exactly on its stability boundary")]
    DegenerateContact {
        /// Finger name.
        finger: String,
        /// Its determinant (sliding) or value (rolling).
        value: f64,
    },
    /// The contact-parameter Hessian U_αα overflows: the curvatures times the contact
    /// force (eqs 20, 30) are too large for double precision (e.g. a tip radius of
    /// 1e-300 m makes κ_f = 1e300 1/m). Not a stability boundary.
    #[error("finger '{finger}': the contact-parameter Hessian U_αα is not a finite number: the curvatures κ_o = {object_curvature:e} 1/m and κ_f = {finger_curvature:e} 1/m (κ_f = 1/tip radius) times the contact force overflow double precision; use a curvature (or tip radius) within range, or other units")]
    ContactOverflow {
        /// Finger name.
        finger: String,
        /// κ_o.
        object_curvature: f64,
        /// κ_f.
        finger_curvature: f64,
    },
    /// No contact forces hold the object against gravity.
    #[error("no contact forces balance the object: {reason}")]
    InfeasibleBalance {
        /// Which finger would have to carry what.
        reason: String,
    },
    /// The exact-energy verifier did not find the finger's constrained stationary point.
    #[error("finger '{finger}': the stationary point of the finger energy on the contact closure (eq 12) was not found at the object displacement ε = {displacement:?}: {reason}")]
    NoConvergence {
        /// Finger name.
        finger: String,
        /// The object displacement (x_o, y_o, ζ_o).
        displacement: [f64; 3],
        /// What went wrong.
        reason: String,
    },
    /// Valid inputs whose analysis does not fit in double precision: a result overflows
    /// (or is 0·∞) although every input is finite.
    #[error("the analysis overflows: {quantity} is not a finite number; the inputs are too large for double precision (the largest in magnitude is {largest_key} = {largest_value:e}): use other units")]
    Overflow {
        /// The first result that is not finite, e.g. `stiffness` or `finger[2].joint_torques`.
        quantity: String,
        /// The key of the input of largest magnitude among those the results scale with
        /// (lengths, joint positions, masses, forces, gravity, stiffness, curvatures; not
        /// the pose angles), e.g. `object.pose.y`.
        largest_key: String,
        /// Its value.
        largest_value: f64,
    },
    /// The object has an outline and a finger's contact point is not on it (a finger
    /// without placement must already touch the outline).
    #[error("finger '{finger}': the contact point is {distance:.3e} m {side} the object's outline (tolerance {tolerance:.1e} m = 1e-9 R); move the finger onto the outline or place it, or for a measured posture add `snap = true` to the finger (moves it onto the outline by the smallest change of its joint positions)")]
    OffOutline {
        /// Finger name.
        finger: String,
        /// Distance from the contact point to the outline (m).
        distance: f64,
        /// "outside" or "inside".
        side: &'static str,
        /// The tolerance used (m).
        tolerance: f64,
    },
    /// The finger's contact normal is not opposed to the outline's outward normal.
    #[error("finger '{finger}': the contact frame's x axis is {angle:.3e} rad away from minus the outline's outward normal at the contact (tolerance 1e-9 rad); the fingertip must press along the outline's normal (for a measured posture, `snap = true` on the finger re-opposes the normals by the smallest change of its joint positions)")]
    NormalsNotOpposed {
        /// Finger name.
        finger: String,
        /// Angle between the x axis of Σ_Lfk and minus the outward normal (rad).
        angle: f64,
    },
    /// A finger with `snap = true` is farther off the outline than a snap moves
    /// ([`crate::placement::snap::SNAP_BOUND`]).
    #[error("finger '{finger}': `snap = true` moves a measured posture at most {bound:.1e} m (1e-3 R) onto the outline and 1e-3 rad to re-oppose the normals, but its contact is {distance:.3e} m off the outline with the normals {angle:.3e} rad apart: a typo or a wrong geometry rather than a measurement; correct the joint positions (or place the finger with `[finger.place]`)")]
    SnapTooFar {
        /// Finger name.
        finger: String,
        /// Distance of the given contact point from the outline (m).
        distance: f64,
        /// Angle between the given contact frame's x axis and minus the outward normal (rad).
        angle: f64,
        /// The largest distance a snap moves (m).
        bound: f64,
    },
    /// A snap did not reach the outline.
    #[error("finger '{finger}': `snap = true` could not move the contact onto the outline by changing the joint positions: {reason}")]
    SnapFailed {
        /// Finger name.
        finger: String,
        /// What the geometry check says of the closest posture found.
        reason: String,
    },
    /// The contact is on a sharp corner of the outline, where κ_o is undefined.
    #[error("finger '{finger}': the contact is on a sharp corner of the object's outline (at s = {s:.9}), where the normal and curvature are undefined; round the corners (corner_radius) or move the contact")]
    ContactOnCorner {
        /// Finger name.
        finger: String,
        /// Outline parameter of the corner.
        s: f64,
    },
    /// A given κ_o differs from the outline's curvature at the contact.
    #[error("finger '{finger}': object_curvature = {given} differs from the outline's curvature {outline} at the contact (s = {s:.9}); leave object_curvature out to take it from the shape")]
    CurvatureDiffers {
        /// Finger name.
        finger: String,
        /// The given κ_o.
        given: f64,
        /// The outline's curvature there.
        outline: f64,
        /// Outline parameter of the contact.
        s: f64,
    },
    /// A link or a fingertip disc enters the object's interior.
    #[error("finger '{finger}': {part} enters the object {depth:.3e} m deep (tolerance {tolerance:.1e} m = 1e-9 R)")]
    Penetration {
        /// Finger name.
        finger: String,
        /// Which part: "link 2 (joint 1 to joint 2)", "the fingertip disc", ...
        part: String,
        /// How deep (m).
        depth: f64,
        /// The tolerance used (m).
        tolerance: f64,
    },
    /// A grasp the MuJoCo export cannot write (a concave patch without an object shape,
    /// a grasp out of equilibrium, ...).
    #[error("cannot export to MuJoCo: {what}: {reason}")]
    NotExportable {
        /// What it is about: `finger 'name'`, `the grasp`, an option.
        what: String,
        /// Why, and what to do instead.
        reason: String,
    },
    /// A spatial contact whose relative curvature K_o + I/r (spatial-model §1.4) is not
    /// positive definite: a line or area contact, outside the point-contact model.
    #[error("finger '{finger}': the relative curvature K_o + I/r at the contact is not positive definite (smallest eigenvalue {eigenvalue:e} 1/m): a line or area contact, outside the point-contact model")]
    RelativeCurvature {
        /// Finger name.
        finger: String,
        /// The smallest eigenvalue of K_o + I/r (1/m).
        eigenvalue: f64,
    },
    /// A spatial finger whose joints cannot move its contact point in any direction.
    #[error("finger '{finger}': no joint moves the contact point (the joint Jacobian at the contact is zero); the finger cannot follow any direction")]
    FingerCannotMove {
        /// Finger name.
        finger: String,
    },
    /// Any other invalid input to a computation (shapes, counts).
    #[error("{0}")]
    Invalid(String),
}

/// A number as error messages show it: as written for ordinary magnitudes, in exponent
/// form when very large or very small (`1e300`, not its 301 digits).
pub(crate) struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// `Result<T, GraspError>`.
pub type Result<T> = std::result::Result<T, GraspError>;

#[cfg(test)]
mod tests {
    use super::Shown;

    #[test]
    fn numbers_in_messages_are_short() {
        let shown = |v: f64| Shown(v).to_string();
        assert_eq!(shown(-1.0), "-1");
        assert_eq!(shown(0.5), "0.5");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-9223372036854775808.0), "-9.223372036854776e18");
        assert_eq!(shown(1e-300), "1e-300");
        assert_eq!(shown(f64::NAN), "NaN");
    }
}
