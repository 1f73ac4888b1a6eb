//! The geometry of a grasp drawing, in metres in the base frame Σ_b: what is drawn where,
//! computed from the model alone (no pixels, no plotters).

use nalgebra::{Matrix2, Vector2};

use super::geometry::Px;
use crate::model::{Finger, Fingertip, Grasp, JointKind};
use crate::se2::Pose;

/// A point in the base frame (m).
pub type Point = Vector2<f64>;

/// A joint as drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum JointShape {
    /// A revolute joint at this point.
    Revolute(Point),
    /// A prismatic joint: the slider rectangle's corners (along the joint axis).
    Prismatic([Point; 4]),
}

/// One finger as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerShape {
    /// Σ_k0's origin.
    pub base: Point,
    /// From the base origin to the first joint when the first offset is not zero.
    pub base_stem: Option<[Point; 2]>,
    /// One polyline per link: from its joint to the next joint (or to the tip centre).
    pub links: Vec<Vec<Point>>,
    /// One shape per joint.
    pub joints: Vec<JointShape>,
    /// The fingertip outline: the full circle of a round tip, or a short surface arc of
    /// curvature κ_f through the contact point of a frame tip.
    pub tip: Vec<Point>,
    /// The object surface near the contact: an arc of curvature κ_o (a line when flat).
    pub object_surface: Vec<Point>,
    /// The finger contact frame Σ_Lfk in the base frame.
    pub contact_frame: Pose,
}

/// Everything the grasp picture shows, in metres (base frame).
///
/// ```
/// use graspstab_core::draw::{JointShape, Scene};
/// let grasp = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// let scene = Scene::new(&grasp);
/// assert_eq!(scene.fingers[0].links.len(), 3);
/// assert!(matches!(scene.fingers[0].joints[0], JointShape::Revolute(_)));
/// let b = scene.bounds();
/// assert!(b.min.y <= 0.0 && b.max.y > 0.07); // from the palm to above the contacts
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The fingers.
    pub fingers: Vec<FingerShape>,
    /// The palm: one line through the finger bases when they are collinear, else a
    /// short line through each base along its frame's x axis.
    pub palm: Vec<[Point; 2]>,
    /// Per palm line: its unit normal pointing away from the object.
    pub palm_normals: Vec<Vector2<f64>>,
    /// Short hatch strokes on the palm's side away from the object.
    pub palm_hatch: Vec<[Point; 2]>,
    /// The object's centre of mass.
    pub com: Point,
    /// The object frame Σ_bo (the stiffness ellipse is drawn at its origin).
    pub object_pose: Pose,
    /// The object's outline in the base frame (a closed polyline without repeating its
    /// first point) when the object has a shape, else empty.
    pub outline: Vec<Point>,
    /// A length that sets the size of frames, arcs and arrows: the largest distance
    /// from a contact to the object origin, or a link length when that is zero.
    pub size: f64,
}

/// An axis-aligned box (m).
///
/// ```
/// use graspstab_core::draw::{Bounds, Point};
/// let mut b = Bounds::empty();
/// assert!(b.is_empty());
/// b.add(&Point::new(1.0, 2.0));
/// b.add(&Point::new(f64::NAN, 0.0)); // ignored
/// b.add(&Point::new(-1.0, 0.5));
/// assert_eq!((b.min, b.max), (Point::new(-1.0, 0.5), Point::new(1.0, 2.0)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

impl Bounds {
    /// The empty box (adding a point makes it that point).
    pub fn empty() -> Self {
        Bounds {
            min: Point::repeat(f64::INFINITY),
            max: Point::repeat(f64::NEG_INFINITY),
        }
    }

    /// Grows the box to contain `p` (non-finite points are ignored).
    pub fn add(&mut self, p: &Point) {
        if p.x.is_finite() && p.y.is_finite() {
            self.min = self.min.inf(p);
            self.max = self.max.sup(p);
        }
    }

    /// Grows the box to contain all points.
    pub fn add_all<'a>(&mut self, points: impl IntoIterator<Item = &'a Point>) {
        for p in points {
            self.add(p);
        }
    }

    /// True when no point was added.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }
}

/// Points of the curve `frame · A_C(κ, s)` for s in [−half, half] (eq 1; exact for κ = 0).
pub(crate) fn surface_arc(frame: &Pose, curvature: f64, half: f64, samples: usize) -> Vec<Point> {
    let n = samples.max(2);
    (0..n)
        .map(|i| {
            let s = -half + 2.0 * half * i as f64 / (n - 1) as f64;
            (*frame * Pose::surface_motion(curvature, s)).translation()
        })
        .collect()
}

/// A circle as a closed polyline.
pub(crate) fn circle(centre: &Point, radius: f64, samples: usize) -> Vec<Point> {
    let n = samples.max(8);
    (0..=n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            centre + radius * Vector2::new(t.cos(), t.sin())
        })
        .collect()
}

/// Arc half-length for a surface of curvature κ: `half`, but at most a quarter turn.
fn arc_half(curvature: f64, half: f64) -> f64 {
    if curvature.abs() * half > std::f64::consts::FRAC_PI_2 {
        std::f64::consts::FRAC_PI_2 / curvature.abs()
    } else {
        half
    }
}

impl Scene {
    /// The geometry of `grasp` at its joint positions.
    pub fn new(grasp: &Grasp) -> Scene {
        let object_pose = grasp.object.pose;
        let origin = object_pose.translation();
        let mut size: f64 = 0.0;
        for f in &grasp.fingers {
            size = size.max((f.contact_frame().translation() - origin).norm());
        }
        if !(size > 0.0) {
            size = grasp
                .fingers
                .iter()
                .flat_map(|f| f.joints.iter().map(|j| j.offset.translation().norm()))
                .fold(0.0, f64::max);
        }
        if !(size > 0.0 && size.is_finite()) {
            size = 0.01;
        }
        let fingers = grasp
            .fingers
            .iter()
            .map(|f| finger_shape(f, size))
            .collect::<Vec<_>>();
        let palm = palm_lines(grasp, &fingers, size);
        let com = object_pose.transform_point(&grasp.object.com);
        let palm_normals: Vec<Vector2<f64>> =
            palm.iter().map(|l| away_normal(l, &origin)).collect();
        let palm_hatch = palm
            .iter()
            .zip(&palm_normals)
            .flat_map(|(l, n)| hatch(l, n, size))
            .collect();
        let outline = grasp.object.shape.as_ref().map_or_else(Vec::new, |shape| {
            shape
                .polyline(720)
                .iter()
                .map(|p| object_pose.transform_point(p))
                .collect()
        });
        Scene {
            fingers,
            palm,
            palm_normals,
            palm_hatch,
            com,
            object_pose,
            outline,
            size,
        }
    }

    /// The box around the mechanism (palm, links, joints, fingertips), the object
    /// surfaces near the contacts, the object's outline and the centre of mass.
    pub fn bounds(&self) -> Bounds {
        let mut b = self.mechanism_bounds();
        b.add(&self.com);
        for f in &self.fingers {
            b.add_all(&f.object_surface);
        }
        b.add_all(&self.outline);
        b
    }

    /// The box around what is drawn in dark neutral colours: the palm with its
    /// hatching, the finger bases, links, slider outlines and fingertips.
    pub fn mechanism_bounds(&self) -> Bounds {
        let mut b = Bounds::empty();
        for l in &self.palm {
            b.add_all(l);
        }
        for h in &self.palm_hatch {
            b.add_all(h);
        }
        for f in &self.fingers {
            b.add(&f.base);
            if let Some(stem) = &f.base_stem {
                b.add_all(stem);
            }
            for l in &f.links {
                b.add_all(l);
            }
            for j in &f.joints {
                match j {
                    JointShape::Revolute(p) => b.add(p),
                    JointShape::Prismatic(corners) => b.add_all(corners),
                }
            }
            b.add_all(&f.tip);
        }
        b
    }
}

fn finger_shape(finger: &Finger, size: f64) -> FingerShape {
    let base = finger.base.translation();
    let mut links: Vec<Vec<Point>> = Vec::with_capacity(finger.joints.len());
    let mut joints = Vec::with_capacity(finger.joints.len());
    let mut base_stem = None;
    let mut prev = finger.base;
    let slider_width = 0.08 * size;
    for (l, joint) in finger.joints.iter().enumerate() {
        // The joint sits at prev · offset; its link frame is that times M(q).
        let at = prev * joint.offset;
        let frame = at * joint.kind.motion(joint.position);
        let a = at.translation();
        if l == 0 {
            if (a - base).norm() > 0.0 {
                base_stem = Some([base, a]);
            }
        } else if let Some(last) = links.last_mut() {
            last.push(a);
        }
        let b = frame.translation();
        joints.push(match joint.kind {
            JointKind::Revolute => JointShape::Revolute(b),
            JointKind::Prismatic => {
                let axis = at.transform_vector(&Vector2::x());
                let normal = Vector2::new(-axis.y, axis.x) * (0.5 * slider_width);
                // At least a square, so a zero stroke still shows.
                let min_len = slider_width;
                let (s, e) = if (b - a).norm() < min_len {
                    let mid = 0.5 * (a + b);
                    (mid - 0.5 * min_len * axis, mid + 0.5 * min_len * axis)
                } else {
                    (a, b)
                };
                JointShape::Prismatic([s + normal, e + normal, e - normal, s - normal])
            }
        });
        links.push(vec![b]);
        prev = frame;
    }
    let contact_frame = finger.contact_frame();
    let half = 0.35 * size;
    let tip = match finger.tip {
        Fingertip::Round { offset, radius, .. } => {
            let centre = (prev * offset).translation();
            if let Some(last) = links.last_mut() {
                last.push(centre);
            }
            circle(&centre, radius, 64)
        }
        Fingertip::Frame { curvature, .. } => {
            if let Some(last) = links.last_mut() {
                last.push(contact_frame.translation());
            }
            surface_arc(&contact_frame, curvature, arc_half(curvature, half), 33)
        }
    };
    let kappa_o = finger.contact.object_curvature;
    let object_frame = contact_frame * Pose::rotation_of(std::f64::consts::PI);
    let object_surface = surface_arc(&object_frame, kappa_o, arc_half(kappa_o, half), 33);
    FingerShape {
        base,
        base_stem,
        links,
        joints,
        tip,
        object_surface,
        contact_frame,
    }
}

/// One line through the finger bases along their widest spread, extended by `0.5 size`
/// at both ends, when all bases lie on it and their frames' x axes run along it;
/// otherwise one line of length `0.6 size` through each distinct base along its frame's
/// x axis.
fn palm_lines(grasp: &Grasp, fingers: &[FingerShape], size: f64) -> Vec<[Point; 2]> {
    let bases: Vec<Point> = fingers.iter().map(|f| f.base).collect();
    let mut best = (0.0, 0, 0);
    for i in 0..bases.len() {
        for j in i + 1..bases.len() {
            let d = (bases[i] - bases[j]).norm();
            if d > best.0 {
                best = (d, i, j);
            }
        }
    }
    let (d, i, j) = best;
    if d > 0.0 {
        let (a, b) = (bases[i], bases[j]);
        let dir = (b - a) / d;
        let on_line = bases
            .iter()
            .all(|p| (p - a).perp(&dir).abs() <= 1e-3 * size);
        // A common palm also needs the base frames' x axes along it (as in Yamada 2015).
        let aligned = grasp
            .fingers
            .iter()
            .all(|f| f.base.transform_vector(&Vector2::x()).perp(&dir).abs() <= 1e-6);
        if on_line && aligned {
            return vec![[a - 0.5 * size * dir, b + 0.5 * size * dir]];
        }
    }
    let mut lines: Vec<[Point; 2]> = Vec::new();
    for (f, p) in grasp.fingers.iter().zip(&bases) {
        let seen = lines
            .iter()
            .any(|l| (0.5 * (l[0] + l[1]) - p).norm() <= 1e-3 * size);
        if !seen {
            let dir = f.base.transform_vector(&Vector2::x());
            lines.push([p - 0.3 * size * dir, p + 0.3 * size * dir]);
        }
    }
    lines
}

/// The unit normal of `line` on the side away from `object` (any normal when the
/// object is on the line).
fn away_normal(line: &[Point; 2], object: &Point) -> Vector2<f64> {
    let d = line[1] - line[0];
    let len = d.norm();
    if !(len > 0.0) {
        return -Vector2::y();
    }
    let normal = Vector2::new(-d.y, d.x) / len;
    if normal.dot(&(object - line[0])) > 0.0 {
        -normal
    } else {
        normal
    }
}

/// At most this many strokes hatch one palm line: a palm many times longer than the
/// grasp's size (a finger base far away) is drawn with sparser strokes, not with
/// millions of them.
const MAX_HATCH_STROKES: usize = 256;

/// Slanted strokes every `0.15 size` along `line` (sparser on a line longer than
/// [`MAX_HATCH_STROKES`] of those), towards `normal`.
fn hatch(line: &[Point; 2], normal: &Vector2<f64>, size: f64) -> Vec<[Point; 2]> {
    let [a, b] = *line;
    let len = (b - a).norm();
    if !(len > 0.0 && len.is_finite()) {
        return Vec::new();
    }
    let dir = (b - a) / len;
    let mut step = 0.15 * size;
    let mut count = (len / step).floor();
    if !(count <= MAX_HATCH_STROKES as f64) {
        count = MAX_HATCH_STROKES as f64;
        step = len / count;
    }
    let count = count as usize;
    (0..=count)
        .map(|i| {
            let p = a + dir * (i as f64 * step);
            [p, p + 0.2 * size * normal - 0.12 * size * dir]
        })
        .collect()
}

/// The translational 2×2 block of a stiffness H (in Σ_bo) turned into the base frame.
pub(crate) fn translational_block_in_base(
    h: &nalgebra::Matrix3<f64>,
    object_pose: &Pose,
) -> Matrix2<f64> {
    let block = h.fixed_view::<2, 2>(0, 0).into_owned();
    let sym = 0.5 * (block + block.transpose());
    let r = object_pose.rotation();
    r * sym * r.transpose()
}

/// Metres in the base frame to pixels, with the same scale on both axes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MetricMap {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) scale: f64,
    pub(crate) left: f64,
    pub(crate) bottom: f64,
}

impl MetricMap {
    pub(crate) fn px(&self, p: &Point) -> Px {
        (
            self.left + (p.x - self.x0) * self.scale,
            self.bottom - (p.y - self.y0) * self.scale,
        )
    }

    pub(crate) fn all(&self, points: &[Point]) -> Vec<Px> {
        points.iter().map(|p| self.px(p)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_palm_line_far_longer_than_the_grasp_gets_a_bounded_hatch() {
        // Found by the structured fuzz target: a finger base 1e16 sizes away asked for
        // 1e17 strokes (an allocation of 1.5e16 bytes).
        let line = [Point::new(0.0, 0.0), Point::new(1e16, 0.0)];
        let strokes = hatch(&line, &Vector2::new(0.0, 1.0), 1.0);
        assert_eq!(strokes.len(), MAX_HATCH_STROKES + 1);
        assert_eq!(strokes[MAX_HATCH_STROKES][0], line[1]);
        // An ordinary palm keeps its spacing of 0.15 size.
        let short = hatch(
            &[Point::new(0.0, 0.0), Point::new(1.0, 0.0)],
            &Vector2::y(),
            1.0,
        );
        assert_eq!(short.len(), 7);
        assert!((short[1][0].x - 0.15).abs() < 1e-15);
        let inf = hatch(
            &[Point::new(0.0, 0.0), Point::new(f64::MAX, f64::MAX)],
            &Vector2::y(),
            1.0,
        );
        assert!(inf.is_empty());
    }
}
