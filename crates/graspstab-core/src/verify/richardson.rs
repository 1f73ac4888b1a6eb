//! Richardson extrapolation of finite differences (Ridders' scheme).
//!
//! Central differences have an error series in even powers of the step, so estimates made
//! with steps `h0, h0/2, h0/4, ...` can be combined into higher-order estimates. The tableau
//! entry with the smallest error estimate is kept, so the result stops improving where
//! rounding starts to dominate instead of getting worse.

/// The best extrapolated estimate of a (flattened) derivative and its error estimate
/// (NaN-sticky: a NaN entry makes a tableau entry's error NaN, and it is never kept).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Extrapolated {
    /// The estimate, one value per flattened entry.
    pub value: Vec<f64>,
    /// Estimated absolute error, the largest over the entries.
    pub error: f64,
}

use super::worst::max_abs_diff;
use crate::error::{GraspError, Result};

impl Extrapolated {
    /// The first `N` entries of the estimate, or an error naming `what` when the
    /// estimate has fewer (a stencil that returned fewer values than its caller reads).
    pub(crate) fn entries<const N: usize>(&self, what: &str) -> Result<[f64; N]> {
        self.value
            .get(..N)
            .and_then(|v| <[f64; N]>::try_from(v).ok())
            .ok_or_else(|| {
                GraspError::Invalid(format!(
                    "verifier: {what} has {} extrapolated entries, {N} expected",
                    self.value.len()
                ))
            })
    }
}

/// Extrapolates `levels[i]`, an estimate made with step `h0 / 2^i` whose error is a series
/// in h², towards h → 0 (Ridders' tableau, shrink factor 2).
///
/// With a single level the error estimate is infinite.
pub(crate) fn extrapolate(levels: &[Vec<f64>]) -> Extrapolated {
    let Some(first) = levels.first() else {
        return Extrapolated {
            value: Vec::new(),
            error: f64::INFINITY,
        };
    };
    let mut best = Extrapolated {
        value: first.clone(),
        error: f64::INFINITY,
    };
    let mut previous: Vec<Vec<f64>> = Vec::new();
    for (i, level) in levels.iter().enumerate() {
        let mut row: Vec<Vec<f64>> = vec![level.clone()];
        let mut factor = 1.0;
        for j in 1..=i {
            factor *= 4.0;
            let (Some(a), Some(b)) = (row.get(j - 1), previous.get(j - 1)) else {
                break;
            };
            let t: Vec<f64> = a
                .iter()
                .zip(b)
                .map(|(a, b)| a + (a - b) / (factor - 1.0))
                .collect();
            let error = max_abs_diff(&t, a).max(max_abs_diff(&t, b));
            if error <= best.error {
                best = Extrapolated {
                    value: t.clone(),
                    error,
                };
            }
            row.push(t);
        }
        // Stop once the highest order has become clearly worse than the best so far:
        // rounding dominates from here on.
        if i > 0 {
            if let (Some(last), Some(prev_last)) = (row.get(i), previous.get(i - 1)) {
                if max_abs_diff(last, prev_last) >= 2.0 * best.error {
                    break;
                }
            }
        }
        previous = row;
    }
    best
}

/// The derivative at 0 of a vector-valued function of one variable: central differences
/// with steps `h0 / 2^i`, `i < levels`, extrapolated.
pub(crate) fn derivative(
    mut f: impl FnMut(f64) -> Vec<f64>,
    h0: f64,
    levels: usize,
) -> Extrapolated {
    let estimates: Vec<Vec<f64>> = (0..levels.max(2))
        .map(|i| {
            let h = h0 / f64::from(1u32 << i.min(30));
            let plus = f(h);
            let minus = f(-h);
            plus.iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect()
        })
        .collect();
    extrapolate(&estimates)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_smooth_functions_is_near_machine_precision() {
        let d = derivative(|x| vec![x.exp(), (3.0 * x).sin()], 0.1, 8);
        assert!((d.value[0] - 1.0).abs() < 1e-13, "{:?}", d);
        assert!((d.value[1] - 3.0).abs() < 1e-13, "{:?}", d);
        assert!(d.error < 1e-11);
    }

    #[test]
    fn a_nan_entry_is_never_the_best_estimate() {
        // Levels whose second entry is NaN: with a NaN-dropping error the extrapolated
        // entries would get a small error estimate and look converged.
        let levels = [
            vec![1.0, f64::NAN],
            vec![1.0, f64::NAN],
            vec![1.0, f64::NAN],
        ];
        let e = extrapolate(&levels);
        assert!(e.error.is_infinite(), "{e:?}");
        assert!(e.entries::<3>("short").is_err());
        assert_eq!(e.entries::<1>("first").unwrap(), [1.0]);
    }

    #[test]
    fn single_level_has_no_error_estimate() {
        let e = extrapolate(&[vec![1.0]]);
        assert!(e.error.is_infinite());
        assert!(extrapolate(&[]).value.is_empty());
    }
}
