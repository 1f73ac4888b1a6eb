//! Placing a finger on the object's outline: a [`Shape`] in the object frame Σ_bo, the
//! object at its pose in the base frame. A position `at` on the outline (a ray angle or a
//! perimeter fraction s) gives the outline point, its outward normal and curvature κ_o;
//! the finger is placed on that point with the normals opposed ([`Placer::place`]), the
//! weights and residual measured with the shape's size R, and κ_o of the contact is the
//! outline's there.

use super::{Placement, PlacementError, Placer, Target, TipAngle};
use crate::model::Finger;
use crate::se2::Pose;
use crate::shape::{OutlinePoint, Shape, ShapeError};

/// A position on an outline (the grasp file's `place.at`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OutlineAt {
    /// Where the ray from the object-frame origin at this angle (rad, from the object's x
    /// axis) crosses the outline; an error when it crosses more than once.
    Angle(f64),
    /// The fraction of the perimeter counter-clockwise from the shape's start point, in
    /// [0, 1).
    S(f64),
}

impl OutlineAt {
    /// The outline point (in the object frame) at this position.
    ///
    /// # Errors
    /// The shape's: a ray crossing twice or missing, a sharp corner, s outside [0, 1).
    pub fn point_on(&self, shape: &Shape) -> Result<OutlinePoint, ShapeError> {
        match *self {
            OutlineAt::Angle(phi) => shape.at_angle(phi),
            OutlineAt::S(s) => shape.at_s(s),
        }
    }
}

/// The target in the base frame of the outline point `point` of `shape` on an object at
/// `object_pose` (Σ_bo in the base frame).
///
/// ```
/// use graspstab_core::placement::outline::{target_on, OutlineAt};
/// use graspstab_core::se2::Pose;
/// use graspstab_core::shape::Shape;
/// let stadium = Shape::stadium(0.02, 0.01).unwrap();
/// let point = OutlineAt::Angle(0.0).point_on(&stadium).unwrap();
/// let target = target_on(&stadium, &Pose::new(0.0, 0.07, 0.0), &point);
/// assert!((target.point - nalgebra::Vector2::new(0.02, 0.07)).norm() < 1e-15);
/// assert!((target.normal - nalgebra::Vector2::new(1.0, 0.0)).norm() < 1e-15);
/// assert_eq!(target.size, 0.02);
/// ```
pub fn target_on(shape: &Shape, object_pose: &Pose, point: &OutlinePoint) -> Target {
    Target {
        point: object_pose.transform_point(&point.point),
        normal: object_pose.transform_vector(&point.normal),
        size: shape.size(),
    }
}

/// A finger placed on an outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlinePlacement<'a> {
    /// The posture (positions, θ_k, residual against the outline point).
    pub placement: Placement<'a>,
    /// The outline point touched, in the object frame: its `curvature` is κ_o of the
    /// contact, its `s` the perimeter fraction.
    pub outline: OutlinePoint,
}

impl OutlinePlacement<'_> {
    /// Writes the posture into `finger` ([`Placement::apply_to`]) and the outline's
    /// curvature there into its contact's `object_curvature`.
    pub fn apply_to(&self, finger: &mut Finger) {
        self.placement.apply_to(finger);
        finger.contact.object_curvature = self.outline.curvature;
    }
}

impl Placer {
    /// Places `finger` (its positions are the guesses) on the point `at` of `shape`, the
    /// object at `object_pose`.
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::placement::outline::OutlineAt;
    /// use graspstab_core::placement::{Placer, PlaceOptions, TipAngle};
    /// use graspstab_core::se2::Pose;
    /// use graspstab_core::shape::Shape;
    /// // Example 1: the object is a stadium; finger-2 (θ_2 = −45°) at its left end.
    /// let grasp = yamada_example(1, 0.5).unwrap();
    /// let mut finger = grasp.fingers[1].clone();
    /// for (joint, guess) in finger.joints.iter_mut().zip([2.6, -1.0, -0.7]) {
    ///     joint.position = guess;
    /// }
    /// let stadium = Shape::stadium(0.02, 0.01).unwrap();
    /// let pose = Pose::new(0.0, 0.03 * (1.0 + 2f64.sqrt()), 0.0);
    /// let mut placer = Placer::new(PlaceOptions::default());
    /// let placed = placer
    ///     .place_on_outline(&finger, &stadium, &pose, OutlineAt::Angle(std::f64::consts::PI), TipAngle::Keep)
    ///     .unwrap();
    /// assert!((placed.outline.curvature - 100.0).abs() < 1e-9); // κ_o = 1 / radius
    /// assert!((placed.placement.joint_positions[0] - 2.356194490192345).abs() < 1e-12); // 135°
    /// placed.apply_to(&mut finger);
    /// assert_eq!(finger.contact.object_curvature, placed.outline.curvature);
    /// ```
    ///
    /// # Errors
    /// [`PlacementError::Outline`] when `at` is not a point of the outline where a finger
    /// can touch (see [`OutlineAt::point_on`]); else those of [`Placer::place`].
    pub fn place_on_outline(
        &mut self,
        finger: &Finger,
        shape: &Shape,
        object_pose: &Pose,
        at: OutlineAt,
        tip: TipAngle,
    ) -> Result<OutlinePlacement<'_>, PlacementError> {
        let outline = at
            .point_on(shape)
            .map_err(|source| PlacementError::Outline {
                finger: finger.name.clone(),
                source,
            })?;
        if !object_pose.is_finite() {
            return Err(PlacementError::NonFinite {
                finger: finger.name.clone(),
                what: "the object pose".into(),
            });
        }
        let target = target_on(shape, object_pose, &outline);
        let placement = self.place(finger, &target, tip)?;
        Ok(OutlinePlacement { placement, outline })
    }
}
