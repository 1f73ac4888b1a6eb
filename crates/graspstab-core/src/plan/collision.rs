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
pub use crate::shape::distance::{point_segment_distance, segment_distance};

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
