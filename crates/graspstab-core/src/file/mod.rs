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
mod locate;
mod node;
mod params;
pub(crate) mod parse;
mod units;
mod write;

use std::collections::HashMap;
use std::path::Path;

pub use error::FileError;
use error::Position;
pub use units::{sweep_title, unit_of};
pub use write::grasp_to_toml;

use crate::analysis::{analyse, validate, GraspAnalysis, Options};
use crate::error::GraspError;
use crate::forces::balance;
use crate::model::Grasp;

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
    positions: HashMap<String, Position>,
    warnings: Vec<FileError>,
}

/// Reads a grasp file from text; `origin` names it in errors.
///
/// ```
/// let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml")).unwrap();
/// let file = graspstab_core::file::parse_str(&text, "yamada-example-1.toml").unwrap();
/// let f = file.grasp.fingers[0].contact.force;
/// assert!((f.x + 10.0).abs() < 1e-12 && (f.y - 2.45).abs() < 1e-12); // [-grip, m_o g / 2]
/// ```
pub fn parse_str(text: &str, origin: &str) -> Result<GraspFile, FileError> {
    let parsed = parse::parse_document(text, origin)?;
    let mut file = GraspFile {
        grasp: parsed.grasp,
        forces: parsed.forces,
        origin: origin.to_owned(),
        pose_defaulted: parsed.pose_defaulted,
        positions: parsed.positions,
        warnings: parsed.warnings,
    };
    file.solve_and_validate()?;
    Ok(file)
}

/// Reads a grasp file from disk (the path names it in errors).
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/three-finger-prismatic.toml");
/// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
/// assert_eq!(file.grasp.fingers.len(), 3);
/// ```
pub fn load(path: &Path) -> Result<GraspFile, FileError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| FileError {
        file: origin.clone(),
        line: None,
        column: None,
        key: String::new(),
        reason: format!("cannot read the file: {e}"),
    })?;
    parse_str(&text, &origin)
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

    /// Solves the forces in balance mode, then validates the grasp (any joint count).
    fn solve_and_validate(&mut self) -> Result<(), FileError> {
        validate(&self.grasp, None).map_err(|e| self.locate(&e))?;
        if let ForcesMode::Balance { grip } = self.forces {
            balance(&mut self.grasp, grip).map_err(|e| self.locate(&e))?;
            validate(&self.grasp, None).map_err(|e| self.locate(&e))?;
        }
        Ok(())
    }
}
