//! Placing the fingers of a whole grasp on the object's outline: the core of a grasp
//! file's `[finger.place]` tables. Each placed finger k is solved from the initial guesses
//! of a *template* grasp (the file's joint positions and contact angle) and written into
//! the grasp being analysed: joint positions, θ_k, and κ_o from the outline. Because the
//! guesses always come from the template, re-placing at a new `at` (a sweep over
//! `place.at.angle`) gives exactly what placing that value alone gives, and the fingers
//! without a placement and the object pose are left as they are.

use nalgebra::Vector2;

use super::outline::OutlineAt;
use super::{PlacementError, Placer, TipAngle};
use crate::model::{Finger, Fingertip, Grasp};
use crate::se2::Pose;
use crate::shape::Shape;

/// How one finger is placed (the file's `[finger.place]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerPlace {
    /// Where on the outline the fingertip touches.
    pub at: OutlineAt,
    /// θ_k of a round tip when given (`place.tip_angle`); `None` solves it, starting from
    /// the tip's `contact_angle`. Must be `None` for a frame + curvature tip.
    pub tip_angle: Option<f64>,
}

/// The outputs of one placed finger (the `placement` key of `graspstab eval`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlacementRecord {
    /// The solved joint positions from the base outwards (rad or m).
    pub joint_positions: Vec<f64>,
    /// θ_k of a round tip; `None` for a frame + curvature tip.
    pub tip_angle: Option<f64>,
    /// The contact point on the outline, in the object frame (m).
    pub contact_point: Vector2<f64>,
    /// Its perimeter fraction s in [0, 1).
    pub s: f64,
    /// κ_o there (1/m).
    pub object_curvature: f64,
    /// `max(|p − p*|, R·|normal angle error|)` (m).
    pub residual: f64,
}

impl Placer {
    /// Places every finger k of `grasp` with `places[k] = Some(..)` on `shape` (the
    /// object at `grasp.object.pose`), from the guesses of `template.fingers[k]`;
    /// `records[k]` gets its outputs (`None` for a finger not placed). `template` and
    /// `grasp` must have the same fingers (`grasp` may be a clone of `template` with
    /// other values); `records` is resized to the finger count, reusing its buffers.
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::placement::grasp::{FingerPlace, PlacementRecord};
    /// use graspstab_core::placement::outline::OutlineAt;
    /// use graspstab_core::placement::{PlaceOptions, Placer};
    /// use graspstab_core::shape::Shape;
    /// let template = yamada_example(1, 0.5).unwrap(); // its positions are the guesses
    /// let stadium = Shape::stadium(0.02, 0.01).unwrap();
    /// let place = |angle: f64, tip_angle| Some(FingerPlace { at: OutlineAt::Angle(angle), tip_angle });
    /// // finger-1 0.1 rad up the right end, θ_1 solved; finger-2 at the left end, θ_2 = −45°.
    /// let places = [place(0.1, None), place(std::f64::consts::PI, Some(-0.785))];
    /// let (mut grasp, mut records) = (template.clone(), Vec::<Option<PlacementRecord>>::new());
    /// let mut placer = Placer::new(PlaceOptions::default());
    /// placer.place_grasp(&template, &stadium, &places, &mut grasp, &mut records).unwrap();
    /// let record = records[0].as_ref().unwrap();
    /// assert!(record.residual <= 1e-12 && (record.object_curvature - 100.0).abs() < 1e-9);
    /// assert_eq!(grasp.fingers[0].contact.object_curvature, record.object_curvature);
    /// ```
    ///
    /// # Errors
    /// The first finger that cannot be placed ([`Placer::place_on_outline`]), or
    /// [`PlacementError::NoTipAngle`] for a `tip_angle` given to a frame + curvature tip;
    /// [`PlacementError::Mismatch`] when the grasps or `places` do not match.
    pub fn place_grasp(
        &mut self,
        template: &Grasp,
        shape: &Shape,
        places: &[Option<FingerPlace>],
        grasp: &mut Grasp,
        records: &mut Vec<Option<PlacementRecord>>,
    ) -> Result<(), PlacementError> {
        let count = grasp.fingers.len();
        if template.fingers.len() != count || places.len() != count {
            return Err(PlacementError::Mismatch {
                what: format!(
                    "{} placements and a template of {} fingers for a grasp of {count}",
                    places.len(),
                    template.fingers.len()
                ),
            });
        }
        records.resize(count, None);
        let pose = grasp.object.pose;
        for (k, place) in places.iter().enumerate() {
            match place {
                Some(place) => self.place_finger(
                    &template.fingers[k],
                    shape,
                    &pose,
                    place,
                    &mut grasp.fingers[k],
                    &mut records[k],
                )?,
                None => records[k] = None,
            }
        }
        Ok(())
    }

    /// Places one finger as [`Placer::place_grasp`] does: `finger` (the grasp's) gets the
    /// guesses of `guess` (the template's), is solved onto `place` of `shape` (the object
    /// at `object_pose`) and gets the solution; `record` its outputs. The result depends
    /// on `guess`, `shape`, `object_pose` and `place` only, not on `finger`'s previous
    /// positions.
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::placement::grasp::FingerPlace;
    /// use graspstab_core::placement::outline::OutlineAt;
    /// use graspstab_core::placement::{PlaceOptions, Placer};
    /// use graspstab_core::shape::Shape;
    /// let template = yamada_example(1, 0.5).unwrap();
    /// let stadium = Shape::stadium(0.02, 0.01).unwrap();
    /// let place = FingerPlace { at: OutlineAt::Angle(0.1), tip_angle: None };
    /// let (mut finger, mut record) = (template.fingers[0].clone(), None);
    /// let mut placer = Placer::new(PlaceOptions::default());
    /// let pose = template.object.pose;
    /// placer.place_finger(&template.fingers[0], &stadium, &pose, &place, &mut finger, &mut record).unwrap();
    /// assert!(record.unwrap().residual <= 1e-12);
    /// assert!((finger.contact.object_curvature - 100.0).abs() < 1e-9); // the stadium's end
    /// ```
    ///
    /// # Errors
    /// As [`Placer::place_grasp`], for this finger.
    pub fn place_finger(
        &mut self,
        guess: &Finger,
        shape: &Shape,
        object_pose: &Pose,
        place: &FingerPlace,
        finger: &mut Finger,
        record: &mut Option<PlacementRecord>,
    ) -> Result<(), PlacementError> {
        if guess.joints.len() != finger.joints.len() {
            return Err(PlacementError::Mismatch {
                what: format!(
                    "finger '{}' has {} joints in the template and {} in the grasp",
                    guess.name,
                    guess.joints.len(),
                    finger.joints.len()
                ),
            });
        }
        // The finger to place: the template's guesses in the grasp's own geometry.
        for (joint, g) in finger.joints.iter_mut().zip(&guess.joints) {
            joint.position = g.position;
        }
        let theta_guess = match guess.tip {
            Fingertip::Round { contact_angle, .. } => contact_angle,
            Fingertip::Frame { .. } => 0.0,
        };
        let tip = match (&mut finger.tip, place.tip_angle) {
            (Fingertip::Round { contact_angle, .. }, given) => {
                *contact_angle = given.unwrap_or(theta_guess);
                if given.is_some() {
                    TipAngle::Keep
                } else {
                    TipAngle::Solve
                }
            }
            (Fingertip::Frame { .. }, None) => TipAngle::Keep,
            (Fingertip::Frame { .. }, Some(_)) => {
                return Err(PlacementError::NoTipAngle {
                    finger: finger.name.clone(),
                })
            }
        };
        let placed = self.place_on_outline(finger, shape, object_pose, place.at, tip)?;
        placed.apply_to(finger);
        let record = record.get_or_insert_with(PlacementRecord::default);
        record.joint_positions.clear();
        record
            .joint_positions
            .extend_from_slice(placed.placement.joint_positions);
        record.tip_angle = placed.placement.tip_angle;
        record.contact_point = placed.outline.point;
        record.s = placed.outline.s;
        record.object_curvature = placed.outline.curvature;
        record.residual = placed.placement.residual;
        Ok(())
    }
}
