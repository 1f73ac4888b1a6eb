//! The ellipse x(t) = (a cos t, b sin t): closed forms for the point, the normal, the
//! curvature κ(t) = ab/(a² sin² t + b² cos² t)^{3/2} and the ray; the arc length from the
//! adaptive Gauss–Legendre table of `quadrature` (its error bound is tested against the
//! perimeter by the arithmetic-geometric mean).

use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::curve::{Curve, CurveData};

/// The ellipse's parametrisation (t is the eccentric anomaly).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EllipseCurve {
    pub(crate) a: f64,
    pub(crate) b: f64,
}

impl Curve for EllipseCurve {
    fn period(&self) -> f64 {
        TAU
    }
    #[inline]
    fn eval(&self, t: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let (s, c) = t.sin_cos();
        let x = Vector2::new(self.a * c, self.b * s);
        (x, Vector2::new(-self.a * s, self.b * c), -x)
    }
}

impl EllipseCurve {
    /// The curve data: arc-length panels on the four quadrants, 64 samples per quadrant.
    pub(crate) fn data(&self) -> CurveData {
        CurveData::new(self, &[0.0, FRAC_PI_2, PI, 3.0 * FRAC_PI_2, TAU], 64)
    }

    /// The parameter t where the ray at polar angle `phi` crosses the ellipse.
    pub(crate) fn ray(&self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        // Point τ(c, s) with (τc/a)² + (τs/b)² = 1; t = atan2(y/b, x/a) is independent of τ.
        (s / self.b).atan2(c / self.a)
    }
}

/// Perimeter of the ellipse by the arithmetic-geometric mean (Gauss–Kummer):
/// P = 2π/M(a, b) · (a² − Σ_{n≥0} 2^{n−1} c_n²), c₀² = a² − b², c_{n+1} = (a_n − b_n)/2.
/// Converges quadratically; the independent reference for the quadrature's error bound.
#[cfg(test)]
pub(crate) fn perimeter_agm(a: f64, b: f64) -> f64 {
    let (mut an, mut bn) = (a, b);
    let mut sum = 0.5 * (a * a - b * b);
    let mut power = 0.5;
    for _ in 0..64 {
        let c = 0.5 * (an - bn);
        let next_a = 0.5 * (an + bn);
        bn = (an * bn).sqrt();
        an = next_a;
        power *= 2.0;
        sum += power * c * c;
        if c.abs() <= f64::EPSILON * an {
            break;
        }
    }
    2.0 * PI / an * (a * a - sum)
}
