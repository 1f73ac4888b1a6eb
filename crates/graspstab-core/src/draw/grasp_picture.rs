//! The grasp picture: mechanism, object surfaces, contact frames and forces, centre of
//! mass, gravity and (optionally) the translational stiffness ellipse.

use nalgebra::Vector2;
use plotters::prelude::*;

use super::canvas::{Anchor, Canvas};
use super::geometry::WIDE_EM;
use super::grasp_layers::{draw_layers, Annotations};
use super::grasp_legend::legend_entries;
use super::labels::place_labels;
use super::legend::draw_legend_within;
use super::palette::{GRID_BOLD, GRID_LIGHT};
use super::scene::{Bounds, MetricMap, Point, Scene};
use super::stiffness::{draw_stiffness, stiffness_shape};
use super::tagged::{apply_tags, TaggedSvg, Tagger};
use super::zoom::{draw_zoom, ZoomPlan};
use super::{
    draw_error, fmt_num, magnitude, set_display_size, tick_label, xml_escape, DrawOptions,
    SUPERSAMPLE,
};
use crate::analysis::GraspAnalysis;
use crate::error::{GraspError, Result};
use crate::model::Grasp;

/// Draws `grasp` as an SVG document (metres, base frame, equal scales on both axes).
///
/// With `analysis` the title shows the verdict; with `options.stiffness` (needs
/// `analysis`) the translational 2×2 block of H is drawn as the ellipse
/// `{K u : |u| = 1}` about the object origin (semi-axes |eigenvalue|, N/m), its axes in
/// teal when positive and red (dashed) when not, and every non-positive eigenvalue of the
/// full H as a red arrow along its translational part and a red arc for its rotational
/// part — all in an inset (class `stiffness-inset`) at its own scale (the legend's scale
/// bar), where it covers no drawn element (it shrinks, and the extent of the picture
/// grows, until there is such a place).
///
/// Labels (class `label`: force magnitudes, every tip radius, the contact frames' y
/// axes, gravity, finger names, unstable eigenvalues) are placed after all the geometry,
/// each where its box meets no other label and no drawn element.
///
/// The SVG is `options.width` × `options.height` pixels; the root element's
/// `data-plot-area` gives the plot area in those pixels (left top right bottom) and
/// `data-extent` the metres it shows (x_min x_max y_min y_max).
///
/// The drawn elements carry these `class` attributes: `palm`, `palm-hatch`, `base`,
/// `base-stem`, `link` (one polyline per link), `joint` (one outline per joint: a circle
/// for a revolute joint, a slider rectangle for a prismatic one), `joint-fill`, `tip`,
/// `tip-fill`, `tip-radius`, `object-fill`, `object-surface` (one per contact),
/// `contact-frame` (two arrows per contact), `force-arrow` (one per contact), `com`,
/// `gravity-arrow`, `stiffness-ellipse`, `eigen-direction`, `unstable-direction`,
/// `unstable-rotation`, `stiffness-inset`, `stiffness-inset-fill`, `inset-origin`, `label`, `title`, `legend`, `axis`.
///
/// With the zoom inset ([`DrawOptions::zoom`], [`super::Zoom`]): `zoom-inset`,
/// `zoom-inset-fill`, `zoom-region` (the dashed box it magnifies), `zoom-caption` (its
/// magnification and scale-bar texts), `zoom-scale-bar`, and the grasp's layers again
/// as `zoom-link`, `zoom-force-arrow`, `zoom-contact-frame`, … (`zoom-` and the class
/// above), clipped to the inset by `clip-path="url(#zoom-clip)"`; the contacts' labels are
/// then in the inset.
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
    // The stiffness ellipse is drawn in an inset, at its own scale: not in the bounds.
    // The insets take free room in the plot area; when there is none, the extent grows
    // (by a quarter of the scene's larger span on every side, up to ROOM_TRIES times).
    let span = bounds.max - bounds.min;
    let step = 0.25 * span.x.max(span.y);
    let mut tries = 0;
    loop {
        let (svg, free) = render(grasp, analysis, options, &scene, &notes, &bounds)?;
        if free || tries == ROOM_TRIES {
            return Ok(svg);
        }
        tries += 1;
        bounds.min -= Point::repeat(step);
        bounds.max += Point::repeat(step);
    }
}

/// How many times [`grasp_svg`] grows the extent to make room for the insets.
const ROOM_TRIES: usize = 3;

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
    // |f| by hypot (finite while the components are below about 1.3e308), and at most
    // the largest finite number, so that an overflowing force gives a finite scale and
    // the other arrows stay drawn to it.
    let max_force = forces
        .iter()
        .map(|(_, f)| magnitude(f).min(f64::MAX))
        .fold(0.0, f64::max);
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
) -> Result<(String, bool)> {
    let tagger = Tagger::default();
    let mut buf = String::new();
    let fs = options.font_size;
    let font = "sans-serif";
    // Display pixels are multiplied by k for the backend (see `SUPERSAMPLE`).
    let k = SUPERSAMPLE;
    let kf = k as f64;
    let (plot_area, extent, insets);
    {
        let size = (k * options.width, k * options.height);
        let backend = TaggedSvg::new(&mut buf, size, tagger.clone());
        let root = backend.into_drawing_area();
        tagger.set(None);
        root.fill(&WHITE).map_err(draw_error)?;
        let title_h = (2.2 * fs as f64).round();
        let (_, body) = root.split_vertically((title_h * kf) as u32);
        let (left, _) = body.split_horizontally(k * (options.width - options.legend_width));
        let canvas = Canvas {
            area: &root,
            tagger: tagger.clone(),
            font,
            k: kf,
            drawn: Default::default(),
        };
        let title = options
            .title
            .clone()
            .unwrap_or_else(|| default_title(grasp, analysis));
        // 1.3 times the font size, smaller when the title would not fit the width.
        let chars = title.chars().count().max(1) as f64;
        let fitting = (options.width as f64 - 16.0) / (WIDE_EM * chars);
        let title_size = (1.3 * fs as f64).min(fitting).floor().max(6.0) as u32;
        canvas.text(
            "title",
            &title,
            (0.5 * options.width as f64, 0.55 * title_h),
            title_size,
            BLACK,
            Anchor::Centre,
        )?;
        let builder = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
            ChartBuilder::on(&left)
                .margin(10 * k)
                .margin_top(4 * k)
                .x_label_area_size(k * (2 * fs + 14))
                .y_label_area_size(k * (3 * fs + 28))
                .build_cartesian_2d(x, y)
                .map_err(draw_error)
        };
        let probe = builder(0.0..1.0, 0.0..1.0)?;
        let (xr, yr) = probe.plotting_area().get_pixel_range();
        drop(probe);
        // The plot area in display pixels.
        let area = [
            xr.start as f64 / kf,
            yr.start as f64 / kf,
            xr.end as f64 / kf,
            yr.end as f64 / kf,
        ];
        let (w, h) = (area[2] - area[0], area[3] - area[1]);
        let (x0, y0, scale) = fit(bounds, w, h);
        let (x1, y1) = (x0 + w / scale, y0 + h / scale);
        let mut chart = builder(x0..x1, y0..y1)?;
        let step = (x1 - x0).max(y1 - y0) / 8.0;
        let fmt_x = move |v: &f64| tick_label(*v, step, (x0, x1));
        let fmt_y = move |v: &f64| tick_label(*v, step, (y0, y1));
        tagger.set(Some("axis"));
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&fmt_x)
            .y_label_formatter(&fmt_y)
            .label_style((font, k * (fs - 2)))
            .axis_desc_style((font, k * fs))
            .bold_line_style(GRID_BOLD.stroke_width(k))
            .light_line_style(GRID_LIGHT.stroke_width(k))
            .axis_style(BLACK.stroke_width(k))
            .set_tick_mark_size(LabelAreaPosition::Left, 5 * k as i32)
            .set_tick_mark_size(LabelAreaPosition::Bottom, 5 * k as i32)
            .max_light_lines(4)
            .draw()
            .map_err(draw_error)?;
        let map = MetricMap {
            x0,
            y0,
            scale,
            left: area[0],
            bottom: area[3],
        };
        plot_area = area;
        extent = [x0, x1, y0, y1];
        let zoom = super::zoom::plan(options, scene, notes, scale, area);
        insets = draw_grasp(
            &canvas,
            &map,
            grasp,
            scene,
            notes,
            options,
            area,
            zoom.as_ref(),
        )?;
        let entries = legend_entries(grasp, analysis, scene, notes, &map, insets.stiffness_side);
        let legend_x = (options.width - options.legend_width) as f64;
        draw_legend_within(
            &canvas,
            (legend_x + 8.0, title_h + 8.0),
            (
                options.legend_width as f64 - 16.0,
                options.height as f64 - title_h - 16.0,
            ),
            fs,
            &entries,
        )?;
        root.present().map_err(draw_error)?;
    }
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
    let clip = insets.zoom.map(|r: [f64; 4]| r.map(|v| v * kf));
    let svg = apply_tags(&buf, &tagger.take(), &attrs, clip)?;
    Ok((
        set_display_size(&svg, (options.width, options.height)),
        insets.free,
    ))
}

/// What [`draw_grasp`] placed: the zoom inset's box, the stiffness inset's side (pixels),
/// and whether both insets cover no drawn element.
struct Insets {
    zoom: Option<[f64; 4]>,
    stiffness_side: Option<f64>,
    free: bool,
}

/// Draws everything of the grasp inside the plot area: the layers, the zoom inset around
/// the object when `zoom` plans one (it then carries the labels of the contacts), the
/// stiffness inset, and the labels.
#[allow(clippy::too_many_arguments)]
fn draw_grasp(
    c: &Canvas,
    m: &MetricMap,
    grasp: &Grasp,
    scene: &Scene,
    notes: &Annotations,
    options: &DrawOptions,
    area: [f64; 4],
    zoom: Option<&ZoomPlan>,
) -> Result<Insets> {
    let fs = options.font_size;
    let (contact_labels, mut labels) = draw_layers(c, m, grasp, scene, notes, options)?;
    let (inset, mut free) = match zoom {
        Some(plan) => {
            let (rect, free) = draw_zoom(c, m, plan, grasp, scene, notes, options, area)?;
            (Some(rect), free)
        }
        None => {
            // Labels are placed last, clear of everything drawn (see `labels`).
            labels.splice(0..0, contact_labels);
            (None, true)
        }
    };
    let mut stiffness_side = None;
    if let Some(s) = &notes.stiffness {
        let (side, clear) = draw_stiffness(c, s, scene, fs, area, options.labels, inset)?;
        stiffness_side = Some(side);
        free &= clear;
    }
    place_labels(c, area, &labels)?;
    Ok(Insets {
        zoom: inset,
        stiffness_side,
        free,
    })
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
