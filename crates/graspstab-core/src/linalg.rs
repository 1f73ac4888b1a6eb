//! Small dense symmetric linear algebra by Jacobi rotations, shared by the grasp
//! analysis and the constant-force analysis: the 3×3 eigen-decomposition of H (the hot
//! path), the n×n symmetric eigen-decomposition and the SVD pseudo-inverse.
//!
//! Why not nalgebra's `SymmetricEigen`/`SVD`: for 3×3 a cyclic Jacobi is about a fifth of
//! the instructions (callgrind: 1 300 → 130-615, `docs/performance.md`), and nalgebra
//! 0.33's iterations stop early on matrices with nearby eigen/singular values (seen:
//! reconstruction errors of 1e-9 on 3×3 Gram matrices of contact sets, where ~1e-16 is
//! expected), which the rank decisions of Svinin's A_o (eq 16) cannot afford. Jacobi is
//! accurate to a few ulps of the largest entry; the tests compare with nalgebra.

use nalgebra::{DMatrix, Matrix3, Vector3};

mod small;

/// Sweeps after which a Jacobi iteration gives up (it converges quadratically, in ~6-10).
const MAX_SWEEPS: usize = 60;

/// The Euclidean norm of `v` without overflow or underflow on the way: scaled by the
/// largest magnitude first (`norm()` squares, so [1e300, 0, 0] gives inf). NaN stays NaN.
pub(crate) fn norm_of(v: &[f64]) -> f64 {
    let top = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if top == 0.0 || !top.is_finite() || v.iter().any(|x| x.is_nan()) {
        return v.iter().map(|x| x * x).sum::<f64>().sqrt();
    }
    top * v.iter().map(|x| (x / top) * (x / top)).sum::<f64>().sqrt()
}

/// Eigenvalues (ascending) and unit eigenvectors (columns, each signed so that its
/// largest-magnitude component is positive) of the symmetric part of `a`, by cyclic Jacobi.
pub(crate) fn symmetric_eigen(a: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let mut work = EigenWork::default();
    let (mut values, mut vectors) = (Vec::new(), DMatrix::zeros(0, 0));
    eigen_core(a, false, &mut work, &mut values, &mut vectors);
    (values, vectors)
}

/// The buffers of [`symmetric_eigen_into`].
#[derive(Clone, Debug)]
pub(crate) struct EigenWork {
    m: DMatrix<f64>,
    v: DMatrix<f64>,
    order: Vec<usize>,
}

impl Default for EigenWork {
    fn default() -> Self {
        EigenWork {
            m: DMatrix::zeros(0, 0),
            v: DMatrix::zeros(0, 0),
            order: Vec::new(),
        }
    }
}

/// [`symmetric_eigen`] into `values` and `vectors`, reusing `work` (no allocation once the
/// buffers have the size). The sweeps stop when the upper triangle's off-diagonal part is
/// below 1e-17 of the matrix (in norm), or when a sweep rotates nothing: an entry a_pq at
/// or below 1e-15 √|a_pp a_qq| is left as it is (the relative-accuracy test of one-sided
/// Jacobi; it moves an eigenvalue by at most a_pq²/|a_pp − a_qq|). [`symmetric_eigen`]
/// measures both triangles, whose rounding drifts apart by ~1e-16 relative, and rotates
/// every nonzero entry, so on matrices with entries of very different sizes (a D-scaled
/// 6×6 stiffness) it runs all its sweeps, with rotations that no longer change anything.
pub(crate) fn symmetric_eigen_into(
    a: &DMatrix<f64>,
    work: &mut EigenWork,
    values: &mut Vec<f64>,
    vectors: &mut DMatrix<f64>,
) {
    // Up to 6×6 on the stack, the same bits (`small`).
    if !small::eigen(a, values, vectors) {
        eigen_core(a, true, work, values, vectors);
    }
}

/// `m` resized to rows × cols (contents unspecified); reallocates only when the shape
/// changes.
pub(crate) fn reshape(m: &mut DMatrix<f64>, rows: usize, cols: usize) {
    if m.shape() != (rows, cols) {
        *m = DMatrix::zeros(rows, cols);
    }
}

fn eigen_core(
    a: &DMatrix<f64>,
    upper: bool,
    work: &mut EigenWork,
    values: &mut Vec<f64>,
    vectors: &mut DMatrix<f64>,
) {
    let n = a.nrows();
    let EigenWork { m, v, order } = work;
    reshape(m, n, n);
    reshape(v, n, n);
    for c in 0..n {
        for r in 0..n {
            m[(r, c)] = (a[(r, c)] + a[(c, r)]) * 0.5;
            v[(r, c)] = if r == c { 1.0 } else { 0.0 };
        }
    }
    for _ in 0..MAX_SWEEPS {
        let off: f64 = if upper {
            2.0 * (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)] * m[(i, j)])
                .sum::<f64>()
        } else {
            (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)] * m[(i, j)])
                .sum()
        };
        let total: f64 = m.iter().map(|x| x * x).sum();
        if !(off > 1e-34 * total) {
            break;
        }
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[(p, q)];
                if apq == 0.0
                    || (upper && !(apq.abs() > 1e-15 * (m[(p, p)] * m[(q, q)]).abs().sqrt()))
                {
                    continue;
                }
                rotated = true;
                let (c, s) = rotation(m[(q, q)] - m[(p, p)], apq);
                rotate_columns(m, p, q, c, s);
                rotate_rows(m, p, q, c, s);
                rotate_columns(v, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    order.clear();
    order.extend(0..n);
    order.sort_by(|&x, &y| m[(x, x)].total_cmp(&m[(y, y)]));
    values.clear();
    values.extend(order.iter().map(|&i| m[(i, i)]));
    reshape(vectors, n, n);
    for (c, &i) in order.iter().enumerate() {
        let col = v.column(i);
        let largest = col
            .iter()
            .copied()
            .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
        let sign = if largest < 0.0 { -1.0 } else { 1.0 };
        for r in 0..n {
            vectors[(r, c)] = v[(r, i)] * sign;
        }
    }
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
    let (sigma, u, v) = jacobi_svd(a);
    let largest = sigma.iter().copied().fold(0.0, f64::max);
    let cut = relative_cut * largest;
    let mut pinv = DMatrix::zeros(a.ncols(), a.nrows());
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

/// One-sided (Hestenes) Jacobi SVD of any `a` (m×q): the singular values σ_k (q of them,
/// unsorted; zero for the null space when q > m), `a V` (its columns are σ_k u_k) and the
/// orthogonal V (q×q). Columns of V with σ_k at or below a cut span the null space of `a`.
pub(crate) fn jacobi_svd(a: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (mut sigma, mut u, mut v) = (Vec::new(), a.clone(), DMatrix::zeros(0, 0));
    svd_core(&mut u, &mut v, &mut sigma, -1.0);
    (sigma, u, v)
}

/// [`jacobi_svd`] of `u` in place: `u` becomes `a V`, `v` (resized) V, `sigma` the
/// singular values; no allocation once `v` and `sigma` have the size.
///
/// Unlike [`jacobi_svd`], a pair is not rotated when one of its columns has fallen to
/// [`NEGLIGIBLE_COLUMN`] of `a` (Frobenius norm): such a column is in the null space at any
/// rank cut above that, and rotating it against another column is driven by rounding
/// alone. [`jacobi_svd`] keeps rotating those pairs (two null columns of a wide matrix never
/// pass its relative orthogonality test), so it runs all its sweeps; this stops when the
/// other columns are orthogonal. The singular values above the cut and the span of the
/// null columns of V are the same to rounding; the basis inside that span differs.
pub(crate) fn jacobi_svd_in_place(
    u: &mut DMatrix<f64>,
    v: &mut DMatrix<f64>,
    sigma: &mut Vec<f64>,
) {
    let floor = (NEGLIGIBLE_COLUMN * u.norm()).powi(2);
    svd_core(u, v, sigma, floor);
}

/// A column of a Jacobi SVD at or below this fraction of the matrix (Frobenius norm) is
/// left out of further rotations ([`jacobi_svd_in_place`]); far below the spatial
/// analysis' rank cuts (1e-10 of the largest singular value).
const NEGLIGIBLE_COLUMN: f64 = 1e-14;

/// One-sided Jacobi SVD of `u` in place; pairs with a column of squared norm at or below
/// `floor` are not rotated.
fn svd_core(u: &mut DMatrix<f64>, v: &mut DMatrix<f64>, sigma: &mut Vec<f64>, floor: f64) {
    let q = u.ncols();
    reshape(v, q, q);
    v.fill_with_identity();
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..q {
            for j in i + 1..q {
                let alpha = u.column(i).norm_squared();
                let beta = u.column(j).norm_squared();
                if alpha.min(beta) <= floor {
                    continue;
                }
                let gamma = u.column(i).dot(&u.column(j));
                if !(gamma.abs() > 1e-15 * (alpha * beta).sqrt()) {
                    continue;
                }
                rotated = true;
                let (c, s) = rotation(beta - alpha, gamma);
                rotate_columns(u, i, j, c, s);
                rotate_columns(v, i, j, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    sigma.clear();
    sigma.extend((0..q).map(|k| u.column(k).norm()));
}

/// The orthonormal Q (rows × k) of the Householder QR of the first `k` columns of `a`,
/// exactly as nalgebra's `a.qr().q().columns(0, k)` computes it (the same reflections and
/// signs, so the same bits), in place: `a` is overwritten by the factorisation, `q`
/// (resized) receives Q. No allocation once `q` and `diag` have the size.
pub(crate) fn thin_q_in_place(
    a: &mut DMatrix<f64>,
    k: usize,
    q: &mut DMatrix<f64>,
    diag: &mut Vec<f64>,
) {
    use nalgebra::linalg::householder::clear_column_unchecked;
    let rows = a.nrows();
    let k = k.min(rows).min(a.ncols());
    diag.clear();
    for i in 0..k {
        diag.push(clear_column_unchecked(a, i, 0, None));
    }
    reshape(q, rows, k);
    q.fill_with_identity();
    for i in (0..k).rev() {
        let axis = a.view_range(i.., i);
        let reflection = nalgebra::Reflection::new(nalgebra::Unit::new_unchecked(axis), 0.0);
        let mut block = q.view_range_mut(i.., i..);
        reflection.reflect_with_sign(&mut block, diag[i].signum());
    }
}

/// `out ← a b` by the textbook loop (`out` already of the product's shape): for the small
/// matrices of the spatial analysis, where it is faster than a general gemm and never
/// touches the heap.
pub(crate) fn mul_small<R1, C1, S1, R2, C2, S2, R3, C3, S3>(
    a: &nalgebra::Matrix<f64, R1, C1, S1>,
    b: &nalgebra::Matrix<f64, R2, C2, S2>,
    out: &mut nalgebra::Matrix<f64, R3, C3, S3>,
) where
    R1: nalgebra::Dim,
    C1: nalgebra::Dim,
    R2: nalgebra::Dim,
    C2: nalgebra::Dim,
    R3: nalgebra::Dim,
    C3: nalgebra::Dim,
    S1: nalgebra::Storage<f64, R1, C1>,
    S2: nalgebra::Storage<f64, R2, C2>,
    S3: nalgebra::StorageMut<f64, R3, C3>,
{
    assert!(
        a.ncols() == b.nrows() && out.shape() == (a.nrows(), b.ncols()),
        "mul_small: shapes"
    );
    for c in 0..b.ncols() {
        for r in 0..a.nrows() {
            let mut sum = 0.0;
            for k in 0..a.ncols() {
                sum += a[(r, k)] * b[(k, c)];
            }
            out[(r, c)] = sum;
        }
    }
}

/// `order` ← its indices `0..len` stably sorted by `cmp` (insertion sort: a handful of
/// keys, no allocation; the same order as `sort_by`).
pub(crate) fn stable_order(order: &mut [usize], cmp: impl Fn(usize, usize) -> std::cmp::Ordering) {
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    for i in 1..order.len() {
        let mut j = i;
        while j > 0 && cmp(order[j - 1], order[j]).is_gt() {
            order.swap(j - 1, j);
            j -= 1;
        }
    }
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
    // On the column-major storage's two column slices (no index checks per entry); the
    // same operations as entry by entry, so the same bits.
    assert!(p != q && p.max(q) < m.ncols(), "rotate_columns: columns");
    let n = m.nrows();
    let (head, tail) = m.as_mut_slice().split_at_mut(p.max(q) * n);
    let (low, high) = (&mut head[p.min(q) * n..][..n], &mut tail[..n]);
    let (cp, cq) = if p < q { (low, high) } else { (high, low) };
    for (x, y) in cp.iter_mut().zip(cq.iter_mut()) {
        let (xv, yv) = (*x, *y);
        *x = c * xv - s * yv;
        *y = s * xv + c * yv;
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

/// The symmetric eigen-decomposition, ascending, with signed unit eigenvectors.
pub(crate) fn sorted_eigen3(h: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let (eigenvalues, eigenvectors) = symmetric_eigen3(&(0.5 * (h + h.transpose())));
    // A stable sort of three indices as bubble sort's three compare-and-swaps: the
    // order of `sort_by` without its general-purpose machinery.
    let mut idx = [0usize, 1, 2];
    for (a, b) in [(0, 1), (1, 2), (0, 1)] {
        if eigenvalues[idx[a]].total_cmp(&eigenvalues[idx[b]]).is_gt() {
            idx.swap(a, b);
        }
    }
    let mut values = Vector3::zeros();
    let mut vectors = Matrix3::zeros();
    for (i, &k) in idx.iter().enumerate() {
        values[i] = eigenvalues[k];
        let mut v = eigenvectors.column(k).into_owned();
        let norm = v.norm();
        if norm > 0.0 {
            v /= norm;
        }
        let big = v.iamax();
        if v[big] < 0.0 {
            v = -v;
        }
        vectors.set_column(i, &v);
    }
    (values, vectors)
}

/// Eigenvalues (unordered) and eigenvectors (columns) of a symmetric 3×3 matrix by cyclic
/// Jacobi rotations (Golub & Van Loan, Alg. 8.5.3; Numerical Recipes' update formulas).
///
/// For 3×3 this is about half the work of a Householder tridiagonalisation followed by
/// implicit QR, converges quadratically (3-5 sweeps to round-off) and is accurate to
/// round-off relative to the largest eigenvalue — also for the small rotational
/// eigenvalue beside large translational ones.
fn symmetric_eigen3(m: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    const MAX_SWEEPS: usize = 32;
    const PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];
    let mut a = *m;
    let mut v = Matrix3::identity();
    let norm2 = a.norm_squared();
    for _ in 0..MAX_SWEEPS {
        let off2 = 2.0 * (a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2));
        // Stop at round-off; `!(x > y)` also stops on NaN (then the result is NaN).
        if !(off2 > (f64::EPSILON * f64::EPSILON) * norm2) {
            break;
        }
        for (p, q, r) in PAIRS {
            let apq = a[(p, q)];
            if apq == 0.0 {
                continue;
            }
            // The rotation that zeroes a_pq: t = tan φ, the smaller root of t² + 2θt − 1.
            let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
            // θ² may overflow to ∞: then t = 0, the right limit of t ≈ 1/(2θ).
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let tau = s / (1.0 + c);
            a[(p, p)] -= t * apq;
            a[(q, q)] += t * apq;
            a[(p, q)] = 0.0;
            a[(q, p)] = 0.0;
            let (arp, arq) = (a[(r, p)], a[(r, q)]);
            a[(r, p)] = arp - s * (arq + tau * arp);
            a[(r, q)] = arq + s * (arp - tau * arq);
            a[(p, r)] = a[(r, p)];
            a[(q, r)] = a[(r, q)];
            for k in 0..3 {
                let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                v[(k, p)] = vkp - s * (vkq + tau * vkp);
                v[(k, q)] = vkq + s * (vkp - tau * vkq);
            }
        }
    }
    (a.diagonal(), v)
}

#[cfg(test)]
mod tests {
    #[test]
    fn in_place_svd_of_a_wide_matrix_agrees_with_the_plain_one() {
        // 3×7 of rank 3 (columns equilibrated, as the spatial reduction does): four null
        // columns, which the plain SVD keeps rotating by rounding.
        let a = DMatrix::from_fn(3, 7, |r, c| {
            let x = ((r * 5 + c * 3) % 7) as f64 - 2.5 + 0.3 * (r * c) as f64;
            x / (1.0 + c as f64)
        });
        let (want, _, _) = jacobi_svd(&a);
        let (mut u, mut v, mut sigma) = (a.clone(), DMatrix::zeros(0, 0), Vec::new());
        jacobi_svd_in_place(&mut u, &mut v, &mut sigma);
        let sorted = |s: &[f64]| {
            let mut s = s.to_vec();
            s.sort_by(|x, y| y.total_cmp(x));
            s
        };
        let (got, want) = (sorted(&sigma), sorted(&want));
        let top = want[0];
        for (g, w) in got.iter().zip(&want).take(3) {
            assert!((g - w).abs() <= 1e-14 * top, "{got:?} vs {want:?}");
        }
        // The null columns stop at the negligible size, far below any rank cut.
        assert!(got[3] <= 10.0 * NEGLIGIBLE_COLUMN * a.norm(), "{got:?}");
        assert!((v.transpose() * &v - DMatrix::identity(7, 7)).amax() < 1e-14);
        // a V = U: the null columns of V are in the null space of a.
        assert!((&a * &v - &u).amax() < 1e-14 * top);
        for k in (0..7).filter(|&k| sigma[k] <= 1e-10 * top) {
            assert!((&a * v.column(k)).norm() < 1e-13 * top);
        }
        assert_eq!(got.iter().filter(|s| **s > 1e-10 * top).count(), 3);
    }

    #[test]
    fn eigen_into_agrees_on_a_scaled_matrix() {
        // A D-scaled stiffness: entries of very different sizes.
        let d = [1.0, 1.0, 1.0, 50.0, 50.0, 50.0];
        let b = DMatrix::from_fn(6, 6, |r, c| ((r * 3 + c * 5) % 7) as f64 - 3.0 + r as f64);
        let s = &b.transpose() * &b;
        let a = DMatrix::from_fn(6, 6, |r, c| d[r] * s[(r, c)] * d[c]);
        let (want, _) = symmetric_eigen(&a);
        let (mut values, mut vectors) = (Vec::new(), DMatrix::zeros(0, 0));
        symmetric_eigen_into(&a, &mut EigenWork::default(), &mut values, &mut vectors);
        let top = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (g, w) in values.iter().zip(&want) {
            assert!((g - w).abs() <= 1e-13 * top, "{values:?} vs {want:?}");
        }
        let residual = &a * &vectors
            - &vectors * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(values.clone()));
        assert!(residual.amax() <= 1e-13 * top, "{residual}");
    }

    #[test]
    fn thin_q_is_nalgebras_q_bit_for_bit() {
        let a = DMatrix::from_fn(6, 4, |r, c| {
            ((r * 7 + c * 3) % 5) as f64 - 1.7 * c as f64 + 0.1 * r as f64
        });
        for k in 1..=4 {
            let mut padded = DMatrix::zeros(6, 6);
            padded.view_mut((0, 0), (6, k)).copy_from(&a.columns(0, k));
            let want = padded.qr().q().columns(0, k).into_owned();
            let mut work = a.columns(0, k).into_owned();
            let (mut q, mut diag) = (DMatrix::zeros(0, 0), Vec::new());
            thin_q_in_place(&mut work, k, &mut q, &mut diag);
            assert_eq!(q, want, "k = {k}");
            let want = a.columns(0, k).into_owned().qr().q();
            assert_eq!(q, want, "k = {k}");
        }
    }

    use super::*;
    use nalgebra::SymmetricEigen;

    #[test]
    fn eigen_of_a_matrix_with_close_eigenvalues_reconstructs_it() {
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[2.0, 0.001, 0.01, 0.001, 2.005, 0.002, 0.01, 0.002, 0.0001],
        );
        let (values, vectors) = symmetric_eigen(&a);
        let rec = &vectors
            * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(values.clone()))
            * vectors.transpose();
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

    /// Against nalgebra's Householder + QR on matrices with spread, repeated, zero and
    /// negative eigenvalues.
    #[test]
    fn jacobi_eigen_decomposition_matches_nalgebra() {
        let mut seed = 7u64;
        let mut uniform = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut cases = vec![
            Matrix3::zeros(),
            Matrix3::identity(),
            Matrix3::from_diagonal(&Vector3::new(3.0, -1.0, 3.0)),
            Matrix3::new(365.5, 0.0, -17.27, 0.0, 2329.1, 0.0, -17.27, 0.0, 0.6612),
            Matrix3::new(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        ];
        for _ in 0..500 {
            let q = nalgebra::QR::new(Matrix3::from_fn(|_, _| uniform())).q();
            let spread = 10f64.powf(8.0 * uniform());
            let d = Vector3::new(uniform() * spread, uniform(), uniform() * 1e-3);
            cases.push(q * Matrix3::from_diagonal(&d) * q.transpose());
        }
        for m in cases {
            let m = 0.5 * (m + m.transpose());
            let (values, vectors) = sorted_eigen3(&m);
            let mut want: Vec<f64> = SymmetricEigen::new(m).eigenvalues.iter().copied().collect();
            want.sort_by(f64::total_cmp);
            let scale = m.norm().max(1e-300);
            for i in 0..3 {
                assert!(
                    (values[i] - want[i]).abs() <= 1e-13 * scale,
                    "{m}: {values} vs {want:?}"
                );
                let v = vectors.column(i);
                assert!((v.norm() - 1.0).abs() < 1e-14);
                assert!(
                    (m * v - values[i] * v).norm() <= 1e-13 * scale,
                    "{m}: residual of {i}"
                );
            }
            assert!((vectors.transpose() * vectors - Matrix3::identity()).norm() < 1e-14);
        }
    }
}
