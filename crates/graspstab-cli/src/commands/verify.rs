//! `graspstab verify FILE`: the closed forms of the analysis against the exact-energy
//! verifier (`graspstab_core::verify`; for a format 2 file `graspstab_core::spatial::verify`),
//! entry by entry, with the largest difference.

use std::fmt::Write as _;
use std::io::Write as _;

use graspstab_core::spatial::verify as spatial;
use graspstab_core::verify::{compare, Comparison, VerifyOptions};
use graspstab_core::Terms;
use serde::Serialize;

use crate::cli::{VerifyArgs, VerifyFormat};
use crate::error::CliError;
use crate::input::{analyse_file, is_format_2, read_text};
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

/// The default `--tolerance` of a format 1 file: the planar verifier is good to ~1e-12.
const PLANAR_TOLERANCE: f64 = 1e-9;

/// What the text table says about the method and the verifier's default first step.
struct Method {
    header: &'static str,
    default_step: f64,
}

/// Runs `graspstab verify`.
pub fn run(args: &VerifyArgs) -> Result<(), CliError> {
    if let Some(t) = args.tolerance {
        if !(t > 0.0) {
            return Err(CliError::Usage(format!(
                "--tolerance must be > 0 (got {t})"
            )));
        }
    }
    // A format 2 (spatial) file goes to the spatial verifier. Standard input can be read
    // only once: its text is parsed by whichever format it has.
    let (text, origin) = read_text(&args.file)?;
    if is_format_2(&text) {
        return run_spatial(args, &text, &origin);
    }
    let file = graspstab_core::file::parse_str(&text, &origin)?;
    let tolerance = args.tolerance.unwrap_or(PLANAR_TOLERANCE);
    let analysis = analyse_file(&file, Terms::Full)?;
    let comparison =
        compare(&file.grasp, &analysis, &VerifyOptions::default()).map_err(|e| file.locate(&e))?;
    let method = Method {
        header:
            "closed forms (Yamada 2015 eqs 14-41) vs exact energy (finite differences of eq 38)",
        default_step: VerifyOptions::default().rotation_step,
    };
    report(args, &file.origin, &comparison, tolerance, &method)
}

/// `graspstab verify` of a format 2 file: the spatial analysis (dual numbers, eqs 1.6-1.8
/// of the spatial model) against the spatial exact-energy verifier.
fn run_spatial(args: &VerifyArgs, text: &str, origin: &str) -> Result<(), CliError> {
    let file = graspstab_core::file::spatial::parse_str(text, origin)?;
    let defaults = spatial::VerifyOptions::default();
    let options = spatial::VerifyOptions {
        tolerance: args.tolerance.unwrap_or(defaults.tolerance),
        ..defaults
    };
    let v = spatial::verify(&file.grasp, &options).map_err(|e| file.locate(&e))?;
    let method = Method {
        header: "spatial analysis (eqs 1.6-1.8, D H D in the feasible basis) vs exact energy \
                 (Newton on the closure, no-slip integrated along rays, differences of eq 1.2)",
        default_step: defaults.step,
    };
    report(
        args,
        &file.origin,
        &v.comparison,
        options.tolerance,
        &method,
    )
}

/// Prints the comparison as JSON or as the text table.
fn report(
    args: &VerifyArgs,
    origin: &str,
    comparison: &Comparison,
    tolerance: f64,
    method: &Method,
) -> Result<(), CliError> {
    match args.format {
        VerifyFormat::Json => write_json(
            &VerifyReport {
                file: origin,
                tolerance,
                agrees: comparison.agrees(tolerance),
                comparison,
            },
            args.pretty,
        ),
        VerifyFormat::Text => {
            let text = table(origin, comparison, tolerance, args.all, method);
            let mut out = stdout();
            out.write_all(text.as_bytes())?;
            out.flush()?;
            Ok(())
        }
    }
}

/// The side-by-side table and the summary.
fn table(origin: &str, c: &Comparison, tolerance: f64, all: bool, method: &Method) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "file: {origin}");
    let _ = writeln!(s, "{}", method.header);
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
    let default_step = method.default_step;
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
