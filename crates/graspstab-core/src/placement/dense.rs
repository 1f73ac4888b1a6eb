//! A small dense linear solve in caller-owned storage (the KKT systems of a placement,
//! m + 3 ≤ a dozen unknowns), so that a solve allocates nothing.

/// Solves `A x = b` in place by Gaussian elimination with partial pivoting: `a` holds the
/// `n × n` matrix row by row and is destroyed, `b` becomes `x`. Returns false (with `b`
/// unspecified) when a pivot is at most `1e-14` times the largest entry of `A`, i.e. the
/// matrix is singular to working precision.
pub(super) fn solve_in_place(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    debug_assert!(a.len() >= n * n && b.len() >= n);
    let largest = a[..n * n].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(largest > 0.0) || !largest.is_finite() {
        return false;
    }
    let cut = 1e-14 * largest;
    for k in 0..n {
        let (pivot_row, pivot) =
            (k..n)
                .map(|r| (r, a[r * n + k].abs()))
                .fold(
                    (k, -1.0),
                    |best, cur| if cur.1 > best.1 { cur } else { best },
                );
        if !(pivot > cut) {
            return false;
        }
        if pivot_row != k {
            for c in 0..n {
                a.swap(k * n + c, pivot_row * n + c);
            }
            b.swap(k, pivot_row);
        }
        let d = a[k * n + k];
        for r in k + 1..n {
            let factor = a[r * n + k] / d;
            if factor != 0.0 {
                for c in k..n {
                    a[r * n + c] -= factor * a[k * n + c];
                }
                b[r] -= factor * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let tail: f64 = (k + 1..n).map(|c| a[k * n + c] * b[c]).sum();
        b[k] = (b[k] - tail) / a[k * n + k];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // A = [[0, 2, 1], [1, 1, 0], [3, 0, 1]], x = [1, -2, 3].
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut b = [-1.0, -1.0, 6.0];
        assert!(solve_in_place(&mut a, &mut b, 3));
        for (x, e) in b.iter().zip([1.0, -2.0, 3.0]) {
            assert!((x - e).abs() < 1e-15, "{b:?}");
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        let mut b = [1.0, 2.0];
        assert!(!solve_in_place(&mut a, &mut b, 2));
    }
}
