//! The grasp picture: mechanism, object surfaces, contact frames and forces, centre of
//! mass, gravity and (optionally) the translational stiffness ellipse.

use nalgebra::{SymmetricEigen, Vector2};
use plotters::prelude::*;

use super::canvas::{Anchor, Canvas, Px};
use super::legend::{draw_legend, LegendEntry, Swatch};
use super::palette::*;
use super::scene::{translational_block_in_base, Bounds, JointShape, Point, Scene};
use super::tagged::{apply_tags, TaggedSvg, Tagger};
use super::{draw_error, fmt_num, nice_floor, tick_label, xml_escape, DrawOptions};
use crate::analysis::GraspAnalysis;
use crate::error::{GraspError, Result};
use crate::model::{Fingertip, Grasp, JointKind};

/// Metres in the base frame to pixels, with the same scale on both axes.
#[derive(Clone, Copy, Debug)]
struct MetricMap {
    x0: f64,
    y0: f64,
    scale: f64,
    left: f64,
    bottom: f64,
}

impl MetricMap {
    fn px(&self, p: &Point) -> Px {
        (
            self.left + (p.x - self.x0) * self.scale,
            self.bottom - (p.y - self.y0) * self.scale,
        )
    }

    fn all(&self, points: &[Point]) -> Vec<Px> {
        points.iter().map(|p| self.px(p)).collect()
    }
}

/// What is drawn besides the mechanism, in metres.
struct Annotations {
    /// Per finger: contact point and the force of the finger on the object (N, base frame).
    forces: Vec<(Point, Vector2<f64>)>,
    /// Metres per newton.
    force_scale: f64,
    /// The gravity arrow (from the centre of mass).
    gravity: Option<[Point; 2]>,
    stiffness: Option<StiffnessShape>,
}

/// The translational stiffness ellipse and the eigen-directions of H.
struct StiffnessShape {
    centre: Point,
    ellipse: Vec<Point>,
    /// Ellipse axes: eigenvalue of the translational block and the axis end points.
    axes: Vec<(f64, [Point; 2])>,
    /// Metres per N/m.
    scale: f64,
    /// Unstable eigenvalues of H: index, value, translational part (base frame, unit or
    /// zero), rotational share.
    unstable: Vec<(usize, f64, Vector2<f64>, f64)>,
}

/// Draws `grasp` as an SVG document (metres, base frame, equal scales on both axes).
///
/// With `analysis` the title shows the verdict; with `options.stiffness` (needs
/// `analysis`) the translational 2×2 block of H is drawn as the ellipse
/// `{K u : |u| = 1}` at the object origin (semi-axes |eigenvalue|, N/m), its axes in teal
/// when positive and red (dashed) when not, and every non-positive eigenvalue of the full
/// H as a red arrow along its translational part and a red arc for its rotational part.
///
/// The drawn elements carry these `class` attributes: `palm`, `palm-hatch`, `base`,
/// `base-stem`, `link` (one polyline per link), `joint` (one outline per joint: a circle
/// for a revolute joint, a slider rectangle for a prismatic one), `joint-fill`, `tip`,
/// `tip-fill`, `tip-radius`, `object-fill`, `object-surface` (one per contact),
/// `contact-frame` (two arrows per contact), `force-arrow` (one per contact), `com`,
/// `gravity-arrow`, `stiffness-ellipse`, `eigen-direction`, `unstable-direction`,
/// `unstable-rotation`, `label`, `title`, `legend`, `axis`.
///
/// Errors: a non-finite position ([`GraspError::NonFinite`]), a picture too small for
/// its legend, or `stiffness` without an analysis ([`GraspError::Invalid`]).
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let grasp = yamada_example(3, 0.2).unwrap();
/// let svg = draw::grasp_svg(&grasp, None, &draw::DrawOptions::default()).unwrap();
/// assert!(svg.starts_with("<svg"));
/// assert_eq!(svg.matches("class=\"force-arrow\"").count(), 2);
/// ```
pub fn grasp_svg(
    grasp: &Grasp,
    analysis: Option<&GraspAnalysis>,
    options: &DrawOptions,
) -> Result<String> {
    check_options(options, analysis)?;
    let scene = Scene::new(grasp);
    check_finite(&scene)?;
    let notes = annotations(grasp, &scene, analysis, options)?;
    let mut bounds = scene.bounds();
    for (c, f) in &notes.forces {
        bounds.add(c);
        bounds.add(&(c + notes.force_scale * f));
    }
    if let Some(g) = &notes.gravity {
        bounds.add_all(g);
    }
    if let Some(s) = &notes.stiffness {
        bounds.add_all(&s.ellipse);
    }
    render(grasp, analysis, options, &scene, &notes, &bounds)
}

fn check_options(options: &DrawOptions, analysis: Option<&GraspAnalysis>) -> Result<()> {
    if options.stiffness && analysis.is_none() {
        return Err(GraspError::Invalid(
            "drawing: the stiffness ellipse needs the analysis of the grasp".into(),
        ));
    }
    if options.width < options.legend_width + 200 || options.height < 200 {
        return Err(GraspError::Invalid(format!(
            "drawing: {}×{} pixels leave no room for a {} pixel legend and the grasp",
            options.width, options.height, options.legend_width
        )));
    }
    if options.font_size < 6 {
        return Err(GraspError::Invalid("drawing: font size below 6 px".into()));
    }
    for (key, v) in [
        ("force_scale", options.force_scale),
        ("stiffness_scale", options.stiffness_scale),
    ] {
        if let Some(v) = v {
            if !(v > 0.0 && v.is_finite()) {
                return Err(GraspError::OutOfRange {
                    key: format!("draw.{key}"),
                    reason: format!("must be a positive finite number, not {v}"),
                });
            }
        }
    }
    Ok(())
}

fn check_finite(scene: &Scene) -> Result<()> {
    for f in &scene.fingers {
        let points = f
            .links
            .iter()
            .flatten()
            .chain(&f.tip)
            .chain(&f.object_surface)
            .chain(std::iter::once(&f.base));
        for p in points {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(GraspError::NonFinite {
                    key: "drawing: a finger position".into(),
                    value: if p.x.is_finite() { p.y } else { p.x },
                });
            }
        }
    }
    if !(scene.com.x.is_finite() && scene.com.y.is_finite()) {
        return Err(GraspError::NonFinite {
            key: "object.com".into(),
            value: scene.com.x + scene.com.y,
        });
    }
    Ok(())
}

fn annotations(
    grasp: &Grasp,
    scene: &Scene,
    analysis: Option<&GraspAnalysis>,
    options: &DrawOptions,
) -> Result<Annotations> {
    let forces: Vec<(Point, Vector2<f64>)> = grasp
        .fingers
        .iter()
        .zip(&scene.fingers)
        .map(|(f, s)| {
            // Lfk f acts on the finger; the finger pushes the object with −f.
            let on_object = -s.contact_frame.transform_vector(&f.contact.force);
            (s.contact_frame.translation(), on_object)
        })
        .collect();
    let max_force = forces.iter().map(|(_, f)| f.norm()).fold(0.0, f64::max);
    let force_scale = options.force_scale.unwrap_or(if max_force > 0.0 {
        0.5 * scene.size / max_force
    } else {
        1.0
    });
    for (k, (_, f)) in forces.iter().enumerate() {
        if !(f.x.is_finite() && f.y.is_finite()) {
            return Err(GraspError::NonFinite {
                key: format!("finger[{k}].contact.force"),
                value: f.x + f.y,
            });
        }
    }
    let g = grasp.gravity;
    let gravity = (g.norm() > 0.0 && g.norm().is_finite())
        .then(|| [scene.com, scene.com + 0.5 * scene.size * g / g.norm()]);
    let stiffness = match (options.stiffness, analysis) {
        (true, Some(a)) => Some(stiffness_shape(scene, a, options)?),
        _ => None,
    };
    Ok(Annotations {
        forces,
        force_scale,
        gravity,
        stiffness,
    })
}

fn stiffness_shape(
    scene: &Scene,
    analysis: &GraspAnalysis,
    options: &DrawOptions,
) -> Result<StiffnessShape> {
    let k = translational_block_in_base(&analysis.stiffness, &scene.object_pose);
    if !k.iter().all(|v| v.is_finite()) {
        return Err(GraspError::NonFinite {
            key: "analysis.stiffness".into(),
            value: k
                .iter()
                .copied()
                .find(|v| !v.is_finite())
                .unwrap_or(f64::NAN),
        });
    }
    let eig = SymmetricEigen::new(k);
    let largest = eig.eigenvalues.abs().max();
    let scale = options.stiffness_scale.unwrap_or(if largest > 0.0 {
        0.4 * scene.size / largest
    } else {
        1.0
    });
    let centre = scene.object_pose.translation();
    let (e1, e2) = (eig.eigenvectors.column(0), eig.eigenvectors.column(1));
    let (a1, a2) = (eig.eigenvalues[0].abs(), eig.eigenvalues[1].abs());
    let ellipse = (0..=96)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 96.0;
            centre + scale * (a1 * t.cos() * e1 + a2 * t.sin() * e2)
        })
        .collect();
    let axes = (0..2)
        .map(|i| {
            let half = scale * eig.eigenvalues[i].abs() * eig.eigenvectors.column(i);
            (eig.eigenvalues[i], [centre - half, centre + half])
        })
        .collect();
    let max_lambda = analysis.eigenvalues.abs().max();
    let unstable = (0..3)
        .filter(|&i| !(analysis.eigenvalues[i] > 1e-12 * max_lambda))
        .map(|i| {
            let v = analysis.eigenvectors.column(i);
            let t = scene
                .object_pose
                .transform_vector(&Vector2::new(v[0], v[1]));
            let t = if t.norm() > 0.2 {
                t / t.norm()
            } else {
                Vector2::zeros()
            };
            (i, analysis.eigenvalues[i], t, v[2])
        })
        .collect();
    Ok(StiffnessShape {
        centre,
        ellipse,
        axes,
        scale,
        unstable,
    })
}

/// The data range that fits `bounds` (padded) into `w`×`h` pixels with equal scales.
fn fit(bounds: &Bounds, w: f64, h: f64) -> (f64, f64, f64) {
    let span = (bounds.max - bounds.min).abs();
    let pad = 0.08 * span.x.max(span.y).max(1e-6);
    let (dx, dy) = (span.x + 2.0 * pad, span.y + 2.0 * pad);
    let scale = (w / dx).min(h / dy);
    let cx = 0.5 * (bounds.min.x + bounds.max.x);
    let cy = 0.5 * (bounds.min.y + bounds.max.y);
    (cx - 0.5 * w / scale, cy - 0.5 * h / scale, scale)
}

fn render(
    grasp: &Grasp,
    analysis: Option<&GraspAnalysis>,
    options: &DrawOptions,
    scene: &Scene,
    notes: &Annotations,
    bounds: &Bounds,
) -> Result<String> {
    let tagger = Tagger::default();
    let mut buf = String::new();
    let fs = options.font_size;
    let font = "sans-serif";
    let (plot_area, extent, map);
    {
        let backend = TaggedSvg::new(&mut buf, (options.width, options.height), tagger.clone());
        let root = backend.into_drawing_area();
        tagger.set(None);
        root.fill(&WHITE).map_err(draw_error)?;
        let title_h = (2.2 * fs as f64) as u32;
        let (top, body) = root.split_vertically(title_h);
        let (left, right) = body.split_horizontally(options.width - options.legend_width);
        let canvas = Canvas {
            area: &root,
            tagger: tagger.clone(),
            font,
        };
        let title = options
            .title
            .clone()
            .unwrap_or_else(|| default_title(grasp, analysis));
        let (tw, _) = top.dim_in_pixel();
        canvas.text(
            "title",
            &title,
            (0.5 * tw as f64, 0.55 * title_h as f64),
            (1.3 * fs as f64) as u32,
            BLACK,
            Anchor::Centre,
        )?;
        let builder = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
            ChartBuilder::on(&left)
                .margin(10)
                .margin_top(4)
                .x_label_area_size(2 * fs + 14)
                .y_label_area_size(3 * fs + 28)
                .build_cartesian_2d(x, y)
                .map_err(draw_error)
        };
        let probe = builder(0.0..1.0, 0.0..1.0)?;
        let (xr, yr) = probe.plotting_area().get_pixel_range();
        drop(probe);
        let (w, h) = ((xr.end - xr.start) as f64, (yr.end - yr.start) as f64);
        let (x0, y0, scale) = fit(bounds, w, h);
        let (x1, y1) = (x0 + w / scale, y0 + h / scale);
        let mut chart = builder(x0..x1, y0..y1)?;
        let step = (x1 - x0).max(y1 - y0) / 8.0;
        let fmt = move |v: &f64| tick_label(*v, step);
        tagger.set(Some("axis"));
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .label_style((font, fs - 2))
            .axis_desc_style((font, fs))
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .draw()
            .map_err(draw_error)?;
        map = MetricMap {
            x0,
            y0,
            scale,
            left: xr.start as f64,
            bottom: yr.end as f64,
        };
        plot_area = [xr.start, yr.start, xr.end, yr.end];
        extent = [x0, x1, y0, y1];
        draw_grasp(&canvas, &map, grasp, scene, notes, options)?;
        let entries = legend_entries(grasp, analysis, scene, notes, &map);
        let (lx, ly) = right.get_base_pixel();
        let (lw, _) = right.dim_in_pixel();
        draw_legend(
            &canvas,
            (lx as f64 + 8.0, ly as f64 + 8.0),
            lw as f64 - 16.0,
            fs,
            &entries,
        )?;
        root.present().map_err(draw_error)?;
    }
    let _ = map;
    let attrs = format!(
        "data-plot-area=\"{} {} {} {}\" data-extent=\"{} {} {} {}\" data-grasp=\"{}\"",
        plot_area[0],
        plot_area[1],
        plot_area[2],
        plot_area[3],
        extent[0],
        extent[1],
        extent[2],
        extent[3],
        xml_escape(&grasp.name)
    );
    apply_tags(&buf, &tagger.take(), &attrs)
}

fn default_title(grasp: &Grasp, analysis: Option<&GraspAnalysis>) -> String {
    let name = if grasp.name.is_empty() {
        "grasp"
    } else {
        grasp.name.as_str()
    };
    let mass = format!("m_o = {} kg", fmt_num(grasp.object.mass));
    match analysis {
        Some(a) if a.stable() => format!("{name}   ({mass}: stable)"),
        Some(_) => format!("{name}   ({mass}: unstable)"),
        None => format!("{name}   ({mass})"),
    }
}

fn draw_grasp(
    c: &Canvas,
    m: &MetricMap,
    grasp: &Grasp,
    scene: &Scene,
    notes: &Annotations,
    options: &DrawOptions,
) -> Result<()> {
    let fs = options.font_size;
    // The object: a light fill over the hull of the surfaces near the contacts.
    if scene.fingers.len() >= 2 {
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
    let joint_r = (0.45 * fs as f64).round().max(4.0) as u32;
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
    // Radii of round tips.
    for (k, (finger, f)) in grasp.fingers.iter().zip(&scene.fingers).enumerate() {
        if let Fingertip::Round { radius, .. } = finger.tip {
            let centre = f.links.last().and_then(|l| l.last()).copied();
            if let Some(centre) = centre {
                let a = m.px(&centre);
                let b = m.px(&f.contact_frame.translation());
                c.polyline("tip-radius", &[a, b], MECHANISM, 1)?;
                if options.labels && k == 0 {
                    let away = unit_px(a, b, -1.0);
                    let off = radius * m.scale + 0.6 * fs as f64;
                    c.text(
                        "label",
                        &format!("r = {} mm", fmt_num(radius * 1e3)),
                        (a.0 + away.0 * off, a.1 + away.1 * off - 0.9 * fs as f64),
                        fs - 2,
                        MECHANISM,
                        anchor_for(away.0),
                    )?;
                }
            }
        }
    }
    // Contact frames Σ_Lfk: x (into the object) and y.
    let frame_len = 0.3 * scene.size * m.scale;
    // Axis labels go on top of the force arrows, so they are drawn last.
    let mut axis_labels: Vec<(&'static str, Px)> = Vec::new();
    for f in &scene.fingers {
        let o = m.px(&f.contact_frame.translation());
        let y_axis = f.contact_frame.transform_vector(&Vector2::y());
        for (axis, name) in [(Vector2::x(), "x"), (Vector2::y(), "y")] {
            let d = f.contact_frame.transform_vector(&axis);
            let end = (o.0 + d.x * frame_len, o.1 - d.y * frame_len);
            c.arrow("contact-frame", o, end, FRAME, 1.6, 8.0)?;
            if options.labels {
                // Beyond the tip; the x label moved towards +y, off the force arrow.
                let side = if name == "x" { 9.0 } else { 0.0 };
                let lab = (
                    end.0 + d.x * 8.0 + y_axis.x * side,
                    end.1 - d.y * 8.0 - y_axis.y * side,
                );
                axis_labels.push((name, lab));
            }
        }
    }
    if let Some(s) = &notes.stiffness {
        draw_stiffness(c, m, s, scene, fs, options.labels)?;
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
            c.text(
                "label",
                &format!("{} N", fmt_num(force.norm())),
                (mid.0 + n.0 * 1.1 * fs as f64, mid.1 + n.1 * 1.1 * fs as f64),
                fs - 2,
                FORCE,
                Anchor::Centre,
            )?;
        }
    }
    for (name, at) in axis_labels {
        c.text("label", name, at, fs - 3, FRAME, Anchor::Centre)?;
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
                    fmt_num(grasp.object.mass * grasp.gravity.norm())
                )
            } else {
                "g".to_string()
            };
            c.text(
                "label",
                &text,
                (b.0 + 8.0, b.1),
                fs - 2,
                GRAVITY,
                Anchor::Left,
            )?;
        }
    }
    c.com_symbol("com", com, (0.5 * fs as f64).max(5.0))?;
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
            let at = (b.0 + away.0 * off, b.1 + away.1 * off);
            c.text("label", &f.name, at, fs - 2, MECHANISM, Anchor::Centre)?;
        }
    }
    Ok(())
}

fn draw_stiffness(
    c: &Canvas,
    m: &MetricMap,
    s: &StiffnessShape,
    scene: &Scene,
    fs: u32,
    labels: bool,
) -> Result<()> {
    c.polyline("stiffness-ellipse", &m.all(&s.ellipse), STIFFNESS, 2)?;
    for (value, ends) in &s.axes {
        let pts = m.all(ends);
        if *value > 0.0 {
            c.polyline("eigen-direction", &pts, STIFFNESS, 1)?;
        } else {
            c.dashed("unstable-direction", &pts, WARNING, 3, 8, 5)?;
        }
    }
    let centre = m.px(&s.centre);
    let len = 0.45 * scene.size * m.scale;
    for (i, value, t, rot) in &s.unstable {
        let mut label_at = centre;
        if t.norm() > 0.0 {
            let end = (centre.0 + t.x * len, centre.1 - t.y * len);
            c.arrow("unstable-direction", centre, end, WARNING, 3.0, 12.0)?;
            label_at = end;
        }
        if rot.abs() > 0.2 {
            // An arc of 100° about the object origin, arrow head in the rotation sense.
            let r = 0.3 * scene.size * m.scale;
            let sign = rot.signum();
            let arc: Vec<Px> = (0..=24)
                .map(|j| {
                    let a = 0.3 + sign * 1.75 * j as f64 / 24.0;
                    (centre.0 + r * a.cos(), centre.1 - r * a.sin())
                })
                .collect();
            c.polyline("unstable-rotation", &arc[..arc.len() - 1], WARNING, 3)?;
            c.arrow(
                "unstable-rotation",
                arc[arc.len() - 3],
                arc[arc.len() - 1],
                WARNING,
                3.0,
                12.0,
            )?;
            label_at = arc[if sign > 0.0 { arc.len() - 1 } else { 0 }];
        }
        if labels {
            let dx = label_at.0 - centre.0;
            let shift = if dx >= 0.0 { 8.0 } else { -8.0 };
            c.text(
                "label",
                &format!("λ{} = {}", i + 1, fmt_num(*value)),
                (label_at.0 + shift, label_at.1 - 0.6 * fs as f64),
                fs - 2,
                WARNING,
                anchor_for(dx),
            )?;
        }
    }
    Ok(())
}

/// The unit pixel direction from `a` to `b`, times `sign` (zero when they coincide).
fn unit_px(a: Px, b: Px, sign: f64) -> Px {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = (dx * dx + dy * dy).sqrt();
    if n > 0.0 {
        (sign * dx / n, sign * dy / n)
    } else {
        (0.0, 0.0)
    }
}

/// Texts right of a point that lies right of its arrow, left otherwise.
fn anchor_for(dx: f64) -> Anchor {
    if dx >= 0.0 {
        Anchor::Left
    } else {
        Anchor::Right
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

fn legend_entries(
    grasp: &Grasp,
    analysis: Option<&GraspAnalysis>,
    scene: &Scene,
    notes: &Annotations,
    m: &MetricMap,
) -> Vec<LegendEntry> {
    let mut e = vec![
        LegendEntry::new(Swatch::Line(MECHANISM, 4), "link"),
        LegendEntry::new(Swatch::Joint, "revolute joint"),
    ];
    let has_prismatic = grasp
        .fingers
        .iter()
        .any(|f| f.joints.iter().any(|j| j.kind == JointKind::Prismatic));
    if has_prismatic {
        e.push(LegendEntry::new(Swatch::Slider, "prismatic joint"));
    }
    e.push(LegendEntry::new(
        Swatch::Line(MECHANISM_LIGHT, 4),
        "palm, finger bases",
    ));
    e.push(LegendEntry::new(Swatch::Tip, "fingertip"));
    let curvatures: Vec<String> = grasp
        .fingers
        .iter()
        .map(|f| fmt_num(f.contact.object_curvature))
        .collect();
    e.push(LegendEntry::new(
        Swatch::Line(OBJECT, 3),
        &format!("object surface, κ_o = {} 1/m", dedup_join(&curvatures)),
    ));
    e.push(LegendEntry::new(
        Swatch::Arrow(FRAME, 1.6),
        "contact frame Σ_Lfk (x, y)",
    ));
    // A force scale bar: a round number of newtons.
    let max_force = notes
        .forces
        .iter()
        .map(|(_, f)| f.norm())
        .fold(0.0, f64::max);
    if max_force > 0.0 {
        let unit = nice_floor(max_force);
        let px = unit * notes.force_scale * m.scale;
        e.push(LegendEntry::new(
            Swatch::ScaledArrow(FORCE, 3.5, px),
            &format!("contact force on object: {} N", fmt_num(unit)),
        ));
    } else {
        e.push(LegendEntry::new(
            Swatch::Arrow(FORCE, 3.5),
            "contact force (all zero)",
        ));
    }
    e.push(LegendEntry::new(Swatch::Com, "object centre of mass"));
    e.push(LegendEntry::new(
        Swatch::Arrow(GRAVITY, 2.5),
        "gravity direction",
    ));
    if let Some(s) = &notes.stiffness {
        let largest = s.axes.iter().map(|(v, _)| v.abs()).fold(0.0, f64::max);
        if largest > 0.0 {
            let unit = nice_floor(largest);
            e.push(LegendEntry::new(
                Swatch::ScaledLine(STIFFNESS, 2, unit * s.scale * m.scale),
                &format!("translational stiffness: {} N/m", fmt_num(unit)),
            ));
        }
        e.push(LegendEntry::new(
            Swatch::Dashed(WARNING),
            "unstable direction (λ ≤ 0)",
        ));
    }
    e.push(LegendEntry::text(""));
    e.push(LegendEntry::text(&format!(
        "object mass m_o = {} kg, |g| = {} m/s²",
        fmt_num(grasp.object.mass),
        fmt_num(grasp.gravity.norm())
    )));
    let _ = scene;
    if let Some(a) = analysis {
        e.push(LegendEntry::text(&format!(
            "verdict: {}",
            if a.stable() { "stable" } else { "unstable" }
        )));
        for i in 0..3 {
            let v = a.eigenvectors.column(i);
            let what = if v[2].abs() > 0.5 {
                "N·m/rad, mostly ζ"
            } else if v[0].abs() > v[1].abs() {
                "N/m, mostly x"
            } else {
                "N/m, mostly y"
            };
            e.push(LegendEntry::warn(
                &format!("λ{} = {} ({what})", i + 1, fmt_num(a.eigenvalues[i])),
                !(a.eigenvalues[i] > 0.0),
            ));
        }
        for (k, f) in a.fingers.iter().enumerate() {
            let name = grasp.fingers.get(k).map(|f| f.name.as_str()).unwrap_or("?");
            if f.condition.eigenvalues().is_empty() {
                e.push(LegendEntry::text(&format!(
                    "{name}: finger condition holds (no free finger motion)"
                )));
            } else {
                let cond = f.condition.min_eigenvalue();
                e.push(LegendEntry::warn(
                    &format!("{name}: finger condition {}", fmt_num(cond)),
                    !(cond > 0.0),
                ));
            }
        }
    }
    e
}

/// One value when all are equal, else all of them separated by commas.
fn dedup_join(values: &[String]) -> String {
    if values.windows(2).all(|w| w[0] == w[1]) {
        values.first().cloned().unwrap_or_default()
    } else {
        values.join(", ")
    }
}
