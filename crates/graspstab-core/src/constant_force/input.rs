//! A constant-force problem as data: contact points, mass, gravity and either the forces
//! or the virtual-spring parameters α. The TOML form is in [`crate::constant_force::file`]
//! (feature `toml`).

use nalgebra::{DMatrix, DVector, Vector2, Vector3};

use crate::constant_force::analysis::{
    analyse_planar, analyse_spatial, forces_from_alpha, ConstantForceAnalysis,
};
use crate::error::{GraspError, Result};

/// How the loading is given.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// The forces on the body, one row per contact (n × dim).
    Forces(DMatrix<f64>),
    /// α_ij per pair in the order (1,2), (1,3), …, (2,3), …; the forces follow from eq (15),
    /// f = B_o⁺ Φ_o + P_Iα α.
    Alpha(DVector<f64>),
}

/// One constant-force problem.
///
/// ```
/// use graspstab_core::constant_force::{ConstantForceInput, Load};
/// use nalgebra::{DMatrix, DVector};
/// let input = ConstantForceInput {
///     name: None,
///     dim: 2,
///     mass: 0.1,
///     gravity: DVector::from_vec(vec![0.0, -9.8]),
///     points: DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]),
///     load: Load::Alpha(DVector::from_vec(vec![-0.8])), // a 10 N squeeze over 4 cm
/// };
/// let f = input.forces().unwrap();
/// assert!((f[(0, 0)] + 10.0).abs() < 1e-12 && (f[(0, 1)] - 0.49).abs() < 1e-12);
/// assert!((input.analyse().unwrap().stiffness[(0, 0)] + 0.4).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantForceInput {
    /// Optional name echoed in reports.
    pub name: Option<String>,
    /// 2 (planar) or 3 (spatial).
    pub dim: usize,
    /// Body mass m (kg), ≥ 0.
    pub mass: f64,
    /// Gravity g (m/s²), `dim` components.
    pub gravity: DVector<f64>,
    /// Contact points ρ_i from the centre of mass (m), one row per contact (n × dim).
    pub points: DMatrix<f64>,
    /// Forces or α.
    pub load: Load,
}

impl ConstantForceInput {
    /// The forces on the body (rows), from eq (15) when α is given.
    pub fn forces(&self) -> Result<DMatrix<f64>> {
        match &self.load {
            Load::Forces(f) => {
                if f.shape() != self.points.shape() {
                    return Err(GraspError::Invalid(format!(
                        "forces are {}×{} but the contact points are {}×{}",
                        f.nrows(),
                        f.ncols(),
                        self.points.nrows(),
                        self.points.ncols()
                    )));
                }
                Ok(f.clone())
            }
            Load::Alpha(alpha) => forces_from_alpha(&self.points, alpha, self.mass, &self.gravity),
        }
    }

    /// The full analysis ([`analyse_planar`] or [`analyse_spatial`]).
    pub fn analyse(&self) -> Result<ConstantForceAnalysis> {
        if self.points.ncols() != self.dim || self.gravity.len() != self.dim {
            return Err(GraspError::OutOfRange {
                key: "dim".into(),
                reason: format!(
                    "dim = {} but the points have {} and gravity {} components",
                    self.dim,
                    self.points.ncols(),
                    self.gravity.len()
                ),
            });
        }
        let forces = self.forces()?;
        let g = &self.gravity;
        match self.dim {
            2 => {
                let v2 = |m: &DMatrix<f64>| -> Vec<Vector2<f64>> {
                    m.row_iter().map(|r| Vector2::new(r[0], r[1])).collect()
                };
                analyse_planar(&v2(&self.points), &v2(&forces), self.mass, Vector2::new(g[0], g[1]))
            }
            3 => {
                let v3 = |m: &DMatrix<f64>| -> Vec<Vector3<f64>> {
                    m.row_iter().map(|r| Vector3::new(r[0], r[1], r[2])).collect()
                };
                analyse_spatial(
                    &v3(&self.points),
                    &v3(&forces),
                    self.mass,
                    Vector3::new(g[0], g[1], g[2]),
                )
            }
            d => Err(GraspError::OutOfRange {
                key: "dim".into(),
                reason: format!("must be 2 or 3, got {d}"),
            }),
        }
    }
}
