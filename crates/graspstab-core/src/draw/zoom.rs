//! The zoom inset of the grasp picture: the object, its contacts, contact frames, forces,
//! centre of mass and gravity drawn again, magnified, in a framed box of the plot area
//! with its own scale bar (see [`super::Zoom`] for when it is drawn).

use plotters::style::WHITE;

use super::canvas::{Anchor, Canvas, Drawn};
use super::grasp_layers::{draw_layers, Annotations};
use super::labels::{least_crowded, place_labels};
use super::palette::{GRID_FRAME, MECHANISM};
use super::scene::{Bounds, MetricMap, Point, Scene};
use super::{fmt_num, nice_floor, DrawOptions, Zoom};
use crate::error::Result;
use crate::model::Grasp;

/// Magnification from which [`Zoom::Auto`] draws the inset.
pub(super) const AUTO_MAGNIFICATION: f64 = 2.0;

/// The largest share of the plot area's width and height the inset takes.
const MAX_SHARE: f64 = 0.5;

/// What the zoom inset shows and how large it is.
#[derive(Clone, Debug)]
pub(super) struct ZoomPlan {
    /// The metres shown (centred on the object region).
    pub(super) view: Bounds,
    /// Inset pixels per metre.
    pub(super) scale: f64,
    /// The inset's width and height (pixels).
    pub(super) size: (f64, f64),
    /// Inset scale over the overview's scale.
    pub(super) magnification: f64,
}

/// The object region (metres): the object (outline, or its surfaces near the contacts),
/// the contacts with their frames, the force arrows, the centre of mass with the gravity
/// arrow, and the fingertip outline within half the scene size of each contact; padded
/// by a tenth of its larger side.
pub(super) fn object_region(scene: &Scene, notes: &Annotations) -> Bounds {
    let mut b = Bounds::empty();
    b.add_all(&scene.outline);
    b.add(&scene.com);
    for f in &scene.fingers {
        let o = f.contact_frame.translation();
        b.add_all(&f.object_surface);
        for axis in [nalgebra::Vector2::x(), nalgebra::Vector2::y()] {
            b.add(&(o + 0.3 * scene.size * f.contact_frame.transform_vector(&axis)));
        }
        b.add_all(f.tip.iter().filter(|p| (*p - o).norm() <= 0.5 * scene.size));
    }
    for (c, f) in &notes.forces {
        b.add(c);
        b.add(&(c + notes.force_scale * f));
    }
    if let Some(g) = &notes.gravity {
        b.add_all(g);
    }
    if b.is_empty() {
        return b;
    }
    let span = b.max - b.min;
    let pad = 0.1 * span.x.max(span.y).max(1e-9);
    b.min -= Point::repeat(pad);
    b.max += Point::repeat(pad);
    b
}

/// The zoom inset for a plot `area` drawn at `overview_scale` pixels per metre, when
/// `options.zoom` asks for it: [`Zoom::On`] always, [`Zoom::Auto`] when it magnifies the
/// object region at least [`AUTO_MAGNIFICATION`] times, [`Zoom::Off`] never.
///
/// The inset takes at most half the plot area's width and height: the object region at
/// one scale with 2.5 font sizes of room for labels on every side (at least 14 × 8 font
/// sizes, for its caption and scale bar).
pub(super) fn plan(
    options: &DrawOptions,
    scene: &Scene,
    notes: &Annotations,
    overview_scale: f64,
    area: [f64; 4],
) -> Option<ZoomPlan> {
    if options.zoom == Zoom::Off {
        return None;
    }
    let region = object_region(scene, notes);
    if region.is_empty() {
        return None;
    }
    let span = region.max - region.min;
    let (w_max, h_max) = (
        MAX_SHARE * (area[2] - area[0]),
        MAX_SHARE * (area[3] - area[1]),
    );
    // Room for the labels around the region: 2.5 font sizes on every side.
    let fs = options.font_size as f64;
    let room = 2.5 * fs;
    let scale = ((w_max - 2.0 * room) / span.x).min((h_max - 2.0 * room) / span.y);
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let w = (span.x * scale + 2.0 * room).max(14.0 * fs);
    let h = (span.y * scale + 2.0 * room).max(8.0 * fs);
    let centre = 0.5 * (region.min + region.max);
    let half = Point::new(0.5 * w / scale, 0.5 * h / scale);
    let magnification = scale / overview_scale;
    let wanted = match options.zoom {
        Zoom::On => true,
        Zoom::Auto => magnification >= AUTO_MAGNIFICATION,
        Zoom::Off => false,
    };
    wanted.then_some(ZoomPlan {
        view: Bounds {
            min: centre - half,
            max: centre + half,
        },
        scale,
        size: (w, h),
        magnification,
    })
}

/// Draws the zoom inset (classes `zoom-inset`, `zoom-inset-fill`, `zoom-region` for the
/// dashed box of the overview it magnifies, `zoom-caption`, `zoom-scale-bar`, and every
/// layer again as `zoom-{class}`, clipped to the inset) with the labels of the contacts;
/// returns the inset's box (pixels: left, top, right, bottom) and whether it covers no
/// drawn element of the overview.
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_zoom(
    c: &Canvas,
    m: &MetricMap,
    plan: &ZoomPlan,
    grasp: &Grasp,
    scene: &Scene,
    notes: &Annotations,
    options: &DrawOptions,
    area: [f64; 4],
) -> Result<([f64; 4], bool)> {
    let fs = options.font_size;
    // The magnified region, marked in the overview.
    let (a, b) = (
        m.px(&plan.view.min),
        m.px(&Point::new(plan.view.max.x, plan.view.max.y)),
    );
    let marked = [a.0, b.1, b.0, a.1];
    let corners = |r: [f64; 4]| {
        vec![
            (r[0], r[1]),
            (r[2], r[1]),
            (r[2], r[3]),
            (r[0], r[3]),
            (r[0], r[1]),
        ]
    };
    c.dashed("zoom-region", &corners(marked), GRID_FRAME, 1, 5, 4)?;
    let ((x, y), free) = least_crowded(c, area, plan.size, Some(marked));
    let rect = [x, y, x + plan.size.0, y + plan.size.1];
    // The inset's own drawn elements are what its labels keep clear of; the overview's
    // are set aside meanwhile (the inset covers them).
    let overview = std::mem::take(&mut *c.drawn.borrow_mut());
    let frame = corners(rect);
    c.polygon("zoom-inset-fill", &frame[..4], WHITE, 1.0)?;
    let zm = MetricMap {
        x0: plan.view.min.x,
        y0: plan.view.min.y,
        scale: plan.scale,
        left: rect[0],
        bottom: rect[3],
    };
    c.tagger.set_zoom(true);
    let layers = draw_layers(c, &zm, grasp, scene, notes, options);
    c.tagger.set_zoom(false);
    let (labels, _names) = layers?;
    c.polyline("zoom-inset", &frame, GRID_FRAME, 1)?;
    // Caption (top left) and scale bar (bottom left).
    let pad = 0.6 * fs as f64;
    let caption = format!(
        "zoom ×{}",
        fmt_num((plan.magnification * 10.0).round() / 10.0)
    );
    c.text(
        "zoom-caption",
        &caption,
        (rect[0] + pad, rect[1] + pad + 0.5 * fs as f64),
        fs - 2,
        MECHANISM,
        Anchor::Left,
    )?;
    let bar = nice_floor(0.3 * plan.size.0 / plan.scale);
    let bar_px = bar * plan.scale;
    let (bx, by) = (rect[0] + pad, rect[3] - pad);
    c.polyline(
        "zoom-scale-bar",
        &[
            (bx, by - 4.0),
            (bx, by),
            (bx + bar_px, by),
            (bx + bar_px, by - 4.0),
        ],
        MECHANISM,
        2,
    )?;
    let bar_text = if bar < 1.0 {
        format!("{} mm", fmt_num(bar * 1e3))
    } else {
        format!("{} m", fmt_num(bar))
    };
    c.text(
        "zoom-caption",
        &bar_text,
        (bx + bar_px + 0.4 * fs as f64, by - 0.5 * fs as f64),
        fs - 2,
        MECHANISM,
        Anchor::Left,
    )?;
    let inner = [rect[0] + 1.0, rect[1] + 1.0, rect[2] - 1.0, rect[3] - 1.0];
    place_labels(c, inner, &labels)?;
    let mut drawn = c.drawn.borrow_mut();
    *drawn = overview;
    drawn.push(("zoom-inset", Drawn::Box(rect)));
    Ok((rect, free))
}
