//! Label placement for the grasp picture: every label is set, after all the geometry, at
//! the first of its candidate positions where its box meets no other label, no drawn
//! element (links, joints, tips, arrows, frames, markers, the stiffness inset) and does
//! not leave the plot area.
//!
//! Candidates lie around the labelled point: the preferred direction first, then the
//! directions nearest to it, each at growing distances. A label's box is estimated from
//! its character count and font size ([`super::geometry`]).

use plotters::style::RGBColor;

use super::canvas::{Anchor, Canvas};
use super::geometry::{half_extent, rects_meet, Px, Rect};
use crate::error::Result;

/// A label to place: its text and style, the point it labels and where it would rather be.
#[derive(Clone, Debug)]
pub(crate) struct Label {
    pub(crate) text: String,
    /// Font size in pixels (as passed to [`Canvas::text`]).
    pub(crate) size: u32,
    pub(crate) colour: RGBColor,
    /// The labelled point (pixels).
    pub(crate) anchor: Px,
    /// Preferred direction from the anchor to the label (pixels, any length > 0).
    pub(crate) towards: Px,
    /// Distance in pixels from the anchor to the nearest edge of the box, at least.
    pub(crate) gap: f64,
}

/// Places and draws `labels` (class `label`) inside `area` (left, top, right, bottom).
/// Each label takes the first free candidate; when none is free, the one that meets the
/// fewest other labels, then the fewest drawn elements.
pub(crate) fn place_labels(c: &Canvas, area: Rect, labels: &[Label]) -> Result<()> {
    let mut taken: Vec<Rect> = Vec::new();
    for label in labels {
        let (hw, hh) = half_extent(&label.text, label.size);
        let mut best: Option<(usize, Px)> = None;
        for centre in candidates(label, hw, hh) {
            let r = [centre.0 - hw, centre.1 - hh, centre.0 + hw, centre.1 + hh];
            if r[0] < area[0] || r[1] < area[1] || r[2] > area[2] || r[3] > area[3] {
                continue;
            }
            // Covering another label is worse than touching a drawn element.
            let hits = 100 * taken.iter().filter(|t| rects_meet(t, &r)).count()
                + c.drawn.borrow().iter().filter(|(_, d)| d.meets(&r)).count();
            if best.is_none_or(|(h, _)| hits < h) {
                best = Some((hits, centre));
            }
            if hits == 0 {
                break;
            }
        }
        let at = best.map(|(_, p)| p).unwrap_or(label.anchor);
        taken.push([at.0 - hw, at.1 - hh, at.0 + hw, at.1 + hh]);
        c.text(
            "label",
            &label.text,
            at,
            label.size,
            label.colour,
            Anchor::Centre,
        )?;
    }
    Ok(())
}

/// Candidate centres: 16 directions ordered by their angle from the preferred one, at
/// seven distances.
fn candidates(label: &Label, hw: f64, hh: f64) -> Vec<Px> {
    let t = label.towards;
    let base = if t.0 == 0.0 && t.1 == 0.0 {
        0.0
    } else {
        t.1.atan2(t.0)
    };
    let mut dirs: Vec<(f64, Px)> = (0..16)
        .map(|j| {
            let a = base + std::f64::consts::TAU * j as f64 / 16.0;
            let off = (a - base + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            (off.abs(), (a.cos(), a.sin()))
        })
        .collect();
    dirs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let s = label.size as f64;
    let mut out = Vec::with_capacity(7 * dirs.len());
    for extra in [0.0, 0.8 * s, 1.8 * s, 3.0 * s, 4.5 * s, 6.5 * s, 9.0 * s] {
        for (_, (dx, dy)) in &dirs {
            // From the anchor to the box edge along (dx, dy), then to its centre.
            let to_edge = (hw / dx.abs().max(1e-9)).min(hh / dy.abs().max(1e-9));
            let d = label.gap + extra + to_edge;
            out.push((label.anchor.0 + dx * d, label.anchor.1 + dy * d));
        }
    }
    out
}

/// Positions per side of the grid [`least_crowded`] tries.
const GRID: usize = 13;

/// Free pixels [`least_crowded`] wants around a box.
const BOX_GAP: f64 = 3.0;

/// The top-left corner of a `size` (w, h) pixel box in `area`: of the positions on a
/// [`GRID`] × [`GRID`] grid over the area (6 px from its edges), the one that covers the
/// fewest drawn elements within [`BOX_GAP`] (never within 12 px of `avoid` when another
/// position can), nearest to a corner among equals; and whether it covers nothing and
/// keeps clear of `avoid`.
pub(super) fn least_crowded(
    c: &Canvas,
    area: [f64; 4],
    (w, h): (f64, f64),
    avoid: Option<[f64; 4]>,
) -> (Px, bool) {
    let margin = 6.0;
    let (x_lo, x_hi) = (
        area[0] + margin,
        (area[2] - margin - w).max(area[0] + margin),
    );
    let (y_lo, y_hi) = (
        area[1] + margin,
        (area[3] - margin - h).max(area[1] + margin),
    );
    let last = GRID - 1;
    let grid = (0..GRID).flat_map(|i| (0..GRID).map(move |j| (i, j)));
    let crowding = |(x, y): (f64, f64)| {
        let b = [x - BOX_GAP, y - BOX_GAP, x + w + BOX_GAP, y + h + BOX_GAP];
        // At least 12 px from `avoid`.
        let hidden = avoid
            .is_some_and(|a| rects_meet(&[a[0] - 12.0, a[1] - 12.0, a[2] + 12.0, a[3] + 12.0], &b));
        let covered = c.drawn.borrow().iter().filter(|(_, d)| d.meets(&b)).count();
        (hidden, covered)
    };
    grid.map(|(i, j)| {
        let p = (
            x_lo + (x_hi - x_lo) * i as f64 / last as f64,
            y_lo + (y_hi - y_lo) * j as f64 / last as f64,
        );
        let to_corner = i.min(last - i) + j.min(last - j);
        (crowding(p), to_corner, p)
    })
    .min_by_key(|(n, d, _)| (*n, *d))
    .map(|((hidden, covered), _, p)| (p, !hidden && covered == 0))
    .unwrap_or(((x_lo, y_lo), false))
}
