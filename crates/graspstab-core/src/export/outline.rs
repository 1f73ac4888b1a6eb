//! The object's outline as MuJoCo solids: prisms along MuJoCo's y axis (the normal of the
//! plane of motion) whose cross-section in the plane y = 0 is the outline.
//!
//! Where primitives are exact in the plane they are used: a circle is a cylinder, an
//! ellipse an ellipsoid (its mid-plane section is the ellipse), a stadium a box and two
//! cylinders, a rectangle with rounded corners two crossing boxes and four cylinders (one
//! box when the corners are sharp). A polygon with fillets and a spline become convex
//! prisms (MuJoCo meshes, which MuJoCo collides by their convex hulls): the outline is
//! replaced by the polygon of [`Shape::polyline_within`] with the tolerance
//! [`OUTLINE_TOLERANCE`] · R, and a concave polygon is split into convex pieces (ear
//! clipping, then neighbouring pieces merged while the union stays convex: Hertel and
//! Mehlhorn). The union of the pieces is that polygon, so the cross-section is within
//! [`OUTLINE_TOLERANCE`] · R of the outline.

use nalgebra::Vector2;

use crate::se2::cross;
use crate::shape::Shape;

/// The distance (relative to the shape's size R) within which the exported cross-section
/// follows the outline where no primitive is exact (polygons, splines).
pub const OUTLINE_TOLERANCE: f64 = 1e-3;

/// One solid of the exported outline, in the object frame (its cross-section in the plane
/// of motion; every solid extends the same half-thickness along MuJoCo's y).
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A cylinder along y: a disc in the plane.
    Cylinder {
        /// Centre (m).
        centre: Vector2<f64>,
        /// Radius (m).
        radius: f64,
    },
    /// An ellipsoid centred on the origin with semi-axes a along x and b along y of the
    /// plane (its third semi-axis is the half-thickness).
    Ellipsoid {
        /// [a, b] (m).
        semi_axes: [f64; 2],
    },
    /// A box with the object frame's axes: the rectangle centre ± half_size.
    Box {
        /// Centre (m).
        centre: Vector2<f64>,
        /// Half the extent along x and y (m).
        half_size: [f64; 2],
    },
    /// A convex prism (a MuJoCo mesh): its section, counter-clockwise.
    Prism {
        /// The convex polygon's vertices, points of the outline.
        vertices: Vec<Vector2<f64>>,
    },
}

/// The solids whose union is the outline (exactly for circle, ellipse, stadium and
/// rectangle; within [`OUTLINE_TOLERANCE`] · R otherwise).
///
/// ```
/// use graspstab_core::export::outline::{outline_solids, Solid};
/// use graspstab_core::shape::Shape;
/// let stadium = outline_solids(&Shape::stadium(0.02, 0.01).unwrap());
/// assert_eq!(stadium.len(), 3); // a box and two cylinders
/// assert!(matches!(stadium[0], Solid::Box { half_size: [h, r], .. } if h == 0.01 && r == 0.01));
/// let blob = Shape::spline(&[[0.02, 0.0], [0.0, 0.015], [-0.02, 0.0], [0.0, -0.015]]).unwrap();
/// assert!(matches!(outline_solids(&blob)[..], [Solid::Prism { .. }])); // convex: one piece
/// ```
pub fn outline_solids(shape: &Shape) -> Vec<Solid> {
    match shape {
        Shape::Circle(c) => vec![Solid::Cylinder {
            centre: Vector2::zeros(),
            radius: c.radius(),
        }],
        Shape::Ellipse(e) => vec![Solid::Ellipsoid {
            semi_axes: e.semi_axes(),
        }],
        Shape::Stadium(st) => {
            let (h, r) = (0.5 * st.length(), st.radius());
            vec![
                Solid::Box {
                    centre: Vector2::zeros(),
                    half_size: [h, r],
                },
                Solid::Cylinder {
                    centre: Vector2::new(h, 0.0),
                    radius: r,
                },
                Solid::Cylinder {
                    centre: Vector2::new(-h, 0.0),
                    radius: r,
                },
            ]
        }
        Shape::Rectangle(rect) => {
            let [w, h] = rect.size();
            let r = rect.corner_radius();
            let (x, y) = (0.5 * w, 0.5 * h);
            let (ix, iy) = (x - r, y - r);
            let mut out = Vec::with_capacity(6);
            let centre = Vector2::zeros();
            if iy > 0.0 {
                out.push(Solid::Box {
                    centre,
                    half_size: [x, iy],
                });
            }
            if r > 0.0 && ix > 0.0 {
                out.push(Solid::Box {
                    centre,
                    half_size: [ix, y],
                });
            }
            if r > 0.0 {
                for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                    out.push(Solid::Cylinder {
                        centre: Vector2::new(sx * ix, sy * iy),
                        radius: r,
                    });
                }
            }
            out
        }
        Shape::Polygon(_) | Shape::Spline(_) => {
            let points = shape.polyline_within(OUTLINE_TOLERANCE * shape.size());
            convex_pieces(&points)
                .into_iter()
                .map(|vertices| Solid::Prism { vertices })
                .collect()
        }
    }
}

/// 2 × the signed area of the triangle (a, b, c): > 0 counter-clockwise.
fn turn(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> f64 {
    cross(&(b - a), &(c - b))
}

/// The simple counter-clockwise polygon `points` as convex polygons (counter-clockwise)
/// whose union it is: one piece when it is convex, else ear clipping and Hertel–Mehlhorn
/// merging. Vertices on a straight line with their neighbours are dropped first (they do
/// not change the polygon).
fn convex_pieces(points: &[Vector2<f64>]) -> Vec<Vec<Vector2<f64>>> {
    let scale = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
    // |turn| below this is a straight line: 1e-14 of the scale squared.
    let flat = 1e-14 * scale * scale;
    let mut pts: Vec<Vector2<f64>> = points.to_vec();
    loop {
        let n = pts.len();
        if n <= 3 {
            break;
        }
        let Some(i) =
            (0..n).find(|&i| turn(&pts[(i + n - 1) % n], &pts[i], &pts[(i + 1) % n]).abs() <= flat)
        else {
            break;
        };
        pts.remove(i);
    }
    let n = pts.len();
    if (0..n).all(|i| turn(&pts[(i + n - 1) % n], &pts[i], &pts[(i + 1) % n]) > 0.0) {
        return vec![pts];
    }
    let triangles = ear_clip(&pts, flat);
    merge_convex(&pts, triangles, flat)
        .into_iter()
        .map(|piece| piece.into_iter().map(|i| pts[i]).collect())
        .collect()
}

/// Whether p lies in the closed triangle (a, b, c), counter-clockwise.
fn in_triangle(p: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> bool {
    cross(&(b - a), &(p - a)) >= 0.0
        && cross(&(c - b), &(p - b)) >= 0.0
        && cross(&(a - c), &(p - c)) >= 0.0
}

/// Triangles (indices, counter-clockwise) of the simple counter-clockwise polygon `pts` by
/// ear clipping: a convex vertex whose triangle holds no other vertex is cut off. If round
/// off leaves no ear, the most convex vertex is cut.
fn ear_clip(pts: &[Vector2<f64>], flat: f64) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    let mut out = Vec::with_capacity(pts.len());
    while idx.len() > 3 {
        let m = idx.len();
        let corner = |i: usize| (idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]);
        let ear = (0..m).find(|&i| {
            let (a, b, c) = corner(i);
            turn(&pts[a], &pts[b], &pts[c]) > flat
                && !idx.iter().any(|&j| {
                    j != a && j != b && j != c && in_triangle(&pts[j], &pts[a], &pts[b], &pts[c])
                })
        });
        let i = ear.unwrap_or_else(|| {
            (0..m)
                .max_by(|&i, &j| {
                    let t = |k: usize| {
                        let (a, b, c) = corner(k);
                        turn(&pts[a], &pts[b], &pts[c])
                    };
                    t(i).total_cmp(&t(j))
                })
                .unwrap_or(0)
        });
        let (a, b, c) = corner(i);
        out.push([a, b, c]);
        idx.remove(i);
    }
    out.push([idx[0], idx[1], idx[2]]);
    out
}

/// Hertel–Mehlhorn: neighbouring pieces (sharing an edge) are merged while the union
/// stays convex (at most four times the fewest convex pieces).
fn merge_convex(pts: &[Vector2<f64>], triangles: Vec<[usize; 3]>, flat: f64) -> Vec<Vec<usize>> {
    let mut pieces: Vec<Vec<usize>> = triangles.into_iter().map(|t| t.to_vec()).collect();
    let convex_at =
        |prev: usize, at: usize, next: usize| turn(&pts[prev], &pts[at], &pts[next]) >= -flat;
    loop {
        let mut merged = false;
        'search: for p in 0..pieces.len() {
            let lp = pieces[p].len();
            for e in 0..lp {
                let (a, b) = (pieces[p][e], pieces[p][(e + 1) % lp]);
                for q in p + 1..pieces.len() {
                    let lq = pieces[q].len();
                    let Some(f) =
                        (0..lq).find(|&f| pieces[q][f] == b && pieces[q][(f + 1) % lq] == a)
                    else {
                        continue;
                    };
                    // p from b round to a, then q's vertices strictly between a and b
                    let mut union: Vec<usize> =
                        (0..lp).map(|i| pieces[p][(e + 1 + i) % lp]).collect();
                    union.extend((2..lq).map(|i| pieces[q][(f + i) % lq]));
                    let n = union.len();
                    let at_a = lp - 1; // a's place in the union; b is at 0
                    let ok = convex_at(union[at_a - 1], union[at_a], union[(at_a + 1) % n])
                        && convex_at(union[n - 1], union[0], union[1]);
                    if ok {
                        pieces[p] = union;
                        pieces.swap_remove(q);
                        merged = true;
                        break 'search;
                    }
                }
            }
        }
        if !merged {
            return pieces;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(poly: &[Vector2<f64>]) -> f64 {
        let n = poly.len();
        0.5 * (0..n)
            .map(|i| cross(&poly[i], &poly[(i + 1) % n]))
            .sum::<f64>()
    }

    #[test]
    fn a_concave_polygon_splits_into_convex_pieces_of_the_same_area() {
        // an L and a comb: concave, each piece convex, areas add up
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let comb = [
            [0.0, 0.0],
            [5.0, 0.0],
            [5.0, 3.0],
            [4.0, 3.0],
            [4.0, 1.0],
            [3.0, 1.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        for (points, at_most) in [(&l[..], 2), (&comb[..], 8)] {
            let pts: Vec<Vector2<f64>> = points.iter().map(|p| Vector2::new(p[0], p[1])).collect();
            let pieces = convex_pieces(&pts);
            assert!(
                pieces.len() >= 2 && pieces.len() <= at_most,
                "{}",
                pieces.len()
            );
            let total: f64 = pieces.iter().map(|p| area(p)).sum();
            assert!((total - area(&pts)).abs() < 1e-12, "{total}");
            for piece in &pieces {
                let n = piece.len();
                assert!((0..n).all(|i| turn(
                    &piece[(i + n - 1) % n],
                    &piece[i],
                    &piece[(i + 1) % n]
                ) >= 0.0));
            }
        }
    }
}
