//! Stack versions of the spatial analysis' two Jacobi routines for small matrices (issue
//! #27 "Speed"): [`symmetric_eigen_into`](super::symmetric_eigen_into) up to 6×6 (every
//! form on the feasible subspace F, dim F ≤ 6) and
//! [`jacobi_svd_in_place`](super::jacobi_svd_in_place) up to 7 rows and 8 columns (a
//! finger's constraint Jacobian Y of 3 or 5 rows, the blocked rows of a few fingers).
//!
//! They are the same algorithms, operation for operation: the same rotations in the same
//! cyclic order, the same tests, the same summation orders (nalgebra's dot product of a
//! column shorter than 8 sums in order from 0), so they give the same bits; the tests
//! compare them with the dynamic routines on random matrices. What they save is the
//! heap matrices' indexing: a 6×6 eigen-decomposition of the analysis took ~3.6 µs
//! (~50 rotations), its arithmetic alone ~1 µs. The SVD also keeps the squared column
//! norms from one pair to the next (recomputed, the same sums, after a rotation only).

use nalgebra::DMatrix;

use super::{reshape, rotation, stable_order, MAX_SWEEPS, NEGLIGIBLE_COLUMN};

/// The largest row count of the stack SVD (columns shorter than 8: nalgebra sums their
/// dot products in order, longer ones in 8 interleaved partial sums).
pub(super) const SVD_MAX_ROWS: usize = 7;

/// The largest column count of the stack SVD.
pub(super) const SVD_MAX_COLS: usize = 8;

/// [`super::symmetric_eigen_into`] of an n×n `a`, n ≤ 6, on the stack: the
/// ascending eigenvalues into `values`, the signed unit eigenvectors into `vectors`.
/// False (and nothing written) for a larger `a`.
pub(super) fn eigen(a: &DMatrix<f64>, values: &mut Vec<f64>, vectors: &mut DMatrix<f64>) -> bool {
    match a.nrows() {
        0 => eigen_n::<0>(a, values, vectors),
        1 => eigen_n::<1>(a, values, vectors),
        2 => eigen_n::<2>(a, values, vectors),
        3 => eigen_n::<3>(a, values, vectors),
        4 => eigen_n::<4>(a, values, vectors),
        5 => eigen_n::<5>(a, values, vectors),
        6 => eigen_n::<6>(a, values, vectors),
        _ => return false,
    }
    true
}

/// Columns p < q of the column-major `m` (`m[c]` is column c) ← (c·m_p − s·m_q,
/// s·m_p + c·m_q), on their first `len` entries.
fn rotate_columns<const R: usize>(
    m: &mut [[f64; R]],
    p: usize,
    q: usize,
    len: usize,
    c: f64,
    s: f64,
) {
    let (head, tail) = m.split_at_mut(q);
    for (x, y) in head[p][..len].iter_mut().zip(tail[0][..len].iter_mut()) {
        let (xv, yv) = (*x, *y);
        *x = c * xv - s * yv;
        *y = s * xv + c * yv;
    }
}

/// The dot product of two columns in nalgebra's order for fewer than 8 entries: from 0,
/// in order.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        sum += x * y;
    }
    sum
}

fn eigen_n<const N: usize>(a: &DMatrix<f64>, values: &mut Vec<f64>, vectors: &mut DMatrix<f64>) {
    // m[c][r] = m_rc (column-major, as the dynamic routine's storage).
    let mut m = [[0.0; N]; N];
    let mut v = [[0.0; N]; N];
    for c in 0..N {
        for r in 0..N {
            m[c][r] = (a[(r, c)] + a[(c, r)]) * 0.5;
            v[c][r] = if r == c { 1.0 } else { 0.0 };
        }
    }
    for _ in 0..MAX_SWEEPS {
        // The upper triangle's off-diagonal part, row by row, and all entries, column by
        // column (the dynamic routine's orders).
        let mut upper = 0.0;
        for i in 0..N {
            for column in &m[i + 1..] {
                upper += column[i] * column[i];
            }
        }
        let off = 2.0 * upper;
        let mut total = 0.0;
        for column in &m {
            for x in column {
                total += x * x;
            }
        }
        if !(off > 1e-34 * total) {
            break;
        }
        let mut rotated = false;
        for p in 0..N {
            for q in p + 1..N {
                let apq = m[q][p];
                if apq == 0.0 || !(apq.abs() > 1e-15 * (m[p][p] * m[q][q]).abs().sqrt()) {
                    continue;
                }
                rotated = true;
                let (c, s) = rotation(m[q][q] - m[p][p], apq);
                rotate_columns(&mut m, p, q, N, c, s);
                for column in m.iter_mut() {
                    let (x, y) = (column[p], column[q]);
                    column[p] = c * x - s * y;
                    column[q] = s * x + c * y;
                }
                rotate_columns(&mut v, p, q, N, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let mut order = [0usize; N];
    stable_order(&mut order, |x, y| m[x][x].total_cmp(&m[y][y]));
    values.clear();
    values.extend(order.iter().map(|&i| m[i][i]));
    reshape(vectors, N, N);
    for (c, &i) in order.iter().enumerate() {
        let largest = v[i]
            .iter()
            .copied()
            .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
        let sign = if largest < 0.0 { -1.0 } else { 1.0 };
        for r in 0..N {
            vectors[(r, c)] = v[i][r] * sign;
        }
    }
}

/// [`super::jacobi_svd_in_place`] of `u` (at most [`SVD_MAX_ROWS`] × [`SVD_MAX_COLS`]) on
/// the stack; false (and nothing written) for a larger `u`.
pub(super) fn svd(u: &mut DMatrix<f64>, v: &mut DMatrix<f64>, sigma: &mut Vec<f64>) -> bool {
    let (rows, q) = u.shape();
    if rows > SVD_MAX_ROWS || q > SVD_MAX_COLS {
        return false;
    }
    let mut w = [[0.0; SVD_MAX_ROWS]; SVD_MAX_COLS];
    let mut vs = [[0.0; SVD_MAX_COLS]; SVD_MAX_COLS];
    let mut norms = [0.0; SVD_MAX_COLS];
    // ‖u‖_F² as nalgebra sums it: column by column.
    let mut frobenius = 0.0;
    for c in 0..q {
        for r in 0..rows {
            w[c][r] = u[(r, c)];
        }
        vs[c][c] = 1.0;
        norms[c] = dot(&w[c][..rows], &w[c][..rows]);
        frobenius += norms[c];
    }
    let floor = (NEGLIGIBLE_COLUMN * frobenius.sqrt()).powi(2);
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..q {
            for j in i + 1..q {
                let (alpha, beta) = (norms[i], norms[j]);
                if alpha.min(beta) <= floor {
                    continue;
                }
                let gamma = dot(&w[i][..rows], &w[j][..rows]);
                if !(gamma.abs() > 1e-15 * (alpha * beta).sqrt()) {
                    continue;
                }
                rotated = true;
                let (c, s) = rotation(beta - alpha, gamma);
                rotate_columns(&mut w, i, j, rows, c, s);
                rotate_columns(&mut vs, i, j, q, c, s);
                norms[i] = dot(&w[i][..rows], &w[i][..rows]);
                norms[j] = dot(&w[j][..rows], &w[j][..rows]);
            }
        }
        if !rotated {
            break;
        }
    }
    sigma.clear();
    sigma.extend(norms[..q].iter().map(|n| n.sqrt()));
    reshape(v, q, q);
    for c in 0..q {
        for r in 0..rows {
            u[(r, c)] = w[c][r];
        }
        for r in 0..q {
            v[(r, c)] = vs[c][r];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::super::{eigen_core, svd_core, EigenWork};
    use super::*;

    /// A deterministic uniform draw in [−½, ½).
    fn draws(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// The same bits, NaN for NaN.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn same_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>) -> bool {
        a.shape() == b.shape() && a.iter().zip(b.iter()).all(|(x, y)| same(*x, *y))
    }

    /// Symmetric n×n test matrices: random, Q diag Qᵀ with repeated and zero eigenvalues,
    /// graded (D-scaled), diagonal with ties, zero, identity, rank one, with a NaN.
    fn symmetric_cases(n: usize, next: &mut impl FnMut() -> f64) -> Vec<DMatrix<f64>> {
        let random = DMatrix::from_fn(n, n, |_, _| next());
        let q = random.clone().qr().q();
        let spectrum = |values: &[f64]| {
            let d = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |i, _| {
                values[i % values.len()]
            }));
            &q * d * q.transpose()
        };
        let grade = DMatrix::from_fn(n, n, |r, c| {
            let d = |i: usize| if i < 3 { 1.0 } else { 40.0 };
            d(r) * (random[(r, c)] + random[(c, r)]) * d(c)
        });
        let x = nalgebra::DVector::from_fn(n, |_, _| next());
        let mut nan = random.clone() + random.transpose();
        if n > 1 {
            nan[(1, 0)] = f64::NAN;
        }
        vec![
            random.clone(),
            &random + random.transpose(),
            spectrum(&[2.0, 2.0, -1.0]),
            spectrum(&[0.0, 3.0]),
            spectrum(&[1e4, 1e4, 1e4, 1e-3, 0.0, 0.0]),
            spectrum(&[5.0]),
            grade,
            DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |i, _| (i % 2) as f64)),
            DMatrix::zeros(n, n),
            DMatrix::identity(n, n),
            &x * x.transpose(),
            nan,
        ]
    }

    #[test]
    fn the_stack_eigen_decomposition_is_the_dynamic_one_bit_for_bit() {
        let mut next = draws(27);
        let mut compared = 0;
        for n in 0..=6 {
            for _ in 0..40 {
                for a in symmetric_cases(n, &mut next) {
                    let (mut want, mut want_vectors) = (Vec::new(), DMatrix::zeros(0, 0));
                    eigen_core(
                        &a,
                        true,
                        &mut EigenWork::default(),
                        &mut want,
                        &mut want_vectors,
                    );
                    let (mut got, mut vectors) = (vec![9.0], DMatrix::zeros(1, 1));
                    assert!(eigen(&a, &mut got, &mut vectors));
                    assert!(
                        got.len() == want.len() && got.iter().zip(&want).all(|(x, y)| same(*x, *y)),
                        "{a}: {got:?} vs {want:?}"
                    );
                    assert!(
                        same_matrix(&vectors, &want_vectors),
                        "{a}: {vectors} vs {want_vectors}"
                    );
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 7 * 40 * 12);
        // Larger matrices are left to the dynamic routine.
        assert!(!eigen(
            &DMatrix::identity(7, 7),
            &mut Vec::new(),
            &mut DMatrix::zeros(0, 0)
        ));
    }

    /// The decomposition itself: the eigenvalues those of nalgebra's to 1e-12 of the
    /// largest, A V = V Λ with V orthonormal (nalgebra's own eigenvectors are no
    /// reference: on a graded 4×4 of these cases one was 6e-3 off an exact eigenvector), and
    /// the eigenvectors of a repeated or zero eigenvalue span its eigenspace.
    #[test]
    fn the_stack_eigen_decomposition_agrees_with_nalgebra() {
        let mut next = draws(5);
        for n in 1..=6 {
            for _ in 0..40 {
                for a in symmetric_cases(n, &mut next) {
                    if a.iter().any(|x| x.is_nan()) {
                        continue;
                    }
                    let a = (&a + a.transpose()) * 0.5;
                    let (mut values, mut vectors) = (Vec::new(), DMatrix::zeros(0, 0));
                    assert!(eigen(&a, &mut values, &mut vectors));
                    let mut want: Vec<f64> = a
                        .clone()
                        .symmetric_eigen()
                        .eigenvalues
                        .iter()
                        .copied()
                        .collect();
                    want.sort_by(f64::total_cmp);
                    let scale = a.amax().max(1e-300);
                    for (g, w) in values.iter().zip(&want) {
                        assert!(
                            (g - w).abs() <= 1e-12 * scale,
                            "{a}: {values:?} vs {want:?}"
                        );
                    }
                    let identity = DMatrix::identity(n, n);
                    assert!((vectors.transpose() * &vectors - &identity).amax() < 1e-13);
                    let lambda =
                        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(values.clone()));
                    let residual = &a * &vectors - &vectors * lambda;
                    assert!(residual.amax() <= 1e-13 * scale, "{a}: {residual}");
                }
            }
        }
        // Repeated and zero eigenvalues of a known Q Λ Qᵀ: the projector on the
        // eigenvectors of each repeated value is Q_S Q_Sᵀ.
        let q = DMatrix::from_fn(6, 6, |_, _| next()).qr().q();
        let spectrum = [0.0, 0.0, 2.0, 2.0, 2.0, -1.0];
        let a = &q
            * DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&spectrum))
            * q.transpose();
        let (mut values, mut vectors) = (Vec::new(), DMatrix::zeros(0, 0));
        assert!(eigen(&a, &mut values, &mut vectors));
        for target in [0.0, 2.0] {
            let mine: Vec<usize> = (0..6)
                .filter(|&i| (values[i] - target).abs() < 1e-12)
                .collect();
            let theirs: Vec<usize> = (0..6).filter(|&i| spectrum[i] == target).collect();
            assert_eq!(mine.len(), theirs.len(), "{values:?}");
            let p = |m: &DMatrix<f64>, cols: &[usize]| {
                let s = m.select_columns(cols);
                &s * s.transpose()
            };
            assert!(
                (p(&vectors, &mine) - p(&q, &theirs)).amax() < 1e-13,
                "{target}"
            );
        }
    }

    #[test]
    fn the_stack_svd_is_the_dynamic_one_bit_for_bit() {
        let mut next = draws(11);
        let mut compared = 0;
        for rows in 0..=SVD_MAX_ROWS {
            for cols in 0..=SVD_MAX_COLS {
                for case in 0..30 {
                    let mut a = DMatrix::from_fn(rows, cols, |_, _| next());
                    match case % 6 {
                        // Repeated and zero columns (rank deficient), a tiny column.
                        1 if cols > 2 => {
                            let c0 = a.column(0).into_owned();
                            a.set_column(2, &(c0 * 3.0));
                            a.column_mut(1).fill(0.0);
                        }
                        2 if cols > 1 => a.column_mut(cols - 1).scale_mut(1e-15),
                        3 if rows > 0 && cols > 0 => a[(0, 0)] = f64::NAN,
                        4 => a.fill(0.0),
                        5 => a = &a * 1e8,
                        _ => {}
                    }
                    let floor = (NEGLIGIBLE_COLUMN * a.norm()).powi(2);
                    let (mut want_u, mut want_v, mut want) =
                        (a.clone(), DMatrix::zeros(0, 0), Vec::new());
                    svd_core(&mut want_u, &mut want_v, &mut want, floor);
                    let (mut u, mut v, mut sigma) = (a.clone(), DMatrix::zeros(2, 2), vec![1.0]);
                    assert!(svd(&mut u, &mut v, &mut sigma));
                    assert!(
                        sigma.len() == want.len()
                            && sigma.iter().zip(&want).all(|(x, y)| same(*x, *y)),
                        "{a}: {sigma:?} vs {want:?}"
                    );
                    assert!(same_matrix(&u, &want_u) && same_matrix(&v, &want_v), "{a}");
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 8 * 9 * 30);
        assert!(!svd(
            &mut DMatrix::zeros(8, 3),
            &mut DMatrix::zeros(0, 0),
            &mut Vec::new()
        ));
        assert!(!svd(
            &mut DMatrix::zeros(3, 9),
            &mut DMatrix::zeros(0, 0),
            &mut Vec::new()
        ));
    }
}
