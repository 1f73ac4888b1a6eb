//! The worst agreement and the failures over many `verify::compare` runs.
#![allow(dead_code)]

use graspstab_core::verify::{Comparison, Worst};
use graspstab_core::GraspError;

/// Collects comparisons: the worst relative difference and every case over tolerance.
#[derive(Debug, Default)]
pub struct Tally {
    /// The largest relative difference seen (NaN-sticky) and which case and entry it was.
    pub worst: Worst,
    /// Cases over tolerance or where the verifier failed.
    pub failures: Vec<String>,
}

impl Tally {
    /// Records the comparison of case `label` against relative tolerance `tol`.
    pub fn record(&mut self, label: &str, result: Result<Comparison, GraspError>, tol: f64) {
        let c = match result {
            Ok(c) => c,
            Err(e) => {
                self.failures.push(format!("{label}: {e}"));
                return;
            }
        };
        self.worst.record(c.largest_relative_diff, || {
            format!("{label}: {}", c.largest_relative_diff_entry)
        });
        if !c.agrees(tol) {
            self.failures.push(format!(
                "{label}: {} differs by {:.3e} (verifier error estimate {:.1e})",
                c.largest_relative_diff_entry,
                c.largest_relative_diff,
                c.exact_stiffness_error_estimate
            ));
        }
    }

    /// Panics listing every failure.
    pub fn assert_ok(&self) {
        assert!(self.failures.is_empty(), "{}", self.failures.join("\n"));
    }
}
