//! Grasp files as search spaces of the planner ([`crate::plan`]): a placed finger's
//! `place.at.angle`, `angle_deg` or `s`, its `place.tip_angle` or `tip_angle_deg`, and
//! `forces.grip` may be ranges `[low, high]` instead of numbers. These keys are read here
//! only; every other reader refuses a range with an error that says to run
//! `graspstab plan`.
//!
//! The file is read with each range replaced by its low end (written over the range in
//! the text, so that every line and column of an error stays where it is in the file):
//! every key is checked as usual. The placement of that one point, its balance and its
//! geometry checks may fail without making the file invalid (the planner rejects such
//! candidates); the fingers that are not placed must touch the outline and the grasp
//! must pass the usual validation, and `forces.mode` must be `"balance"`.

use std::path::Path;

use serde_spanned::Spanned;

use super::error::{FileError, LineIndex};
use super::node::{span_of, Node};
use super::{parse_str_partial, read_file_capped, ForcesMode, GraspFile};
use crate::analysis::validate;
use crate::model::Grasp;
use crate::placement::geometry::outline_contact;
use crate::placement::outline::OutlineAt;
use crate::plan::{FingerSearch, PositionSpan, SearchSpace, Span};

/// A grasp file read as a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanFile {
    /// The file with every range at its low end (its placements and forces may have
    /// failed there: the low ends need not make a valid grasp; the planner rejects such
    /// candidates).
    pub file: GraspFile,
    /// The template of the planner: the file's grasp with the placed fingers' initial
    /// guesses (and κ_o of the others from the outline where the file does not give it).
    pub template: Grasp,
    /// What the plan searches.
    pub space: SearchSpace,
}

/// One range found in the text.
struct Found {
    finger: Option<usize>,
    key: &'static str,
    lo: f64,
    hi: f64,
}

/// Reads a grasp file whose placed fingers and grip may give ranges.
///
/// ```
/// let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml"))
///     .unwrap()
///     .replace("tip_angle_deg = 45.0", "tip_angle_deg = [20.0, 70.0]");
/// let plan = graspstab_core::file::parse_plan_str(&text, "plan.toml").unwrap();
/// let tip = plan.space.fingers[0].unwrap().tip_angle.unwrap();
/// let (lo, hi) = tip.bounds();
/// assert!((lo - 20f64.to_radians()).abs() < 1e-15 && (hi - 70f64.to_radians()).abs() < 1e-15);
/// // Every other command refuses the range.
/// let e = graspstab_core::file::parse_str(&text, "plan.toml").unwrap_err();
/// assert_eq!(e.key, "finger[1].place.tip_angle_deg");
/// assert!(e.reason.contains("graspstab plan"), "{}", e.reason);
/// ```
///
/// # Errors
/// A range that is not two finite numbers `[low, high]` with low ≤ high; any error of
/// [`super::parse_str`] other than those of placing, balancing and checking the
/// geometry at the low ends; `forces.mode` other than `"balance"`.
pub fn parse_plan_str(text: &str, origin: &str) -> Result<PlanFile, FileError> {
    let (flat, found) = match toml::from_str::<Node>(text) {
        Ok(root) => flatten_ranges(text, &root, origin)?,
        // Not TOML: the file reader says where.
        Err(_) => (text.to_owned(), Vec::new()),
    };
    let file = parse_str_partial(&flat, origin)?.file;
    let ForcesMode::Balance { grip } = file.forces else {
        let pos = file.position("forces.mode");
        return Err(FileError {
            file: origin.to_owned(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key: "forces.mode".into(),
            reason: "`graspstab plan` solves the balancing forces of every candidate: set forces.mode = \"balance\" and a grip (or a grip range)".into(),
        });
    };
    let mut template = match file.template.as_deref() {
        Some(t) => t.clone(),
        None => file.grasp.clone(),
    };
    // κ_o of the fingers that are not placed, from the outline where the file leaves it.
    if let Some(shape) = &template.object.shape {
        let pose = template.object.pose;
        for (k, finger) in template.fingers.iter_mut().enumerate() {
            if file.curvature_from_shape(k) && !file.is_placed(k) {
                let q = outline_contact(shape, &pose, finger).map_err(|e| file.locate(&e))?;
                finger.contact.object_curvature = q.curvature;
            }
        }
    }
    validate(&template, None).map_err(|e| file.locate(&e))?;
    let range = |finger: Option<usize>, keys: &[&str]| {
        found
            .iter()
            .find(|f| f.finger == finger && keys.contains(&f.key))
            .map(|f| {
                let to_rad = if f.key.ends_with("_deg") {
                    std::f64::consts::PI / 180.0
                } else {
                    1.0
                };
                Span::Range {
                    lo: f.lo * to_rad,
                    hi: f.hi * to_rad,
                }
            })
    };
    let fingers = file
        .places()
        .iter()
        .enumerate()
        .map(|(k, place)| {
            place.map(|p| {
                let at = match p.at {
                    OutlineAt::S(s) => {
                        PositionSpan::S(range(Some(k), &["s"]).unwrap_or(Span::Fixed(s)))
                    }
                    OutlineAt::Angle(a) => PositionSpan::Angle(
                        range(Some(k), &["angle", "angle_deg"]).unwrap_or(Span::Fixed(a)),
                    ),
                };
                let tip_angle = range(Some(k), &["tip_angle", "tip_angle_deg"])
                    .or(p.tip_angle.map(Span::Fixed));
                FingerSearch { at, tip_angle }
            })
        })
        .collect();
    let space = SearchSpace {
        fingers,
        grip: range(None, &["grip"]).unwrap_or(Span::Fixed(grip)),
    };
    Ok(PlanFile {
        file,
        template,
        space,
    })
}

/// [`parse_plan_str`] of a file on disk (at most [`super::MAX_FILE_BYTES`]).
///
/// # Errors
/// The file cannot be read, or those of [`parse_plan_str`].
pub fn load_plan(path: &Path) -> Result<PlanFile, FileError> {
    let text = read_file_capped(path)?;
    parse_plan_str(&text, &path.display().to_string())
}

fn entry<'n>(table: &'n Node, key: &str) -> Option<&'n Spanned<Node>> {
    match table {
        Node::Table(entries) => entries
            .iter()
            .find(|(k, _)| k.get_ref() == key)
            .map(|(_, v)| v),
        _ => None,
    }
}

/// The text with every plan range written over by its low end, and the ranges.
fn flatten_ranges(
    text: &str,
    root: &Node,
    origin: &str,
) -> Result<(String, Vec<Found>), FileError> {
    let mut bytes = text.as_bytes().to_vec();
    let mut found = Vec::new();
    let lines = LineIndex::new(text);
    let mut visit = |finger: Option<usize>,
                     path: String,
                     table: &Node,
                     keys: &[&'static str]|
     -> Result<(), FileError> {
        for &key in keys {
            let Some(value) = entry(table, key) else {
                continue;
            };
            let Node::Array(items) = value.get_ref() else {
                continue;
            };
            let span = span_of(value);
            let error = |reason: String| {
                let pos = span.as_ref().map(|s| lines.position(s.start));
                FileError {
                    file: origin.to_owned(),
                    line: pos.map(|p| p.0),
                    column: pos.map(|p| p.1),
                    key: format!("{path}.{key}"),
                    reason,
                }
            };
            let number = |n: &Spanned<Node>| match n.get_ref() {
                Node::Float(x) => Some(*x),
                Node::Int(i) => Some(*i as f64),
                _ => None,
            };
            let (lo, hi) = match items.as_slice() {
                [a, b] => match (number(a), number(b)) {
                    (Some(lo), Some(hi)) => (lo, hi),
                    _ => return Err(error("a range is two numbers [low, high]".into())),
                },
                _ => {
                    return Err(error(format!(
                        "a range is two numbers [low, high], not {} values",
                        items.len()
                    )))
                }
            };
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(error(format!("the range [{lo}, {hi}] must be finite")));
            }
            if hi < lo {
                return Err(error(format!(
                    "the range [{lo}, {hi}] is reversed: give [low, high]"
                )));
            }
            // Write the low end's own text over the range, blanks after it (line breaks
            // kept), so that the rest of the file keeps its lines and columns.
            let (Some(whole), Some(low)) = (span.clone(), span_of(&items[0])) else {
                return Err(error("a range needs its position in the file".into()));
            };
            let low_text = text.as_bytes()[low].to_vec();
            for (i, b) in bytes[whole.clone()].iter_mut().enumerate() {
                *b = match low_text.get(i) {
                    Some(&c) => c,
                    None if *b == b'\n' || *b == b'\r' => *b,
                    None => b' ',
                };
            }
            found.push(Found {
                finger,
                key,
                lo,
                hi,
            });
        }
        Ok(())
    };
    if let Some(fingers) = entry(root, "finger") {
        if let Node::Array(fingers) = fingers.get_ref() {
            for (k, finger) in fingers.iter().enumerate() {
                let Some(place) = entry(finger.get_ref(), "place") else {
                    continue;
                };
                let path = format!("finger[{}].place", k + 1);
                if let Some(at) = entry(place.get_ref(), "at") {
                    visit(
                        Some(k),
                        format!("{path}.at"),
                        at.get_ref(),
                        &["angle", "angle_deg", "s"],
                    )?;
                }
                visit(
                    Some(k),
                    path,
                    place.get_ref(),
                    &["tip_angle", "tip_angle_deg"],
                )?;
            }
        }
    }
    if let Some(forces) = entry(root, "forces") {
        visit(None, "forces".into(), forces.get_ref(), &["grip"])?;
    }
    // Only ASCII was written, over whole characters: still UTF-8.
    let text = String::from_utf8(bytes).map_err(|e| FileError {
        file: origin.to_owned(),
        line: None,
        column: None,
        key: String::new(),
        reason: format!("internal: {e}"),
    })?;
    Ok((text, found))
}
