//! Label placement for the grasp picture: every label is set, after all the geometry, at
//! the first of its candidate positions where its box meets no other label, no drawn
//! element (links, joints, tips, arrows, frames, markers, the stiffness inset) and does
//! not leave the plot area.
//!
//! Candidates lie around the labelled point: the preferred direction first, then the
//! directions nearest to it, each at growing distances. A label's box is estimated from
//! its character count and font size (sans-serif glyphs average under 0.5 em; the box
//! uses 0.5 em per character and 0.85 em of height, plus [`PAD`] on every side).

use plotters::style::RGBColor;

use super::canvas::{Anchor, Canvas, Drawn, Px};
use crate::error::Result;

/// Free pixels kept around every label box.
pub(crate) const PAD: f64 = 2.0;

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

/// An axis-aligned box in pixels: left, top, right, bottom.
pub(crate) type Rect = [f64; 4];

/// The box of `text` in `size` px fonts centred at `at`, padded by [`PAD`].
pub(crate) fn text_box(text: &str, size: u32, at: Px) -> Rect {
    let (hw, hh) = half_extent(text, size);
    [at.0 - hw, at.1 - hh, at.0 + hw, at.1 + hh]
}

fn half_extent(text: &str, size: u32) -> (f64, f64) {
    let chars = text.chars().count() as f64;
    let s = size as f64;
    (0.25 * s * chars + PAD, 0.425 * s + PAD)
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

/// Whether two boxes may share a point (edges included, as [`segment_meets`] counts
/// them): false only when one lies wholly beyond the other, so a box holding a NaN (an
/// overflowed label) goes on to the exact tests as before.
fn touch(a: &Rect, b: &Rect) -> bool {
    !(a[0] > b[2] || b[0] > a[2] || a[1] > b[3] || b[1] > a[3])
}

/// Whether two boxes overlap.
pub(crate) fn rects_meet(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether the segment `p`–`q` meets the box `r` (Liang–Barsky clipping).
pub(crate) fn segment_meets(p: Px, q: Px, r: &Rect) -> bool {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [
        (-dx, p.0 - r[0]),
        (dx, r[2] - p.0),
        (-dy, p.1 - r[1]),
        (dy, r[3] - p.1),
    ] {
        if den == 0.0 {
            if num < 0.0 {
                return false;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Whether `p` lies inside the polygon `poly` (even-odd rule).
pub(crate) fn inside(poly: &[Px], p: Px) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            c = !c;
        }
    }
    c
}

impl Drawn {
    /// Whether this drawn element meets the box `r`.
    pub(crate) fn meets(&self, r: &Rect) -> bool {
        match self {
            // The bounding box first: an outline of 720 points is tested against every
            // candidate box of every label, and most candidates are far from most paths.
            Drawn::Path(pts, width, bounds) => {
                let grow = 0.5 * width;
                let r = [r[0] - grow, r[1] - grow, r[2] + grow, r[3] + grow];
                touch(bounds, &r)
                    && (pts.windows(2).any(|w| segment_meets(w[0], w[1], &r))
                        || (pts.len() == 1 && segment_meets(pts[0], pts[0], &r)))
            }
            Drawn::Area(pts, bounds) => {
                let n = pts.len();
                touch(bounds, r)
                    && ((0..n).any(|i| segment_meets(pts[i], pts[(i + 1) % n], r))
                        || inside(pts, (0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]))))
            }
            Drawn::Disc(c, radius) => {
                // max/min, not clamp: a non-finite rectangle (an overflowing label
                // position) must not panic; it meets nothing it should not.
                let x = c.0.max(r[0]).min(r[2]);
                let y = c.1.max(r[1]).min(r[3]);
                (x - c.0).powi(2) + (y - c.1).powi(2) <= radius * radius
            }
            Drawn::Box(b) => rects_meet(b, r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_predicates() {
        let r = [0.0, 0.0, 10.0, 10.0];
        assert!(segment_meets((-5.0, 5.0), (15.0, 5.0), &r));
        assert!(segment_meets((2.0, 2.0), (3.0, 3.0), &r));
        assert!(!segment_meets((-5.0, -1.0), (15.0, -1.0), &r));
        assert!(!segment_meets((11.0, -5.0), (20.0, 5.0), &r));
        let square = [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0), (20.0, 30.0)];
        assert!(inside(&square, (25.0, 25.0)));
        assert!(!inside(&square, (15.0, 25.0)));
        assert!(Drawn::Disc((12.0, 5.0), 2.5).meets(&r));
        assert!(!Drawn::Disc((13.0, 13.0), 3.0).meets(&r));
        // A label rectangle that overflowed (hypothesis: force_scale = 5.6e306 made a force
        // label's position inf, its rectangle NaN): no panic.
        let nan = [f64::NAN, f64::NAN, f64::NAN, f64::NAN];
        let _ = Drawn::Disc((1.0, 1.0), 1.0).meets(&nan);
        let _ = Drawn::Disc((1.0, 1.0), 1.0).meets(&[f64::INFINITY, 0.0, f64::NEG_INFINITY, 1.0]);
        assert!(rects_meet(&r, &[9.0, 9.0, 12.0, 12.0]));
        assert!(!rects_meet(&r, &[10.5, 0.0, 12.0, 12.0]));
    }
}
