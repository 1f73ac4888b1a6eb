//! Pixel geometry of the pictures: positions, boxes, the estimated box of a text, and the
//! intersection tests that label placement and the tests of drawn footprints use.
//!
//! A text's box is estimated from its character count and font size (sans-serif glyphs
//! average under 0.5 em; the box uses 0.5 em per character and 0.85 em of height, plus
//! [`PAD`] on every side).

/// A pixel position (x right, y down).
pub(crate) type Px = (f64, f64);

/// An axis-aligned box in pixels: left, top, right, bottom.
pub(crate) type Rect = [f64; 4];

/// The box of `text` in `size` px fonts centred at `at`, padded by [`PAD`].
pub(crate) fn text_box(text: &str, size: u32, at: Px) -> Rect {
    let (hw, hh) = half_extent(text, size);
    [at.0 - hw, at.1 - hh, at.0 + hw, at.1 + hh]
}

/// Half the width and height of the box of `text` in `size` px fonts, [`PAD`] included.
pub(crate) fn half_extent(text: &str, size: u32) -> (f64, f64) {
    let chars = text.chars().count() as f64;
    let s = size as f64;
    (0.25 * s * chars + PAD, 0.425 * s + PAD)
}

/// An upper estimate of the average advance of a sans-serif glyph, in em (DejaVu Sans
/// and Liberation Sans average about 0.55 em over text; 0.62 leaves room for wide ones):
/// what texts that must fit a width are measured with.
pub(crate) const WIDE_EM: f64 = 0.62;

/// Free pixels kept around every label box.
pub(crate) const PAD: f64 = 2.0;

/// The bounding box (left, top, right, bottom) of `points`; the whole plane when one is
/// not finite, so the box never excludes what the exact tests would find.
pub(crate) fn bounds(points: &[Px]) -> Rect {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            return [
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
            ];
        }
        b = [b[0].min(p.0), b[1].min(p.1), b[2].max(p.0), b[3].max(p.1)];
    }
    b
}

/// Whether two boxes may share a point (edges included, as [`segment_meets`] counts
/// them): false only when one lies wholly beyond the other, so a box holding a NaN (an
/// overflowed label) goes on to the exact tests as before.
pub(crate) fn touch(a: &Rect, b: &Rect) -> bool {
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
        assert!(rects_meet(&r, &[9.0, 9.0, 12.0, 12.0]));
        assert!(!rects_meet(&r, &[10.5, 0.0, 12.0, 12.0]));
    }
}
