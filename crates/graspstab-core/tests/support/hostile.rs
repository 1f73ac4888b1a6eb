//! Shared by the hostile-input tests (`hostile_input`, `hostile_structure`): running many
//! changed files under `catch_unwind`, counting what they gave, and finding NaNs or
//! infinities in an `Ok` report.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a hostile case gave: how far it got (e.g. "read error", "analysed").
pub type Outcome = &'static str;

/// The cases run, what they gave, and the findings (panics, non-finite results, ...).
#[derive(Debug, Default)]
pub struct Findings {
    /// Cases run.
    pub cases: usize,
    /// How many cases gave each outcome.
    pub outcomes: BTreeMap<Outcome, usize>,
    /// One line per case that went wrong: what was changed and how it went wrong.
    pub findings: Vec<String>,
}

impl Findings {
    /// Runs one case: an `Ok` outcome is counted, an `Err` or a panic is a finding.
    pub fn run(&mut self, what: &str, case: impl FnOnce() -> Result<Outcome, String>) {
        self.cases += 1;
        match catch_unwind(AssertUnwindSafe(case)) {
            Ok(Ok(outcome)) => *self.outcomes.entry(outcome).or_insert(0) += 1,
            Ok(Err(finding)) => self.findings.push(format!("{what}: {finding}")),
            Err(_) => self.findings.push(format!("{what}: PANIC")),
        }
    }

    /// No findings, at least `min_cases` cases, and at least the given number of cases of
    /// each outcome in `expected` (so that the cases reach the stages they are meant to).
    pub fn assert_none(&self, kind: &str, min_cases: usize, expected: &[(Outcome, usize)]) {
        eprintln!(
            "{} {kind} cases, {} findings; {:?}",
            self.cases,
            self.findings.len(),
            self.outcomes
        );
        assert!(self.cases >= min_cases, "only {} cases", self.cases);
        for &(outcome, min_each) in expected {
            let n = self.outcomes.get(outcome).copied().unwrap_or(0);
            assert!(n >= min_each, "only {n} cases gave {outcome:?}");
        }
        assert!(
            self.findings.is_empty(),
            "{} of {} cases:\n{}",
            self.findings.len(),
            self.cases,
            self.findings.join("\n")
        );
    }
}

/// `Err` naming every NaN or infinity in `report` (`graspstab_core::report::non_finite`).
pub fn finite_report(report: &impl serde::Serialize) -> Result<(), String> {
    let found =
        graspstab_core::report::non_finite(report, "report").map_err(|e| format!("report: {e}"))?;
    if found.is_empty() {
        Ok(())
    } else {
        let found: Vec<String> = found.iter().map(ToString::to_string).collect();
        Err(format!("Ok with non-finite numbers: {}", found.join(", ")))
    }
}
