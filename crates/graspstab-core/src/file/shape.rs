//! `[object.shape]`: the object's outline (`docs/grasp-files.md`, "Object shapes"), read
//! into a [`Shape`] with errors naming the key, and written back.

use std::fmt::Write;

use super::{read_matrix, Reader, Res, Table};
use crate::shape::{Shape, ShapeError};

/// The keys each shape type takes (besides `type`).
const KEYS: &[(&str, &[&str])] = &[
    ("circle", &["radius"]),
    ("ellipse", &["semi_axes"]),
    ("stadium", &["length", "radius"]),
    ("rectangle", &["size", "corner_radius"]),
    ("polygon", &["points", "corner_radius"]),
    ("spline", &["points"]),
];

/// Reads `object.shape` if the object table has one.
pub(super) fn read_shape(r: &mut Reader, object: &Table) -> Res<Option<Shape>> {
    let Some(t) = r.table(object, "shape")? else {
        return Ok(None);
    };
    let types: Vec<&str> = KEYS.iter().map(|(k, _)| *k).collect();
    let (kind, span) = match r.string(&t, "type")? {
        Some(v) => v,
        None => {
            return Err(r.missing(
                &t,
                "type",
                &format!(" (the outline's type: one of {})", types.join(", ")),
            ))
        }
    };
    let Some((_, keys)) = KEYS.iter().find(|(k, _)| *k == kind) else {
        return Err(r.error(
            &t.child("type"),
            span,
            format!(
                "unknown shape type \"{kind}\": expected one of {}",
                types.join(", ")
            ),
        ));
    };
    let mut known = vec!["type"];
    known.extend_from_slice(keys);
    r.check_keys(&t, &known)?;
    let number = |r: &mut Reader, key: &str, why: &str| r.required_number(&t, key, why);
    let pair = |r: &mut Reader, key: &str, why: &str| -> Res<[f64; 2]> {
        match r.vector2(&t, key)? {
            Some(v) => Ok([v.x, v.y]),
            None => Err(r.missing(&t, key, why)),
        }
    };
    let points = |r: &mut Reader| -> Res<Vec<[f64; 2]>> {
        let key = t.child("points");
        let Some(v) = t.get("points") else {
            return Err(r.missing(
                &t,
                "points",
                " (the outline's points [[x, y], ...] in the object frame, counter-clockwise)",
            ));
        };
        let rows = read_matrix(r, &key, v)?;
        rows.iter()
            .enumerate()
            .map(|(i, row)| match row.as_slice() {
                [x, y] => Ok([*x, *y]),
                _ => Err(r.error(
                    &format!("{key}[{i}]"),
                    super::span_of(v),
                    format!("expected a point [x, y], found {} numbers", row.len()),
                )),
            })
            .collect()
    };
    let corner = |r: &mut Reader| -> Res<f64> { Ok(r.number(&t, "corner_radius")?.unwrap_or(0.0)) };
    let built = match kind {
        "circle" => Shape::circle(number(r, "radius", " (the circle's radius, m)")?),
        "ellipse" => {
            let [a, b] = pair(r, "semi_axes", " ([a, b]: a along the object's x axis, m)")?;
            Shape::ellipse(a, b)
        }
        "stadium" => {
            let length = number(
                r,
                "length",
                " (distance between the two semicircle centres, along x, m)",
            )?;
            let radius = number(r, "radius", " (the semicircles' radius, m)")?;
            Shape::stadium(length, radius)
        }
        "rectangle" => {
            let [w, h] = pair(r, "size", " ([w, h] in m, centred on the object origin)")?;
            Shape::rectangle(w, h, corner(r)?)
        }
        "polygon" => {
            let pts = points(r)?;
            Shape::polygon(&pts, corner(r)?)
        }
        _ => Shape::spline(&points(r)?),
    };
    built.map(Some).map_err(|e| {
        let key = t.child(key_of(&e, kind));
        let span = t
            .get(key.rsplit('.').next().unwrap_or("type"))
            .and_then(super::span_of)
            .or(t.span.clone());
        r.error(&key, span, e.to_string())
    })
}

/// The key of `object.shape` a construction error is about.
fn key_of(e: &ShapeError, kind: &str) -> &'static str {
    match e {
        ShapeError::NotPositive { what, .. } => match *what {
            "radius" => "radius",
            "length" => "length",
            w if w.starts_with("semi_axes") => "semi_axes",
            w if w.starts_with("size") => "size",
            _ => "type",
        },
        ShapeError::CornerRadiusTooLarge { .. } => "corner_radius",
        ShapeError::Invalid { what, .. } if what == "corner_radius" => "corner_radius",
        _ if kind == "polygon" || kind == "spline" => "points",
        _ => "type",
    }
}

/// An f64 in shortest round-trip form (valid TOML).
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The `[object.shape]` table for `shape`, reading back to the same shape.
pub(crate) fn write_shape(out: &mut String, shape: &Shape) {
    let _ = writeln!(out, "\n  [object.shape]");
    let points = |pts: &[nalgebra::Vector2<f64>]| {
        let items: Vec<String> = pts
            .iter()
            .map(|p| format!("[{}, {}]", num(p.x), num(p.y)))
            .collect();
        format!("[{}]", items.join(", "))
    };
    let _ = match shape {
        Shape::Circle(c) => writeln!(out, "  type = \"circle\"\n  radius = {}", num(c.radius())),
        Shape::Ellipse(e) => {
            let [a, b] = e.semi_axes();
            writeln!(
                out,
                "  type = \"ellipse\"\n  semi_axes = [{}, {}]",
                num(a),
                num(b)
            )
        }
        Shape::Stadium(s) => writeln!(
            out,
            "  type = \"stadium\"\n  length = {}\n  radius = {}",
            num(s.length()),
            num(s.radius())
        ),
        Shape::Rectangle(r) => {
            let [w, h] = r.size();
            writeln!(
                out,
                "  type = \"rectangle\"\n  size = [{}, {}]\n  corner_radius = {}",
                num(w),
                num(h),
                num(r.corner_radius())
            )
        }
        Shape::Polygon(p) => writeln!(
            out,
            "  type = \"polygon\"\n  points = {}\n  corner_radius = {}",
            points(p.points()),
            num(p.corner_radius())
        ),
        Shape::Spline(s) => writeln!(
            out,
            "  type = \"spline\"\n  points = {}",
            points(s.points())
        ),
    };
}
