use nalgebra::Vector2;

use crate::se2::Pose;

/// The contact condition between fingertip and object (Sections 3.5, 3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactModel {
    /// Pure rolling: α_f = −α_o, one free contact parameter (eq 29).
    Rolling,
    /// Frictionless sliding: α_o, α_f independent; only normal force (eqs 21, 22).
    Sliding,
}

impl ContactModel {
    /// The lower-case name used in grasp files and reports.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactModel::Rolling => "rolling",
            ContactModel::Sliding => "sliding",
        }
    }
}

/// Where and how the fingertip touches: the finger contact frame Σ_Lfk in the last link
/// frame and the fingertip curvature κ_f.
///
/// The x axis of Σ_Lfk is the fingertip's outward normal (it points into the object).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fingertip {
    /// A round tip: `Σ_Lfk = Σ_k,last · offset · A_r(θ) · A_t(radius u₁)`, κ_f = 1/radius
    /// (Table 2).
    Round {
        /// From the last link frame to the fingertip centre.
        offset: Pose,
        /// θ_k: direction of the contact point seen from the tip centre (rad).
        contact_angle: f64,
        /// Fingertip radius (m), > 0.
        radius: f64,
    },
    /// An explicit contact frame and curvature (flat: 0, concave: < 0).
    Frame {
        /// Σ_Lfk in the last link frame.
        frame: Pose,
        /// κ_f (1/m).
        curvature: f64,
    },
}

impl Fingertip {
    /// Σ_Lfk in the last link frame.
    ///
    /// ```
    /// use graspstab_core::model::Fingertip;
    /// use graspstab_core::se2::Pose;
    /// let tip = Fingertip::Round { offset: Pose::new(0.03, 0.0, 0.0), contact_angle: 0.0, radius: 0.005 };
    /// assert!((tip.contact_frame().translation().x - 0.035).abs() < 1e-15);
    /// assert_eq!(tip.curvature(), 200.0);
    /// ```
    #[inline]
    pub fn contact_frame(&self) -> Pose {
        self.contact_frame_with(Pose::rotation_of)
    }

    /// [`Fingertip::contact_frame`] with `A_r(θ)` of a round tip from `rotation(θ)`
    /// (which may return a cached `Pose::rotation_of(θ)`).
    #[inline]
    pub(crate) fn contact_frame_with(&self, rotation: impl FnOnce(f64) -> Pose) -> Pose {
        match *self {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => offset * rotation(contact_angle) * Pose::translation_of(Vector2::new(radius, 0.0)),
            Fingertip::Frame { frame, .. } => frame,
        }
    }

    /// κ_f: 1/radius for a round tip.
    #[inline]
    pub fn curvature(&self) -> f64 {
        match *self {
            Fingertip::Round { radius, .. } => 1.0 / radius,
            Fingertip::Frame { curvature, .. } => curvature,
        }
    }
}

/// The Coulomb coefficient μ assumed for a rolling contact whose file gives no `friction`
/// wherever friction limits the forces (the force optimiser's cones, the planner's
/// rejection and Ferrari-Canny ε, the MuJoCo export's contact pairs): a common
/// engineering value for rubber or plastic fingertips on dry wood, metal or plastic,
/// on the safe side of the 0.6-1 rubber reaches on clean surfaces.
pub const DEFAULT_FRICTION: f64 = 0.5;

/// The contact of one finger with the object.
///
/// ```
/// use graspstab_core::model::{Contact, ContactModel};
/// let c = Contact::new(ContactModel::Rolling, 100.0, [-10.0, 2.45]);
/// assert!(c.presses());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Rolling or sliding.
    pub model: ContactModel,
    /// κ_o: curvature of the object surface at the contact (1/m); > 0 convex.
    pub object_curvature: f64,
    /// `Lfk f = [f_x, f_y]`: the force of the object on the finger in Σ_Lfk (N).
    /// A pressing finger has f_x < 0.
    pub force: Vector2<f64>,
    /// Optional Coulomb friction coefficient μ of a rolling contact: the analysis checks
    /// the cone where it is given (reason `outside_friction_cone`); the force optimiser,
    /// the planner and the MuJoCo export take [`DEFAULT_FRICTION`] where it is not
    /// ([`Contact::friction_or`]). A sliding contact is frictionless and ignores it.
    pub friction: Option<f64>,
}

impl Contact {
    /// A contact without a friction coefficient.
    pub fn new(model: ContactModel, object_curvature: f64, force: [f64; 2]) -> Self {
        Contact {
            model,
            object_curvature,
            force: Vector2::new(force[0], force[1]),
            friction: None,
        }
    }

    /// μ where friction limits the forces: `None` for a sliding contact (frictionless),
    /// else the contact's `friction`, or `default` when it gives none (the callers pass
    /// [`DEFAULT_FRICTION`] or a user's μ; infinite: no cone).
    ///
    /// ```
    /// use graspstab_core::model::{Contact, ContactModel, DEFAULT_FRICTION};
    /// let mut c = Contact::new(ContactModel::Rolling, 100.0, [-10.0, 2.45]);
    /// assert_eq!(c.friction_or(DEFAULT_FRICTION), Some(0.5));
    /// c.friction = Some(0.8);
    /// assert_eq!(c.friction_or(DEFAULT_FRICTION), Some(0.8));
    /// c.model = ContactModel::Sliding;
    /// assert_eq!(c.friction_or(DEFAULT_FRICTION), None);
    /// ```
    #[inline]
    pub fn friction_or(&self, default: f64) -> Option<f64> {
        match self.model {
            ContactModel::Rolling => Some(self.friction.unwrap_or(default)),
            ContactModel::Sliding => None,
        }
    }

    /// True when the finger pushes on the object (f_x < 0).
    #[inline]
    pub fn presses(&self) -> bool {
        self.force.x < 0.0
    }
}
