//! Outlines made of straight pieces and circular arcs: circle, stadium, rectangle with
//! rounded corners and polygon with fillets. Everything here is exact (closed forms): the
//! point, normal and curvature of a piece at an arc length, the closest point, the ray.

use nalgebra::Vector2;
use std::f64::consts::TAU;

use super::OutlinePoint;
use crate::se2::cross;

/// One piece of the outline, traversed counter-clockwise around the interior.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Piece {
    /// A straight piece from `start` along the unit `direction` for `length`.
    Line {
        /// First point.
        start: Vector2<f64>,
        /// Unit direction of travel.
        direction: Vector2<f64>,
        /// Length.
        length: f64,
    },
    /// A circular arc.
    Arc(Arc),
}

/// A circular arc: centre `centre`, radius `radius`, starting at polar angle `start` and
/// turning by `sweep` (> 0 counter-clockwise: convex; < 0: concave fillet).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Arc {
    /// Centre.
    pub(crate) centre: Vector2<f64>,
    /// Radius.
    pub(crate) radius: f64,
    /// Polar angle of the first point about the centre.
    pub(crate) start: f64,
    /// Signed turn (rad).
    pub(crate) sweep: f64,
}

impl Arc {
    /// Point, outward normal and signed curvature at arc length `l` from the start.
    #[inline]
    fn eval(&self, l: f64) -> (Vector2<f64>, Vector2<f64>, f64) {
        let sign = self.sweep.signum();
        let (s, c) = (self.start + sign * l / self.radius).sin_cos();
        let radial = Vector2::new(c, s);
        (
            self.centre + radial * self.radius,
            radial * sign,
            sign / self.radius,
        )
    }

    /// The angle of `p − centre` from the start in the direction of travel, in [0, 2π)
    /// (`None` at the centre).
    #[inline]
    fn offset_of(&self, p: &Vector2<f64>) -> Option<f64> {
        let d = p - self.centre;
        (d.x != 0.0 || d.y != 0.0).then(|| angular_offset(d.y.atan2(d.x), self.start, self.sweep))
    }

    /// The two halves of the arc, in order.
    pub(crate) fn halves(&self) -> (Arc, Arc) {
        let half = 0.5 * self.sweep;
        (
            Arc {
                sweep: half,
                ..*self
            },
            Arc {
                start: self.start + half,
                sweep: half,
                ..*self
            },
        )
    }
}

impl Piece {
    pub(crate) fn length(&self) -> f64 {
        match *self {
            Piece::Line { length, .. } => length,
            Piece::Arc(a) => a.radius * a.sweep.abs(),
        }
    }

    /// Point, outward normal and signed curvature at arc length `l` from the piece's start.
    #[inline]
    fn eval(&self, l: f64) -> (Vector2<f64>, Vector2<f64>, f64) {
        match *self {
            Piece::Line {
                start, direction, ..
            } => (
                start + direction * l,
                Vector2::new(direction.y, -direction.x),
                0.0,
            ),
            Piece::Arc(a) => a.eval(l),
        }
    }

    /// Closest point of the piece to `p`, as arc length from the piece's start.
    #[inline]
    fn closest(&self, p: &Vector2<f64>) -> f64 {
        match *self {
            Piece::Line {
                start,
                direction,
                length,
            } => (p - start).dot(&direction).clamp(0.0, length),
            Piece::Arc(a) => {
                let Some(lambda) = a.offset_of(p) else {
                    return 0.0;
                };
                let width = a.sweep.abs();
                if lambda <= width {
                    lambda * a.radius
                } else if lambda - width < TAU - lambda {
                    width * a.radius
                } else {
                    0.0
                }
            }
        }
    }

    /// Ray parameters τ > 0 where the ray τ·`direction` from the origin meets the piece,
    /// with the arc length on the piece (at most two).
    fn ray(&self, direction: &Vector2<f64>, out: &mut [(f64, f64); 2]) -> usize {
        match *self {
            Piece::Line {
                start,
                direction: e,
                length,
            } => {
                let denom = cross(direction, &e);
                if denom == 0.0 {
                    return 0;
                }
                // τ d = start + l e  ⇒  τ = cross(start, e)/cross(d, e), l = cross(start, d)/cross(d, e)
                let tau = cross(&start, &e) / denom;
                let l = cross(&start, direction) / denom;
                if tau > 0.0 && (0.0..=length).contains(&l) {
                    out[0] = (tau, l);
                    1
                } else {
                    0
                }
            }
            Piece::Arc(a) => {
                // |τ d − c|² = r²: τ² − 2 τ d·c + |c|² − r² = 0.
                let b = direction.dot(&a.centre);
                let disc = b * b - (a.centre.norm_squared() - a.radius * a.radius);
                if disc < 0.0 {
                    return 0;
                }
                let root = disc.sqrt();
                let width = a.sweep.abs();
                let mut n = 0;
                for tau in [b - root, b + root] {
                    if tau > 0.0 && (n == 0 || tau != out[0].0) {
                        let lambda = a.offset_of(&(direction * tau)).unwrap_or(0.0);
                        if lambda <= width * (1.0 + 1e-15) {
                            out[n] = (tau, lambda.min(width) * a.radius);
                            n += 1;
                        }
                    }
                }
                n
            }
        }
    }

    /// Largest distance from the origin to a point of the piece.
    fn farthest(&self) -> f64 {
        let len = self.length();
        let ends = self.eval(0.0).0.norm().max(self.eval(len).0.norm());
        match *self {
            Piece::Line { .. } => ends,
            Piece::Arc(a) => {
                let n = a.centre.norm();
                if n == 0.0 {
                    return a.radius;
                }
                // The farthest point of the full circle is along +centre.
                let lambda = angular_offset(a.centre.y.atan2(a.centre.x), a.start, a.sweep);
                if lambda <= a.sweep.abs() {
                    ends.max(n + a.radius)
                } else {
                    ends
                }
            }
        }
    }
}

/// The angle from `start` to `angle` in the arc's direction of travel, in [0, 2π).
#[inline]
fn angular_offset(angle: f64, start: f64, sweep: f64) -> f64 {
    let raw = (angle - start) * sweep.signum();
    let w = raw.rem_euclid(TAU);
    if w >= TAU {
        0.0
    } else {
        w
    }
}

/// A closed outline of pieces, with the arc length at which each piece starts and which
/// joins are sharp corners.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Piecewise {
    pieces: Vec<Piece>,
    /// Arc length at the start of each piece (first = 0).
    starts: Vec<f64>,
    /// `sharp[i]`: the join at the start of piece i (end of piece i−1) is a sharp corner.
    sharp: Vec<bool>,
    perimeter: f64,
    size: f64,
    convex: bool,
    /// Shortest piece: the sampling step of the non-convex segment-depth search.
    shortest: f64,
}

/// Relative position tolerance (of the perimeter) within which an arc length is at a
/// sharp corner, and within which two ray crossings are the same point.
pub(crate) const CORNER_TOLERANCE: f64 = 1e-12;

impl Piecewise {
    /// Pieces with zero length are dropped (a NaN length is kept, so the perimeter is
    /// NaN and the shape's constructor refuses it); `sharp[i]` tells whether the join
    /// before piece i is a corner.
    pub(crate) fn new(pieces: Vec<(Piece, bool)>, convex: bool) -> Piecewise {
        let pieces: Vec<(Piece, bool)> = pieces
            .into_iter()
            .filter(|(p, _)| p.length() != 0.0)
            .collect();
        let mut starts = Vec::with_capacity(pieces.len());
        let mut total = 0.0;
        for (p, _) in &pieces {
            starts.push(total);
            total += p.length();
        }
        let size = pieces.iter().map(|(p, _)| p.farthest()).fold(0.0, f64::max);
        let shortest = pieces
            .iter()
            .map(|(p, _)| p.length())
            .fold(f64::INFINITY, f64::min);
        Piecewise {
            sharp: pieces.iter().map(|(_, s)| *s).collect(),
            pieces: pieces.into_iter().map(|(p, _)| p).collect(),
            starts,
            perimeter: total,
            size,
            convex,
            shortest,
        }
    }

    pub(crate) fn perimeter(&self) -> f64 {
        self.perimeter
    }
    pub(crate) fn size(&self) -> f64 {
        self.size
    }
    pub(crate) fn convex(&self) -> bool {
        self.convex
    }
    pub(crate) fn shortest_piece(&self) -> f64 {
        self.shortest
    }

    fn point(&self, i: usize, l: f64, corner: bool) -> OutlinePoint {
        let (point, normal, curvature) = self.pieces[i].eval(l);
        let mut arc = self.starts[i] + l;
        if arc >= self.perimeter {
            arc -= self.perimeter;
        }
        OutlinePoint {
            point,
            normal,
            curvature,
            s: arc / self.perimeter,
            arc_length: arc,
            corner,
        }
    }

    /// Index of the sharp join within [`CORNER_TOLERANCE`] of arc length `arc`, if any.
    fn corner_at(&self, arc: f64) -> Option<usize> {
        let tol = CORNER_TOLERANCE * self.perimeter;
        let n = self.pieces.len();
        let i = self.starts.partition_point(|&s| s <= arc);
        for j in [i.wrapping_sub(1), i] {
            let j = if j == usize::MAX { n - 1 } else { j % n };
            if self.sharp[j] {
                let d = (arc - self.starts[j]).abs();
                if d <= tol || (self.perimeter - d) <= tol {
                    return Some(j);
                }
            }
        }
        None
    }

    /// The point at arc length `arc` ∈ [0, perimeter); `None` on a sharp corner.
    pub(crate) fn at_arc(&self, arc: f64) -> Option<OutlinePoint> {
        if self.corner_at(arc).is_some() {
            return None;
        }
        let i = self.starts.partition_point(|&s| s <= arc).max(1) - 1;
        Some(self.point(
            i,
            (arc - self.starts[i]).clamp(0.0, self.pieces[i].length()),
            false,
        ))
    }

    /// Points along the outline, every piece's start included (so sharp corners are
    /// exact), about `n` in all, arcs sampled by angle.
    pub(crate) fn polyline(&self, n: usize) -> Vec<Vector2<f64>> {
        let mut out = Vec::with_capacity(n + 2 * self.pieces.len());
        for piece in &self.pieces {
            let len = piece.length();
            let k = match piece {
                Piece::Line { .. } => 1,
                Piece::Arc(a) => ((n as f64 * len / self.perimeter).ceil() as usize)
                    .max((a.sweep.abs() / 0.1).ceil() as usize),
            };
            for i in 0..k {
                out.push(piece.eval(len * i as f64 / k as f64).0);
            }
        }
        out
    }

    /// Points along the outline, counter-clockwise from the start, every piece's start
    /// included (so sharp corners are exact) and each arc split into equal chords whose
    /// sagitta r (1 − cos(θ/2)) is at most `tolerance` (> 0): the closed polygon through
    /// them is within `tolerance` of the outline.
    pub(crate) fn chords(&self, tolerance: f64) -> Vec<Vector2<f64>> {
        let mut out = Vec::new();
        for piece in &self.pieces {
            let len = piece.length();
            let k = match piece {
                Piece::Line { .. } => 1,
                Piece::Arc(a) => {
                    let cos_half = 1.0 - (tolerance / a.radius).min(1.0);
                    let angle = (2.0 * cos_half.acos()).min(std::f64::consts::FRAC_PI_2);
                    ((a.sweep.abs() / angle).ceil() as usize).max(1)
                }
            };
            for i in 0..k {
                out.push(piece.eval(len * i as f64 / k as f64).0);
            }
        }
        out
    }

    /// Crossings of the ray from the origin at unit `direction`: (count of distinct
    /// crossings, capped at 2; arc length of the first).
    pub(crate) fn ray(&self, direction: &Vector2<f64>) -> (usize, f64) {
        let tol = CORNER_TOLERANCE * self.perimeter;
        let mut found = 0;
        let mut first = 0.0;
        let mut buf = [(0.0, 0.0); 2];
        for (i, piece) in self.pieces.iter().enumerate() {
            let n = piece.ray(direction, &mut buf);
            for &(_, l) in &buf[..n] {
                let mut arc = self.starts[i] + l;
                if arc >= self.perimeter {
                    arc -= self.perimeter;
                }
                if found == 0 {
                    first = arc;
                    found = 1;
                } else {
                    let d = (arc - first).abs();
                    if d > tol && self.perimeter - d > tol {
                        return (2, first);
                    }
                }
            }
        }
        (found, first)
    }

    /// The closest outline point to `p`; at a sharp corner `corner` is set, the normal is
    /// the bisector of the two faces' normals and the curvature 0.
    pub(crate) fn closest(&self, p: &Vector2<f64>) -> OutlinePoint {
        let mut best = (f64::INFINITY, 0, 0.0);
        for (i, piece) in self.pieces.iter().enumerate() {
            let l = piece.closest(p);
            let d = (piece.eval(l).0 - p).norm_squared();
            if d < best.0 {
                best = (d, i, l);
            }
        }
        let (_, i, l) = best;
        let n = self.pieces.len();
        let at_start = l == 0.0 && self.sharp[i];
        let at_end = l == self.pieces[i].length() && self.sharp[(i + 1) % n];
        if at_start || at_end {
            let (before, after) = if at_start {
                ((i + n - 1) % n, i)
            } else {
                (i, (i + 1) % n)
            };
            let n_before = self.pieces[before].eval(self.pieces[before].length()).1;
            let n_after = self.pieces[after].eval(0.0).1;
            let mut q = if at_start {
                self.point(i, 0.0, true)
            } else {
                self.point(i, l, true)
            };
            let bisector = n_before + n_after;
            q.normal = if bisector.norm() > 0.0 {
                bisector.normalize()
            } else {
                n_after
            };
            q.curvature = 0.0;
            q
        } else {
            self.point(i, l, false)
        }
    }
}
