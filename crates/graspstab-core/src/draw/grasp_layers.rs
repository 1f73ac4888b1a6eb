//! The layers of the grasp picture: object, palm, fingers, contact frames, forces,
//! centre of mass and gravity, in pixels through a [`MetricMap`].

use nalgebra::Vector2;
use plotters::style::{BLACK, WHITE};

use super::canvas::{Canvas, Px};
use super::grasp_picture::{Annotations, MetricMap};
use super::labels::{place_labels, Label};
use super::palette::*;
use super::scene::{JointShape, Point, Scene};
use super::stiffness::draw_stiffness;
use super::zoom::{draw_zoom, ZoomPlan};
use super::{fmt_num, magnitude, DrawOptions};
use crate::error::Result;
use crate::model::{Fingertip, Grasp};

/// Draws everything of the grasp inside the plot area: the layers, the zoom inset around
/// the object when `zoom` plans one (it then carries the labels of the contacts), the
/// stiffness inset, and the labels. Returns the zoom inset's box (pixels), if drawn.
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_grasp(
    c: &Canvas,
    m: &MetricMap,
    grasp: &Grasp,
    scene: &Scene,
    notes: &Annotations,
    options: &DrawOptions,
    area: [f64; 4],
    zoom: Option<&ZoomPlan>,
) -> Result<Option<[f64; 4]>> {
    let fs = options.font_size;
    let (contact_labels, mut labels) = draw_layers(c, m, grasp, scene, notes, options)?;
    let inset = match zoom {
        Some(plan) => Some(draw_zoom(c, m, plan, grasp, scene, notes, options, area)?),
        None => {
            // Labels are placed last, clear of everything drawn (see `labels`).
            labels.splice(0..0, contact_labels);
            None
        }
    };
    if let Some(s) = &notes.stiffness {
        draw_stiffness(c, m, s, scene, fs, area, options.labels, inset)?;
    }
    place_labels(c, area, &labels)?;
    Ok(inset)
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
                    let mut pts = m.all(corners);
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
        c.arrow("force-arrow", a, b, FORCE, 3.5, 13.0)?;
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
        let (a, b) = (m.px(&g[0]), m.px(&g[1]));
        c.arrow("gravity-arrow", a, b, GRAVITY, 2.5, 11.0)?;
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
