//! From the span-keeping TOML tree to a [`Grasp`]: every key of format 1, checked one by
//! one, with the position of every key recorded for later error mapping.

use std::collections::HashMap;
use std::ops::Range;

use nalgebra::{DMatrix, Vector2};
use serde_spanned::Spanned;

use super::error::{unknown_key_reason, FileError, LineIndex, Position};
use super::node::{span_of, Node};
use super::ranges::{self, Ranged};
use super::{ForcesMode, MAX_FINGERS, MAX_JOINTS};

#[path = "shape.rs"]
pub(crate) mod shape;
#[path = "spatial/read.rs"]
pub(crate) mod spatial_read;
use crate::model::{Contact, ContactModel, Finger, Fingertip, Grasp, Joint, JointKind, Object};
use crate::placement::grasp::FingerPlace;
use crate::placement::outline::OutlineAt;
use crate::se2::Pose;

type Entries = [(Spanned<String>, Spanned<Node>)];
type Res<T> = Result<T, FileError>;
/// A string value and where it is in the file.
type StrAt<'n> = (&'n str, Option<Range<usize>>);

pub(crate) const TOP_KEYS: &[&str] = &[
    "format", "name", "gravity", "length", "object", "finger", "forces",
];
const OBJECT_KEYS: &[&str] = &["mass", "com", "pose", "inertia", "shape"];
const FORCES_KEYS: &[&str] = &["mode", "grip"];
const FINGER_KEYS: &[&str] = &[
    "name",
    "base",
    "stiffness",
    "joint",
    "tip",
    "place",
    "contact",
    "snap",
];
const PLACE_KEYS: &[&str] = &["at", "tip_angle", "tip_angle_deg"];
const AT_KEYS: &[&str] = &["angle", "angle_deg", "s"];
const JOINT_KEYS: &[&str] = &[
    "type",
    "offset",
    "position",
    "position_deg",
    "stiffness",
    "mass",
    "com",
    "inertia",
    "torque_limit",
    "limits",
    "limits_deg",
];
const TIP_KEYS: &[&str] = &[
    "offset",
    "contact_angle",
    "contact_angle_deg",
    "radius",
    "frame",
    "curvature",
];
const CONTACT_KEYS: &[&str] = &["model", "object_curvature", "force", "friction"];
const POSE_KEYS: &[&str] = &["x", "y", "angle", "angle_deg"];

/// What the parser produces besides the grasp.
pub(crate) struct Parsed {
    pub grasp: Grasp,
    pub forces: ForcesMode,
    pub pose_defaulted: bool,
    /// Per finger: its κ_o is to be taken from the object's outline (not given).
    pub curvature_from_shape: Vec<bool>,
    /// Per finger: its `[finger.place]`, if any.
    pub places: Vec<Option<FingerPlace>>,
    /// Per finger: `snap = true` (its posture is snapped onto the outline).
    pub snaps: Vec<bool>,
    pub positions: HashMap<String, Position>,
    pub warnings: Vec<FileError>,
}

/// A table of the document and its key path.
struct Table<'n> {
    path: String,
    span: Option<Range<usize>>,
    entries: &'n Entries,
}

impl<'n> Table<'n> {
    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn get(&self, key: &str) -> Option<&'n Spanned<Node>> {
        self.entries
            .iter()
            .find(|(k, _)| k.get_ref() == key)
            .map(|(_, v)| v)
    }

    fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }
}

struct Reader<'a> {
    origin: &'a str,
    lines: LineIndex<'a>,
    positions: HashMap<String, Position>,
    warnings: Vec<FileError>,
    /// The object has `[object.shape]`: `contact.object_curvature` is optional.
    has_shape: bool,
}

impl Reader<'_> {
    fn error(&self, key: &str, span: Option<Range<usize>>, reason: impl Into<String>) -> FileError {
        let pos = span.map(|s| self.lines.position(s.start));
        FileError {
            file: self.origin.to_owned(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key: key.to_owned(),
            reason: reason.into(),
        }
    }

    fn record(&mut self, key: String, span: Option<Range<usize>>) {
        if let Some(s) = span {
            let pos = self.lines.position(s.start);
            self.positions.entry(key).or_insert(pos);
        }
    }

    /// Records the position of every key and rejects unknown ones.
    fn check_keys(&mut self, t: &Table, known: &[&str]) -> Res<()> {
        for (k, _) in t.entries {
            let key = t.child(k.get_ref());
            if !known.contains(&k.get_ref().as_str()) {
                return Err(self.error(&key, span_of(k), unknown_key_reason(k.get_ref(), known)));
            }
            self.record(key, span_of(k));
        }
        Ok(())
    }

    /// A missing key, reported at the header of its table (line 1 for top-level keys).
    fn missing(&self, t: &Table, key: &str, why: &str) -> FileError {
        let span = t.span.clone().or(t.path.is_empty().then_some(0..0));
        self.error(&t.child(key), span, format!("missing key `{key}`{why}"))
    }

    fn wrong_type(&self, key: &str, v: &Spanned<Node>, expected: &str) -> FileError {
        self.error(
            key,
            span_of(v),
            format!("expected {expected}, found {}", v.get_ref().kind()),
        )
    }

    fn number_value(&self, key: &str, v: &Spanned<Node>) -> Res<f64> {
        let x = match v.get_ref() {
            Node::Float(x) => *x,
            Node::Int(i) => *i as f64,
            _ => return Err(self.wrong_type(key, v, "a number")),
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(
                key,
                span_of(v),
                format!("the value is not a finite number ({x})"),
            ))
        }
    }

    fn number(&mut self, t: &Table, key: &str) -> Res<Option<f64>> {
        let path = t.child(key);
        t.get(key).map(|v| self.number_value(&path, v)).transpose()
    }

    /// An optional moment of inertia (kg·m² about the centre of mass), > 0.
    fn inertia(&mut self, t: &Table, key: &str) -> Res<Option<f64>> {
        let value = self.number(t, key)?;
        if let Some(i) = value {
            self.in_range(t, key, Ranged::Inertia, i)?;
        }
        Ok(value)
    }

    /// An error at `key` of `t` unless `value` is in the range of `what`
    /// ([`ranges::check`], which [`super::GraspFile::set`] applies too).
    fn in_range(&self, t: &Table, key: &str, what: Ranged, value: f64) -> Res<()> {
        ranges::check(what, value)
            .map_err(|reason| self.error(&t.child(key), t.get(key).and_then(span_of), reason))
    }

    fn required_number(&mut self, t: &Table, key: &str, why: &str) -> Res<f64> {
        self.number(t, key)?
            .ok_or_else(|| self.missing(t, key, why))
    }

    fn string<'n>(&self, t: &Table<'n>, key: &str) -> Res<Option<StrAt<'n>>> {
        match t.get(key) {
            None => Ok(None),
            Some(v) => match v.get_ref() {
                Node::Str(s) => Ok(Some((s.as_str(), span_of(v)))),
                _ => Err(self.wrong_type(&t.child(key), v, "a string")),
            },
        }
    }

    fn numbers(&mut self, key: &str, v: &Spanned<Node>) -> Res<Vec<f64>> {
        let Node::Array(items) = v.get_ref() else {
            return Err(self.wrong_type(key, v, "an array of numbers"));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let k = format!("{key}[{i}]");
                self.record(k.clone(), span_of(item));
                self.number_value(&k, item)
            })
            .collect()
    }

    fn vector2(&mut self, t: &Table, key: &str) -> Res<Option<Vector2<f64>>> {
        let Some(v) = t.get(key) else {
            return Ok(None);
        };
        let path = t.child(key);
        let xs = self.numbers(&path, v)?;
        match xs.as_slice() {
            [a, b] => Ok(Some(Vector2::new(*a, *b))),
            _ => Err(self.error(
                &path,
                span_of(v),
                format!("expected 2 numbers [x, y], found {}", xs.len()),
            )),
        }
    }

    fn table<'n>(&self, t: &Table<'n>, key: &str) -> Res<Option<Table<'n>>> {
        match t.get(key) {
            None => Ok(None),
            Some(v) => match v.get_ref() {
                Node::Table(entries) => Ok(Some(Table {
                    path: t.child(key),
                    span: span_of(v),
                    entries,
                })),
                _ => Err(self.wrong_type(&t.child(key), v, "a table")),
            },
        }
    }

    /// An array of tables (`[[finger]]`), each with its 1-based key path; more than `max`
    /// tables (`limit` names the limit) is an error at the first one too many.
    fn tables<'n>(
        &mut self,
        t: &Table<'n>,
        key: &str,
        max: usize,
        limit: &str,
    ) -> Res<Vec<Table<'n>>> {
        let Some(v) = t.get(key) else {
            return Ok(Vec::new());
        };
        let path = t.child(key);
        let Node::Array(items) = v.get_ref() else {
            return Err(self.wrong_type(&path, v, &format!("an array of tables `[[{path}]]`")));
        };
        if items.len() > max {
            return Err(self.error(
                &format!("{path}[{}]", max + 1),
                span_of(&items[max]),
                format!(
                    "{} `[[{path}]]` tables; at most {max} are allowed ({limit})",
                    items.len()
                ),
            ));
        }
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let p = format!("{path}[{}]", i + 1);
            let Node::Table(entries) = item.get_ref() else {
                return Err(self.wrong_type(&p, item, "a table"));
            };
            self.record(p.clone(), span_of(item));
            out.push(Table {
                path: p,
                span: span_of(item),
                entries,
            });
        }
        Ok(out)
    }

    /// An angle given as `key` (rad) or `key_deg` (degrees), not both.
    fn angle(&mut self, t: &Table, key: &str) -> Res<Option<f64>> {
        let deg_key = format!("{key}_deg");
        let rad = self.number(t, key)?;
        let deg = self.number(t, &deg_key)?;
        match (rad, deg) {
            (Some(_), Some(_)) => Err(self.error(
                &t.child(&deg_key),
                t.get(&deg_key).and_then(span_of),
                format!("give either `{key}` (radians) or `{deg_key}` (degrees), not both"),
            )),
            (Some(r), None) => Ok(Some(r)),
            (None, Some(d)) => Ok(Some(d.to_radians())),
            (None, None) => Ok(None),
        }
    }

    /// A pose `{ x, y, angle }` = A_t([x, y]) · A_r(angle); missing keys are 0.
    fn pose(&mut self, t: &Table, key: &str) -> Res<Option<Pose>> {
        let Some(p) = self.table(t, key)? else {
            return Ok(None);
        };
        self.check_keys(&p, POSE_KEYS)?;
        let x = self.number(&p, "x")?.unwrap_or(0.0);
        let y = self.number(&p, "y")?.unwrap_or(0.0);
        let angle = self.angle(&p, "angle")?.unwrap_or(0.0);
        Ok(Some(Pose::new(x, y, angle)))
    }
}

/// Parses the document tree of a grasp file (format 1) into a grasp.
pub(crate) fn parse_document(text: &str, origin: &str) -> Res<Parsed> {
    let mut r = Reader {
        origin,
        lines: LineIndex::new(text),
        positions: HashMap::new(),
        warnings: Vec::new(),
        has_shape: false,
    };
    let root: Node = toml::from_str(text).map_err(|e| {
        let pos = e.span().map(|s| r.lines.position(s.start));
        FileError {
            file: origin.to_owned(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key: String::new(),
            reason: format!("invalid TOML: {}", e.message().trim_end()),
        }
    })?;
    let Node::Table(entries) = &root else {
        return Err(r.error("", None, "a grasp file is a TOML table"));
    };
    let top = Table {
        path: String::new(),
        span: None,
        entries,
    };
    r.check_keys(&top, TOP_KEYS).map_err(|mut e| {
        // An unknown top-level key that a constant-force file has: say which command
        // reads such files.
        if crate::constant_force::file::TOP_KEYS.contains(&e.key.as_str()) {
            e.reason += " (this looks like a constant-force file: use `graspstab forces`)";
        }
        e
    })?;
    check_format(&r, &top)?;
    let name = r.string(&top, "name")?.map(|(s, _)| s.to_owned());
    let gravity = r.vector2(&top, "gravity")?.ok_or_else(|| {
        r.missing(
            &top,
            "gravity",
            " (gravity acceleration [g_x, g_y] in m/s², e.g. [0.0, -9.8])",
        )
    })?;
    let length = r.number(&top, "length")?;
    let forces = read_forces(&mut r, &top)?;

    let object_table = r.table(&top, "object")?.ok_or_else(|| {
        r.missing(
            &top,
            "object",
            " (the `[object]` table with at least `mass`)",
        )
    })?;
    r.check_keys(&object_table, OBJECT_KEYS)?;
    let mass = r.required_number(&object_table, "mass", " (object mass m_o in kg)")?;
    let com = r
        .vector2(&object_table, "com")?
        .unwrap_or_else(Vector2::zeros);
    let pose = r.pose(&object_table, "pose")?;
    let object_inertia = r.inertia(&object_table, "inertia")?;
    let outline = shape::read_shape(&mut r, &object_table)?;
    if outline.is_some() && pose.is_none() {
        return Err(r.missing(
            &object_table,
            "pose",
            " (required when the object has a shape: the outline is given in the object frame, so the frame must be placed)",
        ));
    }
    r.has_shape = outline.is_some();

    let finger_tables = r.tables(&top, "finger", MAX_FINGERS, "MAX_FINGERS")?;
    if finger_tables.is_empty() {
        return Err(r.missing(&top, "finger", " (at least one `[[finger]]` table)"));
    }
    let mut fingers = Vec::with_capacity(finger_tables.len());
    let mut places = Vec::with_capacity(finger_tables.len());
    let mut snaps = Vec::with_capacity(finger_tables.len());
    for (k, ft) in finger_tables.iter().enumerate() {
        let (finger, place) = read_finger(&mut r, ft, k, &forces)?;
        snaps.push(read_snap(&r, ft, place.is_some())?);
        places.push(place);
        if let Some(other) = fingers.iter().position(|f: &Finger| f.name == finger.name) {
            return Err(r.error(
                &ft.child("name"),
                ft.get("name").and_then(span_of).or(ft.span.clone()),
                format!(
                    "finger name `{}` is already used by finger[{}]; names must be unique",
                    finger.name,
                    other + 1
                ),
            ));
        }
        fingers.push(finger);
    }

    let pose_defaulted = pose.is_none();
    let pose = pose.unwrap_or_else(|| default_object_pose(&fingers));
    let mut object = Object::new(mass, pose);
    object.inertia = object_inertia;
    object.com = com;
    object.shape = outline;
    // With a shape, a missing object_curvature was read as NaN: it comes from the outline.
    let curvature_from_shape = fingers
        .iter()
        .map(|f| f.contact.object_curvature.is_nan())
        .collect();
    let mut grasp = Grasp::new([gravity.x, gravity.y], object, fingers);
    grasp.name = name.unwrap_or_default();
    grasp.length = length;
    Ok(Parsed {
        grasp,
        forces,
        pose_defaulted,
        curvature_from_shape,
        places,
        snaps,
        positions: r.positions,
        warnings: r.warnings,
    })
}

/// The default object frame: at the centroid of the finger contact points, axes parallel
/// to the base frame.
pub(crate) fn default_object_pose(fingers: &[Finger]) -> Pose {
    let sum = fingers
        .iter()
        .map(|f| f.contact_frame().translation())
        .fold(Vector2::zeros(), |a, b| a + b);
    let c = sum / fingers.len().max(1) as f64;
    Pose::new(c.x, c.y, 0.0)
}

fn check_format(r: &Reader, top: &Table) -> Res<()> {
    let Some(v) = top.get("format") else {
        return Err(r.missing(
            top,
            "format",
            " (write `format = 1` at the top of the file)",
        ));
    };
    match v.get_ref() {
        Node::Int(1) => Ok(()),
        Node::Int(2) => Err(r.error(
            "format",
            span_of(v),
            crate::file::spatial::not_yet_reason("this reader"),
        )),
        Node::Int(n) => Err(r.error(
            "format",
            span_of(v),
            format!(
                "unsupported grasp file format {n}: this version of graspstab reads formats 1 (planar) and 2 (spatial)"
            ),
        )),
        other => Err(r.error(
            "format",
            span_of(v),
            format!("`format` must be the integer 1, found {}", other.kind()),
        )),
    }
}

fn read_forces(r: &mut Reader, top: &Table) -> Res<ForcesMode> {
    let Some(t) = r.table(top, "forces")? else {
        return Ok(ForcesMode::Explicit);
    };
    r.check_keys(&t, FORCES_KEYS)?;
    let mode = r.string(&t, "mode")?.map(|(s, span)| (s.to_owned(), span));
    refuse_range(r, &t, &["grip"])?;
    let grip = r.number(&t, "grip")?;
    match mode.as_ref().map(|(s, _)| s.as_str()) {
        None | Some("explicit") => match grip {
            Some(_) => Err(r.error(
                &t.child("grip"),
                t.get("grip").and_then(span_of),
                "`grip` is only used with forces.mode = \"balance\"; with \"explicit\" every finger gives contact.force",
            )),
            None => Ok(ForcesMode::Explicit),
        },
        Some("balance") => {
            let grip = grip.ok_or_else(|| {
                r.missing(&t, "grip", " (the squeezing force in N, required when forces.mode = \"balance\")")
            })?;
            r.in_range(&t, "grip", Ranged::Grip, grip)?;
            Ok(ForcesMode::Balance { grip })
        }
        Some(other) => Err(r.error(
            &t.child("mode"),
            mode.as_ref().and_then(|(_, s)| s.clone()),
            format!("unknown forces mode \"{other}\": expected \"explicit\" or \"balance\""),
        )),
    }
}

fn read_finger(
    r: &mut Reader,
    ft: &Table,
    k: usize,
    forces: &ForcesMode,
) -> Res<(Finger, Option<FingerPlace>)> {
    r.check_keys(ft, FINGER_KEYS)?;
    let place_table = r.table(ft, "place")?;
    let place = match &place_table {
        Some(pt) => Some(read_place(r, pt)?),
        None => None,
    };
    let name = r
        .string(ft, "name")?
        .map_or_else(|| format!("finger-{}", k + 1), |(s, _)| s.to_owned());
    let base = r.pose(ft, "base")?.ok_or_else(|| {
        r.missing(
            ft,
            "base",
            " (the finger base frame, e.g. base = { x = 0.025, y = 0.0 })",
        )
    })?;
    let full = match ft.get("stiffness") {
        None => None,
        Some(v) => Some(read_matrix(r, &ft.child("stiffness"), v)?),
    };
    let joint_tables = r.tables(ft, "joint", MAX_JOINTS, "MAX_JOINTS")?;
    let n = joint_tables.len();
    let mut joints = Vec::with_capacity(n);
    let mut diagonal = Vec::with_capacity(n);
    for jt in &joint_tables {
        let (joint, s) = read_joint(r, jt, full.is_some(), place.is_some())?;
        joints.push(joint);
        diagonal.push(s);
    }
    let stiffness = match full {
        Some(rows) => {
            let key = ft.child("stiffness");
            let span = ft.get("stiffness").and_then(span_of);
            if rows.len() != n || rows.iter().any(|row| row.len() != n) {
                let shape = rows
                    .iter()
                    .map(|row| row.len().to_string())
                    .collect::<Vec<_>>();
                return Err(r.error(
                    &key,
                    span,
                    format!(
                        "the stiffness matrix must be {n}×{n} (one row per joint of this finger), got {} row(s) of length [{}]",
                        rows.len(),
                        shape.join(", ")
                    ),
                ));
            }
            for (l, (jt, s)) in joint_tables.iter().zip(&diagonal).enumerate() {
                if let Some(s) = *s {
                    if s != rows[l][l] {
                        let warning = r.error(
                            &jt.child("stiffness"),
                            jt.get("stiffness").and_then(span_of),
                            format!(
                                "ignored: the finger's full `stiffness` matrix overrides it with S[{l}][{l}] = {}",
                                rows[l][l]
                            ),
                        );
                        r.warnings.push(warning);
                    }
                }
            }
            DMatrix::from_fn(n, n, |i, j| rows[i][j])
        }
        None => DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n,
            diagonal.iter().map(|s| s.unwrap_or(0.0)),
        )),
    };
    let tip_table = r
        .table(ft, "tip")?
        .ok_or_else(|| r.missing(ft, "tip", " (the `[finger.tip]` table)"))?;
    let tip = read_tip(r, &tip_table, place.as_ref())?;
    if let (Some(pt), Fingertip::Frame { .. }) = (&place_table, tip) {
        if let Some(key) = ["tip_angle", "tip_angle_deg"]
            .into_iter()
            .find(|k| pt.has(k))
        {
            return Err(r.error(
                &pt.child(key),
                pt.get(key).and_then(span_of),
                "only a round tip has a tip angle θ_k; a frame + curvature tip is placed with its `frame` as given (remove this key)",
            ));
        }
    }
    let contact_table = r
        .table(ft, "contact")?
        .ok_or_else(|| r.missing(ft, "contact", " (the `[finger.contact]` table)"))?;
    let contact = read_contact(r, &contact_table, forces, place.is_some())?;
    let finger = Finger {
        name,
        base,
        joints,
        stiffness,
        tip,
        contact,
    };
    Ok((finger, place))
}

/// `snap = true | false` (default false): snap the finger's posture onto the outline
/// ([`crate::placement::snap`]); needs the outline, and a finger that is not placed.
fn read_snap(r: &Reader, ft: &Table, placed: bool) -> Res<bool> {
    let Some(v) = ft.get("snap") else {
        return Ok(false);
    };
    let key = ft.child("snap");
    let Node::Bool(snap) = v.get_ref() else {
        return Err(r.wrong_type(&key, v, "a boolean (`snap = true`)"));
    };
    if *snap && !r.has_shape {
        return Err(r.error(
            &key,
            span_of(v),
            "`snap = true` moves the finger's contact onto the object's outline: add `[object.shape]` (and `object.pose`), or remove it",
        ));
    }
    if *snap && placed {
        return Err(r.error(
            &key,
            span_of(v),
            "this finger is placed (`[finger.place]`): its posture is solved on the outline already; remove `snap`",
        ));
    }
    Ok(*snap)
}

/// `[finger.place]`: where on the outline the finger touches, and θ_k if given. Needs the
/// object's outline.
fn read_place(r: &mut Reader, pt: &Table) -> Res<FingerPlace> {
    if !r.has_shape {
        return Err(r.error(
            &pt.path,
            pt.span.clone(),
            "a finger can only be placed on the object's outline: add `[object.shape]` (and `object.pose`), or give the joint positions and `contact.object_curvature` instead of `[finger.place]`",
        ));
    }
    r.check_keys(pt, PLACE_KEYS)?;
    let Some(at) = r.table(pt, "at")? else {
        return Err(r.missing(
            pt,
            "at",
            " (where on the outline the fingertip touches: `at = { angle_deg = φ }`, `{ angle = φ }` (rad) or `{ s = σ }`)",
        ));
    };
    r.check_keys(&at, AT_KEYS)?;
    refuse_range(r, &at, &["angle", "angle_deg", "s"])?;
    let angle = r.angle(&at, "angle")?;
    let s = r.number(&at, "s")?;
    let at = match (angle, s) {
        (Some(_), Some(_)) => {
            return Err(r.error(
                &at.child("s"),
                at.get("s").and_then(span_of),
                "give the position on the outline either as a ray angle (`angle` or `angle_deg`) or as `s`, not both",
            ))
        }
        (Some(phi), None) => OutlineAt::Angle(phi),
        (None, Some(s)) => {
            r.in_range(&at, "s", Ranged::PlaceS, s)?;
            OutlineAt::S(s)
        }
        (None, None) => {
            return Err(r.error(
                &at.path,
                at.span.clone(),
                "give the position on the outline: `angle` (rad), `angle_deg` or `s` (fraction of the perimeter, in [0, 1))",
            ))
        }
    };
    refuse_range(r, pt, &["tip_angle", "tip_angle_deg"])?;
    let tip_angle = r.angle(pt, "tip_angle")?;
    Ok(FingerPlace { at, tip_angle })
}

/// A range `[low, high]` where one number is expected: the search space of
/// `graspstab plan` (`file::plan`), which every other reader refuses with this error.
fn refuse_range(r: &Reader, t: &Table, keys: &[&str]) -> Res<()> {
    for key in keys {
        if let Some(v) = t.get(key) {
            if let Node::Array(_) = v.get_ref() {
                return Err(r.error(
                    &t.child(key),
                    span_of(v),
                    "a range [low, high] is a search space for `graspstab plan`; this command needs one value (run `graspstab plan FILE` to search the range)",
                ));
            }
        }
    }
    Ok(())
}

fn read_matrix(r: &mut Reader, key: &str, v: &Spanned<Node>) -> Res<Vec<Vec<f64>>> {
    let Node::Array(rows) = v.get_ref() else {
        return Err(r.wrong_type(key, v, "a matrix (an array of rows)"));
    };
    rows.iter()
        .enumerate()
        .map(|(i, row)| r.numbers(&format!("{key}[{i}]"), row))
        .collect()
}

/// A joint's `type`: "revolute" or "prismatic" (formats 1 and 2).
fn joint_kind(r: &Reader, jt: &Table) -> Res<JointKind> {
    match r.string(jt, "type")? {
        Some(("revolute", _)) => Ok(JointKind::Revolute),
        Some(("prismatic", _)) => Ok(JointKind::Prismatic),
        Some((other, span)) => Err(r.error(
            &jt.child("type"),
            span,
            format!("unknown joint type \"{other}\": expected \"revolute\" or \"prismatic\""),
        )),
        None => Err(r.missing(jt, "type", " (\"revolute\" or \"prismatic\")")),
    }
}

/// A contact's `model`: "rolling" or "sliding" (formats 1 and 2).
fn contact_model(r: &Reader, t: &Table) -> Res<ContactModel> {
    match r.string(t, "model")? {
        Some(("rolling", _)) => Ok(ContactModel::Rolling),
        Some(("sliding", _)) => Ok(ContactModel::Sliding),
        Some((other, span)) => Err(r.error(
            &t.child("model"),
            span,
            format!("unknown contact model \"{other}\": expected \"rolling\" or \"sliding\""),
        )),
        None => Err(r.missing(t, "model", " (\"rolling\" or \"sliding\")")),
    }
}

/// One joint, and its per-joint stiffness (required unless the finger has a full matrix).
/// A placed finger's positions are initial guesses, default 0.
fn read_joint(
    r: &mut Reader,
    jt: &Table,
    has_full: bool,
    placed: bool,
) -> Res<(Joint, Option<f64>)> {
    r.check_keys(jt, JOINT_KEYS)?;
    let kind = joint_kind(r, jt)?;
    let offset = r.pose(jt, "offset")?.unwrap_or_else(Pose::identity);
    let position = match kind {
        JointKind::Revolute => match r.angle(jt, "position")? {
            Some(q) => q,
            None if placed => 0.0,
            None => {
                return Err(r.missing(
                    jt,
                    "position",
                    " (joint angle q in rad, or `position_deg` in degrees)",
                ))
            }
        },
        JointKind::Prismatic => {
            if let Some(v) = jt.get("position_deg") {
                return Err(r.error(
                    &jt.child("position_deg"),
                    span_of(v),
                    "a prismatic joint's position is a length in m: give `position`, not `position_deg`",
                ));
            }
            match r.number(jt, "position")? {
                Some(q) => q,
                None if placed => 0.0,
                None => return Err(r.missing(jt, "position", " (joint displacement q in m)")),
            }
        }
    };
    let stiffness = r.number(jt, "stiffness")?;
    match stiffness {
        None if !has_full => {
            return Err(r.missing(
                jt,
                "stiffness",
                " (the joint's spring stiffness; needed because the finger gives no full `stiffness` matrix)",
            ))
        }
        Some(s) if !has_full => r.in_range(jt, "stiffness", Ranged::JointStiffness, s)?,
        _ => {}
    }
    let mass = r.number(jt, "mass")?.unwrap_or(0.0);
    let com = r.vector2(jt, "com")?.unwrap_or_else(Vector2::zeros);
    let torque_limit = r.number(jt, "torque_limit")?;
    if let Some(l) = torque_limit {
        r.in_range(jt, "torque_limit", Ranged::TorqueLimit, l)?;
    }
    let mut joint = Joint::new(kind, offset, position);
    joint.mass = mass;
    joint.com = com;
    joint.inertia = r.inertia(jt, "inertia")?;
    joint.torque_limit = torque_limit;
    joint.limits = read_limits(r, jt, kind)?;
    Ok((joint, stiffness))
}

/// `limits = [lower, upper]` (rad or m) or, for a revolute joint, `limits_deg`: finite,
/// lower < upper ([`ranges::check_limits`]).
fn read_limits(r: &mut Reader, jt: &Table, kind: JointKind) -> Res<Option<[f64; 2]>> {
    let (key, deg) = match (jt.has("limits"), jt.has("limits_deg")) {
        (true, true) => {
            return Err(r.error(
                &jt.child("limits_deg"),
                jt.get("limits_deg").and_then(span_of),
                "give either `limits` (rad or m) or `limits_deg` (degrees), not both",
            ))
        }
        (true, false) => ("limits", false),
        (false, true) => ("limits_deg", true),
        (false, false) => return Ok(None),
    };
    if deg && kind == JointKind::Prismatic {
        return Err(r.error(
            &jt.child(key),
            jt.get(key).and_then(span_of),
            "a prismatic joint's limits are lengths in m: give `limits`, not `limits_deg`",
        ));
    }
    let Some(v) = r.vector2(jt, key)? else {
        return Ok(None);
    };
    let (lower, upper) = if deg {
        (v.x.to_radians(), v.y.to_radians())
    } else {
        (v.x, v.y)
    };
    let unit = match (kind, deg) {
        (JointKind::Prismatic, _) => "m",
        (JointKind::Revolute, true) => "deg",
        (JointKind::Revolute, false) => "rad",
    };
    ranges::check_limits(v.x, v.y, unit)
        .map_err(|reason| r.error(&jt.child(key), jt.get(key).and_then(span_of), reason))?;
    Ok(Some([lower, upper]))
}

/// The tip; of a placed finger (`place`), a round tip's `contact_angle` is the initial
/// guess of θ_k (default 0), or θ_k is `place.tip_angle` (then `contact_angle` is an error).
fn read_tip(r: &mut Reader, t: &Table, place: Option<&FingerPlace>) -> Res<Fingertip> {
    r.check_keys(t, TIP_KEYS)?;
    let round_key = ["offset", "contact_angle", "contact_angle_deg", "radius"]
        .into_iter()
        .find(|k| t.has(k));
    let frame_key = ["frame", "curvature"].into_iter().find(|k| t.has(k));
    match (round_key, frame_key) {
        (Some(rk), Some(fk)) => Err(r.error(
            &t.child(fk),
            t.get(fk).and_then(span_of),
            format!(
                "a tip is either round (`offset`, `contact_angle`, `radius`) or explicit (`frame`, `curvature`); `{fk}` cannot be combined with `{rk}`"
            ),
        )),
        (None, Some(_)) => {
            let frame = r
                .pose(t, "frame")?
                .ok_or_else(|| r.missing(t, "frame", " (Σ_Lfk in the last link frame; x axis = outward normal)"))?;
            let curvature = r.required_number(t, "curvature", " (κ_f in 1/m: > 0 convex, 0 flat, < 0 concave)")?;
            Ok(Fingertip::Frame { frame, curvature })
        }
        (Some(_), None) => {
            let offset = r.pose(t, "offset")?.unwrap_or_else(Pose::identity);
            let given = r.angle(t, "contact_angle")?;
            let contact_angle = match (given, place) {
                (Some(_), Some(FingerPlace { tip_angle: Some(_), .. })) => {
                    let key = ["contact_angle", "contact_angle_deg"]
                        .into_iter()
                        .find(|k| t.has(k))
                        .unwrap_or("contact_angle");
                    return Err(r.error(
                        &t.child(key),
                        t.get(key).and_then(span_of),
                        "θ_k of this placed finger is given by `place.tip_angle`: remove the tip's contact angle (or `place.tip_angle` to have θ_k solved from it)",
                    ));
                }
                (Some(theta), _) => theta,
                (None, Some(p)) => p.tip_angle.unwrap_or(0.0),
                (None, None) => {
                    return Err(r.missing(
                        t,
                        "contact_angle",
                        " (θ_k, or `contact_angle_deg` in degrees)",
                    ))
                }
            };
            let radius = r.required_number(t, "radius", " (fingertip radius = 1/κ_f in m)")?;
            Ok(Fingertip::Round {
                offset,
                contact_angle,
                radius,
            })
        }
        (None, None) => Err(r.error(
            &t.path,
            t.span.clone(),
            "the tip needs `offset`, `contact_angle` and `radius` (round tip) or `frame` and `curvature` (explicit contact frame)",
        )),
    }
}

/// The contact; a placed finger's κ_o comes from the outline (giving it is an error).
fn read_contact(r: &mut Reader, t: &Table, forces: &ForcesMode, placed: bool) -> Res<Contact> {
    r.check_keys(t, CONTACT_KEYS)?;
    if placed && t.has("object_curvature") {
        return Err(r.error(
            &t.child("object_curvature"),
            t.get("object_curvature").and_then(span_of),
            "this finger is placed (`[finger.place]`): κ_o comes from the outline at its placement; remove `object_curvature`",
        ));
    }
    let model = contact_model(r, t)?;
    let object_curvature = match r.number(t, "object_curvature")? {
        Some(k) => k,
        // Taken from the outline after parsing (see parse_document).
        None if r.has_shape => f64::NAN,
        None => {
            return Err(r.missing(
                t,
                "object_curvature",
                " (κ_o of the object surface at the contact, 1/m)",
            ))
        }
    };
    let force = r.vector2(t, "force")?;
    let force = contact_force(r, t, forces, force, "[f_x, f_y]")?.unwrap_or_else(Vector2::zeros);
    let friction = r.number(t, "friction")?;
    Ok(Contact {
        model,
        object_curvature,
        force,
        friction,
    })
}

/// The contact force of `[finger.contact]` as the forces mode wants it (formats 1 and 2):
/// required with explicit forces, refused in balance mode (`None`: solved later). `form`
/// names the components in the message (`[f_x, f_y]` or `[f_x, f_y, f_z]`).
fn contact_force<V>(
    r: &Reader,
    t: &Table,
    forces: &ForcesMode,
    force: Option<V>,
    form: &str,
) -> Res<Option<V>> {
    match (forces, force) {
        (ForcesMode::Explicit, Some(f)) => Ok(Some(f)),
        (ForcesMode::Explicit, None) => Err(r.missing(
            t,
            "force",
            &format!(" (contact force {form} in Σ_Lfk; every finger needs one when forces.mode = \"explicit\", the default)"),
        )),
        (ForcesMode::Balance { .. }, Some(_)) => Err(r.error(
            &t.child("force"),
            t.get("force").and_then(span_of),
            "contact.force is not used with forces.mode = \"balance\" (the forces are solved); remove it or use mode = \"explicit\"",
        )),
        (ForcesMode::Balance { .. }, None) => Ok(None),
    }
}
