//! The triangular factorisations: Cholesky (`dpotrf`, `dpotrs`) and LU with partial
//! pivoting (`dgesv`), unblocked, as LAPACK's `dpotf2` and `dgetf2` (reference:
//! <https://www.netlib.org/lapack/explore-html/>). Column-major with leading dimensions;
//! arguments checked by [`crate::ffi`].

/// The Cholesky factor of the symmetric positive definite `n × n` matrix A in place:
/// `A = L·Lᵀ` into the lower triangle (`upper` false) or `A = Uᵀ·U` into the upper one,
/// the other triangle neither read nor written (DPOTRF). `Err(j)` (1-based) when the
/// leading minor of order j is not positive definite (its pivot ≤ 0 or NaN); the
/// factorisation stops there, as LAPACK's.
pub(crate) fn dpotrf(upper: bool, n: usize, a: &mut [f64], lda: usize) -> Result<(), usize> {
    // With `upper`, U(l, j) is stored at (l, j); without, L(j, l) at (j, l): both are
    // the entry "factor row l, column j" of Uᵀ = L, addressed by `at(l, j)` for l ≤ j.
    let at = |l: usize, j: usize| if upper { l + j * lda } else { j + l * lda };
    for j in 0..n {
        let d = a[j + j * lda] - (0..j).map(|l| a[at(l, j)].powi(2)).sum::<f64>();
        // Not positive, or NaN (as the reference's `DISNAN` test).
        if d <= 0.0 || d.is_nan() {
            a[j + j * lda] = d;
            return Err(j + 1);
        }
        let d = d.sqrt();
        a[j + j * lda] = d;
        for i in j + 1..n {
            let s: f64 = (0..j).map(|l| a[at(l, j)] * a[at(l, i)]).sum();
            let x = &mut a[at(j, i)];
            *x = (*x - s) / d;
        }
    }
    Ok(())
}

/// Solves `A·X = B` for the `n × nrhs` right-hand sides B in place, given the Cholesky
/// factor of A from [`dpotrf`] with the same `upper` (DPOTRS).
pub(crate) fn dpotrs(
    upper: bool,
    (n, nrhs): (usize, usize),
    a: &[f64],
    lda: usize,
    b: &mut [f64],
    ldb: usize,
) {
    // L(i, l) for l ≤ i, wherever the factor is stored.
    let l = |i: usize, k: usize| {
        if upper {
            a[k + i * lda]
        } else {
            a[i + k * lda]
        }
    };
    for c in 0..nrhs {
        let x = &mut b[c * ldb..c * ldb + n];
        // L y = b, forward.
        for i in 0..n {
            let s: f64 = (0..i).map(|k| l(i, k) * x[k]).sum();
            x[i] = (x[i] - s) / l(i, i);
        }
        // Lᵀ x = y, backward.
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| l(k, i) * x[k]).sum();
            x[i] = (x[i] - s) / l(i, i);
        }
    }
}

/// Solves `A·X = B` by the LU factorisation `A = P·L·U` with partial pivoting (DGESV):
/// A is overwritten by L (unit diagonal, not stored) and U, `ipiv[i]` (1-based) is the
/// row swapped with row i, B by X. `Err(i)` (1-based) when U(i, i) is exactly zero: the
/// factorisation is completed, no solution computed.
pub(crate) fn dgesv(
    (n, nrhs): (usize, usize),
    a: &mut [f64],
    lda: usize,
    ipiv: &mut [i32],
    b: &mut [f64],
    ldb: usize,
) -> Result<(), usize> {
    let mut singular = None;
    for j in 0..n {
        let p = (j..n)
            .max_by(|&r, &s| a[r + j * lda].abs().total_cmp(&a[s + j * lda].abs()))
            .unwrap_or(j);
        ipiv[j] = (p + 1) as i32;
        let pivot = a[p + j * lda];
        if pivot != 0.0 {
            if p != j {
                for c in 0..n {
                    a.swap(j + c * lda, p + c * lda);
                }
            }
            for i in j + 1..n {
                a[i + j * lda] /= pivot;
            }
        } else if singular.is_none() {
            singular = Some(j + 1);
        }
        for c in j + 1..n {
            let t = a[j + c * lda];
            if t != 0.0 {
                for i in j + 1..n {
                    a[i + c * lda] -= a[i + j * lda] * t;
                }
            }
        }
    }
    if let Some(j) = singular {
        return Err(j);
    }
    for c in 0..nrhs {
        let x = &mut b[c * ldb..c * ldb + n];
        for (i, &p) in ipiv.iter().enumerate().take(n) {
            x.swap(i, p as usize - 1);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|k| a[i + k * lda] * x[k]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| a[i + k * lda] * x[k]).sum();
            x[i] = (x[i] - s) / a[i + i * lda];
        }
    }
    Ok(())
}
