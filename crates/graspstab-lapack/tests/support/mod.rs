//! The routines' Fortran-ABI declarations (as the `blas-sys`/`lapack-sys` crates clarabel
//! calls through declare them) and small dense helpers for the tests: column-major
//! matrices with a leading dimension, a seeded generator, products and norms.
//!
//! The tests call the routines through these declarations, so they check whatever
//! defines the symbols: this crate by default, the system's OpenBLAS with
//! `--features system-blas`.

#![allow(dead_code)]

use std::ffi::c_char;

extern "C" {
    pub fn dgemm_(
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
    );
    pub fn dsyrk_(
        uplo: *const c_char,
        trans: *const c_char,
        n: *const i32,
        k: *const i32,
        alpha: *const f64,
        a: *const f64,
        lda: *const i32,
        beta: *const f64,
        c: *mut f64,
        ldc: *const i32,
    );
    pub fn dsyr2k_(
        uplo: *const c_char,
        trans: *const c_char,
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
    );
    pub fn dgemv_(
        trans: *const c_char,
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
    );
    pub fn dsymv_(
        uplo: *const c_char,
        n: *const i32,
        alpha: *const f64,
        a: *const f64,
        lda: *const i32,
        x: *const f64,
        incx: *const i32,
        beta: *const f64,
        y: *mut f64,
        incy: *const i32,
    );
    pub fn dpotrf_(
        uplo: *const c_char,
        n: *const i32,
        a: *mut f64,
        lda: *const i32,
        info: *mut i32,
    );
    pub fn dpotrs_(
        uplo: *const c_char,
        n: *const i32,
        nrhs: *const i32,
        a: *const f64,
        lda: *const i32,
        b: *mut f64,
        ldb: *const i32,
        info: *mut i32,
    );
    pub fn dgesv_(
        n: *const i32,
        nrhs: *const i32,
        a: *mut f64,
        lda: *const i32,
        ipiv: *mut i32,
        b: *mut f64,
        ldb: *const i32,
        info: *mut i32,
    );
    pub fn dsyevr_(
        jobz: *const c_char,
        range: *const c_char,
        uplo: *const c_char,
        n: *const i32,
        a: *mut f64,
        lda: *const i32,
        vl: *const f64,
        vu: *const f64,
        il: *const i32,
        iu: *const i32,
        abstol: *const f64,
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
    );
    pub fn dgesdd_(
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
        iwork: *mut i32,
        info: *mut i32,
    );
    pub fn dgesvd_(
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
    );
}

/// An option letter as the routines take it.
pub fn ch(c: u8) -> *const c_char {
    // A 'static byte per letter: the pointer outlives the call.
    static LETTERS: [u8; 26] = *b"ABCDEFGHIJKLMNOPQRSTUVWXYZ";
    static LOWER: [u8; 26] = *b"abcdefghijklmnopqrstuvwxyz";
    let (table, base) = if c.is_ascii_lowercase() {
        (&LOWER, b'a')
    } else {
        (&LETTERS, b'A')
    };
    &table[(c - base) as usize] as *const u8 as *const c_char
}

/// Unit roundoff.
pub const EPS: f64 = f64::EPSILON;

/// A value the routines must not write, filling the padding of leading dimensions.
pub const SENTINEL: f64 = -7.25e77;

/// A seeded generator (SplitMix64): the same matrices on every run.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Uniform in `lo..=hi`.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }
}

/// A column-major `rows × cols` matrix stored with leading dimension `ld ≥ rows` (the
/// padding rows hold [`SENTINEL`]).
#[derive(Clone, Debug)]
pub struct Mat {
    pub rows: usize,
    pub cols: usize,
    pub ld: usize,
    pub data: Vec<f64>,
}

impl Mat {
    pub fn zeros(rows: usize, cols: usize, ld: usize) -> Mat {
        assert!(ld >= rows.max(1));
        let mut data = vec![SENTINEL; ld * cols.max(1)];
        for j in 0..cols {
            data[j * ld..j * ld + rows].fill(0.0);
        }
        Mat {
            rows,
            cols,
            ld,
            data,
        }
    }

    pub fn from_fn(rows: usize, cols: usize, ld: usize, f: impl Fn(usize, usize) -> f64) -> Mat {
        let mut m = Mat::zeros(rows, cols, ld);
        for j in 0..cols {
            for i in 0..rows {
                m[(i, j)] = f(i, j);
            }
        }
        m
    }

    pub fn random(rows: usize, cols: usize, ld: usize, rng: &mut Rng) -> Mat {
        let mut m = Mat::zeros(rows, cols, ld);
        for j in 0..cols {
            for i in 0..rows {
                m[(i, j)] = rng.uniform();
            }
        }
        m
    }

    pub fn identity(n: usize) -> Mat {
        Mat::from_fn(n, n, n, |i, j| if i == j { 1.0 } else { 0.0 })
    }

    /// The same entries with leading dimension `ld`.
    pub fn with_ld(&self, ld: usize) -> Mat {
        Mat::from_fn(self.rows, self.cols, ld, |i, j| self[(i, j)])
    }

    pub fn t(&self) -> Mat {
        Mat::from_fn(self.cols, self.rows, self.cols.max(1), |i, j| self[(j, i)])
    }

    pub fn mul(&self, b: &Mat) -> Mat {
        assert_eq!(self.cols, b.rows);
        Mat::from_fn(self.rows, b.cols, self.rows.max(1), |i, j| {
            (0..self.cols).map(|l| self[(i, l)] * b[(l, j)]).sum()
        })
    }

    pub fn sub(&self, b: &Mat) -> Mat {
        Mat::from_fn(self.rows, self.cols, self.rows.max(1), |i, j| {
            self[(i, j)] - b[(i, j)]
        })
    }

    /// The first `cols` columns.
    pub fn left(&self, cols: usize) -> Mat {
        Mat::from_fn(self.rows, cols, self.rows.max(1), |i, j| self[(i, j)])
    }

    /// The first `rows` rows.
    pub fn top(&self, rows: usize) -> Mat {
        Mat::from_fn(rows, self.cols, rows.max(1), |i, j| self[(i, j)])
    }

    /// The Frobenius norm.
    pub fn norm(&self) -> f64 {
        let mut s = 0.0;
        for j in 0..self.cols {
            for i in 0..self.rows {
                s += self[(i, j)].powi(2);
            }
        }
        s.sqrt()
    }

    /// Whether the padding rows still hold [`SENTINEL`].
    pub fn padding_intact(&self) -> bool {
        (0..self.cols).all(|j| {
            self.data[j * self.ld + self.rows..(j + 1) * self.ld]
                .iter()
                .all(|&x| x == SENTINEL)
        })
    }

    pub fn ptr(&self) -> *const f64 {
        self.data.as_ptr()
    }

    pub fn mut_ptr(&mut self) -> *mut f64 {
        self.data.as_mut_ptr()
    }

    pub fn ld_i32(&self) -> i32 {
        self.ld as i32
    }
}

impl std::ops::Index<(usize, usize)> for Mat {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        assert!(i < self.rows && j < self.cols);
        &self.data[i + j * self.ld]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Mat {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        assert!(i < self.rows && j < self.cols);
        &mut self.data[i + j * self.ld]
    }
}

/// `‖QᵀQ − I‖_F` of the columns of `q`.
pub fn orthogonality(q: &Mat) -> f64 {
    q.t().mul(q).sub(&Mat::identity(q.cols)).norm()
}

/// A random orthogonal `n × n` matrix (modified Gram–Schmidt, twice, of a random one).
pub fn random_orthogonal(n: usize, rng: &mut Rng) -> Mat {
    let mut q = Mat::random(n, n, n, rng);
    for j in 0..n {
        for _ in 0..2 {
            for k in 0..j {
                let d: f64 = (0..n).map(|i| q[(i, k)] * q[(i, j)]).sum();
                for i in 0..n {
                    q[(i, j)] -= d * q[(i, k)];
                }
            }
        }
        let norm = (0..n).map(|i| q[(i, j)].powi(2)).sum::<f64>().sqrt();
        for i in 0..n {
            q[(i, j)] /= norm;
        }
    }
    q
}

/// `Q·diag(d)·Pᵀ` with `Q` `m × k`, `P` `n × k`.
pub fn from_factors(q: &Mat, d: &[f64], p: &Mat) -> Mat {
    Mat::from_fn(q.rows, p.rows, q.rows.max(1), |i, j| {
        (0..d.len()).map(|l| q[(i, l)] * d[l] * p[(j, l)]).sum()
    })
}
