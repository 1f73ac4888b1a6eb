//! The layers of the grasp picture: object, palm, fingers, contact frames, forces,
//! centre of mass and gravity, in pixels through a [`MetricMap`].

use nalgebra::Vector2;
use plotters::style::{BLACK, WHITE};

use super::canvas::Canvas;
use super::geometry::Px;
use super::labels::Label;
use super::palette::*;
use super::scene::{JointShape, MetricMap, Point, Scene};
use super::stiffness::StiffnessShape;
use super::{fmt_num, magnitude, DrawOptions};
use crate::error::Result;
use crate::model::{Fingertip, Grasp};

/// What is drawn besides the mechanism, in metres.
pub(super) struct Annotations {
    /// Per finger: contact point and the force of the finger on the object (N, base frame).
    pub(super) forces: Vec<(Point, Vector2<f64>)>,
    /// Metres per newton.
    pub(super) force_scale: f64,
    /// The gravity arrow (from the centre of mass).
    pub(super) gravity: Option<[Point; 2]>,
    /// The stiffness ellipse and unstable directions, when asked for.
    pub(super) stiffness: Option<StiffnessShape>,
}

/// Draws the layers of the grasp through `m` and returns the labels to place: those of
/// the contacts (tip radii, contact frames, forces, gravity) and the finger names.
pub(super) fn draw_layers(
    c: &Canvas,
    m: &MetricMap,
    grasp: &Grasp,
    scene: &Scene,
    notes: &Annotations,
    options: &DrawOptions,
) -> Result<(Vec<Label>, Vec<Label>)> {
    let fs = options.font_size;
    let mut labels: Vec<Label> = Vec::new();
    let label = |text: String, size: u32, colour, anchor: Px, towards: Px, gap: f64| Label {
        text,
        size,
        colour,
        anchor,
        towards,
        gap,
    };
    // The object: its outline when it has a shape, else a light fill over the hull of
    // the surfaces near the contacts.
    if scene.outline.len() >= 3 {
        let mut px = m.all(&scene.outline);
        c.polygon("object-fill", &px, OBJECT_FILL, 1.0)?;
        px.push(px[0]);
        c.polyline("object-outline", &px, OBJECT, 2)?;
    } else if scene.fingers.len() >= 2 {
        let pts: Vec<Point> = scene
            .fingers
            .iter()
            .flat_map(|f| f.object_surface.iter().copied())
            .collect();
        let hull = convex_hull(&pts);
        if hull.len() >= 3 {
            c.polygon("object-fill", &m.all(&hull), OBJECT_FILL, 1.0)?;
        }
    }
    // Palm and finger bases.
    for h in &scene.palm_hatch {
        c.polyline("palm-hatch", &m.all(h), MECHANISM_LIGHT, 1)?;
    }
    for l in &scene.palm {
        c.polyline("palm", &m.all(l), MECHANISM_LIGHT, 4)?;
    }
    for f in &scene.fingers {
        let b = m.px(&f.base);
        c.polygon(
            "base",
            &[(b.0 - 7.0, b.1 + 9.0), (b.0 + 7.0, b.1 + 9.0), b],
            MECHANISM_LIGHT,
            1.0,
        )?;
        if let Some(stem) = &f.base_stem {
            c.polyline("base-stem", &m.all(stem), MECHANISM, 3)?;
        }
    }
    // Links, then joints on top.
    for f in &scene.fingers {
        for link in &f.links {
            c.polyline("link", &m.all(link), MECHANISM, 4)?;
        }
    }
    let joint_r = (0.45 * fs as f64).max(4.0);
    for f in &scene.fingers {
        for j in &f.joints {
            match j {
                JointShape::Revolute(p) => {
                    let p = m.px(p);
                    c.circle("joint-fill", p, joint_r, WHITE, true, 1)?;
                    c.circle("joint", p, joint_r, BLACK, false, 2)?;
                }
                JointShape::Prismatic(corners) => {
                    let mut pts = visible_slider(m.all(corners), joint_r);
                    c.polygon("joint-fill", &pts, SLIDER_FILL, 1.0)?;
                    pts.push(pts[0]);
                    c.polyline("joint", &pts, BLACK, 2)?;
                }
            }
        }
    }
    // Fingertips (with the radius of a round tip).
    for (finger, f) in grasp.fingers.iter().zip(&scene.fingers) {
        let tip = m.all(&f.tip);
        if let Fingertip::Round { .. } = finger.tip {
            c.polygon("tip-fill", &tip, TIP_FILL, 1.0)?;
        }
        c.polyline("tip", &tip, MECHANISM, 2)?;
    }
    // Object surfaces near the contacts.
    for f in &scene.fingers {
        c.polyline("object-surface", &m.all(&f.object_surface), OBJECT, 3)?;
    }
    // Radii of round tips, each labelled beyond its tip, away from the contact.
    for (finger, f) in grasp.fingers.iter().zip(&scene.fingers) {
        if let Fingertip::Round { radius, .. } = finger.tip {
            let centre = f.links.last().and_then(|l| l.last()).copied();
            if let Some(centre) = centre {
                let a = m.px(&centre);
                let b = m.px(&f.contact_frame.translation());
                c.polyline("tip-radius", &[a, b], MECHANISM, 1)?;
                if options.labels {
                    labels.push(label(
                        format!("r = {} mm", fmt_num(radius * 1e3)),
                        fs - 2,
                        MECHANISM,
                        a,
                        unit_px(a, b, -1.0),
                        radius * m.scale + 0.3 * fs as f64,
                    ));
                }
            }
        }
    }
    // Contact frames Σ_Lfk: x (into the object) and y.
    let frame_len = 0.3 * scene.size * m.scale;
    for f in &scene.fingers {
        let o = m.px(&f.contact_frame.translation());
        for axis in [Vector2::x(), Vector2::y()] {
            let d = f.contact_frame.transform_vector(&axis);
            let end = (o.0 + d.x * frame_len, o.1 - d.y * frame_len);
            c.arrow("contact-frame", o, end, FRAME, 1.6, 8.0)?;
            // Only y is labelled: x is the inward normal, under the force arrow.
            if options.labels && axis.y > 0.0 {
                labels.push(label("y".into(), fs - 3, FRAME, end, (d.x, -d.y), 3.0));
            }
        }
    }
    // Contact forces on the object, labelled beside their middle, on the side away from
    // the contact frame's y axis (which has its own label).
    for ((contact, force), f) in notes.forces.iter().zip(&scene.fingers) {
        let a = m.px(contact);
        let b = m.px(&(contact + notes.force_scale * force));
        c.arrow("force-arrow", a, b, FORCE, 3.5, FORCE_HEAD)?;
        if options.labels && force.norm() > 0.0 {
            let d = unit_px(a, b, 1.0);
            let y_axis = f.contact_frame.transform_vector(&Vector2::y());
            let mut n = (-d.1, d.0);
            // Pixel y grows downwards.
            if n.0 * y_axis.x - n.1 * y_axis.y > 0.0 {
                n = (-n.0, -n.1);
            }
            let mid = (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
            labels.push(label(
                format!("{} N", fmt_num(magnitude(force))),
                fs - 2,
                FORCE,
                mid,
                n,
                4.0,
            ));
        }
    }
    // Centre of mass and gravity.
    let com = m.px(&scene.com);
    if let Some(g) = &notes.gravity {
        let (mut a, mut b) = (m.px(&g[0]), m.px(&g[1]));
        // Beside a force arrow along the same line, not over it.
        for (contact, force) in &notes.forces {
            let f = (m.px(contact), m.px(&(contact + notes.force_scale * force)));
            if let Some(shift) = beside(f, (a, b), FORCE_HEAD_HALF + GRAVITY_HEAD_HALF + 3.0) {
                a = (a.0 + shift.0, a.1 + shift.1);
                b = (b.0 + shift.0, b.1 + shift.1);
            }
        }
        c.arrow("gravity-arrow", a, b, GRAVITY, 2.5, GRAVITY_HEAD)?;
        if options.labels {
            let text = if grasp.object.mass > 0.0 {
                format!(
                    "m_o g = {} N",
                    fmt_num(grasp.object.mass * magnitude(&grasp.gravity))
                )
            } else {
                "g".to_string()
            };
            labels.push(label(text, fs - 2, GRAVITY, b, (1.0, 0.0), 6.0));
        }
    }
    c.com_symbol("com", com, (0.5 * fs as f64).max(5.0))?;
    let contact_labels = std::mem::take(&mut labels);
    if options.labels {
        // Finger names beyond the palm hatching.
        let off = 0.2 * scene.size * m.scale + 0.9 * fs as f64;
        for (k, f) in grasp.fingers.iter().enumerate() {
            let base = scene.fingers[k].base;
            // The normal of the nearest palm line, on screen.
            let normal = scene
                .palm
                .iter()
                .zip(&scene.palm_normals)
                .min_by(|(a, _), (b, _)| {
                    let da = (0.5 * (a[0] + a[1]) - base).norm();
                    let db = (0.5 * (b[0] + b[1]) - base).norm();
                    da.total_cmp(&db)
                })
                .map(|(_, n)| *n)
                .unwrap_or(-Vector2::y());
            let away = (normal.x, -normal.y);
            let b = m.px(&base);
            labels.push(label(
                f.name.clone(),
                fs - 2,
                MECHANISM,
                b,
                away,
                off - fs as f64,
            ));
        }
    }
    Ok((contact_labels, labels))
}

/// Head lengths of the force and gravity arrows (pixels).
const FORCE_HEAD: f64 = 13.0;
const GRAVITY_HEAD: f64 = 11.0;
/// Half the width of those heads (the canvas draws a head 0.9 times as wide as long).
const FORCE_HEAD_HALF: f64 = 0.45 * FORCE_HEAD;
const GRAVITY_HEAD_HALF: f64 = 0.45 * GRAVITY_HEAD;

/// The shift (pixels) that moves the segment `g` beside the segment `f` when they lie
/// along one line and overlap there: perpendicular to `f`, `gap` pixels from its line,
/// on the side `g` already leans to (right of `f` when on it); `None` when `g` is more
/// than `gap` from `f`'s line or beyond its ends by more than `gap`.
fn beside(f: (Px, Px), g: (Px, Px), gap: f64) -> Option<Px> {
    let u = unit_px(f.0, f.1, 1.0);
    if u == (0.0, 0.0) {
        return None;
    }
    let n = (-u.1, u.0);
    let along = |p: Px| (p.0 - f.0 .0) * u.0 + (p.1 - f.0 .1) * u.1;
    let across = |p: Px| (p.0 - f.0 .0) * n.0 + (p.1 - f.0 .1) * n.1;
    let len = along(f.1);
    let (s0, s1) = (along(g.0), along(g.1));
    let (d0, d1) = (across(g.0), across(g.1));
    // Within `gap` of its ends too: the heads are wider than the shafts.
    let overlaps = s0.max(s1) > -gap && s0.min(s1) < len + gap;
    if !overlaps || d0.abs().min(d1.abs()) >= gap {
        return None;
    }
    // The whole segment moves so that its nearer end is `gap` off the line.
    let side = if d0 + d1 < 0.0 { -1.0 } else { 1.0 };
    let nearer = if side > 0.0 { d0.min(d1) } else { d0.max(d1) };
    let by = side * gap - nearer;
    Some((n.0 * by, n.1 * by))
}

/// The slider `corners` (pixels: the rectangle of a prismatic joint along its axis) at
/// least 1.6 `joint_r` wide and 2.4 `joint_r` long about its centre, so that it reads
/// like a revolute joint's circle (of radius `joint_r`) however small the scene's slider.
fn visible_slider(corners: Vec<Px>, joint_r: f64) -> Vec<Px> {
    let [p0, p1, _, p3] = [corners[0], corners[1], corners[2], corners[3]];
    let centre = (
        0.25 * corners.iter().map(|p| p.0).sum::<f64>(),
        0.25 * corners.iter().map(|p| p.1).sum::<f64>(),
    );
    let (along, across) = (unit_px(p0, p1, 1.0), unit_px(p0, p3, 1.0));
    if along == (0.0, 0.0) || across == (0.0, 0.0) {
        return corners;
    }
    let dist = |a: Px, b: Px| ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let half_l = 0.5 * dist(p0, p1).max(2.4 * joint_r);
    let half_w = 0.5 * dist(p0, p3).max(1.6 * joint_r);
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|(l, w)| {
            (
                centre.0 + l * half_l * along.0 + w * half_w * across.0,
                centre.1 + l * half_l * along.1 + w * half_w * across.1,
            )
        })
        .collect()
}

/// The unit pixel direction from `a` to `b`, times `sign` (zero when they coincide).
pub(super) fn unit_px(a: Px, b: Px, sign: f64) -> Px {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = (dx * dx + dy * dy).sqrt();
    if n > 0.0 {
        (sign * dx / n, sign * dy / n)
    } else {
        (0.0, 0.0)
    }
}

/// Andrew's monotone chain: the convex hull, counter-clockwise.
fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut p: Vec<Point> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Point, a: &Point, b: &Point| (a - o).perp(&(b - o));
    let mut hull: Vec<Point> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}
