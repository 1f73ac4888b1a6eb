//! Grasp files of format 2 (spatial grasps, `format = 2`; docs/grasp-files.md, "Format 2"):
//! read into a [`SpatialGrasp`], checked key by key like format 1 (`file:line:column: key:
//! reason`, "did you mean"), written back ([`SpatialGraspFile::to_toml`]), and made from a
//! format 1 file by the planar embedding ([`SpatialGraspFile::from_planar`]).
//!
//! ```
//! use graspstab_core::file::spatial::parse_str;
//! let text = r#"
//! format = 2
//! gravity = [0.0, 0.0, 0.0]
//! [object]
//! mass = 0.0
//! [[finger]]
//! base = { xyz = [-0.03, 0.0, 0.0] }
//!   [[finger.joint]]
//!   type = "prismatic"
//!   axis = [1.0, 0.0, 0.0]
//!   position = 0.0
//!   stiffness = 100.0
//!   [finger.tip]
//!   radius = 0.01
//!   contact_direction = [1.0, 0.0, 0.0]
//!   [finger.contact]
//!   model = "sliding"
//!   force = [-1.0, 0.0, 0.0]
//!   object_curvature = 50.0
//!   [finger.contact.extra]
//! "#;
//! let err = parse_str(text, "pinch.toml").unwrap_err();
//! assert_eq!(err.key, "finger[1].contact.extra");
//! assert_eq!((err.line, err.column), (Some(20), Some(19))); // at the unknown key
//! ```
//!
//! Choices beyond the contract (listed in docs/grasp-files.md): `offset` of a tip takes
//! `xyz` only (a sphere's centre); a finger needs at least one joint; with
//! `forces.mode = "balance"` a `contact.force` is an error and so is `grip` with
//! `"explicit"`; a sliding contact's explicit force must be normal (f_y = f_z = 0).

mod checks;
mod write;

use std::collections::HashMap;
use std::path::Path;

pub use checks::{SurfaceContact, SURFACE_ANGLE_TOLERANCE, SURFACE_DISTANCE_TOLERANCE};

use super::error::Position;
use super::parse::spatial_read as read;
use super::{read_file_capped, FileError, ForcesMode, GraspFile};
use crate::error::GraspError;
use crate::spatial::embed::embed;
use crate::spatial::SpatialGrasp;

/// A unit vector (`axis`, `contact_direction`) or quaternion whose norm is off 1 by more
/// than this is an error.
pub const NORM_ERROR: f64 = 1e-3;
/// ... and by more than this a warning (it is normalised either way).
pub const NORM_WARNING: f64 = 1e-9;

/// A spatial grasp read from a format 2 grasp file, with how its forces are given, where
/// each key was and what the file check found.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialGraspFile {
    /// The grasp, with the contact forces solved in balance mode.
    pub grasp: SpatialGrasp,
    /// Explicit forces or balance with a grip.
    pub forces: ForcesMode,
    /// The file name used in errors.
    pub origin: String,
    /// True when the file gave no `object.pose` (the centroid of the contact points, axes
    /// of the base, was used).
    pub pose_defaulted: bool,
    /// True when the contact forces are the file's (explicit) or were solved (balance).
    pub solved: bool,
    /// Warnings at their keys (a unit vector or quaternion normalised from a norm off by
    /// more than [`NORM_WARNING`], a joint stiffness overridden by the full matrix).
    pub warnings: Vec<FileError>,
    /// Per finger: where it touches the object's solid (`None` without a shape).
    pub surface: Vec<Option<SurfaceContact>>,
    positions: HashMap<String, Position>,
}

/// The integer of the top-level `format` key of a grasp file's text (`None` when the text
/// is not TOML or has no integer `format`): which reader a file needs.
///
/// ```
/// assert_eq!(graspstab_core::file::spatial::format_of("format = 2\n"), Some(2));
/// assert_eq!(graspstab_core::file::spatial::format_of("not toml ["), None);
/// ```
pub fn format_of(text: &str) -> Option<i64> {
    read::format_of(text).map(|(n, _)| n)
}

/// The commands of `graspstab` that read format 2 files, as the "not yet" error names them.
pub const FORMAT_2_COMMANDS: &str = "`graspstab eval` and `graspstab check`";

/// The error of a reader or command of format 1 files only given a format 2 file: at the
/// `format` key of `text` (its line and column), naming `what` reads format 1 only (e.g.
/// ``"`graspstab place`"``) and what reads format 2 ([`FORMAT_2_COMMANDS`]).
///
/// ```
/// use graspstab_core::file::spatial::not_yet;
/// let e = not_yet("# a spatial grasp\nformat = 2\n", "pinch.toml", "`graspstab place`");
/// assert_eq!((e.key.as_str(), e.line, e.column), ("format", Some(2), Some(10)));
/// assert!(e.to_string().starts_with("pinch.toml:2:10: format: not yet for format 2: `graspstab place`"));
/// ```
pub fn not_yet(text: &str, origin: &str, what: &str) -> FileError {
    let pos = read::format_of(text).and_then(|(_, p)| p);
    FileError {
        file: origin.to_owned(),
        line: pos.map(|p| p.0),
        column: pos.map(|p| p.1),
        key: "format".into(),
        reason: not_yet_reason(what),
    }
}

/// The reason of [`not_yet`]: `what` reads format 1 (planar) files only.
pub(crate) fn not_yet_reason(what: &str) -> String {
    format!(
        "not yet for format 2: {what} reads format 1 (planar) grasp files, and this is a \
         format 2 (spatial) one; {FORMAT_2_COMMANDS} analyse it"
    )
}

/// Reads a format 2 grasp file from text; `origin` names it in errors. Balance-mode
/// forces are solved ([`crate::spatial::forces::balance`]), the contacts checked against
/// the object's shape, the curvatures checked.
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/spatial/sphere-pinch.toml");
/// let text = std::fs::read_to_string(path).unwrap();
/// let file = graspstab_core::file::spatial::parse_str(&text, "pinch.toml").unwrap();
/// assert_eq!(file.grasp.fingers.len(), 2);
/// assert!(file.solved && file.warnings.is_empty());
/// ```
pub fn parse_str(text: &str, origin: &str) -> Result<SpatialGraspFile, FileError> {
    super::limits::check_text_size(text, origin)?;
    let parsed = read::parse_document(text, origin)?;
    let mut file = SpatialGraspFile {
        surface: Vec::new(),
        grasp: parsed.grasp,
        forces: parsed.forces,
        origin: origin.to_owned(),
        pose_defaulted: parsed.pose_defaulted,
        solved: !matches!(parsed.forces, ForcesMode::Balance { .. }),
        warnings: parsed.warnings,
        positions: parsed.positions,
    };
    file.check()?;
    if let ForcesMode::Balance { grip } = file.forces {
        crate::spatial::forces::balance(&mut file.grasp, grip).map_err(|e| file.locate(&e))?;
        file.solved = true;
    }
    Ok(file)
}

/// Reads a format 2 grasp file from disk (the path names it in errors); at most
/// [`super::MAX_FILE_BYTES`] are read.
pub fn load(path: &Path) -> Result<SpatialGraspFile, FileError> {
    let text = read_file_capped(path)?;
    parse_str(&text, &path.display().to_string())
}

impl SpatialGraspFile {
    /// The format 2 file of a format 1 file by the planar embedding
    /// ([`crate::spatial::embed::embed`]; `kz` = the object's curvature across the plane,
    /// κ_o of each contact when `None`): same forces mode and grip; the 2-D shape is
    /// dropped (its fingers as placed), its size R kept as `length` when the file gives
    /// none, so that the scaled eigenvalues keep their L. What `graspstab embed` writes.
    ///
    /// ```
    /// use graspstab_core::file::{load, spatial::{parse_str, SpatialGraspFile}};
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let planar = load(std::path::Path::new(path)).unwrap();
    /// let spatial = SpatialGraspFile::from_planar(&planar, None).unwrap();
    /// let again = parse_str(&spatial.to_toml(), "e1-3d.toml").unwrap();
    /// let (f, g) = (planar.grasp.fingers[0].contact.force, again.grasp.fingers[0].contact.force);
    /// assert!((g.xy() - f).norm() < 1e-12 && g.z.abs() < 1e-12); // the same balance
    /// ```
    pub fn from_planar(file: &GraspFile, kz: Option<f64>) -> Result<SpatialGraspFile, FileError> {
        let mut grasp = embed(&file.grasp, kz).map_err(|e| file.locate(&e))?;
        if grasp.length.is_none() {
            grasp.length = file.grasp.object.shape.as_ref().map(|s| s.size());
        }
        Ok(SpatialGraspFile {
            surface: vec![None; grasp.fingers.len()],
            grasp,
            forces: file.forces,
            origin: file.origin.clone(),
            pose_defaulted: false,
            solved: true,
            warnings: Vec::new(),
            positions: HashMap::new(),
        })
    }

    /// The 1-based (line, column) where `key` (or its closest enclosing key) was written.
    pub fn position(&self, key: &str) -> Option<(usize, usize)> {
        super::locate::position_of(&self.positions, key)
    }

    /// Maps an error about this grasp (from [`crate::spatial::forces::balance`] or the
    /// analysis) to the key it is about and that key's line in the file.
    pub fn locate(&self, err: &GraspError) -> FileError {
        let finger = |name: &str| {
            self.grasp
                .fingers
                .iter()
                .position(|f| f.name == name)
                .map_or_else(|| "finger".to_owned(), |k| format!("finger[{}]", k + 1))
        };
        let (key, reason) = match err {
            GraspError::NonFinite { key, value } => (
                key.clone(),
                format!("the value is not a finite number ({value})"),
            ),
            GraspError::OutOfRange { key, reason } => (key.clone(), reason.clone()),
            GraspError::InfeasibleBalance { .. } => ("forces.mode".into(), err.to_string()),
            GraspError::Overflow { largest_key, .. } => (largest_key.clone(), err.to_string()),
            GraspError::SingularJacobian { finger: f, .. }
            | GraspError::DegenerateContact { finger: f, .. }
            | GraspError::TooFewJoints { finger: f, .. } => (finger(f), err.to_string()),
            GraspError::CurvatureSum { finger: f, .. } => (
                format!("{}.contact.object_curvature", finger(f)),
                err.to_string(),
            ),
            GraspError::StiffnessNotSpd { finger: f, .. }
            | GraspError::StiffnessShape { finger: f, .. } => {
                (format!("{}.stiffness", finger(f)), err.to_string())
            }
            _ => (String::new(), err.to_string()),
        };
        self.error_at(key, reason)
    }

    fn error_at(&self, key: String, reason: String) -> FileError {
        let pos = self.position(&key);
        FileError {
            file: self.origin.clone(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key,
            reason,
        }
    }

    /// The checks that need the whole grasp (contacts on the shape, curvatures).
    fn check(&mut self) -> Result<(), FileError> {
        let fail = |f: checks::Failed| self.error_at(f.key, f.reason);
        checks::curvatures(&self.grasp).map_err(fail)?;
        let surface = checks::surface_contacts(&self.grasp).map_err(fail)?;
        self.surface = surface;
        Ok(())
    }
}
