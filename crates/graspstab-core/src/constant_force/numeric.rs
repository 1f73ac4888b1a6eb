//! Small dense linear algebra done by Jacobi rotations: the symmetric eigen-decomposition
//! and the SVD pseudo-inverse.
//!
//! nalgebra 0.33's `SymmetricEigen` and `SVD` stop early on matrices with nearby
//! eigen/singular values (seen: reconstruction errors of 1e-9 on 3×3 Gram matrices of
//! contact sets, where ~1e-16 is expected). Jacobi methods are slower but accurate to a
//! few ulps of the largest entry, which the 1e-9 tolerance of the reference vectors and
//! the rank decisions of A_o (eq 16) need.

use nalgebra::DMatrix;

/// Sweeps after which a Jacobi iteration gives up (it converges quadratically, in ~6-10).
const MAX_SWEEPS: usize = 60;

/// Eigenvalues (ascending) and unit eigenvectors (columns, each signed so that its
/// largest-magnitude component is positive) of the symmetric part of `a`, by cyclic Jacobi.
pub(crate) fn symmetric_eigen(a: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let mut m = (a + a.transpose()) * 0.5;
    let mut v = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_SWEEPS {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)] * m[(i, j)])
            .sum();
        let total: f64 = m.iter().map(|x| x * x).sum();
        if !(off > 1e-34 * total) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                let (c, s) = rotation(m[(q, q)] - m[(p, p)], apq);
                rotate_columns(&mut m, p, q, c, s);
                rotate_rows(&mut m, p, q, c, s);
                rotate_columns(&mut v, p, q, c, s);
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&x, &y| m[(x, x)].total_cmp(&m[(y, y)]));
    let values = order.iter().map(|&i| m[(i, i)]).collect();
    let mut vectors = DMatrix::zeros(n, n);
    for (c, &i) in order.iter().enumerate() {
        let col = v.column(i);
        let largest = col
            .iter()
            .copied()
            .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
        vectors.set_column(c, &(col * if largest < 0.0 { -1.0 } else { 1.0 }));
    }
    (values, vectors)
}

/// The pseudo-inverse of `a` and its rank, by one-sided (Hestenes) Jacobi SVD; singular
/// values at or below `relative_cut` times the largest count as zero.
pub(crate) fn pseudo_inverse(a: &DMatrix<f64>, relative_cut: f64) -> (DMatrix<f64>, usize) {
    if a.nrows() < a.ncols() {
        let (p, rank) = pseudo_inverse(&a.transpose(), relative_cut);
        return (p.transpose(), rank);
    }
    if a.nrows() > a.ncols() {
        // Thin Householder QR first, a = Q R, a⁺ = R⁺ Qᵀ: the rotations then work on the
        // small square R (A_o has n(n−1)/2 rows but only dim·n columns).
        let qr = a.clone().qr();
        let (r_pinv, rank) = square_pseudo_inverse(&qr.r(), relative_cut);
        return (r_pinv * qr.q().transpose(), rank);
    }
    square_pseudo_inverse(a, relative_cut)
}

/// [`pseudo_inverse`] of a matrix with at least as many rows as columns.
fn square_pseudo_inverse(a: &DMatrix<f64>, relative_cut: f64) -> (DMatrix<f64>, usize) {
    // a = U Σ Vᵀ with U Σ = a V: orthogonalise the columns of a by rotations from the right.
    let q = a.ncols();
    let mut u = a.clone();
    let mut v = DMatrix::<f64>::identity(q, q);
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..q {
            for j in i + 1..q {
                let alpha = u.column(i).norm_squared();
                let beta = u.column(j).norm_squared();
                let gamma = u.column(i).dot(&u.column(j));
                if !(gamma.abs() > 1e-15 * (alpha * beta).sqrt()) {
                    continue;
                }
                rotated = true;
                let (c, s) = rotation(beta - alpha, gamma);
                rotate_columns(&mut u, i, j, c, s);
                rotate_columns(&mut v, i, j, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let sigma: Vec<f64> = (0..q).map(|k| u.column(k).norm()).collect();
    let largest = sigma.iter().copied().fold(0.0, f64::max);
    let cut = relative_cut * largest;
    let mut pinv = DMatrix::zeros(q, a.nrows());
    let mut rank = 0;
    for (k, &s) in sigma.iter().enumerate() {
        if s > cut && s > 0.0 {
            rank += 1;
            // V_k σ_k⁻¹ U_kᵀ with U_k = u_k / σ_k.
            pinv += v.column(k) * u.column(k).transpose() / (s * s);
        }
    }
    (pinv, rank)
}

/// The Jacobi rotation (c, s) that zeroes the off-diagonal `off` of the symmetric 2×2
/// [[a, off], [off, b]] with `difference` = b − a (the smaller of the two angles).
fn rotation(difference: f64, off: f64) -> (f64, f64) {
    let zeta = difference / (2.0 * off);
    let t = if zeta == 0.0 {
        1.0
    } else {
        zeta.signum() / (zeta.abs() + (zeta * zeta + 1.0).sqrt())
    };
    let c = 1.0 / (t * t + 1.0).sqrt();
    (c, t * c)
}

/// Columns p, q of m ← (c·m_p − s·m_q, s·m_p + c·m_q).
fn rotate_columns(m: &mut DMatrix<f64>, p: usize, q: usize, c: f64, s: f64) {
    for r in 0..m.nrows() {
        let (x, y) = (m[(r, p)], m[(r, q)]);
        m[(r, p)] = c * x - s * y;
        m[(r, q)] = s * x + c * y;
    }
}

/// Rows p, q of m ← (c·m_p − s·m_q, s·m_p + c·m_q).
fn rotate_rows(m: &mut DMatrix<f64>, p: usize, q: usize, c: f64, s: f64) {
    for col in 0..m.ncols() {
        let (x, y) = (m[(p, col)], m[(q, col)]);
        m[(p, col)] = c * x - s * y;
        m[(q, col)] = s * x + c * y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_a_matrix_with_close_eigenvalues_reconstructs_it() {
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[2.0, 0.001, 0.01, 0.001, 2.005, 0.002, 0.01, 0.002, 0.0001],
        );
        let (values, vectors) = symmetric_eigen(&a);
        let rec = &vectors * DMatrix::from_diagonal(&values.clone().into()) * vectors.transpose();
        let err = (rec - &a).amax();
        assert!(err < 4e-15, "reconstruction {err:e}");
        assert!(values.windows(2).all(|w| w[0] <= w[1]));
        let orth = vectors.transpose() * &vectors - DMatrix::identity(3, 3);
        assert!(orth.amax() < 1e-15);
    }

    #[test]
    fn pseudo_inverse_of_a_tall_rank_deficient_matrix() {
        let a = DMatrix::from_fn(7, 3, |i, j| {
            ((i + 1) * (j + 2)) as f64 + if j == 2 { i as f64 } else { 0.0 }
        });
        let (p, rank) = pseudo_inverse(&a, 1e-12);
        assert_eq!(rank, 2); // column 0 ∝ column 1
        assert!((&a * &p * &a - &a).amax() < 1e-12 * a.amax());
        assert!((&p * &a * &p - &p).amax() < 1e-12 * p.amax());
    }

    #[test]
    fn pseudo_inverse_satisfies_the_penrose_conditions() {
        // Rank 2, wide, with a repeated row direction.
        let a = DMatrix::from_row_slice(
            3,
            4,
            &[1.0, 2.0, 0.0, 1.0, 2.0, 4.0, 0.0, 2.0, 0.0, 1.0, 1.0, 0.0],
        );
        let (p, rank) = pseudo_inverse(&a, 1e-12);
        assert_eq!(rank, 2);
        assert!((&a * &p * &a - &a).amax() < 1e-14);
        assert!((&p * &a * &p - &p).amax() < 1e-14);
        let ap = &a * &p;
        let pa = &p * &a;
        assert!((&ap - ap.transpose()).amax() < 1e-14 && (&pa - pa.transpose()).amax() < 1e-14);
    }
}
