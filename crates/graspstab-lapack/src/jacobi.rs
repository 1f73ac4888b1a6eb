//! The cyclic Jacobi methods: the symmetric eigenproblem (two-sided, Rutishauser's
//! rotations) and the SVD (one-sided, Hestenes), both to full relative accuracy of the
//! rotation test (Demmel & Veselić, "Jacobi's method is more accurate than QR", SIAM J.
//! Matrix Anal. Appl. 13 (1992)). Robust and accurate, quadratically convergent; O(n³)
//! per sweep, 5–8 sweeps at these sizes (n ≤ 12 in clarabel's PSD cones).

/// Most sweeps before giving up (LAPACK's `dsyevj`/`dgesvj` use 30; quadratic
/// convergence needs well under 10 at double precision).
pub(crate) const MAX_SWEEPS: usize = 60;

/// An off-diagonal entry below this (absolutely) counts as zero whatever its diagonal:
/// rotating it could only underflow.
const TINY: f64 = f64::MIN_POSITIVE / f64::EPSILON;

/// Whether the pair with off-diagonal `g` and diagonals (or squared column norms) `p`,
/// `q` still needs a rotation: `|g| > ε·√|p|·√|q|` (the relative test of Demmel–Veselić).
fn needs_rotation(g: f64, p: f64, q: f64) -> bool {
    let g = g.abs();
    g > TINY && g > f64::EPSILON * p.abs().sqrt() * q.abs().sqrt()
}

/// The rotation (c, s, t = s/c) annihilating the off-diagonal `g` of the symmetric pair
/// `[[p, g], [g, q]]`: t is the smaller root of t² + 2ζt − 1 = 0, ζ = (q − p)/(2g).
fn rotation(g: f64, p: f64, q: f64) -> (f64, f64, f64) {
    let zeta = (q - p) / (2.0 * g);
    let t = if zeta.abs() > 1e150 {
        // ζ² would overflow: t ≈ 1/(2ζ).
        0.5 / zeta
    } else {
        zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt())
    };
    let c = 1.0 / (1.0 + t * t).sqrt();
    (c, c * t, t)
}

/// The eigenvalues of the symmetric `n × n` matrix `s` (full storage, column-major,
/// leading dimension `n`; destroyed) into `w`, ascending, and, when `z` is given (with
/// its leading dimension), the orthonormal eigenvectors into its columns in the same
/// order. `false` if the sweeps did not converge (the values are then not sorted).
pub(crate) fn symmetric_eigen(
    n: usize,
    s: &mut [f64],
    w: &mut [f64],
    mut z: Option<(&mut [f64], usize)>,
) -> bool {
    if let Some((z, ldz)) = z.as_mut() {
        for j in 0..n {
            let col = &mut z[j * *ldz..j * *ldz + n];
            col.fill(0.0);
            col[j] = 1.0;
        }
    }
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let g = s[p + q * n];
                let (app, aqq) = (s[p + p * n], s[q + q * n]);
                if !needs_rotation(g, app, aqq) {
                    continue;
                }
                rotated = true;
                let (c, sn, t) = rotation(g, app, aqq);
                let tau = sn / (1.0 + c);
                s[p + p * n] = app - t * g;
                s[q + q * n] = aqq + t * g;
                s[p + q * n] = 0.0;
                s[q + p * n] = 0.0;
                for r in (0..n).filter(|&r| r != p && r != q) {
                    let (x, y) = (s[r + p * n], s[r + q * n]);
                    let xp = x - sn * (y + x * tau);
                    let yq = y + sn * (x - y * tau);
                    s[r + p * n] = xp;
                    s[p + r * n] = xp;
                    s[r + q * n] = yq;
                    s[q + r * n] = yq;
                }
                if let Some((z, ldz)) = z.as_mut() {
                    for r in 0..n {
                        let (x, y) = (z[r + p * *ldz], z[r + q * *ldz]);
                        z[r + p * *ldz] = x - sn * (y + x * tau);
                        z[r + q * *ldz] = y + sn * (x - y * tau);
                    }
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    for (i, x) in w.iter_mut().enumerate().take(n) {
        *x = s[i + i * n];
    }
    if converged {
        sort_with_columns(n, w, z, |a, b| a.total_cmp(b));
    }
    converged
}

/// Sorts `values[..n]` by `order` (a selection sort: n ≤ a dozen) and swaps the first `n`
/// rows of the columns of `columns` (with its leading dimension) alike.
fn sort_with_columns(
    n: usize,
    values: &mut [f64],
    mut columns: Option<(&mut [f64], usize)>,
    order: impl Fn(&f64, &f64) -> std::cmp::Ordering,
) {
    for i in 0..n {
        let k = (i..n)
            .min_by(|&a, &b| order(&values[a], &values[b]))
            .unwrap_or(i);
        if k != i {
            values.swap(i, k);
            if let Some((c, ld)) = columns.as_mut() {
                for r in 0..n {
                    c.swap(r + i * *ld, r + k * *ld);
                }
            }
        }
    }
}

/// The thin SVD `A = U·Σ·Vᵀ` of the `m × n` matrix `a` (`m ≥ n`, leading dimension `m`)
/// by one-sided Jacobi: on return `a` holds U (`m × n`, orthonormal columns, completed
/// where a singular value is zero), `sigma` the singular values (descending) and `v`
/// (leading dimension `n`) the `n × n` orthogonal V. `false` if the sweeps did not
/// converge.
pub(crate) fn thin_svd(
    m: usize,
    n: usize,
    a: &mut [f64],
    sigma: &mut [f64],
    v: &mut [f64],
) -> bool {
    debug_assert!(m >= n);
    for j in 0..n {
        let col = &mut v[j * n..j * n + n];
        col.fill(0.0);
        col[j] = 1.0;
    }
    let dot = |a: &[f64], p: usize, q: usize| -> f64 {
        (0..m).map(|i| a[i + p * m] * a[i + q * m]).sum()
    };
    // The squared column norms, kept up to date by the rotations and recomputed each
    // sweep (against drift).
    let mut norms: Vec<f64> = Vec::with_capacity(n);
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        norms.clear();
        norms.extend((0..n).map(|j| dot(a, j, j)));
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let g = dot(a, p, q);
                if !needs_rotation(g, norms[p], norms[q]) {
                    continue;
                }
                rotated = true;
                let (c, s, t) = rotation(g, norms[p], norms[q]);
                norms[p] -= t * g;
                norms[q] += t * g;
                for (mat, rows) in [(&mut *a, m), (&mut *v, n)] {
                    for r in 0..rows {
                        let (x, y) = (mat[r + p * rows], mat[r + q * rows]);
                        mat[r + p * rows] = c * x - s * y;
                        mat[r + q * rows] = s * x + c * y;
                    }
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    for j in 0..n {
        let norm = dot(a, j, j).sqrt();
        sigma[j] = norm;
        if norm > 0.0 {
            a[j * m..j * m + m].iter_mut().for_each(|x| *x /= norm);
        }
    }
    // Descending; sort U's and V's columns alike.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| sigma[j].total_cmp(&sigma[i]));
    permute_columns(&order, m, a);
    permute_columns(&order, n, v);
    let sorted: Vec<f64> = order.iter().map(|&i| sigma[i]).collect();
    sigma[..n].copy_from_slice(&sorted);
    let known = sigma[..n].iter().take_while(|&&s| s > 0.0).count();
    complete_orthonormal(m, known, n, a, m);
    converged
}

/// Reorders the `order.len()` columns (of `rows` entries, contiguous) of `mat`: new
/// column j is old column `order[j]`.
fn permute_columns(order: &[usize], rows: usize, mat: &mut [f64]) {
    let old: Vec<f64> = mat[..rows * order.len()].to_vec();
    for (j, &i) in order.iter().enumerate() {
        mat[j * rows..(j + 1) * rows].copy_from_slice(&old[i * rows..(i + 1) * rows]);
    }
}

/// Replaces columns `known..total` of the `m × total` matrix `u` (leading dimension `ld`)
/// by unit vectors orthogonal to the columns before them (Gram–Schmidt, twice, of the
/// coordinate vector that keeps the most of its norm): the columns of a zero singular
/// value, and the full U of a `jobz = 'A'` SVD.
pub(crate) fn complete_orthonormal(m: usize, known: usize, total: usize, u: &mut [f64], ld: usize) {
    let mut candidate = vec![0.0; m];
    let mut best = vec![0.0; m];
    for j in known..total {
        let mut best_norm = -1.0;
        for e in 0..m {
            candidate.fill(0.0);
            candidate[e] = 1.0;
            for _ in 0..2 {
                for k in 0..j {
                    let col = &u[k * ld..k * ld + m];
                    let d: f64 = col.iter().zip(&candidate).map(|(x, y)| x * y).sum();
                    candidate.iter_mut().zip(col).for_each(|(x, y)| *x -= d * y);
                }
            }
            let norm = candidate.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > best_norm {
                best_norm = norm;
                best.copy_from_slice(&candidate);
            }
        }
        let col = &mut u[j * ld..j * ld + m];
        col.iter_mut()
            .zip(&best)
            .for_each(|(x, y)| *x = y / best_norm);
    }
}
