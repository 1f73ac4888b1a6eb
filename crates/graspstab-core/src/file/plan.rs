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

/// One range found in the text: its key (`finger[1].place.tip_angle_deg`, ...) and its
/// ends in the key's unit.
struct Found {
    key: String,
    lo: f64,
    hi: f64,
}

/// What a key of the search space sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    /// Finger k's outline position: a ray angle (`false`) or a perimeter fraction s.
    At(usize, bool),
    /// Finger k's tip angle θ_k.
    TipAngle(usize),
    /// The grip.
    Grip,
}

/// The keys a search space reads, for messages.
///
/// ```
/// assert!(graspstab_core::file::PLAN_KEYS.contains("finger[k].place.tip_angle_deg"));
/// ```
pub const PLAN_KEYS: &str = "finger[k].place.at.angle, finger[k].place.at.angle_deg, finger[k].place.at.s, finger[k].place.tip_angle, finger[k].place.tip_angle_deg or forces.grip";

/// The target of a key and the factor from its unit to the planner's (π/180 for `_deg`).
fn target_of(key: &str) -> Option<(Target, f64)> {
    let deg = std::f64::consts::PI / 180.0;
    if key == "forces.grip" {
        return Some((Target::Grip, 1.0));
    }
    let rest = key.strip_prefix("finger[")?;
    let (k, leaf) = rest.split_once("].place.")?;
    if k.is_empty() || !k.bytes().all(|b| b.is_ascii_digit()) || k.starts_with('0') {
        return None;
    }
    let k = k.parse::<usize>().ok()?.checked_sub(1)?;
    Some(match leaf {
        "at.angle" => (Target::At(k, false), 1.0),
        "at.angle_deg" => (Target::At(k, false), deg),
        "at.s" => (Target::At(k, true), 1.0),
        "tip_angle" => (Target::TipAngle(k), 1.0),
        "tip_angle_deg" => (Target::TipAngle(k), deg),
        _ => return None,
    })
}

/// Why `[lo, hi]` is not a range (`None`: it is one).
fn range_problem(lo: f64, hi: f64) -> Option<String> {
    if !(lo.is_finite() && hi.is_finite()) {
        Some(format!("the range [{lo}, {hi}] must be finite"))
    } else if hi < lo {
        Some(format!(
            "the range [{lo}, {hi}] is reversed: give [low, high]"
        ))
    } else {
        None
    }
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
    parse_plan_str_with(text, origin, &[])
}

/// [`parse_plan_str`] with `overrides`: ranges or values by key (as
/// [`PlanFile::from_file`] takes them) that replace or add to those of the file; an
/// override of a finger's position replaces the file's position, whichever key each
/// uses (`at.s` over `at.angle_deg`, say).
///
/// ```
/// use graspstab_core::plan::Span;
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/plan/yamada-example-1-plan.toml");
/// let text = std::fs::read_to_string(path).unwrap();
/// let overrides = [("forces.grip".to_owned(), Span::Range { lo: 5.0, hi: 15.0 })];
/// let plan = graspstab_core::file::parse_plan_str_with(&text, "plan.toml", &overrides).unwrap();
/// assert_eq!(plan.space.grip, Span::Range { lo: 5.0, hi: 15.0 });
/// assert!(plan.space.fingers[0].unwrap().tip_angle.unwrap().is_searched()); // the file's range
/// ```
///
/// # Errors
/// Those of [`parse_plan_str`] and of [`PlanFile::from_file`] for the overrides.
pub fn parse_plan_str_with(
    text: &str,
    origin: &str,
    overrides: &[(String, Span)],
) -> Result<PlanFile, FileError> {
    let (flat, found) = match toml::from_str::<Node>(text) {
        Ok(root) => flatten_ranges(text, &root, origin)?,
        // Not TOML: the file reader says where.
        Err(_) => (text.to_owned(), Vec::new()),
    };
    let file = parse_str_partial(&flat, origin)?.file;
    if !matches!(file.forces, ForcesMode::Balance { .. }) {
        return Err(not_balance(&file));
    }
    let found: Vec<(String, Span)> = found
        .into_iter()
        .map(|f| (f.key, Span::Range { lo: f.lo, hi: f.hi }))
        .collect();
    PlanFile::build(file, &found, overrides)
}

fn not_balance(file: &GraspFile) -> FileError {
    let pos = file.position("forces.mode");
    FileError {
        file: file.origin.clone(),
        line: pos.map(|p| p.0),
        column: pos.map(|p| p.1),
        key: "forces.mode".into(),
        reason: "`graspstab plan` solves the balancing forces of every candidate: set forces.mode = \"balance\" and a grip (or a grip range)".into(),
    }
}

impl PlanFile {
    /// The plan of a grasp file read already (its placed fingers at fixed positions and
    /// tip angles, its grip fixed), with `ranges` by key: `finger[k].place.at.angle`,
    /// `at.angle_deg` or `at.s`, `finger[k].place.tip_angle` or `tip_angle_deg` (fingers
    /// counted from 1; `_deg` keys in degrees), `forces.grip` (N). A [`Span::Range`]
    /// searches the key, a [`Span::Fixed`] sets it; a position key replaces the finger's
    /// position, whichever of `angle` and `s` the file used. A grasp with explicit
    /// forces needs a `forces.grip` here.
    ///
    /// ```
    /// use graspstab_core::plan::{PositionSpan, Span};
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let ranges = [
    ///     ("finger[1].place.tip_angle_deg".to_owned(), Span::Range { lo: 20.0, hi: 70.0 }),
    ///     ("finger[2].place.at.s".to_owned(), Span::Fixed(0.5)),
    /// ];
    /// let plan = graspstab_core::file::PlanFile::from_file(file.clone(), &ranges).unwrap();
    /// let (lo, _) = plan.space.fingers[0].unwrap().tip_angle.unwrap().bounds();
    /// assert!((lo - 20f64.to_radians()).abs() < 1e-15);
    /// assert_eq!(plan.space.fingers[1].unwrap().at, PositionSpan::S(Span::Fixed(0.5)));
    /// let bad = [("finger[3].place.at.s".to_owned(), Span::Fixed(0.5))];
    /// let e = graspstab_core::file::PlanFile::from_file(file, &bad).unwrap_err();
    /// assert_eq!(e.key, "finger[3].place.at.s");
    /// ```
    ///
    /// # Errors
    /// Naming the key: a key that is not one of those above, a finger the grasp does not
    /// have or that is not placed (`[finger.place]`), two keys for one value (`at.angle`
    /// and `at.s`), a range that is not finite or reversed, a value that is not finite;
    /// `forces.mode` without a grip; the template's validation
    /// ([`crate::analysis::validate`]).
    pub fn from_file(file: GraspFile, ranges: &[(String, Span)]) -> Result<PlanFile, FileError> {
        Self::build(file, &[], ranges)
    }

    /// The plan of `file` with the ranges of its text (`found`), then `overrides`.
    fn build(
        file: GraspFile,
        found: &[(String, Span)],
        overrides: &[(String, Span)],
    ) -> Result<PlanFile, FileError> {
        let error = |key: &str, reason: String| {
            let pos = file.position(key);
            FileError {
                file: file.origin.clone(),
                line: pos.map(|p| p.0),
                column: pos.map(|p| p.1),
                key: key.to_owned(),
                reason,
            }
        };
        let n = file.grasp.fingers.len();
        // Each target's span (in the planner's units) and the key that gave it.
        let mut chosen: Vec<(Target, Span, &str)> = Vec::new();
        for (list, replaces) in [(found, false), (overrides, true)] {
            let mut seen: Vec<(Target, &str)> = Vec::new();
            for (key, span) in list {
                let Some((target, factor)) = target_of(key) else {
                    return Err(error(
                        key,
                        format!("not a key of the search space: give {PLAN_KEYS}"),
                    ));
                };
                if let Target::At(k, _) | Target::TipAngle(k) = target {
                    if k >= n {
                        return Err(error(key, format!("the grasp has {n} fingers")));
                    }
                    if !file.is_placed(k) {
                        return Err(error(
                            key,
                            format!(
                                "finger {} is not placed on the outline: ranges apply to placed fingers ([finger.place], Grasp.place)",
                                k + 1
                            ),
                        ));
                    }
                }
                let same = |t: Target| match (t, target) {
                    (Target::At(a, _), Target::At(b, _)) => a == b,
                    (a, b) => a == b,
                };
                if let Some((_, other)) = seen.iter().find(|(t, _)| same(*t)) {
                    return Err(error(
                        key,
                        format!("sets the same value as `{other}`: give one of them"),
                    ));
                }
                seen.push((target, key));
                let span = match *span {
                    Span::Fixed(v) if !v.is_finite() => {
                        return Err(error(key, format!("must be a finite number, not {v}")))
                    }
                    Span::Fixed(v) => Span::Fixed(v * factor),
                    Span::Range { lo, hi } => {
                        if let Some(reason) = range_problem(lo, hi) {
                            return Err(error(key, reason));
                        }
                        Span::Range {
                            lo: lo * factor,
                            hi: hi * factor,
                        }
                    }
                };
                if replaces {
                    chosen.retain(|(t, _, _)| !same(*t));
                }
                chosen.push((target, span, key));
            }
        }
        let grip = match (file.forces, chosen.iter().find(|c| c.0 == Target::Grip)) {
            (_, Some(&(_, span, _))) => span,
            (ForcesMode::Balance { grip }, None) => Span::Fixed(grip),
            (ForcesMode::Explicit, None) => return Err(not_balance(&file)),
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
        let fingers = file
            .places()
            .iter()
            .enumerate()
            .map(|(k, place)| {
                place.map(|p| {
                    let at = chosen.iter().find_map(|&(t, span, _)| match t {
                        Target::At(j, true) if j == k => Some(PositionSpan::S(span)),
                        Target::At(j, false) if j == k => Some(PositionSpan::Angle(span)),
                        _ => None,
                    });
                    let at = at.unwrap_or(match p.at {
                        OutlineAt::S(s) => PositionSpan::S(Span::Fixed(s)),
                        OutlineAt::Angle(a) => PositionSpan::Angle(Span::Fixed(a)),
                    });
                    let tip_angle = chosen
                        .iter()
                        .find(|c| c.0 == Target::TipAngle(k))
                        .map(|c| c.1)
                        .or(p.tip_angle.map(Span::Fixed));
                    FingerSearch { at, tip_angle }
                })
            })
            .collect();
        let space = SearchSpace { fingers, grip };
        Ok(PlanFile {
            file,
            template,
            space,
        })
    }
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
    let mut visit = |path: String, table: &Node, keys: &[&'static str]| -> Result<(), FileError> {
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
            if let Some(reason) = range_problem(lo, hi) {
                return Err(error(reason));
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
                key: format!("{path}.{key}"),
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
                        format!("{path}.at"),
                        at.get_ref(),
                        &["angle", "angle_deg", "s"],
                    )?;
                }
                visit(path, place.get_ref(), &["tip_angle", "tip_angle_deg"])?;
            }
        }
    }
    if let Some(forces) = entry(root, "forces") {
        visit("forces".into(), forces.get_ref(), &["grip"])?;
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
