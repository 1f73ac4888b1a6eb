//! Grasp files: the TOML format 1 (`docs/grasp-files.md` of the repository), read into a [`Grasp`],
//! written back, and changed key by key for sweeps.
//!
//! * [`parse_str`] / [`load`] read a file, check every key (unknown keys get a
//!   "did you mean" suggestion), solve the contact forces for `forces.mode = "balance"`
//!   ([`crate::forces::balance`]) and validate the grasp ([`crate::analysis::validate`]).
//!   Every error is a [`FileError`] `file:line:column: key: reason`.
//! * [`GraspFile::to_toml`] writes a complete file that reads back to the same grasp.
//! * [`GraspFile::get`] / [`GraspFile::set`] address every number by its file key path
//!   (`finger[*].joint[*].mass`, `forces.grip`, `gravity[1]`, ...); `set` re-balances in
//!   balance mode and re-validates.
//! * [`GraspFile::locate`] maps an error of the analysis (a singular finger, ...) back to
//!   the finger's line in the file.
//!
//! Choices beyond the contract (all listed in `docs/grasp-files.md`):
//! * Every angle has a `_deg` twin, including the `position` of a revolute joint
//!   (`position_deg`); a prismatic joint's position is a length and has none.
//! * With `forces.mode = "balance"`, a `contact.force` in the file is an error (it would be
//!   silently replaced), and so is `grip` with `"explicit"`. A missing `[forces]` table
//!   means `"explicit"`.
//! * When a finger gives a full `stiffness` matrix, the per-joint `stiffness` values are
//!   optional and ignored.
//! * Finger names must be unique (errors of the analysis name fingers by name).
//! * The default object pose is computed once, at parse time: [`GraspFile::set`] keeps the
//!   object frame where it was, so results of a sweep stay in one frame.
//!
//! ```
//! use graspstab_core::file::{parse_str, ForcesMode};
//! let text = r#"
//! format = 1
//! gravity = [0.0, -9.8]
//! [object]
//! mass = 0.5
//! [forces]
//! mode = "balance"
//! grip = 10.0
//! [[finger]]
//! base = { x = 0.025 }
//! stiffness = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
//!   [[finger.joint]]
//!   type = "revolute"
//!   position = 0.7853981633974483
//!   [[finger.joint]]
//!   type = "revolute"
//!   offset = { x = 0.03 }
//!   position = 0.7853981633974483
//!   [[finger.joint]]
//!   type = "revolute"
//!   offset = { x = 0.03 }
//!   position = 0.7853981633974483
//!   [finger.tip]
//!   offset = { x = 0.03 }
//!   contact_angle_deg = 45.0
//!   radius = 0.005
//!   [finger.contact]
//!   model = "rolling"
//!   object_curvature = 100.0
//! [[finger]]
//! base = { x = -0.025 }
//! stiffness = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
//!   [[finger.joint]]
//!   type = "revolute"
//!   position_deg = 135.0
//!   stifness = 1.0
//! "#;
//! // A typo is reported with its line, column and a suggestion:
//! let err = parse_str(text, "grasp.toml").unwrap_err();
//! assert_eq!(err.key, "finger[2].joint[1].stifness");
//! assert_eq!((err.line, err.column), (Some(36), Some(3)));
//! assert!(err.reason.contains("did you mean `stiffness`?"));
//! assert!(err.to_string().starts_with("grasp.toml:36:3: finger[2].joint[1].stifness: unknown key"));
//! ```
//!
//! A complete example: `examples/yamada-example-1.toml` of the repository.

mod error;
pub(crate) mod limits;
mod locate;
mod node;
mod params;
pub(crate) mod parse;
mod place;
#[cfg(feature = "plan")]
mod plan;
mod ranges;
pub mod spatial;
mod units;
mod write;

use std::collections::HashMap;
use std::path::Path;

pub use error::FileError;
use error::Position;
pub use limits::{read_file_capped, read_text_capped, MAX_FILE_BYTES, MAX_FINGERS, MAX_JOINTS};
#[cfg(feature = "plan")]
pub use plan::{load_plan, parse_plan_str, parse_plan_str_with, PlanFile, PLAN_KEYS};
pub use units::{sweep_title, unit_of};
pub use write::grasp_to_toml;

use crate::analysis::{analyse, validate, GraspAnalysis, Options};
use crate::error::GraspError;
use crate::forces::balance;
use crate::model::Grasp;
use crate::placement::geometry::{check_geometry, outline_contact};
use crate::placement::grasp::{FingerPlace, PlacementRecord};
use crate::placement::snap::{snap_finger, SnapRecord};

/// How the contact forces of a grasp file are given (`[forces]`).
///
/// ```
/// use graspstab_core::file::{parse_str, ForcesMode};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
/// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
/// assert_eq!(file.forces, ForcesMode::Balance { grip: 10.0 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForcesMode {
    /// Every finger gives `contact.force`.
    Explicit,
    /// The forces are solved by [`crate::forces::balance`] with this grip (N), and solved
    /// again after every [`GraspFile::set`].
    Balance {
        /// The squeezing force (N).
        grip: f64,
    },
}

/// A grasp read from a grasp file, with how its forces are given and where each key was.
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/two-joint-fingers.toml");
/// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
/// assert_eq!(file.grasp.fingers[0].joints.len(), 2);
/// assert!(file.pose_defaulted); // the object frame is the contact centroid
/// assert!(file.origin.ends_with("two-joint-fingers.toml"));
/// assert!(file.warnings().is_empty());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct GraspFile {
    /// The grasp, with the contact forces solved in balance mode.
    pub grasp: Grasp,
    /// Explicit forces or balance with a grip.
    pub forces: ForcesMode,
    /// The file name used in errors.
    pub origin: String,
    /// True when the file gave no `object.pose` and the default (centroid of the contact
    /// points, axes parallel to the base) was used.
    pub pose_defaulted: bool,
    /// Per finger: its κ_o comes from the object's outline (`object_curvature` not given).
    curvature_from_shape: Vec<bool>,
    /// Per finger: its `[finger.place]`, if any.
    places: Vec<Option<FingerPlace>>,
    /// The grasp as the file gives it, before placing: the initial guesses of every
    /// placement (`None` when no finger is placed).
    template: Option<Box<Grasp>>,
    /// Per finger: the outputs of its placement (`None`: not placed, or not yet).
    records: Vec<Option<PlacementRecord>>,
    /// Per finger: `snap = true`.
    snaps: Vec<bool>,
    /// Per finger: what its last snap changed (`None`: not snapped, or not yet).
    snap_records: Vec<Option<SnapRecord>>,
    positions: HashMap<String, Position>,
    warnings: Vec<FileError>,
}

/// Reads a grasp file from text; `origin` names it in errors. A text longer than
/// [`MAX_FILE_BYTES`] is refused before it is parsed.
///
/// ```
/// let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml")).unwrap();
/// let file = graspstab_core::file::parse_str(&text, "yamada-example-1.toml").unwrap();
/// let f = file.grasp.fingers[0].contact.force;
/// assert!((f.x + 10.0).abs() < 1e-12 && (f.y - 2.45).abs() < 1e-12); // [-grip, m_o g / 2]
/// ```
pub fn parse_str(text: &str, origin: &str) -> Result<GraspFile, FileError> {
    let partial = parse_str_partial(text, origin)?;
    match partial.error {
        Some(e) => Err(e),
        None => Ok(partial.file),
    }
}

/// A grasp file read as far as it goes: what [`parse_str_partial`] returns.
#[derive(Clone, Debug, PartialEq)]
pub struct PartialFile {
    /// The file; its contact forces are the solved ones only when `forces_solved`.
    pub file: GraspFile,
    /// False when `forces.mode = "balance"` and the forces could not be solved (they
    /// are then zero).
    pub forces_solved: bool,
    /// Why [`parse_str`] would refuse the file after its keys were read: validating the
    /// grasp or solving its forces failed.
    pub error: Option<FileError>,
}

/// Reads a grasp file for a summary or a picture of what it describes even when its
/// grasp is invalid: every key is read and checked as by [`parse_str`] (an error there
/// is returned as such), but an error of validating the grasp or of solving its forces
/// comes back in [`PartialFile::error`] with the file as far as it was read.
///
/// ```
/// // Two frictionless contacts cannot carry the weight: the balance fails, the geometry
/// // is still there.
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/errors/infeasible-balance.toml");
/// let text = std::fs::read_to_string(path).unwrap();
/// let partial = graspstab_core::file::parse_str_partial(&text, "x.toml").unwrap();
/// assert!(!partial.forces_solved);
/// assert_eq!(partial.error.unwrap().key, "forces.mode");
/// assert_eq!(partial.file.grasp.fingers.len(), 2);
/// ```
pub fn parse_str_partial(text: &str, origin: &str) -> Result<PartialFile, FileError> {
    limits::check_text_size(text, origin)?;
    let parsed = parse::parse_document(text, origin)?;
    let count = parsed.grasp.fingers.len();
    let template = parsed.places.iter().any(Option::is_some).then(|| {
        // Only its guesses are used; κ_o of a placed finger (NaN until placed) is left
        // at 0 so that the file compares equal to itself.
        let mut template = Box::new(parsed.grasp.clone());
        for f in &mut template.fingers {
            if f.contact.object_curvature.is_nan() {
                f.contact.object_curvature = 0.0;
            }
        }
        template
    });
    let mut file = GraspFile {
        grasp: parsed.grasp,
        forces: parsed.forces,
        origin: origin.to_owned(),
        pose_defaulted: parsed.pose_defaulted,
        curvature_from_shape: parsed.curvature_from_shape,
        places: parsed.places,
        template,
        records: vec![None; count],
        snaps: parsed.snaps,
        snap_records: vec![None; count],
        positions: parsed.positions,
        warnings: parsed.warnings,
    };
    let mut forces_solved = !matches!(file.forces, ForcesMode::Balance { .. });
    let error = file.solve_and_validate(&mut forces_solved).err();
    Ok(PartialFile {
        file,
        forces_solved,
        error,
    })
}

/// Reads a grasp file from disk (the path names it in errors). At most
/// [`MAX_FILE_BYTES`] are read ([`read_file_capped`]): a larger file, or an endless one
/// such as `/dev/zero`, is an error.
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/three-finger-prismatic.toml");
/// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
/// assert_eq!(file.grasp.fingers.len(), 3);
/// ```
pub fn load(path: &Path) -> Result<GraspFile, FileError> {
    let text = read_file_capped(path)?;
    parse_str(&text, &path.display().to_string())
}

impl GraspFile {
    /// Maps an error about this grasp (from parsing, [`crate::analysis::analyse`] or
    /// [`crate::forces::balance`]) to the key it is about and that key's line in the file:
    /// finger errors go to `finger[k]` (or a key inside it), key errors to the key.
    ///
    /// ```
    /// use graspstab_core::GraspError;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let err = GraspError::SingularJacobian { finger: "finger-2".into(), rcond: 0.0 };
    /// let located = file.locate(&err);
    /// assert_eq!(located.key, "finger[2]");
    /// assert!(located.line.is_some());
    /// ```
    pub fn locate(&self, err: &GraspError) -> FileError {
        locate::locate_error(err, &self.grasp, &self.origin, &self.positions)
    }

    /// Analyses the grasp ([`crate::analysis::analyse`]) and locates any error of the
    /// analysis in the file (a singular finger, a joint count the analysis cannot take):
    /// what `graspstab eval` does.
    ///
    /// ```
    /// use graspstab_core::Options;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-2.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let a = file.analyse(&Options::default()).unwrap();
    /// assert!(a.stable()); // under the palm: a pendulum
    /// ```
    pub fn analyse(&self, options: &Options) -> Result<GraspAnalysis, FileError> {
        analyse(&self.grasp, options).map_err(|e| self.locate(&e))
    }

    /// What in the file was read but has no effect, each at its key and line: a joint
    /// `stiffness` that differs from the diagonal of the finger's full `stiffness` matrix
    /// (the matrix wins). About the text as read; [`GraspFile::set`] does not change them.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let text = std::fs::read_to_string(path).unwrap().replacen(
    ///     "base = { x = 0.025, y = 0.0 }",
    ///     "base = { x = 0.025, y = 0.0 }\nstiffness = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    ///     1,
    /// );
    /// let file = graspstab_core::file::parse_str(&text, "e1.toml").unwrap();
    /// let w = &file.warnings()[0];
    /// assert_eq!(w.key, "finger[1].joint[1].stiffness");
    /// assert!(w.reason.contains("ignored"));
    /// ```
    pub fn warnings(&self) -> &[FileError] {
        &self.warnings
    }

    /// The 1-based (line, column) where `key` (or its closest enclosing key) was written.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let (line, column) = file.position("finger[2].joint[1].position_deg").unwrap();
    /// let text = std::fs::read_to_string(path).unwrap();
    /// assert!(text.lines().nth(line - 1).unwrap()[column - 1..].starts_with("position_deg"));
    /// // A key that was not written (a default) has the position of its table:
    /// assert_eq!(file.position("finger[2].joint[1].missing"), file.position("finger[2].joint[1]"));
    /// ```
    pub fn position(&self, key: &str) -> Option<(usize, usize)> {
        locate::position_of(&self.positions, key)
    }

    /// Places the placed fingers (`[finger.place]`, from the file's guesses); with an
    /// object outline, takes κ_o from it where the file does not give it; validates
    /// the grasp (any joint count) and solves its forces in balance mode (`solved` is set
    /// once they are); with an outline, runs the geometry checks
    /// ([`crate::placement::geometry::check_geometry`]).
    fn solve_and_validate(&mut self, solved: &mut bool) -> Result<(), FileError> {
        self.place_fingers()?;
        self.snap_fingers()?;
        self.curvatures_from_shape().map_err(|e| self.locate(&e))?;
        validate(&self.grasp, None).map_err(|e| self.locate(&e))?;
        if let ForcesMode::Balance { grip } = self.forces {
            balance(&mut self.grasp, grip).map_err(|e| self.locate(&e))?;
            *solved = true;
            validate(&self.grasp, None).map_err(|e| self.locate(&e))?;
        }
        check_geometry(&self.grasp).map_err(|e| self.locate(&e))
    }

    /// κ_o of every finger that does not give `object_curvature` and is not placed (a
    /// placement sets it): the outline's curvature at its contact (which must touch the
    /// outline).
    fn curvatures_from_shape(&mut self) -> Result<(), GraspError> {
        let Some(shape) = &self.grasp.object.shape else {
            return Ok(());
        };
        let pose = self.grasp.object.pose;
        for ((finger, derived), place) in self
            .grasp
            .fingers
            .iter_mut()
            .zip(&self.curvature_from_shape)
            .zip(&self.places)
        {
            if *derived && place.is_none() {
                finger.contact.object_curvature = outline_contact(shape, &pose, finger)?.curvature;
            }
        }
        Ok(())
    }

    /// Snaps every finger with `snap = true` onto the object's outline
    /// ([`crate::placement::snap::snap_finger`]) from its current joint positions.
    fn snap_fingers(&mut self) -> Result<(), FileError> {
        let grasp = &mut self.grasp;
        let Some(shape) = &grasp.object.shape else {
            return Ok(());
        };
        let pose = grasp.object.pose;
        for (k, finger) in grasp.fingers.iter_mut().enumerate() {
            if !self.snaps.get(k).copied().unwrap_or(false) {
                continue;
            }
            match snap_finger(shape, &pose, finger) {
                Ok(record) => self.snap_records[k] = Some(record),
                Err(e) => {
                    return Err(locate::locate_error(
                        &e,
                        &self.grasp,
                        &self.origin,
                        &self.positions,
                    ));
                }
            }
        }
        Ok(())
    }

    /// Per finger, what `snap = true` changed: the joint positions' Δq and how far off the
    /// outline the given posture was (`None` for a finger without `snap`). After a
    /// [`GraspFile::set`], of the snap made then (from the posture before it).
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let placed = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let text = placed.to_explicit_toml().replace("\n[[finger]]", "\n[[finger]]\nsnap = true");
    /// let mut file = graspstab_core::file::parse_str(&text, "measured.toml").unwrap();
    /// // A joint angle typed to four decimals is snapped back onto the stadium.
    /// file.set("finger[1].joint[1].position", 0.7854).unwrap();
    /// let snap = file.snaps()[0].as_ref().unwrap();
    /// assert!(snap.distance > 1e-10 && snap.distance < 1e-5);
    /// assert!(snap.delta.iter().all(|d| d.abs() < 1e-4));
    /// ```
    pub fn snaps(&self) -> &[Option<SnapRecord>] {
        &self.snap_records
    }

    /// Whether finger `k` (0-based) has `snap = true`.
    pub(crate) fn is_snapped(&self, k: usize) -> bool {
        self.snaps.get(k).copied().unwrap_or(false)
    }

    /// Whether finger `k`'s (0-based) κ_o is taken from the object's outline.
    pub(crate) fn curvature_from_shape(&self, k: usize) -> bool {
        self.curvature_from_shape.get(k).copied().unwrap_or(false)
    }
}
