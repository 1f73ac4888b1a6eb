//! Arc length of a parametric curve by adaptive Gauss–Legendre panels.
//!
//! The arc length `L(u) = ∫ |x'(v)| dv` is tabulated at construction on panels chosen by
//! bisection until the 8-point Gauss–Legendre rule on a panel and on its two halves agree to
//! [`PANEL_TOLERANCE`] times the panel's share of the total length. Evaluation
//! (`length_at`, `param_at`) only reads the table: a binary search, one 8-point rule on a
//! partial panel, and for the inverse a safeguarded Newton iteration; nothing is allocated.
//!
//! Error bound, tested in `shape::tests` against the ellipse's perimeter by the AGM
//! (independent, quadratically convergent) and against composite Simpson sums: relative
//! error below 1e-13 of the perimeter for ellipses up to a/b = 1000 and for splines.

/// Nodes of the 8-point Gauss–Legendre rule on [−1, 1] (positive half; the rule is symmetric).
const NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// Weights belonging to [`NODES`].
const WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// A panel is accepted when the rule on it and on its halves differ by at most this times
/// the panel's share of the whole length (a relative accuracy per panel).
pub(crate) const PANEL_TOLERANCE: f64 = 1e-15;
/// Bisection depth at which a panel is accepted whatever the estimate (a guard for speeds
/// that are not smooth; never reached by the shapes here).
const MAX_DEPTH: u32 = 40;
/// Panels at which the table stops refining (every panel still open is accepted as it is):
/// a guard for speeds the rule cannot resolve anywhere, e.g. an outline so small that the
/// squares in |x'| are subnormal, which would otherwise bisect to [`MAX_DEPTH`] on every
/// panel (2^40 of them). Well-scaled shapes take far fewer (`shape::tests`).
pub(crate) const MAX_PANELS: usize = 1 << 14;

/// ∫_a^b f by the 8-point Gauss–Legendre rule (exact for polynomials of degree ≤ 15).
#[inline]
pub(crate) fn gauss_legendre<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64) -> f64 {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut sum = 0.0;
    for (x, w) in NODES.iter().zip(WEIGHTS.iter()) {
        sum += w * (f(mid - half * x) + f(mid + half * x));
    }
    sum * half
}

/// Cumulative arc length of a curve over a parameter interval, tabulated on panels.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ArcTable {
    /// Parameter at the panel boundaries, increasing; first = start, last = end.
    knots: Vec<f64>,
    /// Arc length from the start at each knot.
    cumulative: Vec<f64>,
}

impl ArcTable {
    /// Tabulates `speed` = |x'(u)| over the consecutive intervals `breaks[i]..breaks[i+1]`
    /// (at least two breaks; the curve's natural pieces, e.g. spline segments).
    pub(crate) fn build<F: Fn(f64) -> f64>(breaks: &[f64], speed: &F) -> ArcTable {
        let rough: f64 = breaks
            .windows(2)
            .map(|w| gauss_legendre(speed, w[0], w[1]))
            .sum();
        let span = breaks[breaks.len() - 1] - breaks[0];
        let mut knots = vec![breaks[0]];
        let mut cumulative = vec![0.0];
        for w in breaks.windows(2) {
            refine(
                speed,
                w[0],
                w[1],
                rough / span,
                0,
                &mut knots,
                &mut cumulative,
            );
        }
        ArcTable { knots, cumulative }
    }

    /// Total length.
    #[inline]
    pub(crate) fn total(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// Arc length from the start to parameter `u` (clamped into the table's interval).
    #[inline]
    pub(crate) fn length_at<F: Fn(f64) -> f64>(&self, u: f64, speed: &F) -> f64 {
        let last = self.knots.len() - 1;
        let u = u.clamp(self.knots[0], self.knots[last]);
        let i = self.knots.partition_point(|&k| k <= u).clamp(1, last) - 1;
        self.cumulative[i] + gauss_legendre(speed, self.knots[i], u)
    }

    /// The parameter at arc length `length` from the start (clamped into [0, total]):
    /// Newton on `L(u) − length` inside the panel, with bisection as a safeguard.
    pub(crate) fn param_at<F: Fn(f64) -> f64>(&self, length: f64, speed: &F) -> f64 {
        let last = self.knots.len() - 1;
        let length = length.clamp(0.0, self.total());
        let i = self
            .cumulative
            .partition_point(|&c| c <= length)
            .clamp(1, last)
            - 1;
        let (mut lo, mut hi) = (self.knots[i], self.knots[i + 1]);
        let (c0, c1) = (self.cumulative[i], self.cumulative[i + 1]);
        let target = length - c0;
        if c1 <= c0 || target == 0.0 {
            return lo;
        }
        let mut u = lo + (hi - lo) * (target / (c1 - c0));
        for _ in 0..60 {
            let f = gauss_legendre(speed, self.knots[i], u) - target;
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let v = speed(u);
            let step = f / v;
            let next = u - step;
            let next = if v > 0.0 && next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if (next - u).abs() <= 4.0 * f64::EPSILON * u.abs().max(hi - lo).max(f64::MIN_POSITIVE)
            {
                return next;
            }
            u = next;
        }
        u
    }
}

/// Appends the accepted panels of [a, b] to the table.
fn refine<F: Fn(f64) -> f64>(
    speed: &F,
    a: f64,
    b: f64,
    mean_speed: f64,
    depth: u32,
    knots: &mut Vec<f64>,
    cumulative: &mut Vec<f64>,
) {
    let mid = 0.5 * (a + b);
    let whole = gauss_legendre(speed, a, b);
    let halves = gauss_legendre(speed, a, mid) + gauss_legendre(speed, mid, b);
    let allowed = PANEL_TOLERANCE * mean_speed * (b - a);
    // A non-finite estimate (an outline so large that |x'| overflows) never settles: the
    // panel is taken, the length is not finite, and the shape is refused as too large.
    let settled = !(whole - halves).is_finite() || (whole - halves).abs() <= allowed;
    if settled || depth >= MAX_DEPTH || knots.len() >= MAX_PANELS {
        let c = cumulative[cumulative.len() - 1];
        knots.push(b);
        cumulative.push(c + whole);
    } else {
        refine(speed, a, mid, mean_speed, depth + 1, knots, cumulative);
        refine(speed, mid, b, mean_speed, depth + 1, knots, cumulative);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_is_exact_to_degree_15_and_not_16() {
        for k in 0..=15 {
            let exact = (1.0 - (-1.0_f64).powi(k + 1)) / f64::from(k + 1);
            let got = gauss_legendre(&|x: f64| x.powi(k), -1.0, 1.0);
            assert!((got - exact).abs() < 1e-15, "degree {k}: {got} vs {exact}");
        }
        let exact16 = 2.0 / 17.0;
        let got16 = gauss_legendre(&|x: f64| x.powi(16), -1.0, 1.0);
        assert!((got16 - exact16).abs() > 1e-6);
    }

    #[test]
    fn speeds_the_rule_cannot_resolve_end_in_bounded_tables() {
        // Overflowing: every estimate is NaN (inf - inf); a few panels, total not finite.
        let t = ArcTable::build(&[0.0, 1.0, 2.0], &|u: f64| {
            if u > 0.5 {
                f64::INFINITY
            } else {
                1.0
            }
        });
        assert!(t.knots.len() < 100, "{} knots", t.knots.len());
        assert!(!t.total().is_finite());
        let t = ArcTable::build(&[0.0, 1.0], &|_: f64| f64::NAN);
        assert_eq!(t.knots.len(), 2);
        // Noisy (no panel ever agrees with its halves): stops at MAX_PANELS (+ the
        // panels still open, at most one per level), not at 2^MAX_DEPTH.
        let noisy = |u: f64| 1.0 + 1e-3 * (1e9 * u).sin();
        let t = ArcTable::build(&[0.0, 1.0, 2.0], &noisy);
        assert!(t.knots.len() >= MAX_PANELS, "{} knots", t.knots.len());
        assert!(
            t.knots.len() <= MAX_PANELS + 2 * MAX_DEPTH as usize,
            "{} knots",
            t.knots.len()
        );
        assert!((t.total() - 2.0).abs() < 1e-2);
        assert!(t.knots.windows(2).all(|w| w[0] < w[1]) && t.knots[t.knots.len() - 1] == 2.0);
    }

    #[test]
    fn table_and_inverse_of_a_known_length_function() {
        // speed = 1 + u², L(u) = u + u³/3 on [0, 2].
        let speed = |u: f64| 1.0 + u * u;
        let t = ArcTable::build(&[0.0, 1.0, 2.0], &speed);
        for k in 0..=40 {
            let u = 2.0 * f64::from(k) / 40.0;
            let l = u + u * u * u / 3.0;
            assert!((t.length_at(u, &speed) - l).abs() < 1e-14);
            assert!((t.param_at(l, &speed) - u).abs() < 1e-14);
        }
    }
}
