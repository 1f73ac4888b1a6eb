//! `graspstab.Shape`: an object outline ([`graspstab_core::shape::Shape`]) and its
//! queries, in the object frame Σ_bo (metres).

use graspstab_core::shape::{OutlinePoint, Shape, ShapeError};
use nalgebra::Vector2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{array, float_input, Expected};
use crate::build::PYTHON_ORIGIN;
use crate::errors::key_error;

/// The parameter a shape error is about, as the key of the `GraspError`.
fn error_key(e: &ShapeError) -> String {
    match e {
        ShapeError::NotPositive { what, .. } => (*what).to_string(),
        ShapeError::Invalid { what, .. } => what.clone(),
        ShapeError::TooFewPoints { .. }
        | ShapeError::CoincidentPoints { .. }
        | ShapeError::SelfIntersecting { .. }
        | ShapeError::NotCounterClockwise { .. } => "points".into(),
        ShapeError::CornerRadiusTooLarge { .. } => "corner_radius".into(),
        ShapeError::SOutOfRange { .. } | ShapeError::SharpCorner { .. } => "s".into(),
        ShapeError::AngleNotFinite { .. }
        | ShapeError::RayCrossesMoreThanOnce { .. }
        | ShapeError::RayMisses { .. } => "angle".into(),
        _ => String::new(),
    }
}

/// A `GraspError` (a `ValueError`) naming the parameter of a shape error.
fn shape_error(py: Python<'_>, e: &ShapeError) -> PyErr {
    key_error(py, PYTHON_ORIGIN, &error_key(e), e.to_string())
}

/// An outline point as a dict: `point` and `normal` ((2,) arrays, object frame),
/// `curvature` (1/m, > 0 convex), `arc_length` (m) and `s` (fraction of the perimeter).
fn point_dict<'py>(py: Python<'py>, p: &OutlinePoint) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("point", array(py, vec![p.point.x, p.point.y], &[2])?)?;
    d.set_item("normal", array(py, vec![p.normal.x, p.normal.y], &[2])?)?;
    d.set_item("curvature", p.curvature)?;
    d.set_item("arc_length", p.arc_length)?;
    d.set_item("s", p.s)?;
    Ok(d)
}

/// Points of a polygon or spline: an (N, 2) array-like of floats.
fn points(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    let flat = float_input(
        py,
        value,
        &Expected {
            name: "points",
            dims: vec![("N", None), ("xy", Some(2))],
        },
    )?;
    Ok(flat.chunks(2).map(|c| [c[0], c[1]]).collect())
}

/// An object outline in the object frame Σ_bo (metres), running counter-clockwise around
/// its interior: build it with `Shape.circle(r)`, `Shape.ellipse(a, b)`,
/// `Shape.stadium(length, radius)`, `Shape.rectangle(w, h, corner_radius=0)`,
/// `Shape.polygon(points, corner_radius=0)` or `Shape.spline(points)` (the shapes of a
/// grasp file's `[object.shape]`, docs/grasp-files.md).
///
/// The outline parameter `s` is the arc length from the start point as a fraction of
/// the perimeter, in [0, 1). Invalid parameters raise `GraspError` (a `ValueError`) whose
/// `key` names the parameter (`radius`, `semi_axes[1]`, `points`, `corner_radius`, ...).
#[pyclass(module = "graspstab", name = "Shape", frozen)]
#[derive(Clone)]
pub struct PyShape {
    pub(crate) shape: Shape,
}

fn built(py: Python<'_>, r: Result<Shape, ShapeError>) -> PyResult<PyShape> {
    r.map(|shape| PyShape { shape })
        .map_err(|e| shape_error(py, &e))
}

#[pymethods]
impl PyShape {
    /// A circle of `radius` (m, > 0) centred on the origin.
    #[staticmethod]
    fn circle(py: Python<'_>, radius: f64) -> PyResult<Self> {
        built(py, Shape::circle(radius))
    }

    /// An ellipse with semi-axes `a` along x and `b` along y (m, > 0), centred on the origin.
    #[staticmethod]
    fn ellipse(py: Python<'_>, a: f64, b: f64) -> PyResult<Self> {
        built(py, Shape::ellipse(a, b))
    }

    /// A stadium: semicircles of `radius` centred at (±length/2, 0), joined by the flat
    /// faces y = ±radius (m, both > 0).
    #[staticmethod]
    fn stadium(py: Python<'_>, length: f64, radius: f64) -> PyResult<Self> {
        built(py, Shape::stadium(length, radius))
    }

    /// A `w` × `h` rectangle centred on the origin, its corners rounded by
    /// `corner_radius` (0: sharp; at most min(w, h)/2).
    #[staticmethod]
    #[pyo3(signature = (w, h, corner_radius = 0.0))]
    fn rectangle(py: Python<'_>, w: f64, h: f64, corner_radius: f64) -> PyResult<Self> {
        built(py, Shape::rectangle(w, h, corner_radius))
    }

    /// A simple polygon through `points` ((N, 2), N >= 3, counter-clockwise), every vertex
    /// rounded by a fillet of `corner_radius` (0: sharp).
    #[staticmethod]
    #[pyo3(signature = (points, corner_radius = 0.0))]
    fn polygon(py: Python<'_>, points: &Bound<'_, PyAny>, corner_radius: f64) -> PyResult<Self> {
        let pts = self::points(py, points)?;
        built(py, Shape::polygon(&pts, corner_radius))
    }

    /// The closed periodic C² cubic spline through `points` ((N, 2), N >= 4,
    /// counter-clockwise); concave stretches are allowed.
    #[staticmethod]
    fn spline(py: Python<'_>, points: &Bound<'_, PyAny>) -> PyResult<Self> {
        let pts = self::points(py, points)?;
        built(py, Shape::spline(&pts))
    }

    /// The point at outline parameter `s` in [0, 1): a dict with `point`, `normal`
    /// (outward, unit), `curvature` (1/m: > 0 convex, < 0 concave, 0 flat), `arc_length`
    /// (m) and `s`. Raises `GraspError` (key `s`) outside [0, 1) or on a sharp corner.
    fn at_s<'py>(&self, py: Python<'py>, s: f64) -> PyResult<Bound<'py, PyDict>> {
        let p = self.shape.at_s(s).map_err(|e| shape_error(py, &e))?;
        point_dict(py, &p)
    }

    /// The point where the ray from the origin at polar angle `phi` (rad) crosses the
    /// outline, as `at_s` gives it. Raises `GraspError` (key `angle`) when the ray crosses
    /// more than once or not at all, or hits a sharp corner.
    fn at_angle<'py>(&self, py: Python<'py>, phi: f64) -> PyResult<Bound<'py, PyDict>> {
        let p = self.shape.at_angle(phi).map_err(|e| shape_error(py, &e))?;
        point_dict(py, &p)
    }

    /// The perimeter (m).
    #[getter]
    fn perimeter(&self) -> f64 {
        self.shape.perimeter()
    }

    /// R, the largest distance from the origin to the outline (m).
    #[getter]
    fn size(&self) -> f64 {
        self.shape.size()
    }

    /// The signed distance from the point `(x, y)` to the outline (m): < 0 inside.
    fn signed_distance(&self, x: f64, y: f64) -> f64 {
        self.shape.signed_distance(&Vector2::new(x, y))
    }

    /// About `n` points along the outline from the start point, counter-clockwise, as an
    /// (N, 2) array (for drawing; sharp corners included exactly).
    #[pyo3(signature = (n = 256))]
    fn polyline<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = "crate::counts::n")] n: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = self.shape.polyline(n);
        let m = pts.len();
        array(py, pts.iter().flat_map(|p| [p.x, p.y]).collect(), &[m, 2])
    }

    fn __repr__(&self) -> String {
        let kind = match &self.shape {
            Shape::Circle(_) => "circle",
            Shape::Ellipse(_) => "ellipse",
            Shape::Stadium(_) => "stadium",
            Shape::Rectangle(_) => "rectangle",
            Shape::Polygon(_) => "polygon",
            Shape::Spline(_) => "spline",
        };
        format!(
            "Shape.{kind}(perimeter={} m, size={} m)",
            self.shape.perimeter(),
            self.shape.size()
        )
    }
}
