//! Hatch patterns in pixel space: families of parallel lines on a fixed global lattice,
//! clipped to rectangles, so that the hatching of neighbouring rectangles lines up into
//! one continuous pattern.

use super::geometry::Px;
use super::geometry::Rect;

/// A hatch pattern: none, one family of parallel lines, or two crossed families.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Hatch {
    /// No lines.
    None,
    /// `/` lines (rising to the right).
    Forward,
    /// `\` lines.
    Backward,
    /// `-` lines.
    Horizontal,
    /// `|` lines.
    Vertical,
    /// `/` and `\` lines.
    Cross,
    /// `-` and `|` lines.
    Grid,
}

/// One family of parallel lines: the points with `a·x + b·y = c` for c on a lattice.
#[derive(Clone, Copy)]
enum Family {
    /// x + y = c.
    Forward,
    /// x − y = c.
    Backward,
    /// y = c.
    Horizontal,
    /// x = c.
    Vertical,
}

impl Hatch {
    fn families(self) -> &'static [Family] {
        match self {
            Hatch::None => &[],
            Hatch::Forward => &[Family::Forward],
            Hatch::Backward => &[Family::Backward],
            Hatch::Horizontal => &[Family::Horizontal],
            Hatch::Vertical => &[Family::Vertical],
            Hatch::Cross => &[Family::Forward, Family::Backward],
            Hatch::Grid => &[Family::Horizontal, Family::Vertical],
        }
    }

    /// The hatch segments inside `rect` (left, top, right, bottom), the lines `spacing`
    /// pixels apart along the axes (diagonal lines are then spacing/√2 apart).
    pub(crate) fn segments(self, rect: Rect, spacing: f64) -> Vec<[Px; 2]> {
        let [l, t, r, b] = rect;
        let mut out = Vec::new();
        let drawable = spacing > 0.0 && r > l && b > t && rect.iter().all(|v| v.is_finite());
        if !drawable {
            return out;
        }
        for family in self.families() {
            let (lo, hi) = match family {
                Family::Forward => (l + t, r + b),
                Family::Backward => (l - b, r - t),
                Family::Horizontal => (t, b),
                Family::Vertical => (l, r),
            };
            let first = (lo / spacing).floor() as i64;
            let last = (hi / spacing).ceil() as i64;
            for j in first..=last {
                let c = j as f64 * spacing;
                let segment = match family {
                    Family::Forward => {
                        let (x0, x1) = ((c - b).max(l), (c - t).min(r));
                        (x0 < x1).then_some([(x0, c - x0), (x1, c - x1)])
                    }
                    Family::Backward => {
                        let (x0, x1) = ((t + c).max(l), (b + c).min(r));
                        (x0 < x1).then_some([(x0, x0 - c), (x1, x1 - c)])
                    }
                    Family::Horizontal => (c > t && c < b).then_some([(l, c), (r, c)]),
                    Family::Vertical => (c > l && c < r).then_some([(c, t), (c, b)]),
                };
                out.extend(segment);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inside(p: Px, r: Rect) -> bool {
        p.0 >= r[0] - 1e-9 && p.0 <= r[2] + 1e-9 && p.1 >= r[1] - 1e-9 && p.1 <= r[3] + 1e-9
    }

    #[test]
    fn segments_stay_in_the_rectangle_and_line_up_across_neighbours() {
        let (a, b) = ([0.0, 0.0, 16.0, 16.0], [16.0, 0.0, 32.0, 16.0]);
        for hatch in [
            Hatch::Forward,
            Hatch::Backward,
            Hatch::Horizontal,
            Hatch::Vertical,
            Hatch::Cross,
            Hatch::Grid,
        ] {
            let (sa, sb) = (hatch.segments(a, 4.0), hatch.segments(b, 4.0));
            assert!(!sa.is_empty(), "{hatch:?}");
            for s in sa.iter().chain(&sb) {
                assert!(
                    inside(s[0], [0.0, 0.0, 32.0, 16.0]) && inside(s[1], [0.0, 0.0, 32.0, 16.0])
                );
            }
            // Every segment ending on the shared edge x = 16 is continued by one starting
            // there in the neighbour (the lattice is global).
            for s in sa
                .iter()
                .filter(|s| s[1].0 == 16.0 && s[1].1 > 0.0 && s[1].1 < 16.0)
            {
                assert!(
                    sb.iter().any(|t| t[0] == s[1] || t[1] == s[1]),
                    "{hatch:?}: {s:?}"
                );
            }
        }
        assert!(Hatch::None.segments(a, 4.0).is_empty());
        assert!(Hatch::Forward.segments(a, 0.0).is_empty());
        assert!(Hatch::Forward
            .segments([0.0, 0.0, f64::NAN, 1.0], 4.0)
            .is_empty());
        // 16 px square, 4 px apart: the `|` lines at x = 4, 8, 12.
        assert_eq!(Hatch::Vertical.segments(a, 4.0).len(), 3);
    }
}
