//! The level-2 and level-3 BLAS routines: `dgemm`, `dsyrk`, `dsyr2k`, `dgemv`, `dsymv`.
//!
//! Column-major storage with leading dimensions, as the reference BLAS
//! (<https://www.netlib.org/blas/>): `a[i + j·lda]` is A(i, j). The loop orders are the
//! reference ones (column sweeps for the untransposed operand, dot products for the
//! transposed one). As there, `beta = 0` sets the output without reading it (NaN in it
//! is not propagated) and `alpha = 0` only scales it by `beta`. The arguments are checked
//! by the callers in [`crate::ffi`]; these functions assume them valid.

/// Whether op(X) is X (`false`) or Xᵀ (`true`).
pub(crate) type Trans = bool;

/// `C ← beta·C` on an `m × n` block (`beta = 0` writes zeros without reading).
fn scale(m: usize, n: usize, beta: f64, c: &mut [f64], ldc: usize) {
    if beta == 1.0 {
        return;
    }
    for j in 0..n {
        let col = &mut c[j * ldc..j * ldc + m];
        if beta == 0.0 {
            col.fill(0.0);
        } else {
            col.iter_mut().for_each(|x| *x *= beta);
        }
    }
}

/// `C ← alpha·op(A)·op(B) + beta·C`, `C` is `m × n`, op(A) `m × k`, op(B) `k × n` (DGEMM).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dgemm(
    ta: Trans,
    tb: Trans,
    (m, n, k): (usize, usize, usize),
    alpha: f64,
    a: &[f64],
    lda: usize,
    b: &[f64],
    ldb: usize,
    beta: f64,
    c: &mut [f64],
    ldc: usize,
) {
    if m == 0 || n == 0 {
        return;
    }
    if alpha == 0.0 || k == 0 {
        scale(m, n, beta, c, ldc);
        return;
    }
    let bv = |l: usize, j: usize| if tb { b[j + l * ldb] } else { b[l + j * ldb] };
    for j in 0..n {
        let col = &mut c[j * ldc..j * ldc + m];
        if !ta {
            // C(:, j) = beta C(:, j) + Σ_l alpha op(B)(l, j) A(:, l).
            if beta == 0.0 {
                col.fill(0.0);
            } else if beta != 1.0 {
                col.iter_mut().for_each(|x| *x *= beta);
            }
            for l in 0..k {
                let t = alpha * bv(l, j);
                let al = &a[l * lda..l * lda + m];
                col.iter_mut().zip(al).for_each(|(x, &y)| *x += t * y);
            }
        } else {
            // C(i, j) = alpha A(:, i)·op(B)(:, j) + beta C(i, j).
            for (i, x) in col.iter_mut().enumerate() {
                let ai = &a[i * lda..i * lda + k];
                let t: f64 = ai.iter().enumerate().map(|(l, &y)| y * bv(l, j)).sum();
                *x = if beta == 0.0 {
                    alpha * t
                } else {
                    alpha * t + beta * *x
                };
            }
        }
    }
}

/// The rows `i` of column `j` in the triangle `upper` (or lower) of an `n × n` matrix.
fn tri(upper: bool, j: usize, n: usize) -> std::ops::Range<usize> {
    if upper {
        0..j + 1
    } else {
        j..n
    }
}

/// `C ← alpha·A·Aᵀ + beta·C` (`trans` false, A `n × k`) or `alpha·Aᵀ·A + beta·C`
/// (`trans` true, A `k × n`), only the triangle `upper` (or lower) of C referenced (DSYRK).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dsyrk(
    upper: bool,
    trans: Trans,
    (n, k): (usize, usize),
    alpha: f64,
    a: &[f64],
    lda: usize,
    beta: f64,
    c: &mut [f64],
    ldc: usize,
) {
    // One product entry: row i of op(A) with row j of op(A).
    let entry = |i: usize, j: usize| -> f64 {
        if trans {
            let (ai, aj) = (&a[i * lda..i * lda + k], &a[j * lda..j * lda + k]);
            ai.iter().zip(aj).map(|(x, y)| x * y).sum()
        } else {
            (0..k).map(|l| a[i + l * lda] * a[j + l * lda]).sum()
        }
    };
    triangle_update(upper, n, k, alpha, beta, c, ldc, entry);
}

/// `C ← alpha·(A·Bᵀ + B·Aᵀ) + beta·C` (`trans` false, A and B `n × k`) or
/// `alpha·(Aᵀ·B + Bᵀ·A) + beta·C` (`trans` true, `k × n`), only the triangle `upper` (or
/// lower) of C referenced (DSYR2K).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dsyr2k(
    upper: bool,
    trans: Trans,
    (n, k): (usize, usize),
    alpha: f64,
    a: &[f64],
    lda: usize,
    b: &[f64],
    ldb: usize,
    beta: f64,
    c: &mut [f64],
    ldc: usize,
) {
    let entry = |i: usize, j: usize| -> f64 {
        if trans {
            (0..k)
                .map(|l| a[l + i * lda] * b[l + j * ldb] + b[l + i * ldb] * a[l + j * lda])
                .sum()
        } else {
            (0..k)
                .map(|l| a[i + l * lda] * b[j + l * ldb] + b[i + l * ldb] * a[j + l * lda])
                .sum()
        }
    };
    triangle_update(upper, n, k, alpha, beta, c, ldc, entry);
}

/// `C(i, j) ← alpha·entry(i, j) + beta·C(i, j)` on one triangle of the `n × n` matrix C.
#[allow(clippy::too_many_arguments)]
fn triangle_update(
    upper: bool,
    n: usize,
    k: usize,
    alpha: f64,
    beta: f64,
    c: &mut [f64],
    ldc: usize,
    entry: impl Fn(usize, usize) -> f64,
) {
    for j in 0..n {
        for i in tri(upper, j, n) {
            let x = &mut c[i + j * ldc];
            let base = if beta == 0.0 { 0.0 } else { beta * *x };
            *x = if alpha == 0.0 || k == 0 {
                base
            } else {
                alpha * entry(i, j) + base
            };
        }
    }
}

/// A strided vector of `len` entries with increment `inc` (negative: the reference's
/// backward order, starting at the far end).
#[derive(Clone, Copy)]
pub(crate) struct Stride {
    pub(crate) len: usize,
    pub(crate) inc: isize,
}

impl Stride {
    /// The slice index of the element `i`.
    fn at(self, i: usize) -> usize {
        if self.inc > 0 {
            i * self.inc as usize
        } else {
            (self.len - 1 - i) * self.inc.unsigned_abs()
        }
    }

    /// The slice length covering the vector.
    pub(crate) fn span(self) -> usize {
        if self.len == 0 {
            0
        } else {
            (self.len - 1) * self.inc.unsigned_abs() + 1
        }
    }
}

/// `y ← alpha·op(A)·x + beta·y`, A `m × n` (DGEMV).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dgemv(
    trans: Trans,
    (m, n): (usize, usize),
    alpha: f64,
    a: &[f64],
    lda: usize,
    (x, sx): (&[f64], Stride),
    beta: f64,
    (y, sy): (&mut [f64], Stride),
) {
    for i in 0..sy.len {
        let v = &mut y[sy.at(i)];
        *v = if beta == 0.0 { 0.0 } else { beta * *v };
    }
    if alpha == 0.0 {
        return;
    }
    if !trans {
        for j in 0..n {
            let t = alpha * x[sx.at(j)];
            for i in 0..m {
                y[sy.at(i)] += t * a[i + j * lda];
            }
        }
    } else {
        for j in 0..n {
            let t: f64 = (0..m).map(|i| a[i + j * lda] * x[sx.at(i)]).sum();
            y[sy.at(j)] += alpha * t;
        }
    }
}

/// `y ← alpha·A·x + beta·y`, A symmetric `n × n` of which the triangle `upper` (or
/// lower) is referenced (DSYMV).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dsymv(
    upper: bool,
    n: usize,
    alpha: f64,
    a: &[f64],
    lda: usize,
    (x, sx): (&[f64], Stride),
    beta: f64,
    (y, sy): (&mut [f64], Stride),
) {
    for i in 0..n {
        let v = &mut y[sy.at(i)];
        *v = if beta == 0.0 { 0.0 } else { beta * *v };
    }
    if alpha == 0.0 {
        return;
    }
    let sym = |i: usize, j: usize| {
        if (i <= j) == upper {
            a[i + j * lda]
        } else {
            a[j + i * lda]
        }
    };
    for i in 0..n {
        let t: f64 = (0..n).map(|j| sym(i, j) * x[sx.at(j)]).sum();
        y[sy.at(i)] += alpha * t;
    }
}
