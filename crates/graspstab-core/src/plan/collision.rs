//! Finger-against-finger collision: the links (segments) and fingertip discs of two
//! different fingers must not overlap.
//!
//! A finger is drawn as in [`crate::placement::geometry`]: the segments joining its base,
//! each joint frame's origin and the fingertip centre (a round tip) or the contact point
//! (a frame tip), and its fingertip disc (the round tip, or the disc of radius 1/κ_f behind
//! a frame tip with κ_f > 0). Two fingers collide when a segment of one crosses or touches
//! a segment of the other (distance ≤ tol), a segment enters the other's disc deeper than
//! tol, or their discs overlap by more than tol, with tol = [`TOUCH_TOLERANCE`]·R. The
//! first segments of two fingers whose bases coincide are not compared (they meet at the
//! shared base by construction).

use nalgebra::Vector2;

use crate::model::{Finger, Fingertip};
use crate::placement::geometry::TOUCH_TOLERANCE;
use crate::se2::cross;

/// The outline of one finger for the collision test, in the base frame; reused between
/// candidates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FingerOutline {
    /// The chain points: the base, each joint frame's origin, the last point (tip centre
    /// or contact point).
    pub points: Vec<Vector2<f64>>,
    /// The fingertip disc (centre, radius), if any.
    pub disc: Option<(Vector2<f64>, f64)>,
}

impl FingerOutline {
    /// Fills the outline of `finger` at its current joint positions (no allocation once the
    /// buffer has room for the chain).
    pub fn update(&mut self, finger: &Finger) {
        self.points.clear();
        self.points.push(finger.base.translation());
        let mut last = finger.base;
        let points = &mut self.points;
        let contact = finger.for_each_link_frame(|_, frame| {
            points.push(frame.translation());
            last = *frame;
        });
        match finger.tip {
            Fingertip::Round { offset, radius, .. } => {
                let centre = (last * offset).translation();
                self.points.push(centre);
                self.disc = Some((centre, radius));
            }
            Fingertip::Frame { curvature, .. } => {
                self.points.push(contact.translation());
                self.disc = (curvature > 0.0).then(|| {
                    let r = 1.0 / curvature;
                    (contact.transform_point(&Vector2::new(-r, 0.0)), r)
                });
            }
        }
    }

    fn segments(&self) -> impl Iterator<Item = (usize, Vector2<f64>, Vector2<f64>)> + '_ {
        self.points
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i, w[0], w[1]))
    }
}

/// The first pair of colliding fingers (indices `i < j`) among `outlines`, with `size` =
/// R, or `None`.
///
/// ```
/// use graspstab_core::plan::collision::{first_collision, FingerOutline};
/// use nalgebra::Vector2;
/// let finger = |x0: f64, x1: f64| FingerOutline {
///     points: vec![Vector2::new(x0, 0.0), Vector2::new(x1, 1.0)],
///     disc: None,
/// };
/// // Two crossing links collide; two parallel ones do not.
/// assert_eq!(first_collision(&[finger(0.0, 1.0), finger(1.0, 0.0)], 1.0), Some((0, 1)));
/// assert_eq!(first_collision(&[finger(0.0, 0.0), finger(1.0, 1.0)], 1.0), None);
/// ```
pub fn first_collision(outlines: &[FingerOutline], size: f64) -> Option<(usize, usize)> {
    let tol = TOUCH_TOLERANCE * size;
    for (i, a) in outlines.iter().enumerate() {
        for (j, b) in outlines.iter().enumerate().skip(i + 1) {
            if collide(a, b, tol) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Whether two finger outlines overlap (see the [module documentation](self)).
fn collide(a: &FingerOutline, b: &FingerOutline, tol: f64) -> bool {
    let shared_base = match (a.points.first(), b.points.first()) {
        (Some(p), Some(q)) => (p - q).norm() <= tol,
        _ => false,
    };
    for (i, p0, p1) in a.segments() {
        for (j, q0, q1) in b.segments() {
            if shared_base && i == 0 && j == 0 {
                continue;
            }
            if segment_distance(&p0, &p1, &q0, &q1) <= tol {
                return true;
            }
        }
    }
    let enters = |disc: Option<(Vector2<f64>, f64)>, other: &FingerOutline| {
        disc.is_some_and(|(c, r)| {
            other
                .segments()
                .any(|(_, p0, p1)| r - point_segment_distance(&c, &p0, &p1) > tol)
        })
    };
    if enters(a.disc, b) || enters(b.disc, a) {
        return true;
    }
    if let (Some((c1, r1)), Some((c2, r2))) = (a.disc, b.disc) {
        if r1 + r2 - (c1 - c2).norm() > tol {
            return true;
        }
    }
    false
}

/// The distance from `p` to the segment `a`–`b`.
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
/// use graspstab_core::plan::collision::segment_distance;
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
