//! The closed periodic C² cubic spline through points p₀ … p_{n−1} with chord-length
//! parametrisation: knots u_{i+1} − u_i = h_i = |p_{i+1} − p_i| (closing from p_{n−1} to
//! p₀), on segment i with v = u − u_i ∈ [0, h_i]
//!
//! x(v) = p_i + b_i v + (M_i/2) v² + (M_{i+1} − M_i)/(6 h_i) v³,
//! b_i = (p_{i+1} − p_i)/h_i − h_i (2 M_i + M_{i+1})/6,
//!
//! where the second derivatives M solve the cyclic tridiagonal system (continuity of x')
//! h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1}
//!     = 6 ((p_{i+1} − p_i)/h_i − (p_i − p_{i−1})/h_{i−1}),  indices mod n,
//! solved by the Sherman–Morrison form of the Thomas algorithm (strictly diagonally dominant).

use nalgebra::Vector2;

use super::curve::Curve;
use super::quadrature::gauss_legendre;
use crate::se2::cross;

/// The spline's segments.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SplineCurve {
    /// u at the start of each segment, then the period (len n + 1).
    pub(crate) knots: Vec<f64>,
    /// Per segment: [p_i, b_i, M_i/2, (M_{i+1} − M_i)/(6 h_i)].
    pub(crate) coefficients: Vec<[Vector2<f64>; 4]>,
}

impl Curve for SplineCurve {
    fn period(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }
    #[inline]
    fn eval(&self, u: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let n = self.coefficients.len();
        let i = self.knots.partition_point(|&k| k <= u).clamp(1, n) - 1;
        let v = u - self.knots[i];
        let [p, b, c, d] = self.coefficients[i];
        (
            p + (b + (c + d * v) * v) * v,
            b + (c * 2.0 + d * (3.0 * v)) * v,
            c * 2.0 + d * (6.0 * v),
        )
    }
}

impl SplineCurve {
    /// The spline through `points` (≥ 3, consecutive points distinct: checked by the caller).
    pub(crate) fn new(points: &[Vector2<f64>]) -> SplineCurve {
        let n = points.len();
        let h: Vec<f64> = (0..n)
            .map(|i| (points[(i + 1) % n] - points[i]).norm())
            .collect();
        let slope: Vec<Vector2<f64>> = (0..n)
            .map(|i| (points[(i + 1) % n] - points[i]) / h[i])
            .collect();
        let rhs: Vec<Vector2<f64>> = (0..n)
            .map(|i| (slope[i] - slope[(i + n - 1) % n]) * 6.0)
            .collect();
        let sub: Vec<f64> = (0..n).map(|i| h[(i + n - 1) % n]).collect();
        let diag: Vec<f64> = (0..n).map(|i| 2.0 * (h[(i + n - 1) % n] + h[i])).collect();
        let sup: Vec<f64> = h.clone();
        let m = cyclic_tridiagonal(&sub, &diag, &sup, &rhs);
        let mut knots = Vec::with_capacity(n + 1);
        let mut u = 0.0;
        let mut coefficients = Vec::with_capacity(n);
        for i in 0..n {
            knots.push(u);
            u += h[i];
            let (mi, mj) = (m[i], m[(i + 1) % n]);
            coefficients.push([
                points[i],
                slope[i] - (mi * 2.0 + mj) * (h[i] / 6.0),
                mi * 0.5,
                (mj - mi) / (6.0 * h[i]),
            ]);
        }
        knots.push(u);
        SplineCurve {
            knots,
            coefficients,
        }
    }

    /// Signed area enclosed, ½ ∮ x × x' du (Gauss–Legendre, exact for these quintics).
    pub(crate) fn area(&self) -> f64 {
        (0..self.coefficients.len())
            .map(|i| {
                gauss_legendre(
                    &|u: f64| {
                        let (x, d, _) = self.eval(u);
                        0.5 * cross(&x, &d)
                    },
                    self.knots[i],
                    self.knots[i + 1],
                )
            })
            .sum()
    }

    /// Parameters u ∈ [u_i, u_{i+1}) on segment `i` where cross(direction, x(u)) = 0 and
    /// the point lies ahead on the ray (written to `out`, at most 3).
    pub(crate) fn ray_on_segment(
        &self,
        i: usize,
        direction: &Vector2<f64>,
        out: &mut [f64; 3],
    ) -> usize {
        let [p, b, c, d] = self.coefficients[i];
        // g(v) = cross(dir, x(v)) = g0 + g1 v + g2 v² + g3 v³.
        let g = [
            cross(direction, &p),
            cross(direction, &b),
            cross(direction, &c),
            cross(direction, &d),
        ];
        let h = self.knots[i + 1] - self.knots[i];
        // At the segment's end, the next segment's value at its start (the same point):
        // the two segments then agree on the sign there, so no crossing at a knot is lost
        // or counted twice.
        let next = self.coefficients[(i + 1) % self.coefficients.len()][0];
        let g_end = cross(direction, &next);
        let f = |v: f64| {
            if v == h {
                g_end
            } else {
                g[0] + (g[1] + (g[2] + g[3] * v) * v) * v
            }
        };
        // Split [0, h] at the roots of g' = g1 + 2 g2 v + 3 g3 v² so that g is monotone on each part.
        let mut cuts = [0.0, h, h, h];
        let mut nc = 1;
        let (qa, qb, qc) = (3.0 * g[3], 2.0 * g[2], g[1]);
        let push = |v: f64, cuts: &mut [f64; 4], nc: &mut usize| {
            if v > 0.0 && v < h {
                cuts[*nc] = v;
                *nc += 1;
            }
        };
        if qa != 0.0 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc > 0.0 {
                let r = disc.sqrt();
                let q = -0.5 * (qb + qb.signum() * r);
                let (r1, r2) = (q / qa, if q != 0.0 { qc / q } else { q / qa });
                let (r1, r2) = (r1.min(r2), r1.max(r2));
                push(r1, &mut cuts, &mut nc);
                push(r2, &mut cuts, &mut nc);
            }
        } else if qb != 0.0 {
            push(-qc / qb, &mut cuts, &mut nc);
        }
        cuts[nc] = h;
        cuts[..=nc].sort_by(f64::total_cmp);
        let mut count = 0;
        for w in 0..nc {
            let (mut lo, mut hi) = (cuts[w], cuts[w + 1]);
            let (flo, fhi) = (f(lo), f(hi));
            // Half-open [lo, hi): a root at the segment's end belongs to the next segment.
            let root = if flo == 0.0 {
                Some(lo)
            } else if (flo < 0.0) != (fhi < 0.0) && fhi != 0.0 {
                let rising = fhi > flo;
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if (f(mid) > 0.0) == rising {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                Some(0.5 * (lo + hi))
            } else {
                None
            };
            if let Some(v) = root {
                let x = p + (b + (c + d * v) * v) * v;
                if x.dot(direction) > 0.0 && (count == 0 || out[count - 1] != self.knots[i] + v) {
                    out[count] = self.knots[i] + v;
                    count += 1;
                }
            }
        }
        count
    }
}

/// Solves the cyclic tridiagonal system with rows sub[i] x_{i−1} + diag[i] x_i + sup[i]
/// x_{i+1} = rhs[i] (indices mod n, n ≥ 3) by Sherman–Morrison.
fn cyclic_tridiagonal(
    sub: &[f64],
    diag: &[f64],
    sup: &[f64],
    rhs: &[Vector2<f64>],
) -> Vec<Vector2<f64>> {
    let n = diag.len();
    let alpha = sup[n - 1]; // A[n−1][0]
    let beta = sub[0]; // A[0][n−1]
    let gamma = -diag[0];
    let mut b = diag.to_vec();
    b[0] -= gamma;
    b[n - 1] -= alpha * beta / gamma;
    let x = thomas(sub, &b, sup, rhs);
    let mut u = vec![Vector2::zeros(); n];
    u[0] = Vector2::new(gamma, gamma);
    u[n - 1] = Vector2::new(alpha, alpha);
    let z = thomas(sub, &b, sup, &u);
    (0..n)
        .map(|i| {
            let fx =
                (x[0].x + beta * x[n - 1].x / gamma) / (1.0 + z[0].x + beta * z[n - 1].x / gamma);
            let fy =
                (x[0].y + beta * x[n - 1].y / gamma) / (1.0 + z[0].y + beta * z[n - 1].y / gamma);
            Vector2::new(x[i].x - fx * z[i].x, x[i].y - fy * z[i].y)
        })
        .collect()
}

/// The Thomas algorithm for a (non-cyclic) tridiagonal system; sub[0] and sup[n−1] unused.
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![Vector2::zeros(); n];
    c[0] = sup[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for i in 1..n {
        let m = diag[i] - sub[i] * c[i - 1];
        c[i] = if i + 1 < n { sup[i] / m } else { 0.0 };
        d[i] = (rhs[i] - d[i - 1] * sub[i]) / m;
    }
    let mut x = d;
    for i in (0..n - 1).rev() {
        let next = x[i + 1];
        x[i] -= next * c[i];
    }
    x
}
