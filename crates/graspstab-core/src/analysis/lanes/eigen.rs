//! The symmetric 3×3 eigen-decomposition over [`Real`]: the cyclic Jacobi rotations of
//! `crate::linalg::symmetric_eigen3` (Golub & Van Loan, Alg. 8.5.3; Numerical Recipes'
//! update formulas) with its branches as selects, then the ascending order and the sign
//! convention of `crate::linalg::sorted_eigen3` (unit columns, largest-magnitude
//! component positive).
//!
//! The sweeps go on while any lane has not converged (the scalar test: off-diagonal mass
//! at most ε² of the Frobenius norm); a converged lane is no longer rotated, so each lane
//! takes exactly the sweeps the scalar path takes and its result does not depend on the
//! other lanes. A lane still not converged after the sweeps (not seen on finite
//! matrices) is flagged as ill-conditioned.

use super::{arr3, Real};

/// A 3×3 matrix, row-major.
pub(crate) type M3<T> = [[T; 3]; 3];

/// Sweeps after which the iteration gives up (the scalar path's limit).
const MAX_SWEEPS: usize = 32;

/// The result of [`sorted_eigen3`].
pub(crate) struct Eigen3<T: Real> {
    /// Eigenvalues, ascending.
    pub values: [T; 3],
    /// Eigenvectors as columns (`vectors[r][c]` is component r of eigenvector c), unit,
    /// largest-magnitude component positive; only with `vectors = true`.
    pub vectors: M3<T>,
    /// Lanes whose eigenvectors the scalar solver could give differently beyond
    /// round-off: two eigenvalues within `1e-6 · max|λ|` of each other (the eigenvectors
    /// then move by round-off / gap), or two components of one eigenvector of nearly the
    /// same largest magnitude (the sign convention could pick either), or not converged.
    pub ill_conditioned: T::Mask,
}

/// Eigenvalues (ascending) and, with `vectors`, eigenvectors of the symmetric part of `m`.
#[inline(always)]
pub(crate) fn sorted_eigen3<T: Real>(m: &M3<T>, vectors: bool) -> Eigen3<T> {
    let half = T::splat(0.5);
    let mut a = [[T::splat(0.0); 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            a[r][c] = half * (m[r][c] + m[c][r]);
        }
    }
    let mut v = [[T::splat(0.0); 3]; 3];
    let (values, unconverged) = jacobi(&mut a, &mut v, vectors);
    // Three compare-and-swaps, stable (like the scalar path's): ascending values.
    let mut idx_values = values;
    let mut cols = arr3(|c| [v[0][c], v[1][c], v[2][c]]);
    for (p, q) in [(0, 1), (1, 2), (0, 1)] {
        let swap = idx_values[q].lt(idx_values[p]);
        let (vp, vq) = (idx_values[p], idx_values[q]);
        idx_values[p] = T::select(swap, vq, vp);
        idx_values[q] = T::select(swap, vp, vq);
        if vectors {
            for r in 0..3 {
                let (xp, xq) = (cols[p][r], cols[q][r]);
                cols[p][r] = T::select(swap, xq, xp);
                cols[q][r] = T::select(swap, xp, xq);
            }
        }
    }
    let zero = T::splat(0.0);
    let amax = idx_values[0].abs().max(idx_values[2].abs());
    let gap = (idx_values[1] - idx_values[0]).abs().max(zero);
    let gap2 = (idx_values[2] - idx_values[1]).abs();
    let close = gap.lt(T::splat(1e-6) * amax) | gap2.lt(T::splat(1e-6) * amax);
    let mut ill = unconverged;
    let mut out = [[zero; 3]; 3];
    if vectors {
        ill = ill | close;
        for (c, col) in cols.iter().enumerate() {
            let norm = (col[0] * col[0] + col[1] * col[1] + col[2] * col[2]).sqrt();
            // nalgebra's `v /= norm` divides each component.
            let unit = arr3(|r| T::select(zero.lt(norm), col[r] / norm, col[r]));
            // The first index of the largest magnitude (`iamax`) and its sign.
            let mags = arr3(|r| unit[r].abs());
            let first_is_big = mags[1].le(mags[0]) & mags[2].le(mags[0]);
            let second_is_big = !first_is_big & mags[2].le(mags[1]);
            let big = T::select(
                first_is_big,
                unit[0],
                T::select(second_is_big, unit[1], unit[2]),
            );
            let top = big.abs();
            // The runner-up magnitude: a near tie could flip the sign convention.
            let runner = T::select(
                first_is_big,
                mags[1].max(mags[2]),
                T::select(second_is_big, mags[0].max(mags[2]), mags[0].max(mags[1])),
            );
            ill = ill | (top - runner).le(T::splat(1e-9) * top);
            let flip = big.lt(zero);
            for r in 0..3 {
                out[r][c] = T::select(flip, -unit[r], unit[r]);
            }
        }
    }
    Eigen3 {
        values: idx_values,
        vectors: out,
        ill_conditioned: ill,
    }
}

/// Cyclic Jacobi on a symmetric `a`, rotated in place to (nearly) diagonal; the
/// rotations accumulate in `v` (the identity on return unless `vectors`). Returns the
/// diagonal and the lanes not converged. (Out-parameters: matrices returned by value
/// are copied through memory.)
#[inline(always)]
fn jacobi<T: Real>(a: &mut M3<T>, v: &mut M3<T>, vectors: bool) -> ([T; 3], T::Mask) {
    const PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    for (i, row) in v.iter_mut().enumerate() {
        *row = [zero; 3];
        row[i] = one;
    }
    let mut norm2 = zero;
    for row in a.iter() {
        for x in row {
            norm2 += *x * *x;
        }
    }
    let eps2 = T::splat(f64::EPSILON * f64::EPSILON);
    let mut active = T::mask_splat(true);
    for _ in 0..MAX_SWEEPS {
        let off2 = T::splat(2.0) * (a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]);
        // `!(off2 > ε² ‖a‖²)` stops a lane, as in the scalar path (NaN stops too).
        active = active & (eps2 * norm2).lt(off2);
        if !T::any(active) {
            break;
        }
        for (p, q, r) in PAIRS {
            let apq = a[p][q];
            // A converged lane is left exactly as it is (t = s = τ = 0 and a_pq kept):
            // each lane takes the sweeps it would take alone, whatever its neighbours.
            let rotate = active & !apq.eq(zero);
            let theta = (a[q][q] - a[p][p]) / (T::splat(2.0) * apq);
            let t = theta.signum() / (theta.abs() + (theta * theta + one).sqrt());
            // θ² may overflow to ∞: then t = 0, the scalar path's limit too.
            let t = T::select(rotate, t, zero);
            let c = one / (t * t + one).sqrt();
            let s = t * c;
            let tau = s / (one + c);
            a[p][p] -= t * apq;
            a[q][q] += t * apq;
            a[p][q] = T::select(active, zero, apq);
            a[q][p] = a[p][q];
            let (arp, arq) = (a[r][p], a[r][q]);
            a[r][p] = arp - s * (arq + tau * arp);
            a[r][q] = arq + s * (arp - tau * arq);
            a[p][r] = a[r][p];
            a[q][r] = a[r][q];
            if vectors {
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = vkp - s * (vkq + tau * vkp);
                    row[q] = vkq + s * (vkp - tau * vkq);
                }
            }
        }
    }
    let off2 = T::splat(2.0) * (a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]);
    let unconverged = (eps2 * norm2).lt(off2) | !norm2.is_finite();
    ([a[0][0], a[1][1], a[2][2]], unconverged)
}

#[cfg(test)]
mod tests {
    use super::super::F64x4;
    use super::*;
    use nalgebra::{Matrix3, Vector3};
    use proptest::prelude::*;

    fn to_m3(m: &Matrix3<f64>) -> M3<f64> {
        [0, 1, 2].map(|r| [0, 1, 2].map(|c| m[(r, c)]))
    }

    /// Four matrices in the lanes against the scalar path's solver (`linalg`), each.
    fn check_lanes_against_scalar(ms: [Matrix3<f64>; 4]) {
        let lanes: M3<F64x4> =
            [0, 1, 2].map(|r| [0, 1, 2].map(|c| F64x4::from_fn(|i| ms[i][(r, c)])));
        let e = sorted_eigen3(&lanes, true);
        for (i, m) in ms.iter().enumerate() {
            let sym = 0.5 * (m + m.transpose());
            let (values, vectors) = crate::linalg::sorted_eigen3(m);
            let scale = values.amax().max(1e-300);
            for k in 0..3 {
                let got = e.values[k].lane(i);
                assert!(
                    (got - values[k]).abs() <= 1e-14 * scale,
                    "{m}: λ{k} {got} vs {}",
                    values[k]
                );
            }
            // Whatever the conditioning, the lane's pairs are eigenpairs of the matrix.
            for k in 0..3 {
                let v = Vector3::from_fn(|r, _| e.vectors[r][k].lane(i));
                let residual = (sym * v - e.values[k].lane(i) * v).norm();
                assert!(residual <= 1e-13 * scale, "{m}: residual {residual:e}");
                assert!((v.norm() - 1.0).abs() < 1e-14);
            }
            // And where they are well-conditioned they are the scalar path's.
            if !F64x4::mask_lane(e.ill_conditioned, i) {
                for k in 0..3 {
                    let gap = (0..3)
                        .filter(|&j| j != k)
                        .map(|j| (values[j] - values[k]).abs())
                        .fold(f64::INFINITY, f64::min);
                    for r in 0..3 {
                        let d = (e.vectors[r][k].lane(i) - vectors[(r, k)]).abs();
                        assert!(
                            d <= 1e-14 * scale / gap + 1e-15,
                            "{m}: v{k}[{r}] differs by {d:e}"
                        );
                    }
                }
            }
            // The f64 instance of the same code agrees with the lanes.
            let one = sorted_eigen3(&to_m3(m), true);
            for k in 0..3 {
                assert!((one.values[k] - e.values[k].lane(i)).abs() <= 1e-14 * scale);
            }
        }
    }

    fn random_symmetric(seed: u64, spread: f64, small: f64) -> Matrix3<f64> {
        let mut s = seed | 1;
        let mut u = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let q = nalgebra::QR::new(Matrix3::from_fn(|_, _| u())).q();
        let d = Vector3::new(u() * spread, u(), u() * small);
        q * Matrix3::from_diagonal(&d) * q.transpose()
    }

    #[test]
    fn lanes_agree_with_the_scalar_solver_on_special_matrices() {
        // Zero, identity, repeated, diagonal, rank one, Example 1's H, a near-repeated
        // pair, a small eigenvalue next to a large one, and a nearly diagonal one.
        let cases = [
            Matrix3::zeros(),
            Matrix3::identity(),
            Matrix3::from_diagonal(&Vector3::new(3.0, -1.0, 3.0)),
            Matrix3::new(365.5, 0.0, -17.27, 0.0, 2329.1, 0.0, -17.27, 0.0, 0.6612),
            Matrix3::new(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
            Matrix3::new(2.0, 1e-9, 0.0, 1e-9, 2.0 + 1e-12, 1e-10, 0.0, 1e-10, 5.0),
            Matrix3::new(1e6, 3.0, -2.0, 3.0, 1e-6, 1e-7, -2.0, 1e-7, 4e5),
            Matrix3::new(7.0, 1e-17, 0.0, 1e-17, -7.0, 1e-300, 0.0, 1e-300, 0.5),
        ];
        for w in cases.chunks(4) {
            check_lanes_against_scalar([w[0], w[1], w[2], w[3]]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// Random symmetric matrices with eigenvalues spread over up to 8 decades, one of
        /// them small (near-degenerate when two draws are close).
        #[test]
        fn lanes_agree_with_the_scalar_solver(seed in any::<u64>(), spread in 0.0f64..8.0, small in -12.0f64..0.0) {
            let ms = [0u64, 1, 2, 3].map(|i| random_symmetric(seed.wrapping_add(i * 7919), 10f64.powf(spread), 10f64.powf(small)));
            check_lanes_against_scalar(ms);
        }

        /// Near-degenerate: two equal eigenvalues perturbed by 1e-15..1e-6 relative.
        #[test]
        fn near_repeated_eigenvalues_are_accurate_and_flagged(seed in any::<u64>(), rel in -15.0f64..-6.0) {
            let ms = [0u64, 1, 2, 3].map(|i| {
                let q = random_symmetric(seed.wrapping_add(i), 1.0, 1.0).qr().q();
                let d = Vector3::new(300.0, 300.0 * (1.0 + 10f64.powf(rel)), -2.0);
                q * Matrix3::from_diagonal(&d) * q.transpose()
            });
            let lanes: M3<F64x4> = [0, 1, 2].map(|r| [0, 1, 2].map(|c| F64x4::from_fn(|i| ms[i][(r, c)])));
            let e = sorted_eigen3(&lanes, true);
            for i in 0..4 {
                prop_assert!(F64x4::mask_lane(e.ill_conditioned, i) || rel > -6.5);
            }
            check_lanes_against_scalar(ms);
        }
    }
}
