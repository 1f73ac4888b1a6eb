//! `graspstab verify FILE`: the closed forms of the analysis against the exact-energy
//! verifier (`graspstab_core::verify`), entry by entry, with the largest difference.

use std::fmt::Write as _;
use std::io::Write as _;

use graspstab_core::verify::{compare, Comparison, VerifyOptions};
use graspstab_core::Terms;
use serde::Serialize;

use crate::cli::{VerifyArgs, VerifyFormat};
use crate::error::CliError;
use crate::input::{analyse_file, read_grasp_file};
use crate::output::{stdout, write_json};
use crate::text::num;

/// The JSON of `graspstab verify --format json`.
#[derive(Serialize)]
struct VerifyReport<'a> {
    file: &'a str,
    tolerance: f64,
    agrees: bool,
    #[serde(flatten)]
    comparison: &'a Comparison,
}

/// Runs `graspstab verify`.
pub fn run(args: &VerifyArgs) -> Result<(), CliError> {
    if !(args.tolerance > 0.0) {
        return Err(CliError::Usage(format!(
            "--tolerance must be > 0 (got {})",
            args.tolerance
        )));
    }
    let file = read_grasp_file(&args.file)?;
    let analysis = analyse_file(&file, Terms::Full)?;
    let comparison =
        compare(&file.grasp, &analysis, &VerifyOptions::default()).map_err(|e| file.locate(&e))?;
    match args.format {
        VerifyFormat::Json => write_json(
            &VerifyReport {
                file: &file.origin,
                tolerance: args.tolerance,
                agrees: comparison.agrees(args.tolerance),
                comparison: &comparison,
            },
            args.pretty,
        ),
        VerifyFormat::Text => {
            let text = table(&file.origin, &comparison, args.tolerance, args.all);
            let mut out = stdout();
            out.write_all(text.as_bytes())?;
            out.flush()?;
            Ok(())
        }
    }
}

/// The side-by-side table and the summary.
fn table(origin: &str, c: &Comparison, tolerance: f64, all: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "file: {origin}");
    let _ = writeln!(
        s,
        "closed forms (Yamada 2015 eqs 14-41) vs exact energy (finite differences of eq 38)"
    );
    let _ = writeln!(s);
    let width = c
        .entries
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(5)
        .max(5);
    let _ = writeln!(
        s,
        "{:width$}  {:>22}  {:>22}  {:>10}  {:>10}",
        "entry", "closed form", "exact", "|diff|", "rel. diff"
    );
    let mut hidden = 0;
    for e in &c.entries {
        if !all && e.closed_form == 0.0 && e.exact == 0.0 {
            hidden += 1;
            continue;
        }
        let _ = writeln!(
            s,
            "{:width$}  {:>22}  {:>22}  {:>10.3e}  {:>10.3e}",
            e.name,
            format!("{:.15e}", e.closed_form),
            format!("{:.15e}", e.exact),
            e.abs_diff,
            e.relative_diff
        );
    }
    if hidden > 0 {
        let _ = writeln!(
            s,
            "({hidden} entries that are exactly 0 in both not shown; --all shows them)"
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "largest difference: {} relative to its scale, at {}",
        num(c.largest_relative_diff),
        c.largest_relative_diff_entry
    );
    let _ = writeln!(
        s,
        "verifier's own error estimate for H: {} (relative); largest closure residual {}",
        num(c.exact_stiffness_error_estimate),
        num(c.max_closure_residual)
    );
    let default_step = VerifyOptions::default().rotation_step;
    if c.first_rotation_step < default_step {
        let _ = writeln!(
            s,
            "verifier's first rotation step: {} rad (default {}; smaller steps were needed: \
             with the larger ones a finger's stationary point was not found, e.g. it folds \
             away nearby, or the differences did not converge)",
            num(c.first_rotation_step),
            num(default_step)
        );
    }
    let verdict = if c.agrees(tolerance) {
        "agree"
    } else {
        "DISAGREE"
    };
    let _ = writeln!(s, "within {tolerance:e}: {verdict}");
    s
}
