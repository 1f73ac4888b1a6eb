//! The BLAS routines against their reference definitions
//! (<https://www.netlib.org/blas/>), computed here entry by entry: every transpose and
//! triangle option, leading dimensions larger than the rows (the padding must stay
//! untouched), the `alpha = 0`, `beta = 0` (NaN in C not read) and empty cases.

mod support;

use support::*;

/// The relative error allowed for one product: k·ε, k ≤ 8 here, with margin.
const TOL: f64 = 64.0 * EPS;

fn op(x: &Mat, t: bool) -> Mat {
    if t {
        x.t()
    } else {
        x.clone()
    }
}

/// |got − want| ≤ TOL·scale entry-wise, where scale bounds the terms' magnitudes.
fn close(got: f64, want: f64, scale: f64) -> bool {
    (got - want).abs() <= TOL * scale.max(f64::MIN_POSITIVE)
}

#[test]
fn dgemm_matches_the_definition_for_every_transpose_and_leading_dimension() {
    graspstab_lapack::link();
    let mut rng = Rng::new(11);
    for case in 0..400 {
        let (m, n, k) = (rng.int(0, 7), rng.int(0, 7), rng.int(0, 7));
        let (ta, tb) = (case % 2 == 1, (case / 2) % 2 == 1);
        let (ra, ca) = if ta { (k, m) } else { (m, k) };
        let (rb, cb) = if tb { (n, k) } else { (k, n) };
        let a = Mat::random(ra, ca, ra.max(1) + rng.int(0, 2), &mut rng);
        let b = Mat::random(rb, cb, rb.max(1) + rng.int(0, 2), &mut rng);
        let alpha = [1.0, -0.5, 0.0, 2.5][case % 4];
        let beta = [0.0, 1.0, -2.0][case % 3];
        let mut c = Mat::random(m, n, m.max(1) + rng.int(0, 2), &mut rng);
        if beta == 0.0 && m > 0 && n > 0 {
            // beta = 0: C is not read.
            c[(0, 0)] = f64::NAN;
        }
        let c0 = c.clone();
        let (mi, ni, ki) = (m as i32, n as i32, k as i32);
        let letter = |t: bool| if t { b'T' } else { b'N' };
        unsafe {
            dgemm_(
                ch(letter(ta)),
                ch(letter(tb)),
                &mi,
                &ni,
                &ki,
                &alpha,
                a.ptr(),
                &a.ld_i32(),
                b.ptr(),
                &b.ld_i32(),
                &beta,
                c.mut_ptr(),
                &c.ld_i32(),
            )
        };
        let product = op(&a, ta).mul(&op(&b, tb));
        for j in 0..n {
            for i in 0..m {
                let old = if beta == 0.0 { 0.0 } else { beta * c0[(i, j)] };
                let want = alpha * product[(i, j)] + old;
                let scale = alpha.abs() * k as f64 + beta.abs();
                assert!(
                    close(c[(i, j)], want, scale),
                    "case {case} ({m}x{n}x{k}, {ta} {tb}): C({i},{j}) = {} want {want}",
                    c[(i, j)]
                );
            }
        }
        assert!(c.padding_intact() && a.padding_intact() && b.padding_intact());
    }
}

/// The reference triangle test of `dsyrk_`/`dsyr2k_`: the triangle `upper` of C equals
/// `alpha·product + beta·C₀`, the other is C₀ unchanged.
fn check_triangle(
    c: &Mat,
    c0: &Mat,
    product: &Mat,
    upper: bool,
    (alpha, beta, k): (f64, f64, usize),
) {
    let n = c.rows;
    for j in 0..n {
        for i in 0..n {
            if (i <= j) == upper || i == j {
                let old = if beta == 0.0 { 0.0 } else { beta * c0[(i, j)] };
                let want = alpha * product[(i, j)] + old;
                assert!(
                    close(c[(i, j)], want, 2.0 * alpha.abs() * k as f64 + beta.abs()),
                    "C({i},{j}) = {} want {want}",
                    c[(i, j)]
                );
            } else {
                assert_eq!(
                    c[(i, j)].to_bits(),
                    c0[(i, j)].to_bits(),
                    "other triangle written"
                );
            }
        }
    }
    assert!(c.padding_intact());
}

#[test]
fn dsyrk_and_dsyr2k_update_only_their_triangle() {
    graspstab_lapack::link();
    let mut rng = Rng::new(12);
    for case in 0..400 {
        let (n, k) = (rng.int(0, 8), rng.int(0, 6));
        let upper = case % 2 == 0;
        let trans = (case / 2) % 2 == 1;
        let (r, c_) = if trans { (k, n) } else { (n, k) };
        let a = Mat::random(r, c_, r.max(1) + rng.int(0, 2), &mut rng);
        let b = Mat::random(r, c_, r.max(1) + rng.int(0, 2), &mut rng);
        let alpha = [1.0, 0.5, 0.0, -1.5][case % 4];
        let beta = [0.0, 1.0, 0.25][case % 3];
        let mut c = Mat::random(n, n, n.max(1) + rng.int(0, 2), &mut rng);
        let c0 = c.clone();
        let (ni, ki) = (n as i32, k as i32);
        let (ul, tr) = (
            ch(if upper { b'U' } else { b'l' }),
            ch(if trans { b'T' } else { b'N' }),
        );
        unsafe {
            dsyrk_(
                ul,
                tr,
                &ni,
                &ki,
                &alpha,
                a.ptr(),
                &a.ld_i32(),
                &beta,
                c.mut_ptr(),
                &c.ld_i32(),
            )
        };
        let opa = if trans { a.t() } else { a.clone() };
        check_triangle(&c, &c0, &opa.mul(&opa.t()), upper, (alpha, beta, k));

        let mut c = c0.clone();
        unsafe {
            dsyr2k_(
                ul,
                tr,
                &ni,
                &ki,
                &alpha,
                a.ptr(),
                &a.ld_i32(),
                b.ptr(),
                &b.ld_i32(),
                &beta,
                c.mut_ptr(),
                &c.ld_i32(),
            )
        };
        let opb = if trans { b.t() } else { b.clone() };
        let sum = Mat::from_fn(n, n, n.max(1), |i, j| {
            opa.mul(&opb.t())[(i, j)] + opb.mul(&opa.t())[(i, j)]
        });
        check_triangle(&c, &c0, &sum, upper, (alpha, beta, k));
    }
}

#[test]
fn dgemv_and_dsymv_follow_strides_in_both_directions() {
    graspstab_lapack::link();
    let mut rng = Rng::new(13);
    for case in 0..300 {
        let (m, n) = (rng.int(1, 7), rng.int(1, 7));
        let trans = case % 2 == 1;
        let (incx, incy): (i32, i32) = ([1, 2, -1, -3][case % 4], [1, -2, 3][case % 3]);
        let a = Mat::random(m, n, m + rng.int(0, 2), &mut rng);
        let (lx, ly) = if trans { (m, n) } else { (n, m) };
        let x: Vec<f64> = (0..lx * incx.unsigned_abs() as usize)
            .map(|_| rng.uniform())
            .collect();
        let y0: Vec<f64> = (0..ly * incy.unsigned_abs() as usize)
            .map(|_| rng.uniform())
            .collect();
        // Element i of a strided vector (negative increments run backwards).
        let at = |len: usize, inc: i32, i: usize| {
            if inc > 0 {
                i * inc as usize
            } else {
                (len - 1 - i) * inc.unsigned_abs() as usize
            }
        };
        let (alpha, beta) = (1.5, [0.0, -0.5][case % 2]);
        let mut y = y0.clone();
        let (mi, ni) = (m as i32, n as i32);
        unsafe {
            dgemv_(
                ch(if trans { b'T' } else { b'N' }),
                &mi,
                &ni,
                &alpha,
                a.ptr(),
                &a.ld_i32(),
                x.as_ptr(),
                &incx,
                &beta,
                y.as_mut_ptr(),
                &incy,
            )
        };
        let opa = if trans { a.t() } else { a.clone() };
        for i in 0..ly {
            let dot: f64 = (0..lx).map(|l| opa[(i, l)] * x[at(lx, incx, l)]).sum();
            let want = alpha * dot + beta * y0[at(ly, incy, i)];
            assert!(
                close(y[at(ly, incy, i)], want, 8.0),
                "dgemv case {case} row {i}"
            );
        }

        // dsymv: only the triangle `uplo` of A is read (the other holds garbage).
        let upper = case % 2 == 0;
        let s = Mat::random(n, n, n, &mut rng);
        let sym = Mat::from_fn(n, n, n, |i, j| if i <= j { s[(i, j)] } else { s[(j, i)] });
        let stored = Mat::from_fn(n, n, n + 1, |i, j| {
            if (i <= j) == upper || i == j {
                sym[(i, j)]
            } else {
                f64::NAN
            }
        });
        let x: Vec<f64> = (0..n * incx.unsigned_abs() as usize)
            .map(|_| rng.uniform())
            .collect();
        let y0: Vec<f64> = (0..n * incy.unsigned_abs() as usize)
            .map(|_| rng.uniform())
            .collect();
        let mut y = y0.clone();
        unsafe {
            dsymv_(
                ch(if upper { b'U' } else { b'L' }),
                &ni,
                &alpha,
                stored.ptr(),
                &stored.ld_i32(),
                x.as_ptr(),
                &incx,
                &beta,
                y.as_mut_ptr(),
                &incy,
            )
        };
        for i in 0..n {
            let dot: f64 = (0..n).map(|l| sym[(i, l)] * x[at(n, incx, l)]).sum();
            let want = alpha * dot + beta * y0[at(n, incy, i)];
            assert!(
                close(y[at(n, incy, i)], want, 8.0),
                "dsymv case {case} row {i}"
            );
        }
    }
}

#[test]
fn an_illegal_argument_leaves_the_output_alone() {
    graspstab_lapack::link();
    let a = Mat::from_fn(2, 2, 2, |i, j| (i + 2 * j) as f64);
    let mut c = Mat::from_fn(2, 2, 2, |_, _| 5.0);
    let (two, one) = (2, 1);
    let (alpha, beta) = (1.0, 0.0);
    // lda = 1 < m = 2 is illegal (argument 8): reported, C untouched.
    unsafe {
        dgemm_(
            ch(b'N'),
            ch(b'N'),
            &two,
            &two,
            &two,
            &alpha,
            a.ptr(),
            &one,
            a.ptr(),
            &two,
            &beta,
            c.mut_ptr(),
            &two,
        )
    };
    assert!(c.data.iter().all(|&x| x == 5.0));
    // An unknown transpose letter (argument 1).
    unsafe {
        dgemm_(
            ch(b'X'),
            ch(b'N'),
            &two,
            &two,
            &two,
            &alpha,
            a.ptr(),
            &two,
            a.ptr(),
            &two,
            &beta,
            c.mut_ptr(),
            &two,
        )
    };
    assert!(c.data.iter().all(|&x| x == 5.0));
}
