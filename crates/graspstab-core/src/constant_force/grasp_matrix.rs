//! The grasp matrix of Svinin et al. eq (9) and its factorisation through the geometric
//! centre: B_o = B_oc B_c, B_c B_cᵀ = diag{nI, J_c} (eq 10), B_o⁺ = B_c⁺ B_oc⁻¹.
//!
//! Forces are the block vector f = {f_1ᵀ, …, f_nᵀ}ᵀ and wrenches {force; moment}: 3 rows in
//! the plane (the moment is the scalar z component), 6 in space. These matrices are what
//! eqs (12)-(13) evaluate in closed form; they are here to state and check that algebra.

use nalgebra::{DMatrix, Vector3};

use crate::constant_force::checks::{check_dim, embed_rows};
use crate::constant_force::decomposition::contacts_error;
use crate::error::Result;

/// The rows of the moment of a force at `p`: [Ω(p)] (3×3 spatial) or the row
/// [−p_y, p_x] (planar), written at (row, col) of `m`.
fn put_moment(m: &mut DMatrix<f64>, dim: usize, row: usize, col: usize, p: &Vector3<f64>) {
    if dim == 2 {
        m[(row, col)] = -p.y;
        m[(row, col + 1)] = p.x;
    } else {
        m.view_mut((row, col), (3, 3)).copy_from(&p.cross_matrix());
    }
}

fn wrench_rows(dim: usize) -> usize {
    if dim == 2 {
        3
    } else {
        6
    }
}

/// B_o (eq 9): B_o f = {Σ f_i; Σ ρ_i × f_i} for contact points given as rows (n × dim).
///
/// ```
/// use graspstab_core::constant_force::grasp_matrix;
/// use nalgebra::{DMatrix, DVector};
/// let rho = DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]);
/// let f = DVector::from_vec(vec![-10.0, 0.49, 10.0, 0.49]);
/// let w = grasp_matrix(&rho).unwrap() * f;
/// assert!((w - DVector::from_vec(vec![0.0, 0.98, 0.0])).amax() < 1e-15); // holds 0.1 kg
/// ```
pub fn grasp_matrix(points: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n, dim) = points.shape();
    check_dim(dim)?;
    let mut b = DMatrix::zeros(wrench_rows(dim), dim * n);
    for (i, p) in embed_rows(points).iter().enumerate() {
        for c in 0..dim {
            b[(c, dim * i + c)] = 1.0;
        }
        put_moment(&mut b, dim, dim, dim * i, p);
    }
    Ok(b)
}

/// The factors of eq (9), (B_oc, B_c), with B_oc = [[I, 0], [Ω(ρ_c), I]] and
/// B_c = [[I … I], [Ω(r_1) … Ω(r_n)]], r_i = ρ_i − ρ_c (eq 8).
///
/// ```
/// use graspstab_core::constant_force::{centred_grasp_matrices, grasp_matrix};
/// use nalgebra::DMatrix;
/// let rho = DMatrix::from_row_slice(3, 3, &[0.03, 0.0, 0.01, -0.01, 0.02, 0.0, -0.01, -0.02, 0.02]);
/// let (b_oc, b_c) = centred_grasp_matrices(&rho).unwrap();
/// assert!((&b_oc * &b_c - grasp_matrix(&rho).unwrap()).amax() < 1e-15);
/// let gram = &b_c * b_c.transpose(); // diag{nI, J_c} (eq 10)
/// assert!(gram.view((0, 3), (3, 3)).amax() < 1e-15 && (gram[(0, 0)] - 3.0).abs() < 1e-15);
/// ```
pub fn centred_grasp_matrices(points: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let (n, dim) = points.shape();
    check_dim(dim)?;
    if n == 0 {
        return Err(contacts_error("no contact points".into()));
    }
    let pts = embed_rows(points);
    let rho_c = pts.iter().sum::<Vector3<f64>>() / n as f64;
    let rows = wrench_rows(dim);
    let mut b_oc = DMatrix::identity(rows, rows);
    put_moment(&mut b_oc, dim, dim, 0, &rho_c);
    let r: Vec<Vector3<f64>> = pts.iter().map(|p| p - rho_c).collect();
    let centred = DMatrix::from_fn(n, dim, |i, c| r[i][c]);
    Ok((b_oc, grasp_matrix(&centred)?))
}

/// B_c⁺ = B_cᵀ diag{I/n, J_c⁻¹} (eq 10; explicit because Σ r_i = 0), and with it
/// B_o⁺ = B_c⁺ B_oc⁻¹, the minimum-norm solution operator of eq (11).
///
/// Errors when J_c is singular (coincident or, in space, collinear contacts).
///
/// ```
/// use graspstab_core::constant_force::{centred_grasp_matrices, centred_pseudo_inverse};
/// use nalgebra::DMatrix;
/// let rho = DMatrix::from_row_slice(3, 2, &[0.03, 0.01, -0.01, 0.02, -0.01, -0.02]);
/// let (_, b_c) = centred_grasp_matrices(&rho).unwrap();
/// let pinv = centred_pseudo_inverse(&rho).unwrap();
/// assert!((&b_c * &pinv - DMatrix::identity(3, 3)).amax() < 1e-12);
/// ```
pub fn centred_pseudo_inverse(points: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n, dim) = points.shape();
    let (_, b_c) = centred_grasp_matrices(points)?;
    let rows = wrench_rows(dim);
    let gram = &b_c * b_c.transpose();
    let j_c = gram.view((dim, dim), (rows - dim, rows - dim)).into_owned();
    let scale = j_c.amax();
    let j_inv = j_c
        .clone()
        .try_inverse()
        .filter(|inv| scale > 0.0 && inv.amax() * scale < 1e10)
        .ok_or_else(|| {
            contacts_error(format!(
                "J_c (eq 10) of these {n} contacts is singular: they coincide{}",
                if dim == 3 { " or lie on one line" } else { "" }
            ))
        })?;
    let mut weights = DMatrix::zeros(rows, rows);
    for c in 0..dim {
        weights[(c, c)] = 1.0 / n as f64;
    }
    weights
        .view_mut((dim, dim), (rows - dim, rows - dim))
        .copy_from(&j_inv);
    Ok(b_c.transpose() * weights)
}
