//! A constant-force problem as data: contact points, mass, gravity and either the forces
//! or the virtual-spring parameters α. The TOML form is in [`crate::constant_force::file`]
//! (feature `toml`).

use nalgebra::{DMatrix, DVector};

use crate::constant_force::analysis::{
    analyse_rows, forces_from_alpha_with_pairs, ConstantForceAnalysis,
};
use crate::constant_force::springs::VirtualSprings;
use crate::error::{GraspError, Result};

/// How the loading is given.
///
/// ```
/// use graspstab_core::constant_force::Load;
/// let load = Load::Alpha { alpha: nalgebra::DVector::from_vec(vec![-0.8]), pairs: None };
/// assert!(matches!(load, Load::Alpha { .. }));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// The forces on the body, one row per contact (n × dim).
    Forces(DMatrix<f64>),
    /// α_ij per pair, in the order of `pairs` (default (1,2), (1,3), …, (2,3), …); the forces
    /// follow from eq (15), f = B_o⁺ Φ_o + P_Iα α.
    Alpha {
        /// The values.
        alpha: DVector<f64>,
        /// Their pairs (1-based), `None` for the default order.
        pairs: Option<Vec<(usize, usize)>>,
    },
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
///     load: Load::Alpha { alpha: DVector::from_vec(vec![-0.8]), pairs: None }, // 10 N over 4 cm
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
    ///
    /// ```
    /// use graspstab_core::constant_force::{ConstantForceInput, Load};
    /// use nalgebra::{DMatrix, DVector};
    /// let input = ConstantForceInput {
    ///     name: None, dim: 2, mass: 0.0, gravity: DVector::zeros(2),
    ///     points: DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]),
    ///     load: Load::Alpha { alpha: DVector::from_vec(vec![0.4]), pairs: Some(vec![(2, 1)]) },
    /// };
    /// let f = input.forces().unwrap();
    /// assert!((f[(1, 0)] + 5.0).abs() < 1e-12); // α_21 = α_12 > 0: contact 2 pulled outwards
    /// ```
    pub fn forces(&self) -> Result<DMatrix<f64>> {
        self.check_dim()?;
        match &self.load {
            Load::Forces(f) => Ok(f.clone()),
            Load::Alpha { alpha, pairs } => {
                let default;
                let pairs = match pairs {
                    Some(p) => p.as_slice(),
                    None => {
                        default = VirtualSprings::new(&self.points)?.pairs;
                        default.as_slice()
                    }
                };
                forces_from_alpha_with_pairs(&self.points, pairs, alpha, self.mass, &self.gravity)
            }
        }
    }

    /// The full analysis ([`analyse_rows`]), α reported in the input's pair order.
    ///
    /// ```
    /// use graspstab_core::constant_force::{ConstantForceInput, Load};
    /// use nalgebra::{DMatrix, DVector};
    /// let input = ConstantForceInput {
    ///     name: None, dim: 2, mass: 0.0, gravity: DVector::zeros(2),
    ///     points: DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]),
    ///     load: Load::Forces(DMatrix::from_row_slice(2, 2, &[5.0, 0.0, -5.0, 0.0])),
    /// };
    /// assert!(input.analyse().unwrap().verdict.stable); // pulling apart: K = 0.2 > 0
    /// ```
    pub fn analyse(&self) -> Result<ConstantForceAnalysis> {
        let forces = self.forces()?;
        let pairs = match &self.load {
            Load::Alpha { pairs: Some(p), .. } => Some(p.as_slice()),
            _ => None,
        };
        analyse_rows(&self.points, &forces, self.mass, &self.gravity, pairs)
    }

    fn check_dim(&self) -> Result<()> {
        if self.dim != 2 && self.dim != 3 {
            return Err(GraspError::OutOfRange {
                key: "dim".into(),
                reason: format!("must be 2 or 3, got {}", self.dim),
            });
        }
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
        Ok(())
    }
}
