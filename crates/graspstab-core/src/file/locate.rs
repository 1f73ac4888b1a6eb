//! Mapping a model-level [`GraspError`] back to the key (and line) of the file it is about.

use std::collections::HashMap;

use super::error::{FileError, Position};
use crate::error::GraspError;
use crate::model::Grasp;

/// The key path a [`GraspError`] is about, and the reason to show next to it.
fn key_and_reason(err: &GraspError, grasp: &Grasp) -> (String, String) {
    let finger = |name: &str| {
        grasp
            .fingers
            .iter()
            .position(|f| f.name == name)
            .map_or_else(|| "finger".to_owned(), |k| format!("finger[{}]", k + 1))
    };
    match err {
        GraspError::NonFinite { key, value } => (
            key.clone(),
            format!("the value is not a finite number ({value})"),
        ),
        GraspError::OutOfRange { key, reason } => (key.clone(), reason.clone()),
        GraspError::NoFingers => ("finger".into(), err.to_string()),
        GraspError::UnsupportedJointCount { finger: f, .. }
        | GraspError::TooFewJoints { finger: f, .. } => {
            (format!("{}.joint", finger(f)), err.to_string())
        }
        GraspError::SingularJacobian { finger: f, .. }
        | GraspError::DegenerateContact { finger: f, .. }
        | GraspError::OffOutline { finger: f, .. }
        | GraspError::NormalsNotOpposed { finger: f, .. }
        | GraspError::ContactOnCorner { finger: f, .. }
        | GraspError::Penetration { finger: f, .. } => (finger(f), err.to_string()),
        GraspError::SnapTooFar { finger: f, .. } | GraspError::SnapFailed { finger: f, .. } => {
            (format!("{}.snap", finger(f)), err.to_string())
        }
        GraspError::CurvatureDiffers { finger: f, .. } => (
            format!("{}.contact.object_curvature", finger(f)),
            err.to_string(),
        ),
        GraspError::CurvatureSum { finger: f, .. } => (
            format!("{}.contact.object_curvature", finger(f)),
            err.to_string(),
        ),
        GraspError::StiffnessNotSpd { finger: f, .. }
        | GraspError::StiffnessShape { finger: f, .. } => {
            (format!("{}.stiffness", finger(f)), err.to_string())
        }
        GraspError::SlidingTangentialForce { finger: f, .. } => {
            (format!("{}.contact.force[1]", finger(f)), err.to_string())
        }
        GraspError::ContactOverflow {
            finger: f,
            object_curvature,
            finger_curvature,
        } => {
            // The larger curvature overflowed: blame the key that gave it.
            let key = match grasp.fingers.iter().find(|g| &g.name == f).map(|g| &g.tip) {
                _ if object_curvature.abs() >= finger_curvature.abs() => "contact.object_curvature",
                Some(crate::model::Fingertip::Round { .. }) => "tip.radius",
                _ => "tip.curvature",
            };
            (format!("{}.{key}", finger(f)), err.to_string())
        }
        GraspError::InfeasibleBalance { .. } => ("forces.mode".into(), err.to_string()),
        GraspError::Overflow { largest_key, .. } => (largest_key.clone(), err.to_string()),
        GraspError::NotExportable { what, .. } => {
            let named = grasp
                .fingers
                .iter()
                .find(|f| *what == format!("finger '{}'", f.name));
            let key = named.map_or_else(String::new, |f| finger(&f.name));
            (key, err.to_string())
        }
        _ => (String::new(), err.to_string()),
    }
}

/// The position of `key`, or of the closest enclosing key that has one
/// (`finger[2].joint[1].stiffness` → `finger[2].joint[1]` → `finger[2]`).
pub(crate) fn position_of(positions: &HashMap<String, Position>, key: &str) -> Option<Position> {
    let mut k = key;
    loop {
        if let Some(p) = positions.get(k) {
            return Some(*p);
        }
        let cut = k.rfind(['.', '['])?;
        k = &k[..cut];
    }
}

/// A [`FileError`] for a model-level error on a grasp read from `origin`.
pub(crate) fn locate_error(
    err: &GraspError,
    grasp: &Grasp,
    origin: &str,
    positions: &HashMap<String, Position>,
) -> FileError {
    let (key, reason) = key_and_reason(err, grasp);
    let pos = position_of(positions, &key);
    FileError {
        file: origin.to_owned(),
        line: pos.map(|p| p.0),
        column: pos.map(|p| p.1),
        key,
        reason,
    }
}
