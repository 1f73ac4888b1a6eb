//! Distances between points and segments in the plane: the geometry checks' and the
//! planner's finger-collision test's building blocks.

use nalgebra::Vector2;

use crate::se2::cross;

/// The distance from `p` to the segment `a`–`b`.
///
/// ```
/// use graspstab_core::shape::distance::point_segment_distance;
/// use nalgebra::Vector2;
/// let v = Vector2::new;
/// assert_eq!(point_segment_distance(&v(0.5, 2.0), &v(0.0, 0.0), &v(1.0, 0.0)), 2.0);
/// assert_eq!(point_segment_distance(&v(4.0, 4.0), &v(0.0, 0.0), &v(1.0, 0.0)), 5.0);
/// ```
pub fn point_segment_distance(p: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + t * ab)).norm()
}

/// The distance between the segments `p0`–`p1` and `q0`–`q1` (0 when they cross).
///
/// ```
/// use graspstab_core::shape::distance::segment_distance;
/// use nalgebra::Vector2;
/// let v = Vector2::new;
/// assert_eq!(segment_distance(&v(0.0, 0.0), &v(1.0, 1.0), &v(0.0, 1.0), &v(1.0, 0.0)), 0.0);
/// assert!((segment_distance(&v(0.0, 0.0), &v(1.0, 0.0), &v(2.0, 1.0), &v(3.0, 1.0)) - 2f64.sqrt()).abs() < 1e-15);
/// ```
pub fn segment_distance(
    p0: &Vector2<f64>,
    p1: &Vector2<f64>,
    q0: &Vector2<f64>,
    q1: &Vector2<f64>,
) -> f64 {
    // Proper crossing: the end points of each segment strictly on both sides of the other.
    let side = |a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>| cross(&(b - a), &(c - a));
    let (d1, d2) = (side(q0, q1, p0), side(q0, q1, p1));
    let (d3, d4) = (side(p0, p1, q0), side(p0, p1, q1));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return 0.0;
    }
    // Otherwise the nearest points include an end point of one of them.
    point_segment_distance(p0, q0, q1)
        .min(point_segment_distance(p1, q0, q1))
        .min(point_segment_distance(q0, p0, p1))
        .min(point_segment_distance(q1, p0, p1))
}
