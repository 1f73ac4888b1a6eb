//! The stack version of the spatial analysis' Jacobi eigen-decomposition
//! [`symmetric_eigen_into`](super::symmetric_eigen_into) up to 6×6 (every form on the
//! feasible subspace F, dim F ≤ 6; issue #27 "Speed").
//!
//! The same algorithm, operation for operation: the same rotations in the same cyclic
//! order, the same tests and stop rules, the same summation orders, so the same bits; the
//! tests compare it with the dynamic routine on random matrices. What it saves is the heap
//! matrix's indexing: a 6×6 of the analysis took ~3.6 µs (~50 rotations), now ~2.5-3 µs,
//! the rest being the rotations' chain of divisions and square roots, each waiting for
//! the one before (a parallel, round-robin order of the pairs overlaps them but needs
//! ~40 % more rotations and is no faster; its results differ in the last bits).
//! The one-sided Jacobi SVD of a finger's constraint Jacobian is bound by the same chain:
//! on the stack it was no faster, so it stays dynamic.

use nalgebra::DMatrix;

use super::{reshape, rotation, stable_order, MAX_SWEEPS};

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
/// s·m_p + c·m_q).
fn rotate_columns<const R: usize>(m: &mut [[f64; R]], p: usize, q: usize, c: f64, s: f64) {
    let (head, tail) = m.split_at_mut(q);
    for (x, y) in head[p].iter_mut().zip(tail[0].iter_mut()) {
        let (xv, yv) = (*x, *y);
        *x = c * xv - s * yv;
        *y = s * xv + c * yv;
    }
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
                rotate_columns(&mut m, p, q, c, s);
                for column in m.iter_mut() {
                    let (x, y) = (column[p], column[q]);
                    column[p] = c * x - s * y;
                    column[q] = s * x + c * y;
                }
                rotate_columns(&mut v, p, q, c, s);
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

#[cfg(test)]
mod tests {
    use super::super::{eigen_core, EigenWork};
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
}
