//! The largest of many differences, NaN-sticky: a NaN anywhere makes the result NaN, so a
//! difference that could not be computed is never passed over as "small".
//!
//! `f64::max` and nalgebra's `amax()` both drop a NaN (`NaN.max(1.0) == 1.0`), and a fold
//! `if !(d <= worst) { worst = d }` takes a NaN and then replaces it by the next finite
//! entry. Every "worst error" of the verifier's comparison and of the test suite goes
//! through these functions instead; a NaN result then fails every `<= tolerance` check.

use std::borrow::Borrow;

/// The larger of `a` and `b`, or NaN when either is NaN.
///
/// ```
/// use graspstab_core::verify::nan_max;
/// assert_eq!(nan_max(1.0, 2.0), 2.0);
/// assert!(nan_max(f64::NAN, 2.0).is_nan());
/// assert!(nan_max(2.0, f64::NAN).is_nan()); // `f64::max` would give 2.0
/// ```
pub fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The largest magnitude of `values` (0 for none), NaN when any value is NaN.
///
/// ```
/// use graspstab_core::verify::max_abs;
/// assert_eq!(max_abs([1.0, -3.0, 2.0]), 3.0);
/// assert!(max_abs([1.0, f64::NAN, 2.0]).is_nan());
/// let m = nalgebra::Matrix2::new(1.0, f64::NAN, 0.5, 4.0);
/// assert!(max_abs(&m).is_nan()); // `m.amax()` would give 4.0
/// assert_eq!(max_abs(&[1.0, -2.0][..]), 2.0);
/// ```
pub fn max_abs<I>(values: I) -> f64
where
    I: IntoIterator,
    I::Item: Borrow<f64>,
{
    values
        .into_iter()
        .fold(0.0, |m, x| nan_max(m, x.borrow().abs()))
}

/// max|a_i − b_i| (0 for empty slices); NaN when any difference is NaN or when the
/// lengths differ (the two are not comparable).
///
/// ```
/// use graspstab_core::verify::max_abs_diff;
/// assert_eq!(max_abs_diff(&[1.0, 2.0], &[1.5, 2.0]), 0.5);
/// assert!(max_abs_diff(&[1.0, f64::NAN], &[1.0, 2.0]).is_nan());
/// assert!(max_abs_diff(&[1.0], &[1.0, 2.0]).is_nan());
/// ```
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::NAN;
    }
    max_abs(a.iter().zip(b).map(|(x, y)| x - y))
}

/// A running worst value with the name of where it was seen: the largest value recorded,
/// except that the first NaN recorded stays (with its name) whatever comes after.
///
/// ```
/// use graspstab_core::verify::Worst;
/// let mut w = Worst::default();
/// w.record(1e-12, || "H[0][0]".into());
/// w.record(f64::NAN, || "H[1][1]".into());
/// w.record(3e-10, || "G[2]".into());
/// assert!(w.value.is_nan());
/// assert_eq!(w.name, "H[1][1]");
/// assert!(!w.within(1e-9));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Worst {
    /// The largest value recorded (0 before any), or NaN once a NaN was recorded.
    pub value: f64,
    /// Where it was seen (empty before any value above 0).
    pub name: String,
}

impl Worst {
    /// Records `value`; `name` is called only when `value` becomes the worst.
    pub fn record(&mut self, value: f64, name: impl FnOnce() -> String) {
        if self.value.is_nan() {
            return;
        }
        if value.is_nan() || value > self.value {
            self.value = value;
            self.name = name();
        }
    }

    /// True when the worst value is at most `tolerance` (false once a NaN was recorded).
    pub fn within(&self, tolerance: f64) -> bool {
        self.value <= tolerance
    }
}
