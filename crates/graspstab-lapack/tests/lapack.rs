//! The LAPACK routines against their defining equations (reference documentation:
//! <https://www.netlib.org/lapack/explore-html/>): Cholesky `A = L·Lᵀ`, LU `A·X = B`, the
//! eigen equation `A·Z = Z·Λ` with `ZᵀZ = I`, the SVD `A = U·Σ·Vᵀ` with orthonormal
//! factors; on many seeded random matrices, including repeated, clustered and widely
//! spread eigenvalues and singular values, rank-deficient and zero matrices; leading
//! dimensions larger than the rows; `info` codes and workspace queries.

mod support;

use support::*;

/// ‖residual‖_F ≤ TOL·‖A‖_F and ‖QᵀQ − I‖_F ≤ TOL for the n ≤ 12 matrices here (about
/// 100 ε; the observed worst cases are printed with `--nocapture`). OpenBLAS's `dsyevr`
/// (the relatively robust representations, orthogonal to O(nε) with a larger constant)
/// reaches 2.2e-14 on these: checked at 1e-13.
const TOL: f64 = if cfg!(feature = "system-blas") {
    1e-13
} else {
    2e-14
};

/// The spectra of the symmetric test matrices: random, repeated, clustered, spread
/// over 14 orders of magnitude, indefinite, with zeros.
fn spectrum(kind: usize, n: usize, rng: &mut Rng) -> Vec<f64> {
    (0..n)
        .map(|i| match kind % 6 {
            0 => rng.uniform() * 10.0,
            1 => [2.0, 2.0, -1.0][i % 3],
            2 => 1.0 + 1e-10 * i as f64,
            3 => 10f64.powf(-14.0 * i as f64 / n.max(2) as f64 + 0.0),
            4 => {
                if i % 2 == 0 {
                    1e3
                } else {
                    -1e-3
                }
            }
            _ => {
                if i < n / 2 {
                    0.0
                } else {
                    rng.uniform()
                }
            }
        })
        .collect()
}

/// Calls `dsyevr_` (range A) on the triangle `uplo` of `a` as clarabel does: a workspace
/// query first, then the computation. Returns (w, Z if wanted, info).
fn syevr(a: &Mat, jobz: u8, upper: bool) -> (Vec<f64>, Option<Mat>, i32) {
    let n = a.rows;
    let ni = n as i32;
    let mut a = a.clone();
    let mut z = Mat::zeros(n, n, n + 1);
    let mut w = vec![0.0; n];
    let mut isuppz = vec![0; 2 * n];
    let (mut m, mut info) = (0, 0);
    let (zero, izero, abstol) = (0.0, 0, -1.0);
    let mut work = vec![0.0; 1];
    let mut iwork = vec![0; 1];
    for pass in 0..2 {
        let (lwork, liwork) = if pass == 0 {
            (-1, -1)
        } else {
            (work.len() as i32, iwork.len() as i32)
        };
        unsafe {
            dsyevr_(
                ch(jobz),
                ch(b'A'),
                ch(if upper { b'U' } else { b'L' }),
                &ni,
                a.mut_ptr(),
                &a.ld_i32(),
                &zero,
                &zero,
                &izero,
                &izero,
                &abstol,
                &mut m,
                w.as_mut_ptr(),
                z.mut_ptr(),
                &z.ld_i32(),
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            )
        };
        if info != 0 {
            return (w, None, info);
        }
        if pass == 0 {
            assert!(work[0] >= (26 * n).max(1) as f64, "lwork query {}", work[0]);
            assert!(
                iwork[0] >= (10 * n).max(1) as i32,
                "liwork query {}",
                iwork[0]
            );
            work = vec![0.0; work[0] as usize];
            iwork = vec![0; iwork[0] as usize];
        }
    }
    assert_eq!(m, ni);
    assert!(z.padding_intact());
    (w, (jobz == b'V').then_some(z), info)
}

#[test]
fn dsyevr_solves_the_eigen_equation_with_orthonormal_vectors() {
    graspstab_lapack::link();
    let mut rng = Rng::new(21);
    let (mut worst_residual, mut worst_orth, mut worst_value) = (0.0f64, 0.0f64, 0.0f64);
    for case in 0..360 {
        let n = 1 + case % 12;
        let q = random_orthogonal(n, &mut rng);
        let mut lambda = spectrum(case / 12, n, &mut rng);
        let exact = from_factors(&q, &lambda, &q);
        // Symmetric to the last bit; the other triangle of the input holds garbage.
        let upper = case % 2 == 0;
        let stored = Mat::from_fn(n, n, n + 2, |i, j| {
            let (r, c) = if i <= j { (i, j) } else { (j, i) };
            if (i <= j) == upper || i == j {
                exact[(r, c)]
            } else {
                f64::NAN
            }
        });
        let sym = Mat::from_fn(
            n,
            n,
            n,
            |i, j| {
                if i <= j {
                    exact[(i, j)]
                } else {
                    exact[(j, i)]
                }
            },
        );
        let norm = sym.norm().max(f64::MIN_POSITIVE);
        let (w, z, info) = syevr(&stored, b'V', upper);
        assert_eq!(info, 0, "case {case}");
        let z = z.unwrap();
        assert!(w.windows(2).all(|p| p[0] <= p[1]), "ascending: {w:?}");
        let az = sym.mul(&z);
        let zl = Mat::from_fn(n, n, n, |i, j| z[(i, j)] * w[j]);
        let residual = az.sub(&zl).norm() / norm;
        let orth = orthogonality(&z);
        lambda.sort_by(f64::total_cmp);
        let value = w
            .iter()
            .zip(&lambda)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / norm;
        worst_residual = worst_residual.max(residual);
        worst_orth = worst_orth.max(orth);
        worst_value = worst_value.max(value);
        assert!(residual <= TOL, "case {case} n {n}: residual {residual:e}");
        assert!(orth <= TOL, "case {case} n {n}: orthogonality {orth:e}");
        // The values are those of the constructed spectrum (Q Λ Qᵀ rounded: ~nε‖A‖).
        assert!(value <= TOL, "case {case}: eigenvalues off by {value:e}");

        // jobz = 'N': the same values, without vectors.
        let (wn, none, info) = syevr(&stored, b'N', upper);
        assert_eq!(info, 0);
        assert!(none.is_none());
        for (a, b) in wn.iter().zip(&w) {
            assert!((a - b).abs() <= TOL * norm, "jobz N {a} against V {b}");
        }
    }
    println!(
        "dsyevr: worst residual {worst_residual:.2e}, orthogonality {worst_orth:.2e}, eigenvalue error {worst_value:.2e}"
    );
}

#[test]
fn dsyevr_handles_the_zero_and_the_diagonal_matrix_and_refuses_what_it_lacks() {
    graspstab_lapack::link();
    let zero = Mat::zeros(5, 5, 5);
    let (w, z, info) = syevr(&zero, b'V', true);
    assert_eq!(info, 0);
    assert_eq!(w, vec![0.0; 5]);
    assert!(orthogonality(&z.unwrap()) <= TOL);

    let diag = Mat::from_fn(4, 4, 4, |i, j| {
        if i == j {
            [3.0, -1.0, 2.0, 0.5][i]
        } else {
            0.0
        }
    });
    let (w, z, _) = syevr(&diag, b'V', false);
    assert_eq!(w, vec![-1.0, 0.5, 2.0, 3.0]);
    // The vectors are the coordinate vectors, reordered.
    let z = z.unwrap();
    for (j, &i) in [1, 3, 2, 0].iter().enumerate() {
        assert_eq!(z[(i, j)].abs(), 1.0);
    }

    // Argument checks: range 'V' (not implemented here: refused as LAPACK refuses an
    // unknown value), lda < n, ldz < n with vectors, lwork too small.
    let n = 4;
    let mut a = Mat::identity(n);
    let mut z = Mat::zeros(n, n, n);
    let (mut w, mut isuppz) = (vec![0.0; n], vec![0; 2 * n]);
    let (mut work, mut iwork) = (vec![0.0; 26 * n], vec![0; 10 * n]);
    let (lwork, liwork) = (work.len() as i32, iwork.len() as i32);
    let mut call = |range: u8, lda: i32, ldz: i32, lwork: i32| -> i32 {
        let (mut m, mut info) = (0, 0);
        let (ni, zero, izero, abstol) = (n as i32, 0.0, 0, -1.0);
        unsafe {
            dsyevr_(
                ch(b'V'),
                ch(range),
                ch(b'U'),
                &ni,
                a.mut_ptr(),
                &lda,
                &zero,
                &zero,
                &izero,
                &izero,
                &abstol,
                &mut m,
                w.as_mut_ptr(),
                z.mut_ptr(),
                &ldz,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            )
        };
        info
    };
    assert_eq!(call(b'A', 4, 4, lwork), 0);
    if cfg!(not(feature = "system-blas")) {
        assert_eq!(call(b'V', 4, 4, lwork), -2);
        assert_eq!(call(b'I', 4, 4, lwork), -2);
    }
    assert_eq!(call(b'Q', 4, 4, lwork), -2);
    assert_eq!(call(b'A', 3, 4, lwork), -6);
    assert_eq!(call(b'A', 4, 3, lwork), -15);
    assert_eq!(call(b'A', 4, 4, 10), -18);
}

#[test]
fn dpotrf_and_dpotrs_factor_and_solve_with_either_triangle() {
    graspstab_lapack::link();
    let mut rng = Rng::new(22);
    let mut worst = 0.0f64;
    for case in 0..240 {
        let n = 1 + case % 12;
        let upper = case % 2 == 1;
        // SPD with condition up to ~1e12.
        let q = random_orthogonal(n, &mut rng);
        let lambda: Vec<f64> = (0..n)
            .map(|i| 10f64.powf(-12.0 * i as f64 / n as f64 * (case % 3) as f64 / 2.0))
            .collect();
        let exact = from_factors(&q, &lambda, &q);
        let sym = Mat::from_fn(n, n, n, |i, j| exact[(i.min(j), i.max(j))]);
        let mut a = sym.with_ld(n + 3);
        let other = |i: usize, j: usize| if upper { i > j } else { i < j };
        for j in 0..n {
            for i in 0..n {
                if other(i, j) {
                    a[(i, j)] = 99.0;
                }
            }
        }
        let (ni, mut info) = (n as i32, 0);
        let ul = ch(if upper { b'U' } else { b'L' });
        unsafe { dpotrf_(ul, &ni, a.mut_ptr(), &a.ld_i32(), &mut info) };
        assert_eq!(info, 0, "case {case}");
        // The factor L (= Uᵀ) in its triangle; the other untouched.
        let l = Mat::from_fn(n, n, n, |i, j| {
            if i < j {
                0.0
            } else if upper {
                a[(j, i)]
            } else {
                a[(i, j)]
            }
        });
        for j in 0..n {
            for i in 0..n {
                if other(i, j) {
                    assert_eq!(a[(i, j)], 99.0);
                }
            }
        }
        let residual = l.mul(&l.t()).sub(&sym).norm() / sym.norm();
        worst = worst.max(residual);
        assert!(residual <= TOL, "case {case}: ‖LLᵀ − A‖ {residual:e}");
        assert!(a.padding_intact());

        // Solve A X = B for 3 right-hand sides; residual relative to ‖A‖‖X‖.
        let x = Mat::random(n, 3, n, &mut rng);
        let mut b = sym.mul(&x).with_ld(n + 1);
        let (three, ldb) = (3, b.ld_i32());
        unsafe {
            dpotrs_(
                ul,
                &ni,
                &three,
                a.ptr(),
                &a.ld_i32(),
                b.mut_ptr(),
                &ldb,
                &mut info,
            )
        };
        assert_eq!(info, 0);
        let r = sym.mul(&b).sub(&sym.mul(&x)).norm() / (sym.norm() * b.norm());
        assert!(r <= TOL, "case {case}: ‖A X − B‖ {r:e}");
    }
    println!("dpotrf: worst residual {worst:.2e}");
}

#[test]
fn dpotrf_names_the_first_minor_that_is_not_positive_definite() {
    graspstab_lapack::link();
    // A NaN pivot is not positive definite in the reference (`dpotrf2` tests DISNAN);
    // OpenBLAS's own kernel does not check it.
    let nan = (4, f64::NAN);
    let cases = if cfg!(feature = "system-blas") {
        vec![(0, -1.0), (2, 0.0)]
    } else {
        vec![(0, -1.0), (2, 0.0), nan]
    };
    for (bad, value) in cases {
        let n = 5;
        let mut a = Mat::from_fn(n, n, n, |i, j| {
            if i == j {
                if i == bad {
                    value
                } else {
                    2.0
                }
            } else {
                0.1
            }
        });
        let (ni, mut info) = (n as i32, 0);
        unsafe { dpotrf_(ch(b'L'), &ni, a.mut_ptr(), &a.ld_i32(), &mut info) };
        assert_eq!(info, bad as i32 + 1, "pivot {bad} = {value}");
    }
    let mut a = Mat::identity(3);
    let (mut info, three, two) = (0, 3, 2);
    unsafe { dpotrf_(ch(b'X'), &three, a.mut_ptr(), &three, &mut info) };
    assert_eq!(info, -1);
    unsafe { dpotrf_(ch(b'U'), &three, a.mut_ptr(), &two, &mut info) };
    assert_eq!(info, -4);
    let minus = -1;
    unsafe { dpotrf_(ch(b'U'), &minus, a.mut_ptr(), &three, &mut info) };
    assert_eq!(info, -2);
}

#[test]
fn dgesv_solves_by_pivoted_lu_and_reports_a_singular_matrix() {
    graspstab_lapack::link();
    let mut rng = Rng::new(23);
    for case in 0..200 {
        let n = 1 + case % 10;
        let a0 = Mat::random(n, n, n + 1, &mut rng);
        let x = Mat::random(n, 2, n, &mut rng);
        let mut b = a0.mul(&x).with_ld(n + 2);
        let mut a = a0.clone();
        let mut ipiv = vec![0; n];
        let (ni, two, mut info) = (n as i32, 2, 0);
        unsafe {
            dgesv_(
                &ni,
                &two,
                a.mut_ptr(),
                &a.ld_i32(),
                ipiv.as_mut_ptr(),
                b.mut_ptr(),
                &b.ld_i32(),
                &mut info,
            )
        };
        assert_eq!(info, 0);
        assert!(ipiv
            .iter()
            .enumerate()
            .all(|(i, &p)| p as usize > i && p as usize <= n));
        let r = a0.mul(&b).sub(&a0.mul(&x)).norm() / (a0.norm() * b.norm());
        assert!(r <= TOL, "case {case}: ‖A X − B‖ {r:e}");
    }
    // Column 2 zero: U(2, 2) = 0, info = 2.
    let mut a = Mat::from_fn(
        3,
        3,
        3,
        |i, j| if j == 1 { 0.0 } else { (1 + i + 3 * j) as f64 },
    );
    let mut b = Mat::zeros(3, 1, 3);
    let (three, one, mut info) = (3, 1, 0);
    let mut ipiv = [0; 3];
    unsafe {
        dgesv_(
            &three,
            &one,
            a.mut_ptr(),
            &three,
            ipiv.as_mut_ptr(),
            b.mut_ptr(),
            &three,
            &mut info,
        )
    };
    assert_eq!(info, 2);
}

/// Calls an SVD (`dgesdd_` with `jobz`, or `dgesvd_` with `jobz` for both factors) as
/// clarabel does: a workspace query first. Returns (s, U, Vᵀ, info), the factors with
/// the columns or rows `jobz` asks for.
fn svd(a: &Mat, jobz: u8, divide_and_conquer: bool) -> (Vec<f64>, Mat, Mat, i32) {
    let (m, n) = (a.rows, a.cols);
    let mn = m.min(n);
    let (ucols, vtrows) = match jobz {
        b'A' => (m, n),
        b'S' => (mn, mn),
        _ => (0, 0),
    };
    let mut a = a.clone();
    let mut u = Mat::zeros(m, ucols, m + 1);
    let mut vt = Mat::zeros(vtrows, n, vtrows + 2);
    let mut s = vec![0.0; mn];
    let mut work = vec![0.0; 1];
    let mut iwork = vec![0; 8 * mn.max(1)];
    let (mi, ni, mut info) = (m as i32, n as i32, 0);
    for pass in 0..2 {
        let lwork = if pass == 0 { -1 } else { work.len() as i32 };
        unsafe {
            if divide_and_conquer {
                dgesdd_(
                    ch(jobz),
                    &mi,
                    &ni,
                    a.mut_ptr(),
                    &a.ld_i32(),
                    s.as_mut_ptr(),
                    u.mut_ptr(),
                    &u.ld_i32(),
                    vt.mut_ptr(),
                    &vt.ld_i32(),
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &mut info,
                )
            } else {
                dgesvd_(
                    ch(jobz),
                    ch(jobz),
                    &mi,
                    &ni,
                    a.mut_ptr(),
                    &a.ld_i32(),
                    s.as_mut_ptr(),
                    u.mut_ptr(),
                    &u.ld_i32(),
                    vt.mut_ptr(),
                    &vt.ld_i32(),
                    work.as_mut_ptr(),
                    &lwork,
                    &mut info,
                )
            }
        };
        if info != 0 {
            break;
        }
        if pass == 0 {
            work = vec![0.0; (work[0] as usize).max(1)];
        }
    }
    assert!(u.padding_intact() && vt.padding_intact());
    (s, u, vt, info)
}

/// Singular values of the test matrices: random, repeated, spread over 14 orders,
/// rank-deficient (zeros), all zero.
fn singular_values(kind: usize, k: usize, rng: &mut Rng) -> Vec<f64> {
    (0..k)
        .map(|i| match kind % 5 {
            0 => rng.uniform().abs() * 5.0,
            1 => [3.0, 3.0, 1.0][i % 3],
            2 => 10f64.powf(-14.0 * i as f64 / k.max(2) as f64),
            3 => {
                if i % 3 == 2 {
                    0.0
                } else {
                    1.0 + i as f64
                }
            }
            _ => 0.0,
        })
        .collect()
}

#[test]
fn dgesdd_and_dgesvd_reconstruct_with_orthonormal_factors() {
    graspstab_lapack::link();
    let mut rng = Rng::new(24);
    let (mut worst_residual, mut worst_orth) = (0.0f64, 0.0f64);
    for case in 0..360 {
        let (m, n) = (rng.int(1, 12), rng.int(1, 12));
        // Square matrices (clarabel's case) a third of the time.
        let n = if case % 3 == 0 { m } else { n };
        let mn = m.min(n);
        let (q, p) = (
            random_orthogonal(m, &mut rng),
            random_orthogonal(n, &mut rng),
        );
        let mut sigma = singular_values(case / 3, mn, &mut rng);
        let a = from_factors(&q.left(mn), &sigma, &p.left(mn)).with_ld(m + case % 3);
        let norm = a.norm().max(f64::MIN_POSITIVE);
        let jobz = [b'S', b'A', b'S', b'N'][case % 4];
        let dc = case % 5 != 0;
        let (s, u, vt, info) = svd(&a, jobz, dc);
        assert_eq!(info, 0, "case {case}");
        assert!(
            s.windows(2).all(|w| w[0] >= w[1]) && s.iter().all(|&x| x >= 0.0),
            "{s:?}"
        );
        sigma.sort_by(|a, b| b.total_cmp(a));
        for (got, want) in s.iter().zip(&sigma) {
            assert!(
                (got - want).abs() <= TOL * norm,
                "case {case}: σ {got} want {want}"
            );
        }
        if jobz == b'N' {
            continue;
        }
        let (uk, vk) = (u.left(mn), vt.top(mn));
        let rebuilt = from_factors(&uk, &s, &vk.t());
        let residual = rebuilt.sub(&a).norm() / norm;
        let orth = orthogonality(&u).max(orthogonality(&vt.t()));
        worst_residual = worst_residual.max(residual);
        worst_orth = worst_orth.max(orth);
        assert!(
            residual <= TOL,
            "case {case} {m}x{n} {}: ‖A − UΣVᵀ‖ {residual:e}",
            jobz as char
        );
        assert!(
            orth <= TOL,
            "case {case} {m}x{n} {}: orthogonality {orth:e}",
            jobz as char
        );
    }
    println!("SVD: worst residual {worst_residual:.2e}, orthogonality {worst_orth:.2e}");
}

#[test]
fn the_svds_check_their_arguments() {
    graspstab_lapack::link();
    let (m, n) = (4, 3);
    let mut a = Mat::identity(4);
    let mut u = Mat::zeros(4, 4, 4);
    let mut vt = Mat::zeros(4, 4, 4);
    let mut s = vec![0.0; 4];
    let mut work = vec![0.0; 200];
    let mut iwork = vec![0; 32];
    let mut gesdd = |jobz: u8, lda: i32, ldu: i32, ldvt: i32, lwork: i32| -> i32 {
        let mut info = 0;
        unsafe {
            dgesdd_(
                ch(jobz),
                &m,
                &n,
                a.mut_ptr(),
                &lda,
                s.as_mut_ptr(),
                u.mut_ptr(),
                &ldu,
                vt.mut_ptr(),
                &ldvt,
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &mut info,
            )
        };
        info
    };
    assert_eq!(gesdd(b'S', 4, 4, 4, 200), 0);
    if cfg!(not(feature = "system-blas")) {
        assert_eq!(gesdd(b'O', 4, 4, 4, 200), -1);
    }
    assert_eq!(gesdd(b'Z', 4, 4, 4, 200), -1);
    assert_eq!(gesdd(b'S', 3, 4, 4, 200), -5);
    assert_eq!(gesdd(b'S', 4, 3, 4, 200), -8);
    assert_eq!(gesdd(b'A', 4, 4, 2, 200), -10);
    assert_eq!(gesdd(b'S', 4, 4, 4, 5), -12);
}
