//! Shapes against closed forms, finite differences of their own outline, independent
//! quadrature and brute-force searches over dense samples.

use super::curve::Curve;
use super::*;
use crate::se2::OMEGA;
use std::f64::consts::TAU;

fn shapes() -> Vec<(&'static str, Shape)> {
    vec![
        ("circle", Shape::circle(0.03).unwrap()),
        ("ellipse", Shape::ellipse(0.04, 0.015).unwrap()),
        ("flat ellipse", Shape::ellipse(0.05, 0.002).unwrap()),
        ("stadium", Shape::stadium(0.02, 0.01).unwrap()),
        (
            "rounded rectangle",
            Shape::rectangle(0.04, 0.02, 0.004).unwrap(),
        ),
        (
            "sharp rectangle",
            Shape::rectangle(0.04, 0.02, 0.0).unwrap(),
        ),
        (
            "rounded triangle",
            Shape::polygon(&[[0.03, -0.01], [0.0, 0.03], [-0.02, -0.015]], 0.003).unwrap(),
        ),
        ("rounded L", Shape::polygon(&l_shape(), 0.002).unwrap()),
        ("sharp L", Shape::polygon(&l_shape(), 0.0).unwrap()),
        ("convex spline", Shape::spline(&oval()).unwrap()),
        ("bean spline", Shape::spline(&bean()).unwrap()),
    ]
}

fn l_shape() -> Vec<[f64; 2]> {
    vec![
        [-0.01, -0.01],
        [0.03, -0.01],
        [0.03, 0.005],
        [0.005, 0.005],
        [0.005, 0.03],
        [-0.01, 0.03],
    ]
}

fn oval() -> Vec<[f64; 2]> {
    (0..7)
        .map(|k| {
            let t = TAU * f64::from(k) / 7.0;
            [0.03 * t.cos(), 0.02 * t.sin() + 0.003 * (2.0 * t).cos()]
        })
        .collect()
}

/// A kidney bean: concave around the top.
fn bean() -> Vec<[f64; 2]> {
    vec![
        [0.03, 0.0],
        [0.025, 0.015],
        [0.01, 0.02],
        [0.0, 0.012],
        [-0.01, 0.02],
        [-0.025, 0.015],
        [-0.03, 0.0],
        [-0.02, -0.015],
        [0.0, -0.02],
        [0.02, -0.015],
    ]
}

/// The outline sampled densely by `at_s` (corners skipped).
fn dense(shape: &Shape, n: usize) -> Vec<OutlinePoint> {
    (0..n)
        .filter_map(|k| shape.at_s(k as f64 / n as f64).ok())
        .collect()
}

#[test]
fn circle_against_closed_forms() {
    let r = 0.03;
    let c = Shape::circle(r).unwrap();
    assert_eq!(c.perimeter(), TAU * r);
    assert_eq!(c.size(), r);
    for k in 0..100 {
        let s = f64::from(k) / 100.0;
        let p = c.at_s(s).unwrap();
        let t = TAU * s;
        let radial = Vector2::new(t.cos(), t.sin());
        assert!((p.point - radial * r).norm() < 2e-15 * r);
        assert!((p.normal - radial).norm() < 1e-15);
        assert!((p.curvature - 1.0 / r).abs() < 1e-12);
        assert!((p.arc_length - r * t).abs() < 1e-16);
        let q = c.at_angle(t - TAU * (t / TAU).round()).unwrap();
        assert!((q.point - p.point).norm() < 2e-15 * r, "s {s}");
        assert!((q.s - s).abs() < 1e-14 || (q.s - s).abs() > 1.0 - 1e-14);
    }
}

#[test]
fn ellipse_against_closed_forms() {
    let (a, b) = (0.04, 0.015);
    let e = Shape::ellipse(a, b).unwrap();
    for k in 0..360 {
        let phi = TAU * f64::from(k) / 360.0 - PI;
        let p = e.at_angle(phi).unwrap();
        // Eccentric anomaly of the point, then the closed forms.
        let t = (p.point.y / b).atan2(p.point.x / a);
        let (st, ct) = t.sin_cos();
        assert!((p.point - Vector2::new(a * ct, b * st)).norm() < 2e-15 * a);
        assert!(crate::se2::cross(&Vector2::new(phi.cos(), phi.sin()), &p.point).abs() < 2e-15 * a);
        let kappa = a * b / (a * a * st * st + b * b * ct * ct).powf(1.5);
        assert!(
            (p.curvature - kappa).abs() < 1e-12 * kappa,
            "{} vs {kappa}",
            p.curvature
        );
        let n = Vector2::new(b * ct, a * st).normalize(); // gradient of (x/a)² + (y/b)²
        assert!((p.normal - n).norm() < 1e-15);
        // Round trip through s.
        let q = e.at_s(p.s).unwrap();
        assert!(
            (q.point - p.point).norm() < 1e-15,
            "{k}: {:?} {:?}",
            q.point,
            p.point
        );
    }
    assert_eq!(e.size(), a);
}

#[test]
fn ellipse_perimeter_against_the_agm_to_1e13() {
    // Reference value: P(2, 1) = 9.688448220547675... (Gauss–Kummer series).
    assert!((ellipse::perimeter_agm(2.0, 1.0) - 9.688_448_220_547_675).abs() < 1e-14);
    let mut worst: f64 = 0.0;
    for &ratio in &[1.0, 1.5, 2.0, 10.0, 100.0, 1000.0] {
        for &a in &[0.001, 1.0] {
            let b = a / ratio;
            for (x, y) in [(a, b), (b, a)] {
                let p = Shape::ellipse(x, y).unwrap().perimeter();
                let reference = ellipse::perimeter_agm(x.max(y), x.min(y));
                worst = worst.max((p - reference).abs() / reference);
            }
        }
    }
    assert!(worst < 1e-13, "largest relative perimeter error {worst:e}");
}

/// Composite Simpson of `f` on [a, b] with `n` (even) intervals.
fn simpson<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for k in 1..n {
        sum += f(a + h * k as f64) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn arc_lengths_against_simpson() {
    let (a, b) = (0.04, 0.015);
    let e = Shape::ellipse(a, b).unwrap();
    let speed = |t: f64| (a * a * t.sin().powi(2) + b * b * t.cos().powi(2)).sqrt();
    for k in 1..12 {
        let t = TAU * f64::from(k) / 12.0 + 0.1;
        let reference = simpson(speed, 0.0, t, 20_000);
        let p = e.at_s(reference / e.perimeter()).unwrap();
        assert!(
            (p.point - Vector2::new(a * t.cos(), b * t.sin())).norm() < 1e-13,
            "t {t}"
        );
    }
    for shape in [
        Shape::spline(&oval()).unwrap(),
        Shape::spline(&bean()).unwrap(),
    ] {
        let Shape::Spline(sp) = &shape else {
            unreachable!()
        };
        let n = sp.points.len();
        let mut total = 0.0;
        for i in 0..n {
            let (u0, u1) = (sp.curve.knots[i], sp.curve.knots[i + 1]);
            total += simpson(|u| sp.curve.eval(u).1.norm(), u0, u1, 20_000);
            // The point at that arc length is the next interpolated point.
            if i + 1 < n {
                let p = shape.at_s(total / shape.perimeter()).unwrap();
                assert!(
                    (p.point - sp.points[i + 1]).norm() < 1e-13,
                    "point {}",
                    i + 1
                );
            }
        }
        assert!((shape.perimeter() - total).abs() < 1e-13 * total);
    }
}

#[test]
fn piecewise_perimeters_in_closed_form() {
    let st = Shape::stadium(0.02, 0.01).unwrap();
    assert!((st.perimeter() - (2.0 * 0.02 + TAU * 0.01)).abs() < 1e-17);
    let r = Shape::rectangle(0.04, 0.02, 0.004).unwrap();
    assert!((r.perimeter() - (2.0 * (0.04 + 0.02) - 8.0 * 0.004 + TAU * 0.004)).abs() < 1e-17);
    assert!((r.size() - ((0.016f64.hypot(0.006)) + 0.004)).abs() < 1e-17);
    // A filleted polygon: edges shortened by r·tan(δ/2) at each end, plus arcs r·|δ| (Σ|δ| = 2π + 2·π/2 for the L).
    let rr = 0.002;
    let l = Shape::polygon(&l_shape(), rr).unwrap();
    let sharp = Shape::polygon(&l_shape(), 0.0).unwrap();
    let expected = sharp.perimeter() - 6.0 * 2.0 * rr * (PI / 4.0).tan() + rr * (PI / 2.0) * 6.0;
    assert!(
        (l.perimeter() - expected).abs() < 1e-16,
        "{} vs {expected}",
        l.perimeter()
    );
    assert!((sharp.perimeter() - 0.04 * 2.0 - 0.015 * 2.0 - 0.025 * 2.0).abs() < 1e-16);
}

#[test]
fn normal_and_curvature_against_finite_differences_of_the_outline() {
    for (name, shape) in shapes() {
        let per = shape.perimeter();
        let h = 1e-6;
        for k in 0..97 {
            let s = (f64::from(k) + 0.31) / 97.0;
            let (Ok(p), Ok(a), Ok(b)) = (shape.at_s(s), shape.at_s(s - h), shape.at_s(s + h))
            else {
                continue;
            };
            // The same smooth piece on both sides (skip joins of lines and arcs).
            if (a.curvature - b.curvature).abs() > 1e-6 * (1.0 + p.curvature.abs())
                && shape.piecewise().is_some()
            {
                continue;
            }
            let ds = 2.0 * h * per;
            let tangent = (b.point - a.point) / ds;
            // Central differences: error ~ (κ ds)² / 6 in the tangent, ~ κ (κ ds)² in κ.
            let kds = p.curvature.abs() * ds;
            assert!(
                (tangent - OMEGA * p.normal).norm() < 1e-7 + kds * kds,
                "{name} s {s}: tangent {tangent:?} normal {:?}",
                p.normal
            );
            assert!((p.normal.norm() - 1.0).abs() < 1e-15);
            let dn = (b.normal - a.normal) / ds;
            let kappa_fd = dn.dot(&(OMEGA * p.normal));
            let scale = 1.0 / shape.size() + p.curvature.abs();
            assert!(
                (kappa_fd - p.curvature).abs() < 1e-4 * scale + p.curvature.abs() * kds * kds,
                "{name} s {s}: curvature {} vs fd {kappa_fd}",
                p.curvature
            );
            assert!(
                (b.arc_length - a.arc_length - ds).abs() < 1e-12 * per,
                "{name}"
            );
            assert!((p.s * per - p.arc_length).abs() < 1e-15 * per);
        }
    }
}

#[test]
fn spline_interpolates_and_is_c2_at_the_joins() {
    for points in [oval(), bean()] {
        let shape = Shape::spline(&points).unwrap();
        let Shape::Spline(sp) = &shape else {
            unreachable!()
        };
        let n = points.len();
        for i in 0..n {
            let [p, b, c, d] = sp.curve.coefficients[i];
            let h = sp.curve.knots[i + 1] - sp.curve.knots[i];
            assert!(
                (h - (sp.points[(i + 1) % n] - sp.points[i]).norm()).abs() < 1e-15 * h,
                "chord-length knots"
            );
            assert_eq!(p, sp.points[i]);
            let end = (
                p + (b + (c + d * h) * h) * h,
                b + (c * 2.0 + d * (3.0 * h)) * h,
                c * 2.0 + d * (6.0 * h),
            );
            let next = sp.curve.coefficients[(i + 1) % n];
            let start = (next[0], next[1], next[2] * 2.0);
            let scale = sp
                .curve
                .coefficients
                .iter()
                .map(|c| c[2].norm() * 2.0)
                .fold(0.0, f64::max);
            assert!(
                (end.0 - start.0).norm() < 1e-14 * shape.size(),
                "C0 at point {}",
                (i + 1) % n
            );
            assert!(
                (end.1 - start.1).norm() < 1e-14,
                "C1 at point {}",
                (i + 1) % n
            );
            assert!(
                (end.2 - start.2).norm() < 1e-12 * scale,
                "C2 at point {}",
                (i + 1) % n
            );
            // The public API finds the point on the outline.
            assert!(shape.signed_distance(&sp.points[i]).abs() < 1e-15);
        }
        assert_eq!(shape.at_s(0.0).unwrap().point, sp.points[0]);
    }
    // The bean's top is concave.
    let bean = Shape::spline(&bean()).unwrap();
    let top = bean.at_angle(FRAC_PI_2).unwrap();
    assert!(top.curvature < 0.0, "{}", top.curvature);
    assert!(!bean.is_convex());
}

/// Brute-force closest distance over dense samples, and whether `p` is inside by the winding
/// number of the sampled polygon.
fn brute(samples: &[OutlinePoint], p: &Vector2<f64>) -> (f64, bool) {
    let d = samples
        .iter()
        .map(|q| (q.point - p).norm())
        .fold(f64::INFINITY, f64::min);
    let mut winding = 0.0;
    let n = samples.len();
    for k in 0..n {
        let (a, b) = (samples[k].point - p, samples[(k + 1) % n].point - p);
        winding += crate::se2::cross(&a, &b).atan2(a.dot(&b));
    }
    (d, winding.abs() > PI)
}

/// Deterministic pseudo-random numbers in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn closest_point_and_signed_distance_against_brute_force() {
    let mut rng = Lcg(7);
    for (name, shape) in shapes() {
        let samples = dense(&shape, 40_000);
        let gap = samples
            .windows(2)
            .map(|w| (w[1].point - w[0].point).norm())
            .fold(0.0, f64::max);
        // Corners are among the samples only approximately: add them (sharp shapes).
        let r = shape.size();
        for _ in 0..300 {
            let p = Vector2::new(rng.next() - 0.5, rng.next() - 0.5) * (3.0 * r);
            let q = shape.closest_point(&p);
            let (d, inside) = brute(&samples, &p);
            let got = (q.point - p).norm();
            // The exact distance is at most the sampled one and at least it minus the gap.
            assert!(
                got <= d + 1e-15 && got >= d - gap,
                "{name} at {p:?}: {got} vs brute {d}"
            );
            assert!(
                shape.signed_distance(&q.point).abs() < 1e-12 * r,
                "{name}: the closest point is on the outline"
            );
            let sd = shape.signed_distance(&p);
            assert!((sd.abs() - got).abs() < 1e-18);
            if d > gap {
                assert_eq!(sd < 0.0, inside, "{name} at {p:?}: signed distance {sd}");
            }
            if !q.corner && got > 1e-9 * r {
                // p − q is along the normal at a smooth closest point.
                assert!(
                    crate::se2::cross(&(p - q.point), &q.normal).abs() < 1e-9 * got,
                    "{name}: {:e} at {p:?} {q:?}",
                    crate::se2::cross(&(p - q.point), &q.normal) / got
                );
            }
        }
    }
}

#[test]
fn rays_against_brute_force_crossing_counts() {
    for (name, shape) in shapes() {
        let samples = dense(&shape, 20_000);
        for k in 0..72 {
            let phi = TAU * (f64::from(k) + 0.37) / 72.0 - PI;
            let d = Vector2::new(phi.cos(), phi.sin());
            // Sign changes of cross(d, x) along the outline, ahead of the origin.
            let n = samples.len();
            let crossings = (0..n)
                .filter(|&i| {
                    let (a, b) = (samples[i].point, samples[(i + 1) % n].point);
                    let (ca, cb) = (crate::se2::cross(&d, &a), crate::se2::cross(&d, &b));
                    (ca < 0.0) != (cb < 0.0) && (a + b).dot(&d) > 0.0
                })
                .count();
            match shape.at_angle(phi) {
                Ok(p) => {
                    assert_eq!(crossings, 1, "{name} phi {phi}");
                    assert!(crate::se2::cross(&d, &p.point).abs() < 1e-15 && p.point.dot(&d) > 0.0);
                    assert!(shape.signed_distance(&p.point).abs() < 1e-15, "{name}");
                    let q = shape.at_s(p.s).unwrap();
                    assert!(
                        (q.point - p.point).norm() < 1e-14,
                        "{name}: s of the ray point"
                    );
                }
                Err(ShapeError::RayCrossesMoreThanOnce { .. }) => {
                    assert!(crossings > 1, "{name} phi {phi}")
                }
                Err(ShapeError::RayMisses { .. }) => assert_eq!(crossings, 0, "{name} phi {phi}"),
                Err(e) => panic!("{name} phi {phi}: {e}"),
            }
        }
    }
}

#[test]
fn segment_depth_against_brute_force() {
    let mut rng = Lcg(11);
    for (name, shape) in shapes() {
        let r = shape.size();
        for _ in 0..30 {
            let a = Vector2::new(rng.next() - 0.5, rng.next() - 0.5) * (3.0 * r);
            let b = Vector2::new(rng.next() - 0.5, rng.next() - 0.5) * (3.0 * r);
            let got = shape.segment_depth(&a, &b);
            let m = 4_000;
            let brute = (0..=m)
                .map(|k| -shape.signed_distance(&(a + (b - a) * (k as f64 / m as f64))))
                .fold(f64::NEG_INFINITY, f64::max);
            // The brute force is a lower bound; a 1-Lipschitz function rises at most half a step above it.
            let step = (b - a).norm() / m as f64;
            assert!(
                got >= brute - 1e-15 && got <= brute + 0.5 * step,
                "{name}: depth {got} vs brute {brute}"
            );
        }
    }
}

#[test]
fn segment_penetration_agrees_with_segment_depth() {
    // Random segments, many near the outline (where the exclusion tests must not exclude):
    // whenever the depth is above the tolerance, segment_penetration gives it (the closed
    // forms of circle and stadium to round-off), and None otherwise.
    let mut rng = Lcg(23);
    for (name, shape) in shapes() {
        let r = shape.size();
        for k in 0..200 {
            let spread = if k % 2 == 0 { 3.0 } else { 1.2 };
            let a = Vector2::new(rng.next() - 0.5, rng.next() - 0.5) * (spread * r);
            let b = Vector2::new(rng.next() - 0.5, rng.next() - 0.5) * (spread * r);
            let tolerance = if k % 3 == 0 { 0.0 } else { 1e-3 * r };
            let depth = shape.segment_depth(&a, &b);
            match shape.segment_penetration(&a, &b, tolerance) {
                Some(d) => assert!(
                    (d - depth).abs() <= 1e-12 * r && d > tolerance,
                    "{name}: penetration {d} vs depth {depth}"
                ),
                None => assert!(
                    depth <= tolerance + 1e-12 * r,
                    "{name}: excluded a segment {depth} deep (tolerance {tolerance})"
                ),
            }
        }
    }
}

#[test]
fn segment_depth_of_constructed_penetrations() {
    // A segment cutting a sharp corner of a 4 × 2 rectangle at 45°, 0.1 inside the corner
    // along the diagonal: the depth is the distance to the nearer face at the deepest point.
    let rect = Shape::rectangle(4.0, 2.0, 0.0).unwrap();
    let c = Vector2::new(2.0, 1.0);
    let depth = 0.1;
    // The line x + y = 3 − δ√2: cuts the corner; its deepest point (on the diagonal bisector)
    // is at distance δ from both faces.
    let k = 3.0 - depth * 2.0;
    let (a, b) = (Vector2::new(k - 1.5, 1.5), Vector2::new(2.5, k - 2.5));
    let got = rect.segment_depth(&a, &b);
    assert!((got - depth).abs() < 1e-12, "corner cut: {got}");
    assert!((rect.signed_distance(&(c - Vector2::new(depth, depth))) + depth).abs() < 1e-15);
    // A segment tangent to a circle touches: depth 0 (to round-off).
    let circle = Shape::circle(1.0).unwrap();
    let t = circle.segment_depth(&Vector2::new(-1.0, 1.0), &Vector2::new(1.0, 1.0));
    assert!(t.abs() < 1e-12, "tangent: {t}");
    // A segment ending on a face from outside: depth 0; from inside 0.3 deep: 0.3.
    assert!(
        rect.segment_depth(&Vector2::new(3.0, 0.0), &Vector2::new(2.0, 0.0))
            .abs()
            < 1e-15
    );
    assert!(
        (rect.segment_depth(&Vector2::new(3.0, 0.0), &Vector2::new(1.7, 0.0)) - 0.3).abs() < 1e-12
    );
    // Outside: minus the clearance.
    assert!(
        (rect.segment_depth(&Vector2::new(3.0, -1.0), &Vector2::new(3.0, 1.0)) + 1.0).abs() < 1e-12
    );
}

#[test]
fn polygon_fillets_sit_on_both_edges() {
    let pts = l_shape();
    let r = 0.002;
    let shape = Shape::polygon(&pts, r).unwrap();
    let Shape::Polygon(p) = &shape else {
        unreachable!()
    };
    let concave = p.points[3]; // the L's inner corner (turns right)
    let q = shape.closest_point(&concave);
    assert!(
        q.curvature < 0.0 && (q.curvature + 1.0 / r).abs() < 1e-9,
        "{}",
        q.curvature
    );
    // A 90° fillet: the inner corner is (√2 − 1) r outside the filleted outline.
    assert!((shape.signed_distance(&concave) + (2f64.sqrt() - 1.0) * r).abs() < 1e-16); // inside: the concave fillet adds material
    let convex = p.points[0];
    assert!((shape.signed_distance(&convex) - (2f64.sqrt() - 1.0) * r).abs() < 1e-16);
    // s = 0: the middle of the first vertex's fillet, the normal along the corner's bisector.
    let start = shape.at_s(0.0).unwrap();
    let bis = Vector2::new(-1.0, -1.0).normalize();
    assert!((start.normal - bis).norm() < 1e-15);
    assert!((start.point - (convex - bis * ((2f64.sqrt() - 1.0) * r))).norm() < 1e-17);
    // Sharp polygon: s = 0 is the vertex, a corner.
    let sharp = Shape::polygon(&pts, 0.0).unwrap();
    assert_eq!(sharp.at_s(0.0), Err(ShapeError::SharpCorner { s: 0.0 }));
    let c = sharp.closest_point(&(convex - Vector2::new(1.0, 1.0)));
    assert!(c.corner && (c.point - convex).norm() < 1e-18 && (c.normal - bis).norm() < 1e-15);
}

#[test]
fn every_shape_error() {
    use ShapeError as E;
    assert!(matches!(
        Shape::circle(-1.0),
        Err(E::NotPositive { what: "radius", .. })
    ));
    assert!(matches!(
        Shape::circle(f64::NAN),
        Err(E::NotPositive { .. })
    ));
    assert!(matches!(
        Shape::ellipse(1.0, 0.0),
        Err(E::NotPositive {
            what: "semi_axes[1]",
            ..
        })
    ));
    assert!(matches!(
        Shape::stadium(0.0, 1.0),
        Err(E::NotPositive { what: "length", .. })
    ));
    assert!(matches!(
        Shape::rectangle(1.0, f64::INFINITY, 0.0),
        Err(E::NotPositive {
            what: "size[1]",
            ..
        })
    ));
    assert!(matches!(
        Shape::rectangle(1.0, 1.0, -0.1),
        Err(E::Invalid { .. })
    ));
    let e = Shape::rectangle(1.0, 0.5, 0.3).unwrap_err();
    assert!(
        matches!(e, E::CornerRadiusTooLarge { .. }) && e.to_string().contains("0.25"),
        "{e}"
    );
    assert!(Shape::rectangle(1.0, 0.5, 0.25).is_ok());
    assert_eq!(
        Shape::polygon(&[[0.0, 0.0], [1.0, 0.0]], 0.0),
        Err(E::TooFewPoints {
            kind: "polygon",
            needed: 3,
            got: 2
        })
    );
    assert_eq!(
        Shape::spline(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
        Err(E::TooFewPoints {
            kind: "spline",
            needed: 4,
            got: 3
        })
    );
    assert_eq!(
        Shape::polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 0.0),
        Err(E::CoincidentPoints {
            first: 1,
            second: 2
        })
    );
    assert!(matches!(
        Shape::polygon(&[[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]], 0.0),
        Err(E::Invalid { .. })
    ));
    let bow = Shape::polygon(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], 0.0).unwrap_err();
    assert!(
        matches!(bow, E::SelfIntersecting { .. }) && bow.to_string().contains("edge 0"),
        "{bow}"
    );
    let cw = Shape::polygon(&[[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]], 0.0).unwrap_err();
    assert!(matches!(cw, E::NotCounterClockwise { area } if area < 0.0));
    let cw = Shape::spline(&[[1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.0, 1.0]]).unwrap_err();
    assert!(matches!(cw, E::NotCounterClockwise { .. }));
    let figure8 = Shape::spline(&[[1.0, 0.5], [1.0, -0.5], [-1.0, 0.5], [-1.0, -0.5]]);
    assert!(
        matches!(figure8, Err(E::SelfIntersecting { .. })),
        "{figure8:?}"
    );
    let big = Shape::polygon(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 0.5).unwrap_err();
    assert!(matches!(big, E::CornerRadiusTooLarge { .. }), "{big}");
    // Finite numbers whose outline overflows (found by the structured fuzz target: a
    // polygon whose edges' lengths overflowed kept no piece, and placing on it panicked).
    let m = f64::MAX;
    for (what, built) in [
        (
            "polygon",
            Shape::polygon(&[[-m, 0.0], [m, 0.0], [0.0, m]], 0.0),
        ),
        (
            "filleted polygon",
            Shape::polygon(&[[-m, -m], [m, -m], [0.0, m]], 1.0),
        ),
        ("circle", Shape::circle(1e308)),
        ("ellipse", Shape::ellipse(1e308, 1.0)),
        ("stadium", Shape::stadium(m, 1.0)),
        ("rectangle", Shape::rectangle(m, m, 0.0)),
        (
            "spline",
            Shape::spline(&[[m, 0.0], [0.0, m], [-m, 0.0], [0.0, -m]]),
        ),
    ] {
        assert!(
            matches!(
                built,
                Err(E::TooLarge { .. }) | Err(E::NotCounterClockwise { .. })
            ),
            "{what}: {built:?}"
        );
    }
    assert!(matches!(Shape::circle(1e307), Ok(c) if c.perimeter().is_finite()));
    let sq = Shape::rectangle(1.0, 1.0, 0.0).unwrap();
    assert_eq!(sq.at_s(1.0), Err(E::SOutOfRange { s: 1.0 }));
    assert!(matches!(sq.at_s(-1e-300), Err(E::SOutOfRange { .. })));
    assert!(matches!(sq.at_s(f64::NAN), Err(E::SOutOfRange { .. })));
    assert!(matches!(sq.at_s(0.125), Err(E::SharpCorner { .. })));
    assert!(matches!(sq.at_angle(PI / 4.0), Err(E::SharpCorner { .. })));
    assert!(matches!(
        sq.at_angle(f64::INFINITY),
        Err(E::AngleNotFinite { .. })
    ));
    assert!(sq.at_angle(PI / 4.0 + 1e-9).is_ok());
    // Origin outside the polygon: some rays miss, others cross twice.
    let away = Shape::polygon(&[[1.0, -0.5], [2.0, -0.5], [2.0, 0.5], [1.0, 0.5]], 0.0).unwrap();
    assert!(matches!(away.at_angle(PI), Err(E::RayMisses { .. })));
    assert!(matches!(
        away.at_angle(0.1),
        Err(E::RayCrossesMoreThanOnce { .. })
    ));
    // Every message says what is wrong.
    for e in [bow, cw, big] {
        assert!(!e.to_string().is_empty());
    }
}

#[test]
fn golden_section_ends_on_a_bracket_too_narrow_for_its_parameters() {
    // 1e-13 of this bracket's width is below one ulp of its ends: the bracket stops
    // shrinking in floating point, and the search used to loop forever.
    let (a, b) = (1e20, 1e20 + 1e5);
    let (u, v) = golden_max(&|u: f64| -(u - (a + 3e4)).powi(2), a, b);
    assert!((a..=b).contains(&u), "{u}");
    assert!((u - (a + 3e4)).abs() <= 1e5 * 1e-12 + 4.0 * 16384.0, "{u}");
    assert!(v <= 0.0);
}
