//! Smooth closed parametric curves x(u), u ∈ [0, U) periodic: the ellipse and the closed
//! cubic spline. What they share lives here: outline points from the derivatives, the arc
//! length table, and the closest point by sampling then Newton.

use nalgebra::Vector2;

use super::quadrature::ArcTable;
use super::OutlinePoint;
use crate::se2::cross;

/// A closed curve, counter-clockwise, with position and first two derivatives in `u`.
pub(crate) trait Curve {
    /// The period U.
    fn period(&self) -> f64;
    /// x(u), x'(u), x''(u) for u in [0, U).
    fn eval(&self, u: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>);
}

/// u wrapped into [0, U).
#[inline]
pub(crate) fn wrap(u: f64, period: f64) -> f64 {
    let w = u.rem_euclid(period);
    if w >= period {
        0.0
    } else {
        w
    }
}

/// Samples of the curve kept for the closest-point search, and its arc-length table.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CurveData {
    pub(crate) table: ArcTable,
    /// Parameters of the samples (increasing, from 0).
    pub(crate) sample_u: Vec<f64>,
    /// Points of the samples.
    pub(crate) sample_x: Vec<Vector2<f64>>,
    /// Longest chord between consecutive samples.
    pub(crate) chord: f64,
}

impl CurveData {
    /// `breaks`: the natural pieces of [0, U] (for the arc-length panels); `samples`
    /// points are spread evenly in u over each piece.
    pub(crate) fn new<C: Curve>(curve: &C, breaks: &[f64], per_piece: usize) -> CurveData {
        let speed = |u: f64| curve.eval(u).1.norm();
        let table = ArcTable::build(breaks, &speed);
        let mut sample_u = Vec::new();
        for w in breaks.windows(2) {
            for k in 0..per_piece {
                sample_u.push(w[0] + (w[1] - w[0]) * (k as f64) / (per_piece as f64));
            }
        }
        let sample_x: Vec<Vector2<f64>> = sample_u.iter().map(|&u| curve.eval(u).0).collect();
        let n = sample_x.len();
        let chord = (0..n)
            .map(|k| (sample_x[(k + 1) % n] - sample_x[k]).norm())
            .fold(0.0, f64::max);
        CurveData {
            table,
            sample_u,
            sample_x,
            chord,
        }
    }

    pub(crate) fn perimeter(&self) -> f64 {
        self.table.total()
    }

    /// The outline point at parameter `u`.
    pub(crate) fn point<C: Curve>(&self, curve: &C, u: f64) -> OutlinePoint {
        let u = wrap(u, curve.period());
        let (x, d1, d2) = curve.eval(u);
        let speed = d1.norm();
        let mut arc = self.table.length_at(u, &|v: f64| curve.eval(v).1.norm());
        let p = self.perimeter();
        if arc >= p {
            arc -= p;
        }
        OutlinePoint {
            point: x,
            normal: Vector2::new(d1.y, -d1.x) / speed,
            curvature: cross(&d1, &d2) / (speed * speed * speed),
            s: arc / p,
            arc_length: arc,
            corner: false,
        }
    }

    /// The parameter at arc length `arc` from the start.
    pub(crate) fn param_at<C: Curve>(&self, curve: &C, arc: f64) -> f64 {
        self.table.param_at(arc, &|v: f64| curve.eval(v).1.norm())
    }

    /// The parameter of the point of the curve closest to `p`: every local minimum of the
    /// sampled distance within one chord of the best sample is refined (golden section
    /// on the distance, then Newton on (x − p)·x' = 0), the nearest kept.
    pub(crate) fn closest<C: Curve>(&self, curve: &C, p: &Vector2<f64>) -> f64 {
        let n = self.sample_x.len();
        let d = |k: usize| (self.sample_x[k % n] - p).norm();
        let best = (0..n).map(d).fold(f64::INFINITY, f64::min);
        let period = curve.period();
        let mut result = (f64::INFINITY, 0.0);
        for k in 0..n {
            let dk = d(k);
            if dk > best + self.chord || dk > d(k + n - 1) || dk > d(k + 1) {
                continue;
            }
            let (lo, hi) = self.bracket(k, period);
            let u = refine_closest(curve, p, lo, hi);
            let du = (curve.eval(wrap(u, period)).0 - p).norm();
            if du < result.0 {
                result = (du, u);
            }
        }
        wrap(result.1, period)
    }

    /// The parameters of the samples before and after sample `k` (continued across the
    /// period's ends): the bracket of a local extremum found at sample `k`.
    fn bracket(&self, k: usize, period: f64) -> (f64, f64) {
        let n = self.sample_u.len();
        let lo = self.sample_u[(k + n - 1) % n];
        let lo = if k == 0 { lo - period } else { lo };
        let hi = if k + 1 == n {
            period
        } else {
            self.sample_u[k + 1]
        };
        (lo, hi)
    }

    /// Largest distance from the origin to the curve (samples refined by golden section).
    pub(crate) fn farthest<C: Curve>(&self, curve: &C) -> f64 {
        let n = self.sample_x.len();
        let r = |k: usize| self.sample_x[k % n].norm();
        let period = curve.period();
        let mut best: f64 = 0.0;
        for k in 0..n {
            if r(k) >= r(k + n - 1) && r(k) >= r(k + 1) {
                let (lo, hi) = self.bracket(k, period);
                let (_, v) = golden_max(&|u: f64| curve.eval(wrap(u, period)).0.norm(), lo, hi);
                best = best.max(v).max(r(k));
            }
        }
        best
    }
}

/// Golden-section steps that narrow a bracket to 1e-13 of its width: R^63 < 1e-13 in
/// exact arithmetic; the spare steps allow for rounding.
const GOLDEN_STEPS: usize = 80;

/// Golden-section search for the maximum of a unimodal `f` on [a, b]: (argmax, max),
/// bracket narrowed to 1e-13 of its width, or as far as [`GOLDEN_STEPS`] steps narrow
/// it: a bracket a few ulps wide at parameters far larger than its width stops
/// shrinking in floating point (found by the structured fuzz target: a spline with one
/// short chord among long ones searched forever).
pub(crate) fn golden_max<F: Fn(f64) -> f64>(f: &F, mut a: f64, mut b: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let width = b - a;
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_STEPS {
        if !(b - a > 1e-13 * width) {
            break;
        }
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - R * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd {
        (c, fc)
    } else {
        (d, fd)
    }
}

/// The local minimiser of |x(u) − p| in [lo, hi] (golden section, then Newton steps on
/// g(u) = (x − p)·x', kept inside the bracket).
fn refine_closest<C: Curve>(curve: &C, p: &Vector2<f64>, lo: f64, hi: f64) -> f64 {
    let period = curve.period();
    let (mut u, _) = golden_max(
        &|u: f64| -(curve.eval(wrap(u, period)).0 - p).norm_squared(),
        lo,
        hi,
    );
    for _ in 0..8 {
        let (x, d1, d2) = curve.eval(wrap(u, period));
        let r = x - p;
        let g = r.dot(&d1);
        let dg = d1.norm_squared() + r.dot(&d2);
        if !(dg > 0.0) {
            break;
        }
        let next = u - g / dg;
        if !(next >= lo && next <= hi) {
            break;
        }
        // Keep the step only while it reduces |g| (the distance itself no longer
        // resolves the steps near the minimum).
        let (xn, dn, _) = curve.eval(wrap(next, period));
        if (xn - p).dot(&dn).abs() >= g.abs() {
            break;
        }
        u = next;
    }
    u
}
