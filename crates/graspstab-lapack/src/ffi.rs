//! The exported routines, under their Fortran names and ABI (every argument by
//! reference, character arguments as one byte, no hidden string lengths: the
//! declarations of the `blas-sys` and `lapack-sys` crates clarabel calls through).
//!
//! Arguments are checked as the reference routines check them: a BLAS routine given an
//! illegal argument prints the reference's message (`xerbla`, as OpenBLAS does) and
//! returns without computing; a LAPACK routine also sets `info = −i` for argument i.
//! LAPACK options not implemented here are refused the same way (documented per
//! routine). Workspace queries (`lwork = −1`) return the optimal size in `work[0]`.
//!
//! # Safety
//!
//! As for any BLAS/LAPACK: every pointer must be valid for the array the reference
//! documentation describes for the given dimensions and leading dimensions (a matrix
//! argument of `rows × cols` with leading dimension `ld` spans `ld·(cols − 1) + rows`
//! elements), and output arrays must not overlap inputs.

use std::ffi::c_char;
use std::slice;

use crate::blas::{self, Stride};
use crate::factor;
use crate::jacobi;

/// The reference error handler: prints which argument of which routine was illegal.
fn xerbla(name: &str, arg: i32) {
    eprintln!(" ** On entry to {name} parameter number {arg:2} had an illegal value");
}

/// The option letter, upper case (the reference's `lsame` is case-insensitive).
unsafe fn letter(p: *const c_char) -> u8 {
    (*p as u8).to_ascii_uppercase()
}

/// A transpose option: `Some(false)` for N, `Some(true)` for T or C (real: the same).
unsafe fn trans(p: *const c_char) -> Option<bool> {
    match letter(p) {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

/// A triangle option: `Some(true)` for U, `Some(false)` for L.
unsafe fn uplo(p: *const c_char) -> Option<bool> {
    match letter(p) {
        b'U' => Some(true),
        b'L' => Some(false),
        _ => None,
    }
}

/// The elements a `rows × cols` matrix with leading dimension `ld` spans.
fn span(rows: usize, cols: usize, ld: usize) -> usize {
    if rows == 0 || cols == 0 {
        0
    } else {
        ld * (cols - 1) + rows
    }
}

/// The matrix at `p` as a slice (empty when it has no element: `p` may then dangle).
unsafe fn mat<'a>(p: *const f64, rows: usize, cols: usize, ld: usize) -> &'a [f64] {
    match span(rows, cols, ld) {
        0 => &[],
        len => slice::from_raw_parts(p, len),
    }
}

/// The matrix at `p` as a mutable slice.
unsafe fn mat_mut<'a>(p: *mut f64, rows: usize, cols: usize, ld: usize) -> &'a mut [f64] {
    match span(rows, cols, ld) {
        0 => &mut [],
        len => slice::from_raw_parts_mut(p, len),
    }
}

/// The first failed check's argument number, reported by `xerbla`; `None` when all hold.
fn first_failure(name: &str, checks: &[(bool, i32)]) -> Option<i32> {
    let arg = checks.iter().find(|(ok, _)| !ok).map(|&(_, arg)| arg)?;
    xerbla(name, arg);
    Some(arg)
}

/// `max(1, n)` as the reference's leading-dimension bounds use it.
fn at_least_one(n: i32) -> i32 {
    n.max(1)
}

/// `C ← alpha·op(A)·op(B) + beta·C`; `C` is `m × n`, op(A) `m × k`, op(B) `k × n`, op(X)
/// = X (`'N'`) or Xᵀ (`'T'`, `'C'`).
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dgemm_(
    transa: *const c_char,
    transb: *const c_char,
    m: *const i32,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    let (ta, tb) = (trans(transa), trans(transb));
    let (m, n, k, lda, ldb, ldc) = (*m, *n, *k, *lda, *ldb, *ldc);
    let nrowa = if ta == Some(true) { k } else { m };
    let nrowb = if tb == Some(true) { n } else { k };
    let checks = [
        (ta.is_some(), 1),
        (tb.is_some(), 2),
        (m >= 0, 3),
        (n >= 0, 4),
        (k >= 0, 5),
        (lda >= at_least_one(nrowa), 8),
        (ldb >= at_least_one(nrowb), 10),
        (ldc >= at_least_one(m), 13),
    ];
    if first_failure("DGEMM ", &checks).is_some() {
        return;
    }
    let (ta, tb) = (ta == Some(true), tb == Some(true));
    let (alpha, beta) = (*alpha, *beta);
    if m == 0 || n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    let (m, n, k) = (m as usize, n as usize, k as usize);
    let (lda, ldb, ldc) = (lda as usize, ldb as usize, ldc as usize);
    let (ra, ca) = if ta { (k, m) } else { (m, k) };
    let (rb, cb) = if tb { (n, k) } else { (k, n) };
    blas::dgemm(
        ta,
        tb,
        (m, n, k),
        alpha,
        mat(a, ra, ca, lda),
        lda,
        mat(b, rb, cb, ldb),
        ldb,
        beta,
        mat_mut(c, m, n, ldc),
        ldc,
    );
}

/// `C ← alpha·A·Aᵀ + beta·C` (`trans = 'N'`, A `n × k`) or `alpha·Aᵀ·A + beta·C`
/// (`'T'`, `'C'`: A `k × n`), C symmetric `n × n`, only its triangle `uplo` referenced.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dsyrk_(
    uplo_: *const c_char,
    trans_: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    let (up, tr) = (uplo(uplo_), trans(trans_));
    let (n, k, lda, ldc) = (*n, *k, *lda, *ldc);
    let nrowa = if tr == Some(true) { k } else { n };
    let checks = [
        (up.is_some(), 1),
        (tr.is_some(), 2),
        (n >= 0, 3),
        (k >= 0, 4),
        (lda >= at_least_one(nrowa), 7),
        (ldc >= at_least_one(n), 10),
    ];
    if first_failure("DSYRK ", &checks).is_some() {
        return;
    }
    let (up, tr) = (up == Some(true), tr == Some(true));
    let (alpha, beta) = (*alpha, *beta);
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    let (n, k, lda, ldc) = (n as usize, k as usize, lda as usize, ldc as usize);
    let (ra, ca) = if tr { (k, n) } else { (n, k) };
    blas::dsyrk(
        up,
        tr,
        (n, k),
        alpha,
        mat(a, ra, ca, lda),
        lda,
        beta,
        mat_mut(c, n, n, ldc),
        ldc,
    );
}

/// `C ← alpha·(A·Bᵀ + B·Aᵀ) + beta·C` (`trans = 'N'`, A and B `n × k`) or
/// `alpha·(Aᵀ·B + Bᵀ·A) + beta·C` (`'T'`, `'C'`: `k × n`), C symmetric `n × n`, only its
/// triangle `uplo` referenced.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dsyr2k_(
    uplo_: *const c_char,
    trans_: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    let (up, tr) = (uplo(uplo_), trans(trans_));
    let (n, k, lda, ldb, ldc) = (*n, *k, *lda, *ldb, *ldc);
    let nrowa = if tr == Some(true) { k } else { n };
    let checks = [
        (up.is_some(), 1),
        (tr.is_some(), 2),
        (n >= 0, 3),
        (k >= 0, 4),
        (lda >= at_least_one(nrowa), 7),
        (ldb >= at_least_one(nrowa), 9),
        (ldc >= at_least_one(n), 12),
    ];
    if first_failure("DSYR2K", &checks).is_some() {
        return;
    }
    let (up, tr) = (up == Some(true), tr == Some(true));
    let (alpha, beta) = (*alpha, *beta);
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    let (n, k, lda, ldb, ldc) = (
        n as usize,
        k as usize,
        lda as usize,
        ldb as usize,
        ldc as usize,
    );
    let (r, c_) = if tr { (k, n) } else { (n, k) };
    blas::dsyr2k(
        up,
        tr,
        (n, k),
        alpha,
        mat(a, r, c_, lda),
        lda,
        mat(b, r, c_, ldb),
        ldb,
        beta,
        mat_mut(c, n, n, ldc),
        ldc,
    );
}

/// A strided vector argument of `len` entries as a slice and its stride.
unsafe fn vector<'a>(p: *const f64, len: usize, inc: i32) -> (&'a [f64], Stride) {
    let s = Stride {
        len,
        inc: inc as isize,
    };
    (mat(p, s.span(), 1, s.span()), s)
}

/// A mutable strided vector argument.
unsafe fn vector_mut<'a>(p: *mut f64, len: usize, inc: i32) -> (&'a mut [f64], Stride) {
    let s = Stride {
        len,
        inc: inc as isize,
    };
    (mat_mut(p, s.span(), 1, s.span()), s)
}

/// `y ← alpha·op(A)·x + beta·y`, A `m × n`, op(A) = A (`'N'`) or Aᵀ (`'T'`, `'C'`).
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dgemv_(
    trans_: *const c_char,
    m: *const i32,
    n: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    x: *const f64,
    incx: *const i32,
    beta: *const f64,
    y: *mut f64,
    incy: *const i32,
) {
    let tr = trans(trans_);
    let (m, n, lda, incx, incy) = (*m, *n, *lda, *incx, *incy);
    let checks = [
        (tr.is_some(), 1),
        (m >= 0, 2),
        (n >= 0, 3),
        (lda >= at_least_one(m), 6),
        (incx != 0, 8),
        (incy != 0, 11),
    ];
    if first_failure("DGEMV ", &checks).is_some() {
        return;
    }
    let tr = tr == Some(true);
    let (alpha, beta) = (*alpha, *beta);
    if m == 0 || n == 0 || (alpha == 0.0 && beta == 1.0) {
        return;
    }
    let (m, n, lda) = (m as usize, n as usize, lda as usize);
    let (lx, ly) = if tr { (m, n) } else { (n, m) };
    blas::dgemv(
        tr,
        (m, n),
        alpha,
        mat(a, m, n, lda),
        lda,
        vector(x, lx, incx),
        beta,
        vector_mut(y, ly, incy),
    );
}

/// `y ← alpha·A·x + beta·y`, A symmetric `n × n`, only its triangle `uplo` referenced.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dsymv_(
    uplo_: *const c_char,
    n: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    x: *const f64,
    incx: *const i32,
    beta: *const f64,
    y: *mut f64,
    incy: *const i32,
) {
    let up = uplo(uplo_);
    let (n, lda, incx, incy) = (*n, *lda, *incx, *incy);
    let checks = [
        (up.is_some(), 1),
        (n >= 0, 2),
        (lda >= at_least_one(n), 5),
        (incx != 0, 7),
        (incy != 0, 10),
    ];
    if first_failure("DSYMV ", &checks).is_some() {
        return;
    }
    let (alpha, beta) = (*alpha, *beta);
    if n == 0 || (alpha == 0.0 && beta == 1.0) {
        return;
    }
    let (n, lda) = (n as usize, lda as usize);
    blas::dsymv(
        up == Some(true),
        n,
        alpha,
        mat(a, n, n, lda),
        lda,
        vector(x, n, incx),
        beta,
        vector_mut(y, n, incy),
    );
}

/// A LAPACK argument check: on the first failure, `xerbla` and `info = −arg`.
unsafe fn lapack_checks(name: &str, checks: &[(bool, i32)], info: *mut i32) -> bool {
    match first_failure(name, checks) {
        Some(arg) => {
            *info = -arg;
            false
        }
        None => {
            *info = 0;
            true
        }
    }
}

/// The Cholesky factorisation of a symmetric positive definite `n × n` matrix in place:
/// `A = Uᵀ·U` (`uplo = 'U'`, into the upper triangle) or `A = L·Lᵀ` (`'L'`, the lower);
/// `info = j > 0` when the leading minor of order j is not positive definite.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
pub unsafe extern "C" fn dpotrf_(
    uplo_: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    info: *mut i32,
) {
    let up = uplo(uplo_);
    let (n, lda) = (*n, *lda);
    let checks = [(up.is_some(), 1), (n >= 0, 2), (lda >= at_least_one(n), 4)];
    if !lapack_checks("DPOTRF", &checks, info) || n == 0 {
        return;
    }
    let (n, lda) = (n as usize, lda as usize);
    if let Err(j) = factor::dpotrf(up == Some(true), n, mat_mut(a, n, n, lda), lda) {
        *info = j as i32;
    }
}

/// Solves `A·X = B` (B `n × nrhs`, overwritten by X) with the Cholesky factor of A from
/// [`dpotrf_`] (the same `uplo`).
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dpotrs_(
    uplo_: *const c_char,
    n: *const i32,
    nrhs: *const i32,
    a: *const f64,
    lda: *const i32,
    b: *mut f64,
    ldb: *const i32,
    info: *mut i32,
) {
    let up = uplo(uplo_);
    let (n, nrhs, lda, ldb) = (*n, *nrhs, *lda, *ldb);
    let checks = [
        (up.is_some(), 1),
        (n >= 0, 2),
        (nrhs >= 0, 3),
        (lda >= at_least_one(n), 5),
        (ldb >= at_least_one(n), 7),
    ];
    if !lapack_checks("DPOTRS", &checks, info) || n == 0 || nrhs == 0 {
        return;
    }
    let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
    factor::dpotrs(
        up == Some(true),
        (n, nrhs),
        mat(a, n, n, lda),
        lda,
        mat_mut(b, n, nrhs, ldb),
        ldb,
    );
}

/// Solves `A·X = B` (A `n × n`, overwritten by its LU factors; B `n × nrhs`, by X) by
/// LU with partial pivoting, `ipiv` the 1-based row interchanges; `info = i > 0` when
/// U(i, i) is exactly zero (no solution computed).
///
/// # Safety
///
/// See the [module documentation](self); `ipiv` holds `n` entries.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dgesv_(
    n: *const i32,
    nrhs: *const i32,
    a: *mut f64,
    lda: *const i32,
    ipiv: *mut i32,
    b: *mut f64,
    ldb: *const i32,
    info: *mut i32,
) {
    let (n, nrhs, lda, ldb) = (*n, *nrhs, *lda, *ldb);
    let checks = [
        (n >= 0, 1),
        (nrhs >= 0, 2),
        (lda >= at_least_one(n), 4),
        (ldb >= at_least_one(n), 7),
    ];
    if !lapack_checks("DGESV ", &checks, info) || n == 0 {
        return;
    }
    let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
    if let Err(i) = factor::dgesv(
        (n, nrhs),
        mat_mut(a, n, n, lda),
        lda,
        slice::from_raw_parts_mut(ipiv, n),
        mat_mut(b, n, nrhs, ldb),
        ldb,
    ) {
        *info = i as i32;
    }
}

/// A workspace of `need` doubles: the caller's when it is large enough, else allocated.
enum Workspace<'a> {
    Given(&'a mut [f64]),
    Owned(Vec<f64>),
}

impl Workspace<'_> {
    unsafe fn new(work: *mut f64, lwork: i32, need: usize) -> Self {
        if lwork as usize >= need {
            Workspace::Given(slice::from_raw_parts_mut(work, need))
        } else {
            Workspace::Owned(vec![0.0; need])
        }
    }

    fn get(&mut self) -> &mut [f64] {
        match self {
            Workspace::Given(w) => w,
            Workspace::Owned(w) => w,
        }
    }
}

/// All eigenvalues of the symmetric `n × n` matrix A (its triangle `uplo` referenced,
/// then destroyed) into `w`, ascending, and with `jobz = 'V'` the orthonormal
/// eigenvectors into the columns of Z; `m = n`, `isuppz` the full support (1, n) of
/// each vector. Computed by the cyclic Jacobi method, not LAPACK's relatively robust
/// representations: only `range = 'A'` is implemented (`'V'` and `'I'` are refused,
/// `info = −2`); `vl`, `vu`, `il`, `iu` and `abstol` are not referenced (Jacobi's accuracy
/// is that of the rotation test, relative). `info = 1` if the sweeps do not converge.
/// `lwork ≥ max(1, 26n)`, `liwork ≥ max(1, 10n)` as LAPACK's; the optimal `lwork`
/// (returned by a query, `lwork = −1` or `liwork = −1`) holds a copy of A.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dsyevr_(
    jobz: *const c_char,
    range: *const c_char,
    uplo_: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    _vl: *const f64,
    _vu: *const f64,
    _il: *const i32,
    _iu: *const i32,
    _abstol: *const f64,
    m: *mut i32,
    w: *mut f64,
    z: *mut f64,
    ldz: *const i32,
    isuppz: *mut i32,
    work: *mut f64,
    lwork: *const i32,
    iwork: *mut i32,
    liwork: *const i32,
    info: *mut i32,
) {
    let jobz = letter(jobz);
    let wantz = jobz == b'V';
    let up = uplo(uplo_);
    let (n, lda, ldz, lwork, liwork) = (*n, *lda, *ldz, *lwork, *liwork);
    let query = lwork == -1 || liwork == -1;
    let (lwmin, liwmin) = (at_least_one(26 * n), at_least_one(10 * n));
    let checks = [
        (wantz || jobz == b'N', 1),
        (letter(range) == b'A', 2),
        (up.is_some(), 3),
        (n >= 0, 4),
        (lda >= at_least_one(n), 6),
        (ldz >= 1 && (!wantz || ldz >= n), 15),
        (query || lwork >= lwmin, 18),
        (query || liwork >= liwmin, 20),
    ];
    if !lapack_checks("DSYEVR", &checks, info) {
        return;
    }
    let need = (n as usize).pow(2);
    if query {
        *work = lwmin.max(need as i32) as f64;
        *iwork = liwmin;
        return;
    }
    *m = n;
    if n == 0 {
        return;
    }
    let (n, lda, ldz) = (n as usize, lda as usize, ldz as usize);
    let a = mat(a, n, n, lda);
    let mut space = Workspace::new(work, lwork, need);
    let s = space.get();
    let upper = up == Some(true);
    for j in 0..n {
        for i in 0..n {
            // The referenced triangle, mirrored.
            let (r, c) = if (i <= j) == upper { (i, j) } else { (j, i) };
            s[i + j * n] = a[r + c * lda];
        }
    }
    let z = if wantz {
        Some((mat_mut(z, n, n, ldz), ldz))
    } else {
        None
    };
    if !jacobi::symmetric_eigen(n, s, slice::from_raw_parts_mut(w, n), z) {
        *info = 1;
        return;
    }
    if wantz {
        let support = slice::from_raw_parts_mut(isuppz, 2 * n);
        for pair in support.chunks_exact_mut(2) {
            pair.copy_from_slice(&[1, n as i32]);
        }
    }
}

/// Which part of U or Vᵀ an SVD computes: none, the first min(m, n) vectors, or all.
#[derive(Clone, Copy, PartialEq)]
enum Part {
    None,
    Thin,
    Full,
}

/// The SVD `A = U·Σ·Vᵀ` of the `m × n` matrix A (destroyed) by one-sided Jacobi, of the
/// taller of A and Aᵀ; `false` if the sweeps did not converge.
#[allow(clippy::too_many_arguments)]
unsafe fn svd(
    (m, n): (usize, usize),
    a: *mut f64,
    lda: usize,
    s: *mut f64,
    (u, ldu, u_part): (*mut f64, usize, Part),
    (vt, ldvt, vt_part): (*mut f64, usize, Part),
    work: &mut [f64],
) -> bool {
    let (rows, cols) = (m.max(n), m.min(n));
    // The taller matrix's full orthogonal factor is asked for: complete it to rows².
    let big_full = if m >= n { u_part } else { vt_part } == Part::Full;
    let big_cols = if big_full { rows } else { cols };
    let (big, small) = work.split_at_mut(rows * big_cols);
    let a = mat(a, m, n, lda);
    for j in 0..n {
        for i in 0..m {
            let (r, c) = if m >= n { (i, j) } else { (j, i) };
            big[r + c * rows] = a[i + j * lda];
        }
    }
    let sigma = slice::from_raw_parts_mut(s, cols);
    let converged = jacobi::thin_svd(rows, cols, big, sigma, &mut small[..cols * cols]);
    if big_full {
        jacobi::complete_orthonormal(rows, cols, rows, big, rows);
    }
    // With m ≥ n: U = big, V = small; else Aᵀ = big·Σ·smallᵀ, so U = small, V = big.
    let (u_src, u_ld, v_src, v_ld) = if m >= n {
        (&*big, rows, &small[..cols * cols], cols)
    } else {
        (&small[..cols * cols], cols, &*big, rows)
    };
    let count = |part: Part, full: usize| match part {
        Part::None => 0,
        Part::Thin => cols,
        Part::Full => full,
    };
    let u_cols = count(u_part, m);
    let u = mat_mut(u, m, u_cols, ldu);
    for j in 0..u_cols {
        u[j * ldu..j * ldu + m].copy_from_slice(&u_src[j * u_ld..j * u_ld + m]);
    }
    let vt_rows = count(vt_part, n);
    let vt = mat_mut(vt, vt_rows, n, ldvt);
    for j in 0..n {
        for i in 0..vt_rows {
            vt[i + j * ldvt] = v_src[j + i * v_ld];
        }
    }
    converged
}

/// The common part of `dgesdd_` and `dgesvd_` once the arguments are checked: the
/// workspace query (the larger of LAPACK's minimum `lwmin` and what [`svd`] needs), the
/// empty matrix, the decomposition (`info = 1` if it did not converge).
unsafe fn svd_driver(
    (m, n): (usize, usize),
    (a, lda, s): (*mut f64, usize, *mut f64),
    u: (*mut f64, usize, Part),
    vt: (*mut f64, usize, Part),
    (work, lwork, lwmin): (*mut f64, i32, i32),
    info: *mut i32,
) {
    let (rows, cols) = (m.max(n), m.min(n));
    let big_full = if m >= n { u.2 } else { vt.2 } == Part::Full;
    let need = rows * if big_full { rows } else { cols } + cols * cols;
    if lwork == -1 {
        *work = (lwmin as usize).max(need) as f64;
        return;
    }
    if m == 0 || n == 0 {
        return;
    }
    let mut space = Workspace::new(work, lwork, need);
    if !svd((m, n), a, lda, s, u, vt, space.get()) {
        *info = 1;
    }
}

/// The singular value decomposition `A = U·Σ·Vᵀ` of the `m × n` matrix A (destroyed):
/// the singular values into `s` (descending), with `jobz = 'S'` the first min(m, n)
/// columns of U and rows of Vᵀ, with `'A'` all of them, with `'N'` neither. Computed by
/// one-sided Jacobi (of A or Aᵀ, the taller), not divide and conquer; `jobz = 'O'` is
/// refused (`info = −1`). `lwork` at least LAPACK's minimum for `jobz`; `iwork` is not
/// referenced; `info = 1` if the sweeps do not converge.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dgesdd_(
    jobz: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    _iwork: *mut i32,
    info: *mut i32,
) {
    let part = match letter(jobz) {
        b'N' => Some(Part::None),
        b'S' => Some(Part::Thin),
        b'A' => Some(Part::Full),
        _ => None,
    };
    let (m, n, lda, ldu, ldvt, lwork) = (*m, *n, *lda, *ldu, *ldvt, *lwork);
    let (mn, mx) = (m.min(n).max(0), m.max(n).max(0));
    let lwmin = match part {
        Some(Part::None) => 3 * mn + mx.max(7 * mn),
        Some(Part::Thin) => 4 * mn * mn + 7 * mn,
        _ => 4 * mn * mn + 6 * mn + mx,
    }
    .max(1);
    let wants = part.is_some_and(|p| p != Part::None);
    let query = lwork == -1;
    let checks = [
        (part.is_some(), 1),
        (m >= 0, 2),
        (n >= 0, 3),
        (lda >= at_least_one(m), 5),
        (ldu >= 1 && (!wants || ldu >= m), 8),
        (
            ldvt >= 1
                && (part != Some(Part::Full) || ldvt >= n)
                && (part != Some(Part::Thin) || ldvt >= mn),
            10,
        ),
        (query || lwork >= lwmin, 12),
    ];
    if !lapack_checks("DGESDD", &checks, info) {
        return;
    }
    let part = part.unwrap_or(Part::None);
    svd_driver(
        (m as usize, n as usize),
        (a, lda as usize, s),
        (u, ldu as usize, part),
        (vt, ldvt as usize, part),
        (work, lwork, lwmin),
        info,
    );
}

/// The singular value decomposition `A = U·Σ·Vᵀ` of the `m × n` matrix A (destroyed),
/// `jobu` and `jobvt` choosing U's columns and Vᵀ's rows apart (`'A'` all, `'S'` the first
/// min(m, n), `'N'` none). Computed as [`dgesdd_`]; `'O'` (overwrite A) is refused
/// (`info = −1` or `−2`). `lwork ≥ max(1, 3·min(m, n) + max(m, n), 5·min(m, n))`;
/// `info = 1` if the sweeps do not converge.
///
/// # Safety
///
/// See the [module documentation](self).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dgesvd_(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    info: *mut i32,
) {
    let job = |c: u8| match c {
        b'N' => Some(Part::None),
        b'S' => Some(Part::Thin),
        b'A' => Some(Part::Full),
        _ => None,
    };
    let (pu, pvt) = (job(letter(jobu)), job(letter(jobvt)));
    let (m, n, lda, ldu, ldvt, lwork) = (*m, *n, *lda, *ldu, *ldvt, *lwork);
    let (mn, mx) = (m.min(n).max(0), m.max(n).max(0));
    let lwmin = (3 * mn + mx).max(5 * mn).max(1);
    let query = lwork == -1;
    let wantu = pu.is_some_and(|p| p != Part::None);
    let checks = [
        (pu.is_some(), 1),
        (pvt.is_some(), 2),
        (m >= 0, 3),
        (n >= 0, 4),
        (lda >= at_least_one(m), 6),
        (ldu >= 1 && (!wantu || ldu >= m), 9),
        (
            ldvt >= 1
                && (pvt != Some(Part::Full) || ldvt >= n)
                && (pvt != Some(Part::Thin) || ldvt >= mn),
            11,
        ),
        (query || lwork >= lwmin, 13),
    ];
    if !lapack_checks("DGESVD", &checks, info) {
        return;
    }
    svd_driver(
        (m as usize, n as usize),
        (a, lda as usize, s),
        (u, ldu as usize, pu.unwrap_or(Part::None)),
        (vt, ldvt as usize, pvt.unwrap_or(Part::None)),
        (work, lwork, lwmin),
        info,
    );
}
