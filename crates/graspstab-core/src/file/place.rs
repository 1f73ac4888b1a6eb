//! Placed fingers of a grasp file (`[finger.place]`, `docs/grasp-files.md`): solving them
//! when the file is read and after every [`GraspFile::set`], their outputs, and placing a
//! finger from code.
//!
//! Every placement starts from the *template*: the grasp as the file gives it, whose joint
//! positions and contact angles are the initial guesses. So a value of a sweep over
//! `finger[k].place.at.angle` gives exactly what a file with that value gives, and the
//! fingers without a placement and the object pose stay as they are
//! ([`crate::placement::Placer::place_grasp`]).

use super::error::FileError;
use super::locate::position_of;
use super::GraspFile;
use crate::model::Fingertip;
use crate::placement::grasp::{FingerPlace, PlacementRecord};
use crate::placement::outline::OutlineAt;
use crate::placement::{PlaceOptions, PlacementError, Placer};

impl GraspFile {
    /// Per finger (in file order), the outputs of its placement: `None` for a finger
    /// without `[finger.place]`. What `graspstab eval` reports as each finger's
    /// `placement` ([`crate::report::GraspReport::with_placements`]).
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let record = file.placements()[0].as_ref().unwrap();
    /// for q in &record.joint_positions {
    ///     assert!((q - std::f64::consts::FRAC_PI_4).abs() < 1e-12); // Table 2: 45° each
    /// }
    /// assert_eq!(record.tip_angle, Some(std::f64::consts::FRAC_PI_4)); // tip_angle_deg = 45
    /// assert!((record.object_curvature - 100.0).abs() < 1e-9); // 1 / 0.01 m
    /// assert!(record.residual <= 1e-12);
    /// assert_eq!(file.grasp.fingers[0].joints[0].position, record.joint_positions[0]);
    /// ```
    pub fn placements(&self) -> &[Option<PlacementRecord>] {
        &self.records
    }

    /// Per finger (in file order), its `[finger.place]` (`None`: not placed).
    ///
    /// ```
    /// use graspstab_core::placement::outline::OutlineAt;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let place = file.places()[1].unwrap();
    /// assert_eq!(place.at, OutlineAt::Angle(std::f64::consts::PI)); // angle_deg = 180
    /// assert_eq!(place.tip_angle, Some(-std::f64::consts::FRAC_PI_4));
    /// ```
    pub fn places(&self) -> &[Option<FingerPlace>] {
        &self.places
    }

    /// Whether finger `k` (0-based) is placed: its joint positions (and θ_k unless
    /// `place.tip_angle` is given) are results of the placement, not inputs.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert!(!file.is_placed(0)); // no [finger.place]: its joint positions are inputs
    /// ```
    pub fn is_placed(&self, k: usize) -> bool {
        matches!(self.places.get(k), Some(Some(_)))
    }

    /// Places finger `k` (0-based) at `place`, or with `None` stops placing it (it keeps
    /// its current posture, which must touch the outline), then solves the forces and
    /// validates like [`GraspFile::set`]: all or nothing. A finger placed here for the
    /// first time starts from its current joint positions and contact angle; its κ_o then
    /// comes from the outline.
    ///
    /// ```
    /// use graspstab_core::placement::grasp::FingerPlace;
    /// use graspstab_core::placement::outline::OutlineAt;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let mut file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// // Move finger-1 10° down the stadium's right end, θ_1 solved.
    /// let place = FingerPlace { at: OutlineAt::Angle(-10f64.to_radians()), tip_angle: None };
    /// file.set_place(0, Some(place)).unwrap();
    /// let record = file.placements()[0].as_ref().unwrap();
    /// assert!(record.residual <= 1e-12 && record.s > 0.9); // s runs counter-clockwise from 0°
    /// // A position off the outline's parameter range is refused, and nothing changes.
    /// let far = FingerPlace { at: OutlineAt::S(1.5), tip_angle: None };
    /// let e = file.set_place(0, Some(far)).unwrap_err();
    /// assert_eq!(e.key, "finger[1].place.at.s");
    /// assert_eq!(file.places()[0], Some(place));
    /// ```
    ///
    /// # Errors
    /// `k` out of range; a placement without an object shape; `tip_angle` for a frame +
    /// curvature tip; a placement that cannot be solved (named at `finger[k].place...`),
    /// or any check of [`GraspFile::set`].
    pub fn set_place(&mut self, k: usize, place: Option<FingerPlace>) -> Result<(), FileError> {
        let key = format!("finger[{}].place", k + 1);
        let error = |reason: String| FileError {
            file: self.origin.clone(),
            line: None,
            column: None,
            key: key.clone(),
            reason,
        };
        let Some(finger) = self.grasp.fingers.get(k) else {
            return Err(error(format!(
                "there is no finger[{}]: the grasp has {} fingers",
                k + 1,
                self.grasp.fingers.len()
            )));
        };
        if place.is_some() && self.grasp.object.shape.is_none() {
            return Err(error(
                "a finger can only be placed on the object's outline, and this object has no shape"
                    .into(),
            ));
        }
        if let (
            Some(FingerPlace {
                tip_angle: Some(_), ..
            }),
            Fingertip::Frame { .. },
        ) = (place, finger.tip)
        {
            return Err(FileError {
                key: format!("{key}.tip_angle"),
                ..error("only a round tip has a tip angle θ_k; a frame + curvature tip is placed with its frame as given".into())
            });
        }
        let before = self.clone();
        if place.is_some() && !self.is_placed(k) {
            // The finger's current posture is its initial guess from now on.
            let template = self
                .template
                .get_or_insert_with(|| Box::new(self.grasp.clone()));
            template.fingers[k] = self.grasp.fingers[k].clone();
            self.curvature_from_shape[k] = true;
        }
        self.places[k] = place;
        if place.is_none() {
            self.records[k] = None;
        }
        if let Err(mut e) = self.solve_and_validate(&mut false) {
            *self = before;
            e.line = None;
            e.column = None;
            return Err(e);
        }
        Ok(())
    }

    /// Solves every placed finger from the template's guesses: joint positions, θ_k and
    /// κ_o written into the grasp, the outputs into the records.
    pub(super) fn place_fingers(&mut self) -> Result<(), FileError> {
        let Some(template) = self.template.as_deref() else {
            return Ok(());
        };
        // Taken out while the fingers are placed (the placement reads it, the grasp is
        // written), put back after.
        let Some(shape) = self.grasp.object.shape.take() else {
            return Ok(());
        };
        let mut placer = Placer::new(PlaceOptions::default());
        let placed = placer.place_grasp(
            template,
            &shape,
            &self.places,
            &mut self.grasp,
            &mut self.records,
        );
        self.grasp.object.shape = Some(shape);
        placed.map_err(|e| self.placement_error(&e))
    }

    /// A placement error at the key it is about: `finger[k].place.at.*` for a position
    /// that is not a point of the outline, `finger[k].place.tip_angle` for a tip angle
    /// on a frame tip, `finger[k].joint[l].limits` (or `_deg`) for no posture within the
    /// joint limits, else `finger[k].place`.
    fn placement_error(&self, e: &PlacementError) -> FileError {
        let finger = match e {
            PlacementError::Unreachable { finger, .. }
            | PlacementError::NonFinite { finger, .. }
            | PlacementError::OutOfRange { finger, .. }
            | PlacementError::Outline { finger, .. }
            | PlacementError::NoTipAngle { finger }
            | PlacementError::JointLimits { finger, .. } => Some(finger.as_str()),
            _ => None,
        };
        let k = finger.and_then(|name| self.grasp.fingers.iter().position(|f| f.name == name));
        let key = match (k, e) {
            (Some(k), PlacementError::Outline { .. }) => self.at_key(k),
            (Some(k), PlacementError::NoTipAngle { .. }) => {
                format!("finger[{}].place.tip_angle", k + 1)
            }
            (Some(k), PlacementError::JointLimits { joint, .. }) => {
                let limits = format!("finger[{}].joint[{joint}].limits", k + 1);
                let deg = format!("{limits}_deg");
                if self.positions.contains_key(&deg) {
                    deg
                } else {
                    limits
                }
            }
            (Some(k), _) => format!("finger[{}].place", k + 1),
            (None, _) => String::new(),
        };
        let pos = position_of(&self.positions, &key);
        FileError {
            file: self.origin.clone(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key,
            reason: e.to_string(),
        }
    }

    /// The key of finger `k`'s `place.at` in its current form: `s`, or `angle_deg` when
    /// the file wrote the angle in degrees, else `angle`.
    fn at_key(&self, k: usize) -> String {
        let at = format!("finger[{}].place.at", k + 1);
        let deg = format!("{at}.angle_deg");
        match self.places.get(k).copied().flatten().map(|p| p.at) {
            Some(OutlineAt::S(_)) => format!("{at}.s"),
            _ if self.positions.contains_key(&deg) => deg,
            _ => format!("{at}.angle"),
        }
    }
}
