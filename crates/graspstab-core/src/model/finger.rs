use nalgebra::{DMatrix, Vector2};

use super::{Contact, Fingertip, Joint};
use crate::se2::Pose;

/// One finger: a serial chain of spring-loaded joints ending in a fingertip that touches
/// the object.
///
/// ```
/// use graspstab_core::model::*;
/// use graspstab_core::se2::Pose;
/// let finger = Finger::new(
///     "right",
///     Pose::new(0.025, 0.0, 0.0),
///     vec![Joint::new(JointKind::Revolute, Pose::identity(), 0.78); 3],
///     Fingertip::Round { offset: Pose::new(0.03, 0.0, 0.0), contact_angle: 0.78, radius: 0.005 },
///     Contact::new(ContactModel::Rolling, 100.0, [-10.0, 0.0]),
/// );
/// assert_eq!(finger.joint_count(), 3);
/// assert_eq!(finger.stiffness[(1, 1)], 1.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Finger {
    /// Name used in reports and errors.
    pub name: String,
    /// The finger base frame Σ_k0 in the base frame Σ_b.
    pub base: Pose,
    /// Joints from the base outwards.
    pub joints: Vec<Joint>,
    /// Joint stiffness S_k (n×n, symmetric positive definite; eq 7).
    pub stiffness: DMatrix<f64>,
    /// The fingertip: contact frame Σ_Lfk and curvature κ_f.
    pub tip: Fingertip,
    /// The contact with the object.
    pub contact: Contact,
}

impl Finger {
    /// A finger with unit diagonal joint stiffness (change `stiffness` afterwards).
    pub fn new(
        name: impl Into<String>,
        base: Pose,
        joints: Vec<Joint>,
        tip: Fingertip,
        contact: Contact,
    ) -> Self {
        let n = joints.len();
        Finger {
            name: name.into(),
            base,
            joints,
            stiffness: DMatrix::identity(n, n),
            tip,
            contact,
        }
    }

    /// The number of joints n.
    #[inline]
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// True when the joint stiffness matrix S_k is diagonal (then per-joint springs say
    /// it all).
    pub fn has_diagonal_stiffness(&self) -> bool {
        let s = &self.stiffness;
        (0..s.nrows()).all(|i| (0..s.ncols()).all(|j| i == j || s[(i, j)] == 0.0))
    }

    /// κ_f of the fingertip.
    #[inline]
    pub fn tip_curvature(&self) -> f64 {
        self.tip.curvature()
    }

    /// The link frame Σ_kl in the base frame, for each joint, at the current positions
    /// (eq 3 truncated after joint l). Calls `visit(l, frame)` from the base outwards and
    /// returns the finger contact frame Σ_Lfk in the base frame.
    #[inline]
    pub fn for_each_link_frame(&self, visit: impl FnMut(usize, &Pose)) -> Pose {
        self.for_each_link_frame_with(|_, angle| Pose::rotation_of(angle), visit)
    }

    /// [`Finger::for_each_link_frame`] with every rotation `A_r(angle)` (of a revolute
    /// joint l, or of the round tip's contact angle as slot n) from
    /// `rotation(slot, angle)`, which may return a cached `Pose::rotation_of(angle)`.
    #[inline]
    pub(crate) fn for_each_link_frame_with(
        &self,
        mut rotation: impl FnMut(usize, f64) -> Pose,
        mut visit: impl FnMut(usize, &Pose),
    ) -> Pose {
        let mut frame = self.base;
        for (l, joint) in self.joints.iter().enumerate() {
            frame = frame * joint.transform_with(0.0, |q| rotation(l, q));
            visit(l, &frame);
        }
        let n = self.joints.len();
        frame * self.tip.contact_frame_with(|angle| rotation(n, angle))
    }

    /// The finger contact frame Σ_Lfk in the base frame (eq 3).
    #[inline]
    pub fn contact_frame(&self) -> Pose {
        self.for_each_link_frame(|_, _| {})
    }

    /// The finger contact frame in the base frame with joint displacements `q_d` (eq 3).
    pub fn contact_frame_displaced(&self, q_d: &[f64]) -> Pose {
        let mut frame = self.base;
        for (joint, dq) in self.joints.iter().zip(q_d) {
            frame = frame * joint.transform(*dq);
        }
        frame * self.tip.contact_frame()
    }

    /// Link centres of mass in the base frame (eq 9), for `q_d = 0`.
    pub fn link_coms(&self) -> Vec<Vector2<f64>> {
        let mut out = Vec::with_capacity(self.joints.len());
        self.for_each_link_frame(|l, f| out.push(f.transform_point(&self.joints[l].com)));
        out
    }
}
