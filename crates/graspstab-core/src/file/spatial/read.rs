//! From the span-keeping TOML tree to a [`SpatialGrasp`]: every key of format 2
//! (docs/grasp-files.md, "Format 2"), checked one by one with the reader of format 1
//! (its positions, "did you mean", missing and wrong-type errors).
//!
//! A child of the format 1 reader (`file::parse`) so that it shares its [`Reader`]; the
//! checks that need the whole grasp (contacts on the shape, curvature directions, the
//! relative curvature) are in `file::spatial::checks`.

use nalgebra::{
    DMatrix, DVector, Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3,
};
use serde_spanned::Spanned;

use super::{
    contact_force, contact_model, joint_kind, read_forces, read_matrix, Node, Reader, Res, Table,
};
use crate::error::Shown;
use crate::file::error::LineIndex;
use crate::file::node::span_of;
use crate::file::spatial::{NORM_ERROR, NORM_WARNING};
use crate::file::{FileError, ForcesMode, MAX_FINGERS, MAX_JOINTS};
use crate::model::{ContactModel, JointKind};
use crate::spatial::model::{
    ObjectCurvature, SolidShape, SpatialContact, SpatialFinger, SpatialGrasp, SpatialJoint,
    SpatialObject, SphereTip,
};

/// The top-level keys of format 2.
pub(crate) const TOP_KEYS: &[&str] = &[
    "format", "name", "gravity", "length", "object", "finger", "forces",
];
const OBJECT_KEYS: &[&str] = &["mass", "com", "pose", "shape"];
const SHAPE_KEYS: &[(&str, &[&str])] = &[
    ("sphere", &["radius"]),
    ("ellipsoid", &["semi_axes"]),
    ("cylinder", &["radius", "length"]),
];
const FINGER_KEYS: &[&str] = &["name", "base", "stiffness", "joint", "tip", "contact"];
const JOINT_KEYS: &[&str] = &[
    "type",
    "offset",
    "axis",
    "position",
    "position_deg",
    "stiffness",
    "mass",
    "com",
    "torque_limit",
];
const TIP_KEYS: &[&str] = &["offset", "radius", "contact_direction"];
const CONTACT_KEYS: &[&str] = &[
    "model",
    "force",
    "friction",
    "object_curvature",
    "object_curvature_direction",
];
const POSE_KEYS: &[&str] = &["xyz", "rpy", "rpy_deg", "quat"];

/// What the format 2 reader produces besides the grasp.
pub(crate) struct Parsed {
    pub grasp: SpatialGrasp,
    pub forces: ForcesMode,
    pub pose_defaulted: bool,
    pub positions: std::collections::HashMap<String, crate::file::error::Position>,
    pub warnings: Vec<FileError>,
}

/// The TOML tree of `text`, or the TOML syntax error at its position.
fn parse_toml(text: &str, origin: &str, lines: &LineIndex) -> Res<Node> {
    toml::from_str(text).map_err(|e| {
        let pos = e.span().map(|s| lines.position(s.start));
        FileError {
            file: origin.to_owned(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key: String::new(),
            reason: format!("invalid TOML: {}", e.message().trim_end()),
        }
    })
}

/// The integer value of the top-level `format` key of a grasp file's text, when the text
/// is TOML and has one, with the position (line, column) of that value.
pub(crate) fn format_of(text: &str) -> Option<(i64, Option<crate::file::error::Position>)> {
    let root: Node = toml::from_str(text).ok()?;
    let Node::Table(entries) = &root else {
        return None;
    };
    let (_, v) = entries.iter().find(|(k, _)| k.get_ref() == "format")?;
    match v.get_ref() {
        Node::Int(n) => Some((
            *n,
            span_of(v).map(|s| LineIndex::new(text).position(s.start)),
        )),
        _ => None,
    }
}

impl Reader<'_> {
    /// `key` as a 3-vector `[x, y, z]`, if given.
    fn vector3(&mut self, t: &Table, key: &str) -> Res<Option<Vector3<f64>>> {
        let Some(v) = t.get(key) else {
            return Ok(None);
        };
        let path = t.child(key);
        let xs = self.numbers(&path, v)?;
        match xs.as_slice() {
            [a, b, c] => Ok(Some(Vector3::new(*a, *b, *c))),
            _ => Err(self.error(
                &path,
                span_of(v),
                format!("expected 3 numbers [x, y, z], found {}", xs.len()),
            )),
        }
    }

    /// The normalisation rule of unit vectors and quaternions: a norm outside
    /// 1 ± [`NORM_ERROR`] is an error, outside 1 ± [`NORM_WARNING`] a warning; the value
    /// is divided by its norm unless that is 1 to a few units of round-off (so that a
    /// value written from a unit vector reads back bit for bit).
    fn unit_norm(
        &mut self,
        key: &str,
        v: Option<&Spanned<Node>>,
        norm: f64,
        what: &str,
    ) -> Res<f64> {
        let span = v.and_then(span_of);
        if !((norm - 1.0).abs() <= NORM_ERROR) {
            return Err(self.error(
                key,
                span,
                format!(
                    "{what} must have norm 1 (within {NORM_ERROR:e}; it is normalised), got norm {}",
                    Shown(norm)
                ),
            ));
        }
        if (norm - 1.0).abs() > NORM_WARNING {
            let warning = self.error(
                key,
                span,
                format!(
                    "{what} has norm {} (not 1 within {NORM_WARNING:e}): normalised",
                    Shown(norm)
                ),
            );
            self.warnings.push(warning);
        }
        Ok(if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
            1.0
        } else {
            norm
        })
    }

    /// A unit 3-vector (`axis`, `contact_direction`), normalised by the rule of
    /// [`Reader::unit_norm`].
    fn unit_vector3(
        &mut self,
        t: &Table,
        key: &str,
        what: &str,
    ) -> Res<Option<Unit<Vector3<f64>>>> {
        let Some(v) = self.vector3(t, key)? else {
            return Ok(None);
        };
        let path = t.child(key);
        let norm = self.unit_norm(&path, t.get(key), v.norm(), what)?;
        Ok(Some(Unit::new_unchecked(v / norm)))
    }

    /// A 3-D pose `{ xyz, rpy | rpy_deg | quat }` = Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)
    /// (URDF), or with the quaternion `[w, x, y, z]` (MuJoCo order); missing parts are zero
    /// and the identity. With `translation_only`, a rotation is an error naming `why`.
    fn pose3(
        &mut self,
        t: &Table,
        key: &str,
        translation_only: Option<&str>,
    ) -> Res<Option<Isometry3<f64>>> {
        let Some(p) = self.table(t, key)? else {
            if let Some(v) = t.get(key) {
                return Err(self.wrong_type(
                    &t.child(key),
                    v,
                    "a pose table { xyz = [..], rpy = [..] }",
                ));
            }
            return Ok(None);
        };
        let known: &[&str] = if translation_only.is_some() {
            &["xyz"]
        } else {
            POSE_KEYS
        };
        if let (Some(why), Some((k, _))) = (
            translation_only,
            p.entries
                .iter()
                .find(|(k, _)| POSE_KEYS[1..].contains(&k.get_ref().as_str())),
        ) {
            return Err(self.error(&p.child(k.get_ref()), span_of(k), why.to_owned()));
        }
        self.check_keys(&p, known)?;
        let xyz = self.vector3(&p, "xyz")?.unwrap_or_else(Vector3::zeros);
        let rpy = self.vector3(&p, "rpy")?;
        let rpy_deg = self.vector3(&p, "rpy_deg")?;
        let quat = match p.get("quat") {
            None => None,
            Some(v) => {
                let path = p.child("quat");
                let xs = self.numbers(&path, v)?;
                let [w, x, y, z] = xs.as_slice() else {
                    return Err(self.error(
                        &path,
                        span_of(v),
                        format!("expected 4 numbers [w, x, y, z], found {}", xs.len()),
                    ));
                };
                let q = Quaternion::new(*w, *x, *y, *z);
                let norm = self.unit_norm(&path, Some(v), q.norm(), "a rotation quaternion")?;
                Some(UnitQuaternion::new_unchecked(q / norm))
            }
        };
        let both = |a: &str, b: &str| {
            format!("give the rotation as one of `rpy` (rad), `rpy_deg` or `quat`: `{a}` and `{b}` together are an error")
        };
        let rotation = match (rpy, rpy_deg, quat) {
            (Some(_), Some(_), _) => {
                return Err(self.error(
                    &p.child("rpy_deg"),
                    p.get("rpy_deg").and_then(span_of),
                    both("rpy", "rpy_deg"),
                ))
            }
            (Some(_), _, Some(_)) => {
                return Err(self.error(
                    &p.child("quat"),
                    p.get("quat").and_then(span_of),
                    both("rpy", "quat"),
                ))
            }
            (_, Some(_), Some(_)) => {
                return Err(self.error(
                    &p.child("quat"),
                    p.get("quat").and_then(span_of),
                    both("rpy_deg", "quat"),
                ))
            }
            (Some(a), None, None) => UnitQuaternion::from_euler_angles(a.x, a.y, a.z),
            (None, Some(d), None) => UnitQuaternion::from_euler_angles(
                d.x.to_radians(),
                d.y.to_radians(),
                d.z.to_radians(),
            ),
            (None, None, Some(q)) => q,
            (None, None, None) => UnitQuaternion::identity(),
        };
        Ok(Some(Isometry3::from_parts(
            Translation3::from(xyz),
            rotation,
        )))
    }

    /// A number that must be > 0 (`strict`) or >= 0, with `what` in the error.
    fn positive(&mut self, t: &Table, key: &str, strict: bool, what: &str) -> Res<Option<f64>> {
        let value = self.number(t, key)?;
        if let Some(x) = value {
            if !(x > 0.0 || (!strict && x == 0.0)) {
                let bound = if strict { "> 0" } else { ">= 0" };
                return Err(self.error(
                    &t.child(key),
                    t.get(key).and_then(span_of),
                    format!("{what} must be {bound} (got {})", Shown(x)),
                ));
            }
        }
        Ok(value)
    }
}

/// Parses the document tree of a format 2 grasp file into a spatial grasp. The forces of
/// `forces.mode = "balance"` are left zero (solved by the caller).
pub(crate) fn parse_document(text: &str, origin: &str) -> Res<Parsed> {
    let mut r = Reader {
        origin,
        lines: LineIndex::new(text),
        positions: Default::default(),
        warnings: Vec::new(),
        has_shape: false,
    };
    let root = parse_toml(text, origin, &r.lines)?;
    let Node::Table(entries) = &root else {
        return Err(r.error("", None, "a grasp file is a TOML table"));
    };
    let top = Table {
        path: String::new(),
        span: None,
        entries,
    };
    r.check_keys(&top, TOP_KEYS)?;
    match top.get("format").map(|v| (v, v.get_ref())) {
        Some((_, Node::Int(2))) => {}
        Some((v, _)) => {
            return Err(r.error("format", span_of(v), "a format 2 file has `format = 2`"));
        }
        None => {
            return Err(r.missing(
                &top,
                "format",
                " (write `format = 2` at the top of the file)",
            ))
        }
    }
    let name = r.string(&top, "name")?.map(|(s, _)| s.to_owned());
    let gravity = r.vector3(&top, "gravity")?.ok_or_else(|| {
        r.missing(
            &top,
            "gravity",
            " (gravity acceleration [g_x, g_y, g_z] in m/s², e.g. [0.0, 0.0, -9.8])",
        )
    })?;
    let length = r.positive(
        &top,
        "length",
        true,
        "the length of the scaled eigenvalues (m)",
    )?;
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
    if mass < 0.0 {
        return Err(r.error(
            &object_table.child("mass"),
            object_table.get("mass").and_then(span_of),
            format!("the object mass must be >= 0 kg (got {})", Shown(mass)),
        ));
    }
    let com = r
        .vector3(&object_table, "com")?
        .unwrap_or_else(Vector3::zeros);
    let pose = r.pose3(&object_table, "pose", None)?;
    let shape = read_shape(&mut r, &object_table)?;
    if shape.is_some() && pose.is_none() {
        return Err(r.missing(
            &object_table,
            "pose",
            " (required when the object has a shape: the solid is given in the object frame, so the frame must be placed)",
        ));
    }
    r.has_shape = shape.is_some();

    let finger_tables = r.tables(&top, "finger", MAX_FINGERS, "MAX_FINGERS")?;
    if finger_tables.is_empty() {
        return Err(r.missing(&top, "finger", " (at least one `[[finger]]` table)"));
    }
    let mut fingers: Vec<SpatialFinger> = Vec::with_capacity(finger_tables.len());
    for (k, ft) in finger_tables.iter().enumerate() {
        let finger = read_finger(&mut r, ft, k, &forces)?;
        if let Some(other) = fingers.iter().position(|f| f.name == finger.name) {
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
    let pose = pose.unwrap_or_else(|| {
        let sum = fingers
            .iter()
            .map(|f| f.contact_frame().translation.vector)
            .fold(Vector3::zeros(), |a, b| a + b);
        Isometry3::from_parts(
            Translation3::from(sum / fingers.len() as f64),
            UnitQuaternion::identity(),
        )
    });
    let mut object = SpatialObject::new(mass, pose);
    object.com = com;
    object.shape = shape;
    let mut grasp = SpatialGrasp::new([gravity.x, gravity.y, gravity.z], object, fingers);
    grasp.name = name.unwrap_or_default();
    grasp.length = length;
    Ok(Parsed {
        grasp,
        forces,
        pose_defaulted,
        positions: r.positions,
        warnings: r.warnings,
    })
}

/// `[object.shape]`: a sphere, an ellipsoid or a cylinder (side only), if given.
fn read_shape(r: &mut Reader, object: &Table) -> Res<Option<SolidShape>> {
    let Some(t) = r.table(object, "shape")? else {
        return Ok(None);
    };
    let types: Vec<&str> = SHAPE_KEYS.iter().map(|(k, _)| *k).collect();
    let Some((kind, span)) = r.string(&t, "type")? else {
        return Err(r.missing(
            &t,
            "type",
            &format!(" (the solid's type: one of {})", types.join(", ")),
        ));
    };
    let Some((_, keys)) = SHAPE_KEYS.iter().find(|(k, _)| *k == kind) else {
        let hint = crate::file::error::plausible(kind, &types)
            .map_or_else(String::new, |k| format!("; did you mean \"{k}\"?"));
        return Err(r.error(
            &t.child("type"),
            span,
            format!(
                "unknown shape type \"{kind}\": expected one of {} in format 2 (the 2-D outlines of format 1 do not exist here){hint}",
                types.join(", ")
            ),
        ));
    };
    let mut known = vec!["type"];
    known.extend_from_slice(keys);
    r.check_keys(&t, &known)?;
    let need = |r: &mut Reader, key: &str, what: &str| -> Res<f64> {
        r.positive(&t, key, true, what)?
            .ok_or_else(|| r.missing(&t, key, &format!(" ({what}, m)")))
    };
    Ok(Some(match kind {
        "sphere" => SolidShape::Sphere {
            radius: need(r, "radius", "the sphere's radius")?,
        },
        "cylinder" => SolidShape::Cylinder {
            radius: need(r, "radius", "the cylinder's radius")?,
            length: r.positive(&t, "length", true, "the cylinder's length (m)")?,
        },
        _ => {
            let semi = r.vector3(&t, "semi_axes")?.ok_or_else(|| {
                r.missing(
                    &t,
                    "semi_axes",
                    " ([a, b, c] along the object's x, y, z, m)",
                )
            })?;
            if let Some(i) = (0..3).find(|&i| !(semi[i] > 0.0)) {
                return Err(r.error(
                    &format!("{}[{i}]", t.child("semi_axes")),
                    t.get("semi_axes").and_then(span_of),
                    format!("every semi-axis must be > 0 m (got {})", Shown(semi[i])),
                ));
            }
            SolidShape::Ellipsoid { semi_axes: semi }
        }
    }))
}

fn read_finger(r: &mut Reader, ft: &Table, k: usize, forces: &ForcesMode) -> Res<SpatialFinger> {
    r.check_keys(ft, FINGER_KEYS)?;
    let name = r
        .string(ft, "name")?
        .map_or_else(|| format!("finger-{}", k + 1), |(s, _)| s.to_owned());
    let base = r.pose3(ft, "base", None)?.ok_or_else(|| {
        r.missing(
            ft,
            "base",
            " (the finger base frame, e.g. base = { xyz = [0.025, 0.0, 0.0] })",
        )
    })?;
    let full = match ft.get("stiffness") {
        None => None,
        Some(v) => Some(read_matrix(r, &ft.child("stiffness"), v)?),
    };
    let joint_tables = r.tables(ft, "joint", MAX_JOINTS, "MAX_JOINTS")?;
    if joint_tables.is_empty() {
        return Err(r.missing(ft, "joint", " (at least one `[[finger.joint]]` table)"));
    }
    let n = joint_tables.len();
    let mut joints = Vec::with_capacity(n);
    let mut diagonal = Vec::with_capacity(n);
    for jt in &joint_tables {
        let (joint, s) = read_joint(r, jt, full.is_some())?;
        joints.push(joint);
        diagonal.push(s);
    }
    let stiffness = match full {
        Some(rows) => {
            if rows.len() != n || rows.iter().any(|row| row.len() != n) {
                return Err(r.error(
                    &ft.child("stiffness"),
                    ft.get("stiffness").and_then(span_of),
                    format!(
                        "the stiffness matrix must be {n}×{n} (one row per joint of this finger), got {} row(s)",
                        rows.len()
                    ),
                ));
            }
            let s = DMatrix::from_fn(n, n, |i, j| rows[i][j]);
            let scale = s.amax();
            let symmetric =
                (0..n).all(|i| (0..i).all(|j| (s[(i, j)] - s[(j, i)]).abs() <= 1e-12 * scale));
            if !symmetric || scale == 0.0 || nalgebra::Cholesky::new(s.clone()).is_none() {
                return Err(r.error(
                    &ft.child("stiffness"),
                    ft.get("stiffness").and_then(span_of),
                    "the joint stiffness matrix S_k must be symmetric positive definite",
                ));
            }
            for (l, (jt, d)) in joint_tables.iter().zip(&diagonal).enumerate() {
                if let Some(d) = *d {
                    if d != s[(l, l)] {
                        let warning = r.error(
                            &jt.child("stiffness"),
                            jt.get("stiffness").and_then(span_of),
                            format!("ignored: the finger's full `stiffness` matrix overrides it with S[{l}][{l}] = {}", s[(l, l)]),
                        );
                        r.warnings.push(warning);
                    }
                }
            }
            s
        }
        None => DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            diagonal.iter().map(|s| s.unwrap_or(0.0)),
        )),
    };
    let tip_table = r
        .table(ft, "tip")?
        .ok_or_else(|| r.missing(ft, "tip", " (the `[finger.tip]` sphere)"))?;
    let tip = read_tip(r, &tip_table)?;
    let contact_table = r
        .table(ft, "contact")?
        .ok_or_else(|| r.missing(ft, "contact", " (the `[finger.contact]` table)"))?;
    let contact = read_contact(r, &contact_table, forces)?;
    let mut finger = SpatialFinger::new(name, base, joints, tip, contact);
    finger.stiffness = stiffness;
    Ok(finger)
}

/// One joint and its per-joint stiffness (required unless the finger has a full matrix).
fn read_joint(r: &mut Reader, jt: &Table, has_full: bool) -> Res<(SpatialJoint, Option<f64>)> {
    r.check_keys(jt, JOINT_KEYS)?;
    let kind = joint_kind(r, jt)?;
    let offset = r
        .pose3(jt, "offset", None)?
        .unwrap_or_else(Isometry3::identity);
    let axis = r
        .unit_vector3(jt, "axis", "a joint axis")?
        .unwrap_or_else(Vector3::z_axis);
    let position = match kind {
        JointKind::Revolute => r.angle(jt, "position")?,
        JointKind::Prismatic => {
            if let Some(v) = jt.get("position_deg") {
                return Err(r.error(
                    &jt.child("position_deg"),
                    span_of(v),
                    "a prismatic joint's position is a length in m: give `position`, not `position_deg`",
                ));
            }
            r.number(jt, "position")?
        }
    };
    let position = position.ok_or_else(|| {
        r.missing(
            jt,
            "position",
            match kind {
                JointKind::Revolute => " (joint angle q in rad, or `position_deg` in degrees)",
                JointKind::Prismatic => " (joint displacement q in m)",
            },
        )
    })?;
    let stiffness = if has_full {
        r.number(jt, "stiffness")?
    } else {
        Some(
            r.positive(jt, "stiffness", true, "a joint stiffness")?
                .ok_or_else(|| {
                    r.missing(jt, "stiffness", " (the joint's spring stiffness; needed because the finger gives no full `stiffness` matrix)")
                })?,
        )
    };
    let mut joint = SpatialJoint::new(kind, offset, axis, position);
    joint.mass = r
        .positive(jt, "mass", false, "a link mass (kg)")?
        .unwrap_or(0.0);
    joint.com = r.vector3(jt, "com")?.unwrap_or_else(Vector3::zeros);
    joint.torque_limit = r.positive(
        jt,
        "torque_limit",
        true,
        "a torque limit (N m revolute, N prismatic)",
    )?;
    Ok((joint, stiffness))
}

/// `[finger.tip]`: a sphere (centre `offset.xyz` in the last link frame, `radius` ≥ 0,
/// `contact_direction`).
fn read_tip(r: &mut Reader, t: &Table) -> Res<SphereTip> {
    if let Some((k, _)) = t.entries.iter().find(|(k, _)| {
        ["contact_angle", "contact_angle_deg", "frame", "curvature"].contains(&k.get_ref().as_str())
    }) {
        return Err(r.error(
            &t.child(k.get_ref()),
            span_of(k),
            format!(
                "`{}` is a format 1 key: a format 2 tip is a sphere of `offset = {{ xyz = [..] }}` (its centre in the last link frame), `radius` and `contact_direction` (from the centre to the contact point)",
                k.get_ref()
            ),
        ));
    }
    r.check_keys(t, TIP_KEYS)?;
    let offset = r.pose3(
        t,
        "offset",
        Some("a sphere tip's `offset` is its centre: give `xyz` only (a rotation of a sphere changes nothing; `contact_direction` says where it touches)"),
    )?;
    let center = offset.map_or_else(Vector3::zeros, |o| o.translation.vector);
    let radius = r
        .positive(
            t,
            "radius",
            false,
            "the fingertip radius (m; 0 = a pointed finger)",
        )?
        .ok_or_else(|| {
            r.missing(
                t,
                "radius",
                " (the sphere's radius in m, >= 0; 0 = a pointed finger)",
            )
        })?;
    let direction = r
        .unit_vector3(t, "contact_direction", "`contact_direction`")?
        .ok_or_else(|| {
            r.missing(t, "contact_direction", " (unit vector in the last link frame from the sphere's centre to the contact point)")
        })?;
    Ok(SphereTip::new(center, radius, direction))
}

fn read_contact(r: &mut Reader, t: &Table, forces: &ForcesMode) -> Res<SpatialContact> {
    r.check_keys(t, CONTACT_KEYS)?;
    let model = contact_model(r, t)?;
    let force = r.vector3(t, "force")?;
    let force =
        contact_force(r, t, forces, force, "[f_x, f_y, f_z]")?.unwrap_or_else(Vector3::zeros);
    if model == ContactModel::Sliding {
        let tangential = force.yz().norm();
        if tangential > 1e-9 * force.norm() {
            return Err(r.error(
                &t.child("force"),
                t.get("force").and_then(span_of),
                format!(
                    "a sliding (frictionless) contact carries normal force only: f_y and f_z must be 0 (tangential force {} N)",
                    Shown(tangential)
                ),
            ));
        }
    }
    let friction = r.positive(t, "friction", false, "a friction coefficient")?;
    let curvature = read_object_curvature(r, t)?;
    let mut contact = SpatialContact::new(model, [force.x, force.y, force.z]);
    contact.friction = friction;
    contact.object_curvature = curvature;
    Ok(contact)
}

/// `object_curvature = k` or `[k1, k2]` with `object_curvature_direction`; required
/// without a shape, an error with one.
fn read_object_curvature(r: &mut Reader, t: &Table) -> Res<Option<ObjectCurvature>> {
    let key = t.child("object_curvature");
    let dir_key = "object_curvature_direction";
    if r.has_shape {
        if let Some((k, v)) = ["object_curvature", dir_key]
            .iter()
            .find_map(|k| t.get(k).map(|v| (*k, v)))
        {
            return Err(r.error(
                &t.child(k),
                span_of(v),
                "the object has a shape (`[object.shape]`): its curvature at the contact comes from the shape; remove this key (a shape and `object_curvature` together are an error)",
            ));
        }
        return Ok(None);
    }
    let Some(v) = t.get("object_curvature") else {
        if let Some(d) = t.get(dir_key) {
            return Err(r.error(
                &t.child(dir_key),
                span_of(d),
                "`object_curvature_direction` belongs to `object_curvature = [k1, k2]`: give both",
            ));
        }
        return Err(r.missing(
            t,
            "object_curvature",
            " (the object's curvature at the contact, 1/m: k for both principal curvatures, or [k1, k2] with `object_curvature_direction`; or give `[object.shape]`)",
        ));
    };
    match v.get_ref() {
        Node::Array(_) => {
            let ks = r.numbers(&key, v)?;
            let [k1, k2] = ks.as_slice() else {
                return Err(r.error(
                    &key,
                    span_of(v),
                    format!(
                        "expected a number k or two numbers [k1, k2], found {} numbers",
                        ks.len()
                    ),
                ));
            };
            let direction = r.vector3(t, dir_key)?.ok_or_else(|| {
                r.missing(t, dir_key, " (the principal direction of k1 in the object frame; needed with `object_curvature = [k1, k2]`)")
            })?;
            Ok(Some(ObjectCurvature::Principal {
                k1: *k1,
                k2: *k2,
                direction,
            }))
        }
        _ => {
            let k = r.number_value(&key, v)?;
            if let Some(d) = t.get(dir_key) {
                return Err(r.error(
                    &t.child(dir_key),
                    span_of(d),
                    "`object_curvature = k` is the same curvature in every direction: `object_curvature_direction` is only for `[k1, k2]`",
                ));
            }
            Ok(Some(ObjectCurvature::Umbilic(k)))
        }
    }
}
