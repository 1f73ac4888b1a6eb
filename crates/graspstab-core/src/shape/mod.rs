//! Object outlines: circle, ellipse, stadium, rectangle with rounded corners, polygon with
//! fillets, closed periodic C² cubic spline. Pure plane geometry in the object frame Σ_bo
//! (no fingers, no files).
//!
//! Every outline runs counter-clockwise around its interior. At a point of it a [`Shape`]
//! answers the outward unit normal, the signed curvature (> 0 convex, < 0 concave, 0 flat:
//! the sign convention of the contact's `object_curvature`, Yamada 2015 Section 2) and the
//! arc length from the shape's start point; the outline parameter `s` is that arc length
//! as a fraction of the perimeter, in [0, 1). The start point is the point at polar angle 0
//! for circle, ellipse, stadium and rectangle (all centred on the origin), the first point
//! of a spline, and the midpoint of the first vertex's fillet for a polygon (the vertex
//! itself when the corner radius is 0).
//!
//! | shape | point, normal, curvature | arc length, perimeter |
//! |---|---|---|
//! | circle, stadium, rectangle, polygon | closed form (lines and circular arcs) | closed form |
//! | ellipse | closed form, κ = ab/(a² sin²t + b² cos²t)^{3/2} | Gauss–Legendre panels, error < 1e-13 relative (tested against the AGM perimeter) |
//! | spline | closed form of the cubic pieces, κ = x'×x''/\|x'\|³ | Gauss–Legendre panels, same bound |
//!
//! Queries: [`Shape::at_s`], [`Shape::at_angle`] (where the ray from the origin crosses),
//! [`Shape::closest_point`], [`Shape::signed_distance`] (< 0 inside) and
//! [`Shape::segment_depth`] (how deep a segment enters the interior). Construction checks
//! the parameters and may allocate; the queries never allocate.
//!
//! ```
//! use graspstab_core::shape::Shape;
//! use nalgebra::Vector2;
//! // The paper's Example 1 object: a stadium of two 1 cm semicircles 2 cm apart.
//! let stadium = Shape::stadium(0.02, 0.01).unwrap();
//! let right = stadium.at_angle(0.0).unwrap();
//! assert!((right.point - Vector2::new(0.02, 0.0)).norm() < 1e-15);
//! assert!((right.curvature - 100.0).abs() < 1e-12); // 1 / radius
//! assert_eq!(right.s, 0.0);
//! let top = stadium.at_angle(std::f64::consts::FRAC_PI_2).unwrap();
//! assert_eq!(top.curvature, 0.0); // the flat face
//! assert!(stadium.signed_distance(&Vector2::new(0.0, 0.0)) < 0.0);
//! ```

mod curve;
pub mod distance;
mod ellipse;
mod piecewise;
mod quadrature;
mod spline;
#[cfg(test)]
mod tests;

use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI};

use curve::{golden_max, CurveData};
use distance::{point_segment_distance, segment_distance};
use ellipse::EllipseCurve;
use piecewise::{Arc, Piece, Piecewise};
use spline::SplineCurve;

/// A point of an outline with its local geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlinePoint {
    /// The point, in the shape's frame (the object frame Σ_bo).
    pub point: Vector2<f64>,
    /// Outward unit normal.
    pub normal: Vector2<f64>,
    /// Signed curvature (1/m): > 0 convex, < 0 concave, 0 flat.
    pub curvature: f64,
    /// Fraction of the perimeter from the start point, counter-clockwise, in [0, 1).
    pub s: f64,
    /// Arc length from the start point, counter-clockwise (m), in [0, perimeter).
    pub arc_length: f64,
    /// The point is a sharp corner (only from [`Shape::closest_point`]): the normal is
    /// then the bisector of the two faces' normals and `curvature` is 0 (it is undefined).
    pub corner: bool,
}

/// Why a shape cannot be built or a point on it cannot be found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ShapeError {
    /// A length parameter is not a finite positive number.
    #[error("{what} must be a finite number > 0, got {value}")]
    NotPositive {
        /// Which parameter (e.g. `radius`, `semi_axes[1]`).
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A coordinate or the corner radius is not finite, or the corner radius is negative.
    #[error("{what} must be finite{extra}, got {value}")]
    Invalid {
        /// Which parameter.
        what: String,
        /// " and >= 0" or "".
        extra: &'static str,
        /// Its value.
        value: f64,
    },
    /// The outline is so large that its size R or its perimeter overflows (finite
    /// coordinates whose differences do not fit in an f64, say).
    #[error("the outline is too large: its size R ({size:e} m) or perimeter ({perimeter:e} m) is not a finite number > 0")]
    TooLarge {
        /// R, the largest distance from the origin to the outline.
        size: f64,
        /// The perimeter.
        perimeter: f64,
    },
    /// Too few points for a polygon (3) or a spline (4).
    #[error("a {kind} needs at least {needed} points, got {got}")]
    TooFewPoints {
        /// "polygon" or "spline".
        kind: &'static str,
        /// Required.
        needed: usize,
        /// Given.
        got: usize,
    },
    /// Two consecutive points coincide (the outline has no direction there).
    #[error("points[{first}] and points[{second}] coincide")]
    CoincidentPoints {
        /// Index of the first.
        first: usize,
        /// Index of the next (0 when closing).
        second: usize,
    },
    /// The outline crosses or touches itself.
    #[error("the outline is self-intersecting: {what}")]
    SelfIntersecting {
        /// Which pieces meet (e.g. `edge 0 (points[0] to points[1]) and edge 2 (points[2] to points[3])`).
        what: String,
    },
    /// The points run clockwise (the enclosed signed area is ≤ 0).
    #[error("the points must run counter-clockwise around the interior (signed area {area:.6e} m^2 <= 0)")]
    NotCounterClockwise {
        /// Signed area of the outline.
        area: f64,
    },
    /// A rounded corner does not fit.
    #[error("corner_radius {radius} is too large: {reason}")]
    CornerRadiusTooLarge {
        /// The radius.
        radius: f64,
        /// What it does not fit (with the largest radius that fits there).
        reason: String,
    },
    /// An outline parameter outside [0, 1) or not finite.
    #[error("s = {s} must be in [0, 1)")]
    SOutOfRange {
        /// The value.
        s: f64,
    },
    /// A non-finite ray angle.
    #[error("the angle {angle} is not finite")]
    AngleNotFinite {
        /// The value.
        angle: f64,
    },
    /// The requested point is a sharp corner, where the normal and curvature are undefined.
    #[error("the point at s = {s:.12} is a sharp corner (normal and curvature undefined); round the corners with corner_radius > 0 or choose another point")]
    SharpCorner {
        /// Its outline parameter.
        s: f64,
    },
    /// The ray from the origin crosses the outline more than once.
    #[error("the ray from the object-frame origin at angle {angle} rad crosses the outline more than once; give the point as s instead")]
    RayCrossesMoreThanOnce {
        /// The angle (rad).
        angle: f64,
    },
    /// The ray from the origin does not meet the outline (the origin is outside).
    #[error("the ray from the object-frame origin at angle {angle} rad does not meet the outline; give the point as s instead")]
    RayMisses {
        /// The angle (rad).
        angle: f64,
    },
}

/// A circle of radius `radius` centred on the origin.
#[derive(Clone, Debug, PartialEq)]
pub struct Circle {
    radius: f64,
    outline: Piecewise,
}
/// An ellipse centred on the origin with semi-axes a (along x) and b (along y).
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipse {
    curve: EllipseCurve,
    data: CurveData,
}
/// Two semicircles of radius `radius` centred at (±length/2, 0), joined by flat faces.
#[derive(Clone, Debug, PartialEq)]
pub struct Stadium {
    length: f64,
    radius: f64,
    outline: Piecewise,
}
/// A w × h rectangle centred on the origin, corners rounded with `corner_radius`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rectangle {
    size: [f64; 2],
    corner_radius: f64,
    outline: Piecewise,
}
/// A simple counter-clockwise polygon, every vertex rounded with `corner_radius`.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    points: Vec<Vector2<f64>>,
    corner_radius: f64,
    outline: Piecewise,
}
/// The closed periodic C² cubic spline through points, chord-length parametrised.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    points: Vec<Vector2<f64>>,
    curve: SplineCurve,
    data: CurveData,
    /// Shortest chord between consecutive points.
    shortest_chord: f64,
    /// R: the largest distance from the origin to the curve.
    size: f64,
}

impl Circle {
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}
impl Ellipse {
    /// The semi-axes [a, b] (a along x).
    pub fn semi_axes(&self) -> [f64; 2] {
        [self.curve.a, self.curve.b]
    }
}
impl Stadium {
    /// Distance between the two semicircle centres.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Radius of the semicircles.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}
impl Rectangle {
    /// [w, h].
    pub fn size(&self) -> [f64; 2] {
        self.size
    }
    /// The corner radius (0: sharp corners).
    pub fn corner_radius(&self) -> f64 {
        self.corner_radius
    }
}
impl Polygon {
    /// The vertices, counter-clockwise.
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }
    /// The fillet radius of every vertex (0: sharp).
    pub fn corner_radius(&self) -> f64 {
        self.corner_radius
    }
}
impl Spline {
    /// The interpolated points, counter-clockwise.
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }
}

/// An object outline. Build one with the checked constructors ([`Shape::circle`],
/// [`Shape::ellipse`], [`Shape::stadium`], [`Shape::rectangle`], [`Shape::polygon`],
/// [`Shape::spline`]); match on the variant to read its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// See [`Circle`].
    Circle(Circle),
    /// See [`Ellipse`].
    Ellipse(Ellipse),
    /// See [`Stadium`].
    Stadium(Stadium),
    /// See [`Rectangle`].
    Rectangle(Rectangle),
    /// See [`Polygon`].
    Polygon(Polygon),
    /// See [`Spline`].
    Spline(Spline),
}

fn positive(what: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ShapeError::NotPositive { what, value })
    }
}

fn corner_radius_checked(r: f64) -> Result<f64, ShapeError> {
    if r.is_finite() && r >= 0.0 {
        Ok(r)
    } else {
        Err(ShapeError::Invalid {
            what: "corner_radius".into(),
            extra: " and >= 0",
            value: r,
        })
    }
}

/// `shape`, if its size R and perimeter are finite and positive: every constructor ends
/// here, so no outline whose arithmetic overflowed reaches a caller.
fn checked(shape: Shape) -> Result<Shape, ShapeError> {
    let (size, perimeter) = (shape.size(), shape.perimeter());
    if size.is_finite() && size > 0.0 && perimeter.is_finite() && perimeter > 0.0 {
        Ok(shape)
    } else {
        Err(ShapeError::TooLarge { size, perimeter })
    }
}

fn points_checked(
    points: &[[f64; 2]],
    kind: &'static str,
    needed: usize,
) -> Result<Vec<Vector2<f64>>, ShapeError> {
    if points.len() < needed {
        return Err(ShapeError::TooFewPoints {
            kind,
            needed,
            got: points.len(),
        });
    }
    for (i, p) in points.iter().enumerate() {
        for (j, &v) in p.iter().enumerate() {
            if !v.is_finite() {
                return Err(ShapeError::Invalid {
                    what: format!("points[{i}][{j}]"),
                    extra: "",
                    value: v,
                });
            }
        }
    }
    let pts: Vec<Vector2<f64>> = points.iter().map(|p| Vector2::new(p[0], p[1])).collect();
    let n = pts.len();
    for i in 0..n {
        if pts[i] == pts[(i + 1) % n] {
            return Err(ShapeError::CoincidentPoints {
                first: i,
                second: (i + 1) % n,
            });
        }
    }
    Ok(pts)
}

/// Whether closed segments [a, b] and [c, d] share a point.
fn segments_meet(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>, d: &Vector2<f64>) -> bool {
    use crate::se2::cross;
    let o = |p: &Vector2<f64>, q: &Vector2<f64>, r: &Vector2<f64>| cross(&(q - p), &(r - p));
    let on = |p: &Vector2<f64>, q: &Vector2<f64>, r: &Vector2<f64>| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// The first pair of non-adjacent edges of the closed polyline that meet, if any.
fn polyline_crossing(pts: &[Vector2<f64>]) -> Option<(usize, usize)> {
    let n = pts.len();
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            if segments_meet(&pts[i], &pts[(i + 1) % n], &pts[j], &pts[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

fn signed_area(pts: &[Vector2<f64>]) -> f64 {
    let n = pts.len();
    0.5 * (0..n)
        .map(|i| crate::se2::cross(&pts[i], &pts[(i + 1) % n]))
        .sum::<f64>()
}

fn angle_of(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

impl Shape {
    /// A circle of `radius` (> 0) centred on the origin.
    ///
    /// ```
    /// let c = graspstab_core::shape::Shape::circle(0.01).unwrap();
    /// assert!((c.perimeter() - 0.02 * std::f64::consts::PI).abs() < 1e-17);
    /// assert!(graspstab_core::shape::Shape::circle(0.0).is_err());
    /// ```
    pub fn circle(radius: f64) -> Result<Shape, ShapeError> {
        let radius = positive("radius", radius)?;
        let outline = Piecewise::new(
            vec![(
                Piece::Arc(Arc {
                    centre: Vector2::zeros(),
                    radius,
                    start: 0.0,
                    sweep: 2.0 * PI,
                }),
                false,
            )],
            true,
        );
        checked(Shape::Circle(Circle { radius, outline }))
    }

    /// An ellipse with semi-axes `a` along x and `b` along y (both > 0), centred on the origin.
    ///
    /// ```
    /// let e = graspstab_core::shape::Shape::ellipse(0.02, 0.01).unwrap();
    /// assert!((e.perimeter() - 0.096_884_482_205_476_7).abs() < 1e-15);
    /// ```
    pub fn ellipse(a: f64, b: f64) -> Result<Shape, ShapeError> {
        let a = positive("semi_axes[0]", a)?;
        let b = positive("semi_axes[1]", b)?;
        let curve = EllipseCurve { a, b };
        let data = curve.data();
        checked(Shape::Ellipse(Ellipse { curve, data }))
    }

    /// A stadium: semicircles of `radius` (> 0) centred at (±`length`/2, 0) (`length` > 0),
    /// joined by the flat faces y = ±radius.
    ///
    /// ```
    /// let s = graspstab_core::shape::Shape::stadium(0.02, 0.01).unwrap();
    /// assert!((s.size() - 0.02).abs() < 1e-17);
    /// ```
    pub fn stadium(length: f64, radius: f64) -> Result<Shape, ShapeError> {
        let length = positive("length", length)?;
        let radius = positive("radius", radius)?;
        let h = 0.5 * length;
        let right = Vector2::new(h, 0.0);
        let left = Vector2::new(-h, 0.0);
        let arc = |centre, start, sweep| {
            Piece::Arc(Arc {
                centre,
                radius,
                start,
                sweep,
            })
        };
        let line = |start: Vector2<f64>, dx: f64| Piece::Line {
            start,
            direction: Vector2::new(dx, 0.0),
            length,
        };
        let outline = Piecewise::new(
            vec![
                (arc(right, 0.0, FRAC_PI_2), false),
                (line(Vector2::new(h, radius), -1.0), false),
                (arc(left, FRAC_PI_2, PI), false),
                (line(Vector2::new(-h, -radius), 1.0), false),
                (arc(right, -FRAC_PI_2, FRAC_PI_2), false),
            ],
            true,
        );
        checked(Shape::Stadium(Stadium {
            length,
            radius,
            outline,
        }))
    }

    /// A `w` × `h` rectangle centred on the origin with its corners rounded by
    /// `corner_radius` (0 = sharp, at most min(w, h)/2).
    ///
    /// ```
    /// use graspstab_core::shape::{Shape, ShapeError};
    /// let r = Shape::rectangle(0.04, 0.02, 0.005).unwrap();
    /// assert_eq!(r.at_s(0.0).unwrap().point.x, 0.02);
    /// assert!(matches!(Shape::rectangle(0.04, 0.02, 0.011), Err(ShapeError::CornerRadiusTooLarge { .. })));
    /// ```
    pub fn rectangle(w: f64, h: f64, corner_radius: f64) -> Result<Shape, ShapeError> {
        let w = positive("size[0]", w)?;
        let h = positive("size[1]", h)?;
        let r = corner_radius_checked(corner_radius)?;
        let max = 0.5 * w.min(h);
        if r > max {
            return Err(ShapeError::CornerRadiusTooLarge {
                radius: r,
                reason: format!("a {w} x {h} rectangle takes at most min(w, h)/2 = {max}"),
            });
        }
        let (x, y) = (0.5 * w, 0.5 * h);
        let sharp = r == 0.0;
        let line = |sx: f64, sy: f64, dx: f64, dy: f64, length: f64| Piece::Line {
            start: Vector2::new(sx, sy),
            direction: Vector2::new(dx, dy),
            length,
        };
        let arc = |cx: f64, cy: f64, start: f64| {
            Piece::Arc(Arc {
                centre: Vector2::new(cx, cy),
                radius: r,
                start,
                sweep: FRAC_PI_2,
            })
        };
        let (ix, iy) = (x - r, y - r);
        let outline = Piecewise::new(
            vec![
                (line(x, 0.0, 0.0, 1.0, iy), false),
                (arc(ix, iy, 0.0), false),
                (line(ix, y, -1.0, 0.0, 2.0 * ix), sharp),
                (arc(-ix, iy, FRAC_PI_2), false),
                (line(-x, iy, 0.0, -1.0, 2.0 * iy), sharp),
                (arc(-ix, -iy, PI), false),
                (line(-ix, -y, 1.0, 0.0, 2.0 * ix), sharp),
                (arc(ix, -iy, -FRAC_PI_2), false),
                (line(x, -iy, 0.0, 1.0, iy), sharp),
            ],
            true,
        );
        checked(Shape::Rectangle(Rectangle {
            size: [w, h],
            corner_radius: r,
            outline,
        }))
    }

    /// A simple polygon through `points` (≥ 3, counter-clockwise), every vertex rounded
    /// by a fillet of `corner_radius` (0 = sharp) tangent to both edges; a concave vertex
    /// gets a concave fillet. The fillet of a vertex with turning angle δ takes r·tan(|δ|/2)
    /// of each adjacent edge; the two fillets of an edge must fit on it.
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let square = Shape::polygon(&[[-0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01]], 0.002).unwrap();
    /// let start = square.at_s(0.0).unwrap(); // the middle of the first vertex's fillet
    /// assert!((start.curvature - 500.0).abs() < 1e-9);
    /// assert!(Shape::polygon(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], 0.0).is_err()); // a bow tie
    /// ```
    pub fn polygon(points: &[[f64; 2]], corner_radius: f64) -> Result<Shape, ShapeError> {
        let pts = points_checked(points, "polygon", 3)?;
        let r = corner_radius_checked(corner_radius)?;
        let n = pts.len();
        if let Some((i, j)) = polyline_crossing(&pts) {
            return Err(ShapeError::SelfIntersecting {
                what: format!(
                    "edge {i} (points[{i}] to points[{}]) and edge {j} (points[{j}] to points[{}])",
                    (i + 1) % n,
                    (j + 1) % n
                ),
            });
        }
        let dir: Vec<Vector2<f64>> = (0..n)
            .map(|i| (pts[(i + 1) % n] - pts[i]).normalize())
            .collect();
        // turn[i]: signed turning angle at vertex i (from edge i−1 to edge i).
        let turn: Vec<f64> = (0..n)
            .map(|i| {
                let (a, b) = (dir[(i + n - 1) % n], dir[i]);
                crate::se2::cross(&a, &b).atan2(a.dot(&b))
            })
            .collect();
        for (i, t) in turn.iter().enumerate() {
            if t.abs() >= PI {
                return Err(ShapeError::SelfIntersecting {
                    what: format!("the edges at points[{i}] fold back onto each other"),
                });
            }
        }
        let area = signed_area(&pts);
        if !(area > 0.0) {
            return Err(ShapeError::NotCounterClockwise { area });
        }
        let cut: Vec<f64> = turn.iter().map(|t| r * (0.5 * t.abs()).tan()).collect();
        for i in 0..n {
            let j = (i + 1) % n;
            let len = (pts[j] - pts[i]).norm();
            if cut[i] + cut[j] > len {
                let fits = len / ((0.5 * turn[i].abs()).tan() + (0.5 * turn[j].abs()).tan());
                return Err(ShapeError::CornerRadiusTooLarge {
                    radius: r,
                    reason: format!(
                        "the fillets at points[{i}] and points[{j}] need {:.6e} m of edge {i}, which is {len:.6e} m long (the largest radius that fits there is {fits:.6e})",
                        cut[i] + cut[j]
                    ),
                });
            }
        }
        // Fillet of vertex i as an arc from the tangent point on edge i−1 to that on edge i.
        let fillet = |i: usize| -> Piece {
            let incoming = dir[(i + n - 1) % n];
            let tangent_in = pts[i] - incoming * cut[i];
            let left = Vector2::new(-incoming.y, incoming.x);
            let sign = turn[i].signum();
            let centre = tangent_in + left * (r * sign);
            Piece::Arc(Arc {
                centre,
                radius: r,
                start: angle_of(&(tangent_in - centre)),
                sweep: turn[i],
            })
        };
        let split = |p: Piece, first: bool| -> Piece {
            match p {
                Piece::Arc(a) => {
                    let (one, two) = a.halves();
                    Piece::Arc(if first { one } else { two })
                }
                line => line,
            }
        };
        let sharp = |i: usize| r == 0.0 && turn[i] != 0.0;
        let mut pieces = Vec::with_capacity(2 * n + 1);
        if r > 0.0 {
            pieces.push((split(fillet(0), false), false));
        }
        for i in 0..n {
            let j = (i + 1) % n;
            let len = (pts[j] - pts[i]).norm() - cut[i] - cut[j];
            pieces.push((
                Piece::Line {
                    start: pts[i] + dir[i] * cut[i],
                    direction: dir[i],
                    length: len,
                },
                sharp(i),
            ));
            if r > 0.0 {
                if j == 0 {
                    pieces.push((split(fillet(0), true), false));
                } else {
                    pieces.push((fillet(j), false));
                }
            }
        }
        let convex = turn.iter().all(|&t| t >= 0.0);
        checked(Shape::Polygon(Polygon {
            points: pts,
            corner_radius: r,
            outline: Piecewise::new(pieces, convex),
        }))
    }

    /// The closed periodic C² cubic spline through `points` (≥ 4, counter-clockwise, no two
    /// consecutive equal), chord-length parametrised. Concave stretches are allowed; the
    /// curve must not cross itself (checked on 32 samples per segment).
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let blob = Shape::spline(&[[0.02, 0.0], [0.0, 0.015], [-0.02, 0.0], [0.0, -0.015]]).unwrap();
    /// let p = blob.at_s(0.0).unwrap();
    /// assert_eq!(p.point, nalgebra::Vector2::new(0.02, 0.0)); // the first point
    /// ```
    pub fn spline(points: &[[f64; 2]]) -> Result<Shape, ShapeError> {
        let pts = points_checked(points, "spline", 4)?;
        let curve = SplineCurve::new(&pts);
        let n = pts.len();
        let area = curve.area();
        if !(area > 0.0) {
            return Err(ShapeError::NotCounterClockwise { area });
        }
        let data = CurveData::new(&curve, &curve.knots, 32);
        // Self-intersection on the sampled polyline (32 samples per segment).
        if let Some((i, j)) = polyline_crossing(&data.sample_x) {
            return Err(ShapeError::SelfIntersecting {
                what: format!(
                    "the spline's segment from points[{}] crosses its segment from points[{}]",
                    i / 32,
                    j / 32
                ),
            });
        }
        let shortest_chord = (0..n)
            .map(|i| (pts[(i + 1) % n] - pts[i]).norm())
            .fold(f64::INFINITY, f64::min);
        let size = data.farthest(&curve);
        checked(Shape::Spline(Spline {
            points: pts,
            curve,
            data,
            shortest_chord,
            size,
        }))
    }

    fn piecewise(&self) -> Option<&Piecewise> {
        match self {
            Shape::Circle(c) => Some(&c.outline),
            Shape::Stadium(s) => Some(&s.outline),
            Shape::Rectangle(r) => Some(&r.outline),
            Shape::Polygon(p) => Some(&p.outline),
            Shape::Ellipse(_) | Shape::Spline(_) => None,
        }
    }

    /// The perimeter (m).
    pub fn perimeter(&self) -> f64 {
        match self {
            Shape::Ellipse(e) => e.data.perimeter(),
            Shape::Spline(s) => s.data.perimeter(),
            _ => self.piecewise().map_or(0.0, Piecewise::perimeter),
        }
    }

    /// R, the shape's size: the largest distance from the origin to the outline (m).
    pub fn size(&self) -> f64 {
        match self {
            Shape::Ellipse(e) => e.curve.a.max(e.curve.b),
            Shape::Spline(s) => s.size,
            _ => self.piecewise().map_or(0.0, Piecewise::size),
        }
    }

    /// Whether the interior is convex (then the segment depth is a one-dimensional concave
    /// maximisation).
    pub fn is_convex(&self) -> bool {
        match self {
            Shape::Ellipse(_) => true,
            Shape::Spline(_) => false,
            _ => self.piecewise().is_some_and(Piecewise::convex),
        }
    }

    /// The point at outline parameter `s` ∈ [0, 1) (fraction of the perimeter from the start
    /// point, counter-clockwise). An error outside [0, 1) or on a sharp corner (within
    /// 1e-12 of the perimeter).
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let c = Shape::circle(0.5).unwrap();
    /// let p = c.at_s(0.25).unwrap();
    /// assert!((p.point - nalgebra::Vector2::new(0.0, 0.5)).norm() < 1e-15);
    /// assert!(Shape::rectangle(1.0, 1.0, 0.0).unwrap().at_s(0.125).is_err()); // a corner
    /// ```
    pub fn at_s(&self, s: f64) -> Result<OutlinePoint, ShapeError> {
        if !(0.0..1.0).contains(&s) {
            return Err(ShapeError::SOutOfRange { s });
        }
        match self {
            Shape::Ellipse(e) => {
                let u = e.data.param_at(&e.curve, s * e.data.perimeter());
                Ok(with_s(e.data.point(&e.curve, u), s, e.data.perimeter()))
            }
            Shape::Spline(sp) => {
                let u = sp.data.param_at(&sp.curve, s * sp.data.perimeter());
                Ok(with_s(sp.data.point(&sp.curve, u), s, sp.data.perimeter()))
            }
            _ => {
                let o = self.piecewise().expect("piecewise shape");
                o.at_arc(s * o.perimeter())
                    .ok_or(ShapeError::SharpCorner { s })
            }
        }
    }

    /// The point where the ray from the origin at polar angle `phi` (rad, from the x axis)
    /// crosses the outline. An error if it crosses more than once or not at all (the origin
    /// is outside), or if it hits a sharp corner.
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let e = Shape::ellipse(2.0, 1.0).unwrap();
    /// let p = e.at_angle(std::f64::consts::FRAC_PI_2).unwrap();
    /// assert!((p.point - nalgebra::Vector2::new(0.0, 1.0)).norm() < 1e-15);
    /// assert!((p.curvature - 0.25).abs() < 1e-15); // b / a²
    /// ```
    pub fn at_angle(&self, phi: f64) -> Result<OutlinePoint, ShapeError> {
        if !phi.is_finite() {
            return Err(ShapeError::AngleNotFinite { angle: phi });
        }
        let direction = Vector2::new(phi.cos(), phi.sin());
        match self {
            Shape::Ellipse(e) => Ok(e.data.point(&e.curve, e.curve.ray(phi))),
            Shape::Spline(sp) => {
                let mut found = 0;
                let mut first = 0.0;
                let mut buf = [0.0; 3];
                for i in 0..sp.curve.coefficients.len() {
                    let k = sp.curve.ray_on_segment(i, &direction, &mut buf);
                    for &u in &buf[..k] {
                        if found == 0 {
                            first = u;
                        }
                        found += 1;
                    }
                }
                match found {
                    0 => Err(ShapeError::RayMisses { angle: phi }),
                    1 => Ok(sp.data.point(&sp.curve, first)),
                    _ => Err(ShapeError::RayCrossesMoreThanOnce { angle: phi }),
                }
            }
            _ => {
                let o = self.piecewise().expect("piecewise shape");
                match o.ray(&direction) {
                    (0, _) => Err(ShapeError::RayMisses { angle: phi }),
                    (1, arc) => o.at_arc(arc).ok_or(ShapeError::SharpCorner {
                        s: arc / o.perimeter(),
                    }),
                    _ => Err(ShapeError::RayCrossesMoreThanOnce { angle: phi }),
                }
            }
        }
    }

    /// The outline point nearest to `p` (for a point equidistant from several, one of them).
    pub fn closest_point(&self, p: &Vector2<f64>) -> OutlinePoint {
        match self {
            Shape::Ellipse(e) => e.data.point(&e.curve, e.data.closest(&e.curve, p)),
            Shape::Spline(s) => s.data.point(&s.curve, s.data.closest(&s.curve, p)),
            _ => self.piecewise().expect("piecewise shape").closest(p),
        }
    }

    /// About `n` points along the outline from the start point, counter-clockwise (not
    /// repeating the start; sharp corners included exactly): for drawing.
    ///
    /// ```
    /// let square = graspstab_core::shape::Shape::rectangle(1.0, 1.0, 0.0).unwrap();
    /// let pts = square.polyline(100);
    /// assert!(pts.iter().any(|p| p.x == 0.5 && p.y == 0.5)); // the corner itself
    /// ```
    pub fn polyline(&self, n: usize) -> Vec<Vector2<f64>> {
        let n = n.max(8);
        match self {
            Shape::Ellipse(_) | Shape::Spline(_) => (0..n)
                .filter_map(|k| self.at_s(k as f64 / n as f64).ok().map(|p| p.point))
                .collect(),
            _ => self.piecewise().map_or_else(Vec::new, |o| o.polyline(n)),
        }
    }

    /// Points on the outline, counter-clockwise from the start point, such that the closed
    /// polygon through them is within `tolerance` (m, > 0) of the outline: every point of
    /// either is at most `tolerance` from the other (Hausdorff distance).
    ///
    /// Lines and arcs (circle, stadium, rectangle, polygon) are exact: every piece's start
    /// is a point (sharp corners included) and each arc is split into equal chords of
    /// sagitta r (1 − cos(θ/2)) ≤ `tolerance`. Curves (ellipse, spline) are stepped by arc
    /// length L with κ̂ L²/8 ≤ `tolerance`, κ̂ 1.25 times the largest |κ| of nine samples
    /// over the step: a chord of a curve with |κ| ≤ κ̂ is within κ̂ L²/8 of its arc (the
    /// error of linear interpolation, |x''| = |κ| in arc length), at most L = perimeter/16.
    /// A `tolerance` that is not a finite number > 0 is taken as 1e-3 R.
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let c = Shape::circle(0.01).unwrap();
    /// let pts = c.polyline_within(1e-5);
    /// // chords of a circle of radius r with sagitta <= 1e-5: angle 2 acos(1 - 1e-5/r) each
    /// let max_angle = 2.0 * (1.0f64 - 1e-3).acos();
    /// assert_eq!(pts.len(), (std::f64::consts::TAU / max_angle).ceil() as usize);
    /// assert!(pts.iter().all(|p| (p.norm() - 0.01).abs() < 1e-15));
    /// ```
    pub fn polyline_within(&self, tolerance: f64) -> Vec<Vector2<f64>> {
        let tolerance = if tolerance.is_finite() && tolerance > 0.0 {
            tolerance
        } else {
            1e-3 * self.size()
        };
        if let Some(o) = self.piecewise() {
            return o.chords(tolerance);
        }
        let perimeter = self.perimeter();
        let longest = perimeter / 16.0;
        let curvature = |s: f64| {
            self.at_s(s.rem_euclid(1.0))
                .map_or(0.0, |p| p.curvature.abs())
        };
        let mut out = Vec::new();
        let mut s = 0.0;
        while s < 1.0 {
            if let Ok(p) = self.at_s(s) {
                out.push(p.point);
            }
            // The step shrinks until the curvature sampled over it allows it.
            let mut step = longest;
            for _ in 0..64 {
                let k = 1.25
                    * (0..=8)
                        .map(|i| curvature(s + step / perimeter * f64::from(i) / 8.0))
                        .fold(0.0, f64::max);
                let allowed = if k > 0.0 {
                    (8.0 * tolerance / k).sqrt().min(longest)
                } else {
                    longest
                };
                if allowed >= step {
                    break;
                }
                step = allowed;
            }
            s += step / perimeter;
        }
        out
    }

    /// The signed distance from `p` to the outline: < 0 inside, > 0 outside (m).
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// let c = Shape::circle(1.0).unwrap();
    /// assert!((c.signed_distance(&nalgebra::Vector2::new(0.25, 0.0)) + 0.75).abs() < 1e-15);
    /// ```
    pub fn signed_distance(&self, p: &Vector2<f64>) -> f64 {
        let q = self.closest_point(p);
        let d = p - q.point;
        let dist = d.norm();
        if d.dot(&q.normal) < 0.0 {
            -dist
        } else {
            dist
        }
    }

    /// How deep the segment from `a` to `b` enters the interior: the largest −distance of
    /// its points, max_t −signed_distance(a + t(b − a)) (m). > 0: it enters that deep;
    /// ≤ 0: it stays outside (−clearance) or touches (0).
    ///
    /// For a convex shape the depth along the segment is concave, and its maximum is found
    /// by golden section to 1e-13 of the segment. Otherwise the segment is sampled at
    /// spacing at most a quarter of the shape's smallest feature (shortest piece or chord,
    /// and at most 1/64 of R; at most 4096 samples) and every local maximum refined.
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// use nalgebra::Vector2;
    /// let c = Shape::circle(1.0).unwrap();
    /// let d = c.segment_depth(&Vector2::new(-2.0, 0.5), &Vector2::new(2.0, 0.5));
    /// assert!((d - 0.5).abs() < 1e-12); // deepest at (0, 0.5)
    /// ```
    pub fn segment_depth(&self, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
        let depth = |t: f64| -self.signed_distance(&(a + (b - a) * t));
        let ends = depth(0.0).max(depth(1.0));
        let length = (b - a).norm();
        if !(length > 0.0) {
            return ends;
        }
        if self.is_convex() {
            return ends.max(golden_max(&depth, 0.0, 1.0).1);
        }
        let feature = match self {
            Shape::Spline(s) => s.shortest_chord,
            _ => self
                .piecewise()
                .map_or(f64::INFINITY, Piecewise::shortest_piece),
        };
        let step = (0.25 * feature).min(self.size() / 64.0);
        let n = ((length / step).ceil() as usize).clamp(8, 4096);
        let t = |k: usize| k as f64 / n as f64;
        let mut best = ends;
        let (mut prev, mut here) = (f64::NEG_INFINITY, depth(0.0));
        for k in 0..=n {
            let next = if k < n {
                depth(t(k + 1))
            } else {
                f64::NEG_INFINITY
            };
            if here >= prev && here >= next {
                let lo = if k == 0 { 0.0 } else { t(k - 1) };
                let hi = if k == n { 1.0 } else { t(k + 1) };
                best = best.max(here).max(golden_max(&depth, lo, hi).1);
            }
            prev = here;
            here = next;
        }
        best
    }

    /// The segment's depth ([`Shape::segment_depth`]) when it is above `tolerance` (≥ 0),
    /// else `None`: the geometry checks' question, answered without the depth search where
    /// a cheap test shows the segment cannot enter the interior. The tests are exact, not
    /// heuristic: a segment no nearer to the origin than R (the circumscribed circle
    /// contains the shape), an ellipse's segment whose image under (x/a, y/b) misses the
    /// unit disc. Circles and stadiums have the depth in closed form (R minus the
    /// distance to the centre, resp. to the segment joining the semicircle centres).
    ///
    /// ```
    /// use graspstab_core::shape::Shape;
    /// use nalgebra::Vector2;
    /// let e = Shape::ellipse(2.0, 1.0).unwrap();
    /// let (a, b) = (Vector2::new(-3.0, 0.5), Vector2::new(3.0, 0.5));
    /// let d = e.segment_penetration(&a, &b, 1e-9).unwrap();
    /// assert!((d - e.segment_depth(&a, &b)).abs() < 1e-15);
    /// assert!(e.segment_penetration(&Vector2::new(-3.0, 1.5), &Vector2::new(3.0, 1.5), 0.0).is_none());
    /// ```
    pub fn segment_penetration(
        &self,
        a: &Vector2<f64>,
        b: &Vector2<f64>,
        tolerance: f64,
    ) -> Option<f64> {
        let origin = Vector2::zeros();
        let depth = match self {
            Shape::Circle(c) => c.radius - point_segment_distance(&origin, a, b),
            Shape::Stadium(st) => {
                let h = Vector2::new(0.5 * st.length, 0.0);
                st.radius - segment_distance(a, b, &-h, &h)
            }
            _ if point_segment_distance(&origin, a, b) >= self.size() => return None,
            Shape::Ellipse(e) => {
                let scale = Vector2::new(1.0 / e.curve.a, 1.0 / e.curve.b);
                let (sa, sb) = (a.component_mul(&scale), b.component_mul(&scale));
                if point_segment_distance(&origin, &sa, &sb) >= 1.0 {
                    return None;
                }
                self.segment_depth(a, b)
            }
            _ => self.segment_depth(a, b),
        };
        (depth > tolerance).then_some(depth)
    }
}

/// The point with its parameter set to the requested `s` exactly (the table's round trip
/// s → u → s is accurate to ~1e-16, but the caller asked for this s).
fn with_s(mut p: OutlinePoint, s: f64, perimeter: f64) -> OutlinePoint {
    p.s = s;
    p.arc_length = s * perimeter;
    p
}
