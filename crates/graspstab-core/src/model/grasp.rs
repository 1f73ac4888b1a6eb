use nalgebra::Vector2;

use super::Finger;
use crate::se2::Pose;
use crate::shape::Shape;

/// The grasped object.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// m_o (kg), ≥ 0.
    pub mass: f64,
    /// Centre of mass in the object frame (m).
    pub com: Vector2<f64>,
    /// The initial object frame Σ_bo in the base frame: results are expressed in it.
    pub pose: Pose,
    /// The outline in the object frame, if the object has one: then the contacts must lie
    /// on it, κ_o can come from it, and the fingers are checked to stay outside it
    /// ([`crate::placement::geometry`]). `None`: only the local contact data matter.
    pub shape: Option<Shape>,
    /// Moment of inertia about the centre of mass (kg·m²), file key `object.inertia`.
    /// Not used by the statics; the MuJoCo export ([`crate::export`]) takes a default
    /// when `None`.
    pub inertia: Option<f64>,
}

impl Object {
    /// An object of mass `mass` with its centre of mass at the object-frame origin.
    pub fn new(mass: f64, pose: Pose) -> Self {
        Object {
            mass,
            com: Vector2::zeros(),
            pose,
            shape: None,
            inertia: None,
        }
    }

    /// The same object with the outline `shape` (in the object frame).
    ///
    /// ```
    /// use graspstab_core::{model::Object, se2::Pose, shape::Shape};
    /// let o = Object::new(0.5, Pose::new(0.0, 0.0724, 0.0)).with_shape(Shape::stadium(0.02, 0.01).unwrap());
    /// assert!(o.shape.is_some());
    /// ```
    pub fn with_shape(mut self, shape: Shape) -> Self {
        self.shape = Some(shape);
        self
    }
}

/// A planar grasp: an object held by fingers under gravity.
///
/// ```
/// use graspstab_core::model::*;
/// use graspstab_core::se2::Pose;
/// let grasp = Grasp::new([0.0, -9.8], Object::new(0.1, Pose::new(0.0, 0.07, 0.0)), vec![]);
/// assert!(grasp.fingers.is_empty());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// Optional name echoed in reports.
    pub name: String,
    /// Gravity acceleration in the base frame (m/s²).
    pub gravity: Vector2<f64>,
    /// The object.
    pub object: Object,
    /// The fingers.
    pub fingers: Vec<Finger>,
    /// The characteristic length L (m, > 0) of the unit-free stability margin (the file
    /// key `length`); `None`: the largest distance from the object-frame origin to a
    /// contact point ([`crate::analysis::margin`]).
    pub length: Option<f64>,
}

impl Grasp {
    /// A grasp with an empty name.
    pub fn new(gravity: [f64; 2], object: Object, fingers: Vec<Finger>) -> Self {
        Grasp {
            name: String::new(),
            gravity: Vector2::new(gravity[0], gravity[1]),
            object,
            fingers,
            length: None,
        }
    }

    /// The same grasp with every pose and the gravity turned by `angle` about the base
    /// origin: the analysis in the object frame must not change.
    pub fn rotated(&self, angle: f64) -> Grasp {
        let r = Pose::rotation_of(angle);
        let mut g = self.clone();
        g.gravity = r.transform_vector(&self.gravity);
        g.object.pose = r * self.object.pose;
        for f in &mut g.fingers {
            f.base = r * f.base;
        }
        g
    }
}
