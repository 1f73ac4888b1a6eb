//! The spatial grasp as data (format 2): object, fingers of revolute/prismatic joints with
//! arbitrary axes (URDF vocabulary), sphere fingertips, contacts.
//!
//! Plain values, like the planar [`crate::model`]: build a [`SpatialGrasp`] once, change
//! positions, forces or masses in place, evaluate it again. Poses are nalgebra's typed
//! SE(3) [`Isometry3`]; every vector says in its doc which frame it is in.
//!
//! ```
//! use graspstab_core::spatial::model::*;
//! use graspstab_core::{ContactModel, JointKind};
//! use nalgebra::{Isometry3, Vector3, Unit};
//!
//! // One pointed finger of one prismatic joint pushing along +x on a sphere of radius 1 cm.
//! let joint = SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), Vector3::x_axis(), 0.0);
//! let tip = SphereTip::new(Vector3::zeros(), 0.0, Vector3::x_axis());
//! let contact = SpatialContact::new(ContactModel::Sliding, [-1.0, 0.0, 0.0]);
//! let finger = SpatialFinger::new("pusher", Isometry3::translation(-0.01, 0.0, 0.0), vec![joint], tip, contact);
//! let object = SpatialObject::new(0.0, Isometry3::identity()).with_shape(SolidShape::Sphere { radius: 0.01 });
//! let grasp = SpatialGrasp::new([0.0, 0.0, 0.0], object, vec![finger]);
//! assert_eq!(grasp.fingers[0].joint_count(), 1);
//! ```

use nalgebra::{
    DMatrix, Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};

use crate::model::{ContactModel, JointKind};

/// One joint of a spatial finger: the fixed transform from the previous frame (URDF
/// `origin`), then the motion about/along `axis` by `position` (+ the displacement q_d).
///
/// Link frame = previous · offset · M(q), M(q) = Rot(axis, q) (revolute) or
/// Trans(axis · q) (prismatic) (seed eqs 4-5 in 3-D).
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The fixed transform from the previous frame to this joint's frame (URDF `origin`).
    pub offset: Isometry3<f64>,
    /// Unit axis in the joint frame (after `offset`).
    pub axis: Unit<Vector3<f64>>,
    /// The joint position of the configuration (rad or m).
    pub position: f64,
    /// Mass of the link after this joint (kg).
    pub mass: f64,
    /// Centre of mass of that link, in the link frame (after the joint's motion).
    pub com: Vector3<f64>,
    /// Largest |torque| (N·m, or N for a prismatic joint) the joint can hold, if known.
    pub torque_limit: Option<f64>,
}

impl SpatialJoint {
    /// A massless joint with no torque limit.
    pub fn new(
        kind: JointKind,
        offset: Isometry3<f64>,
        axis: Unit<Vector3<f64>>,
        position: f64,
    ) -> Self {
        SpatialJoint {
            kind,
            offset,
            axis,
            position,
            mass: 0.0,
            com: Vector3::zeros(),
            torque_limit: None,
        }
    }

    /// The joint's motion M(q): Rot(axis, q) for a revolute joint, Trans(axis · q) for a
    /// prismatic one.
    pub fn motion(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, q),
            ),
            JointKind::Prismatic => {
                Isometry3::translation(self.axis.x * q, self.axis.y * q, self.axis.z * q)
            }
        }
    }

    /// offset · M(position + q_d): the transform from the previous frame to this joint's
    /// link frame at displacement q_d.
    pub fn transform(&self, q_d: f64) -> Isometry3<f64> {
        self.offset * self.motion(self.position + q_d)
    }
}

/// A sphere fingertip (radius 0: a pointed finger).
#[derive(Clone, Debug, PartialEq)]
pub struct SphereTip {
    /// The sphere's centre in the last link frame.
    pub center: Vector3<f64>,
    /// Radius (m), ≥ 0.
    pub radius: f64,
    /// Unit direction from the centre to the contact point, in the last link frame: the
    /// x axis of the finger contact frame Σ_Lfk (the tip's outward normal, into the object).
    pub contact_direction: Unit<Vector3<f64>>,
}

impl SphereTip {
    /// A tip of the given centre, radius and contact direction.
    pub fn new(center: Vector3<f64>, radius: f64, contact_direction: Unit<Vector3<f64>>) -> Self {
        SphereTip {
            center,
            radius,
            contact_direction,
        }
    }
}

/// The object's curvature at a contact, when the object has no [`SolidShape`].
#[derive(Clone, Debug, PartialEq)]
pub enum ObjectCurvature {
    /// Both principal curvatures equal k (1/m; > 0 convex, 0 flat, < 0 concave).
    Umbilic(f64),
    /// Principal curvatures k1, k2 (1/m); k1 belongs to `direction` (object frame,
    /// projected onto the tangent plane), k2 to normal × direction.
    Principal {
        /// Curvature along `direction`.
        k1: f64,
        /// Curvature along normal × `direction`.
        k2: f64,
        /// The principal direction of k1, object frame (need not be unit or tangent).
        direction: Vector3<f64>,
    },
}

/// A contact: its law, the force of the object on the finger and the object's curvature.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialContact {
    /// Rolling (no slip, free spin about the normal) or sliding (frictionless).
    pub model: ContactModel,
    /// The force of the object on the finger in Σ_Lfk: `[f_x, f_y, f_z]`, pressing ⇔
    /// f_x < 0.
    pub force: Vector3<f64>,
    /// Friction coefficient μ of the circular cone √(f_y² + f_z²) ≤ μ(−f_x), if known.
    pub friction: Option<f64>,
    /// The object's curvature at the contact (only without an object shape).
    pub object_curvature: Option<ObjectCurvature>,
}

impl SpatialContact {
    /// A contact with the given law and force, no friction coefficient, no curvature.
    pub fn new(model: ContactModel, force: [f64; 3]) -> Self {
        SpatialContact {
            model,
            force: Vector3::from(force),
            friction: None,
            object_curvature: None,
        }
    }

    /// The finger presses the object: f_x < 0.
    #[inline]
    pub fn presses(&self) -> bool {
        self.force.x < 0.0
    }
}

/// A serial finger: base pose, joints, joint stiffness, sphere tip and contact.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialFinger {
    /// Name used in reports and errors.
    pub name: String,
    /// Pose of the finger base in the base (world) frame Σ_b.
    pub base: Isometry3<f64>,
    /// Joints from the base outwards.
    pub joints: Vec<SpatialJoint>,
    /// The joint stiffness S_k (n×n, symmetric positive definite).
    pub stiffness: DMatrix<f64>,
    /// The sphere fingertip.
    pub tip: SphereTip,
    /// The contact.
    pub contact: SpatialContact,
}

impl SpatialFinger {
    /// A finger with identity joint stiffness.
    pub fn new(
        name: impl Into<String>,
        base: Isometry3<f64>,
        joints: Vec<SpatialJoint>,
        tip: SphereTip,
        contact: SpatialContact,
    ) -> Self {
        let n = joints.len();
        SpatialFinger {
            name: name.into(),
            base,
            joints,
            stiffness: DMatrix::identity(n, n),
            tip,
            contact,
        }
    }

    /// Number of joints n.
    #[inline]
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The link frames F_1 … F_n in the base frame at joint displacements `q_d` (zeros
    /// where `q_d` is shorter than the joints): F_i = F_{i−1} · offset_i · M_i(q_i⁰ + q_di).
    pub fn link_frames(&self, q_d: &[f64]) -> Vec<Isometry3<f64>> {
        let mut frame = self.base;
        self.joints
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                frame *= joint.transform(q_d.get(i).copied().unwrap_or(0.0));
                frame
            })
            .collect()
    }

    /// The last link frame at the configuration (the base frame for a finger of no joints).
    pub fn last_link_frame(&self) -> Isometry3<f64> {
        // The products of `link_frames`, without collecting them.
        self.joints
            .iter()
            .fold(self.base, |frame, joint| frame * joint.transform(0.0))
    }

    /// The fingertip sphere's centre in the base frame, at the configuration.
    pub fn tip_center(&self) -> Vector3<f64> {
        (self.last_link_frame() * nalgebra::Point3::from(self.tip.center)).coords
    }

    /// The finger contact frame Σ_Lfk in the base frame, at the configuration (the
    /// contract): origin at the contact point (tip centre + radius · contact direction);
    /// x = the contact direction (the tip's outward normal, into the object);
    /// y = unit(e_z × x), e_z the last link frame's z axis (when x is within 1e-6 rad of
    /// ±e_z: y = unit(e_y − (e_y·x) x), e_y the last link frame's y axis); z = x × y.
    /// In a planar grasp this is format 1's Σ_Lfk with z = e_z. The object contact frame is
    /// Σ_Lok = Σ_Lfk · Rot_z(π).
    ///
    /// ```
    /// use graspstab_core::spatial::model::*;
    /// use graspstab_core::{ContactModel, JointKind};
    /// use nalgebra::{Isometry3, Vector3};
    /// let joint = SpatialJoint::new(JointKind::Revolute, Isometry3::identity(), Vector3::z_axis(), 0.0);
    /// let tip = SphereTip::new(Vector3::new(0.1, 0.0, 0.0), 0.01, Vector3::x_axis());
    /// let contact = SpatialContact::new(ContactModel::Rolling, [-1.0, 0.0, 0.0]);
    /// let f = SpatialFinger::new("f", Isometry3::identity(), vec![joint], tip, contact);
    /// let c = f.contact_frame();
    /// assert!((c.translation.vector - Vector3::new(0.11, 0.0, 0.0)).norm() < 1e-15);
    /// assert!((c.rotation * Vector3::y() - Vector3::y()).norm() < 1e-15);
    /// ```
    pub fn contact_frame(&self) -> Isometry3<f64> {
        let link = self.last_link_frame();
        let local = tip_contact_frame(&self.tip);
        link * local
    }
}

/// Σ_Lfk in the last link frame (see [`SpatialFinger::contact_frame`]).
pub fn tip_contact_frame(tip: &SphereTip) -> Isometry3<f64> {
    let x = tip.contact_direction.into_inner();
    let ez = Vector3::z();
    let y = if x.cross(&ez).norm() > 1e-6 {
        ez.cross(&x).normalize()
    } else {
        let ey = Vector3::y();
        (ey - x * ey.dot(&x)).normalize()
    };
    let z = x.cross(&y);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    let origin = tip.center + x * tip.radius;
    Isometry3::from_parts(
        Translation3::from(origin),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// An object solid, centred at the object frame's origin with its axes.
#[derive(Clone, Debug, PartialEq)]
pub enum SolidShape {
    /// A sphere of this radius (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// An ellipsoid of these semi-axes (m) along the object's x, y, z.
    Ellipsoid {
        /// Semi-axes a, b, c.
        semi_axes: Vector3<f64>,
    },
    /// A cylinder about the object's z axis; contacts on its side only.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z, centred on the origin; `None`: infinite.
        length: Option<f64>,
    },
}

impl SolidShape {
    /// The shape's size R: the radius, or the largest semi-axis.
    pub fn size(&self) -> f64 {
        match self {
            SolidShape::Sphere { radius } | SolidShape::Cylinder { radius, .. } => *radius,
            SolidShape::Ellipsoid { semi_axes } => semi_axes.max(),
        }
    }
}

/// The grasped object.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialObject {
    /// Mass m_o (kg).
    pub mass: f64,
    /// Centre of mass c_o in the object frame.
    pub com: Vector3<f64>,
    /// The initial object frame Σ_bo in the base frame.
    pub pose: Isometry3<f64>,
    /// The object's solid, if given (else each contact gives its curvature).
    pub shape: Option<SolidShape>,
}

impl SpatialObject {
    /// An object of this mass and pose, centre of mass at the origin, no shape.
    pub fn new(mass: f64, pose: Isometry3<f64>) -> Self {
        SpatialObject {
            mass,
            com: Vector3::zeros(),
            pose,
            shape: None,
        }
    }

    /// The object with a solid shape.
    pub fn with_shape(mut self, shape: SolidShape) -> Self {
        self.shape = Some(shape);
        self
    }
}

/// A spatial grasp: gravity, the object and the fingers.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialGrasp {
    /// Name used in reports.
    pub name: String,
    /// Gravity in the base frame (m/s²).
    pub gravity: Vector3<f64>,
    /// The object.
    pub object: SpatialObject,
    /// The fingers.
    pub fingers: Vec<SpatialFinger>,
    /// The length L (m) of the scaled stiffness D H D, D = diag(1, 1, 1, 1/L, 1/L, 1/L),
    /// if the file gives one.
    pub length: Option<f64>,
}

impl SpatialGrasp {
    /// A grasp with no name and no length.
    pub fn new(gravity: [f64; 3], object: SpatialObject, fingers: Vec<SpatialFinger>) -> Self {
        SpatialGrasp {
            name: String::new(),
            gravity: Vector3::from(gravity),
            object,
            fingers,
            length: None,
        }
    }
}
