//! `graspstab sweep FILE --vary KEY=FROM:TO:STEPS ...`: a parameter study over a grid.
//!
//! The file is parsed once; every grid point changes the varied numbers in place
//! ([`GraspFile::set`], which solves balance forces again and re-validates) and is
//! evaluated with one reused [`Evaluator`].

mod grid;
mod progress;
mod row;
mod sink;

use graspstab_core::file::{FileError, GraspFile};
use graspstab_core::{Evaluator, Options, Terms};

use grid::Grid;
pub use grid::VarySpec;
use progress::Progress;
use row::RowOutcome;
use sink::{CsvSink, JsonSink, Layout, RowSink};

use crate::cli::{SweepArgs, SweepFormat};
use crate::error::CliError;
use crate::input::read_grasp_file;
use crate::output::stdout;

/// Runs `graspstab sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let keys: Vec<String> = args.vary.iter().map(|v| v.key.clone()).collect();
    if let Some(dup) = keys
        .iter()
        .enumerate()
        .find_map(|(i, k)| keys[..i].contains(k).then_some(k))
    {
        return Err(CliError::Usage(format!("--vary {dup} is given twice")));
    }
    let grid = Grid::new(&args.vary).map_err(CliError::Usage)?;
    let mut file = read_grasp_file(&args.file)?;
    for key in &keys {
        // Unknown keys fail here, with a "did you mean" suggestion.
        file.get(key)?;
    }
    let layout = Layout::new(&file, keys);
    let terms = Terms::from(args.terms);
    let out = stdout();
    let summary = match args.format {
        SweepFormat::Csv => sweep(
            &mut file,
            &grid,
            terms,
            args.no_progress,
            CsvSink::new(out, layout)?,
        )?,
        SweepFormat::Json => {
            let sink = JsonSink::new(out, layout, &file.origin.clone(), terms.as_str())?;
            sweep(&mut file, &grid, terms, args.no_progress, sink)?
        }
    };
    summary.into_result(grid.rows())
}

/// What a sweep gave: how many points failed and the first failure.
struct Summary {
    failed: usize,
    first_error: Option<FileError>,
}

impl Summary {
    /// Ok unless every grid point failed; a note on stderr when some did.
    fn into_result(self, rows: usize) -> Result<(), CliError> {
        match self.first_error {
            Some(mut first) if self.failed == rows => {
                first.reason = format!("at every one of the {rows} grid points: {}", first.reason);
                Err(CliError::Input(vec![first]))
            }
            Some(first) => {
                eprintln_quiet(&format!(
                    "graspstab: {} of {rows} grid points could not be evaluated (see the `error` column); the first: {first}",
                    self.failed
                ));
                Ok(())
            }
            None => Ok(()),
        }
    }
}

fn eprintln_quiet(message: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{message}");
}

/// Evaluates every grid point into `sink`.
fn sweep(
    file: &mut GraspFile,
    grid: &Grid<'_>,
    terms: Terms,
    no_progress: bool,
    mut sink: impl RowSink,
) -> Result<Summary, CliError> {
    let names: Vec<String> = file.grasp.fingers.iter().map(|f| f.name.clone()).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let keys: Vec<String> = grid.keys().map(str::to_owned).collect();
    let mut evaluator = Evaluator::new(Options {
        terms,
        ..Options::default()
    });
    let mut values = vec![0.0; keys.len()];
    // The value each key currently has in `file` (NaN: unknown, must be set).
    let mut applied = vec![f64::NAN; keys.len()];
    let mut progress = Progress::new(grid.rows(), no_progress);
    let mut summary = Summary {
        failed: 0,
        first_error: None,
    };
    for row in 0..grid.rows() {
        grid.values(row, &mut values);
        let outcome = match apply(file, &keys, &values, &mut applied) {
            Err(e) => RowOutcome::Failed(e),
            Ok(()) => RowOutcome::from_result(file, evaluator.evaluate(&file.grasp), &names),
        };
        if let RowOutcome::Failed(message) = &outcome {
            summary.failed += 1;
            summary.first_error.get_or_insert_with(|| message.clone());
        }
        sink.row(&values, &outcome)?;
        progress.tick(row + 1);
    }
    progress.finish();
    sink.finish()?;
    Ok(summary)
}

/// Sets the keys of a grid point: from the first key whose value changed on, every key is
/// set again in `--vary` order (so overlapping wildcard keys resolve as written). On an
/// error the keys from the failing one on are marked unknown, to be set at the next point.
fn apply(
    file: &mut GraspFile,
    keys: &[String],
    values: &[f64],
    applied: &mut [f64],
) -> Result<(), FileError> {
    let Some(first) = (0..keys.len()).find(|&i| applied[i] != values[i]) else {
        return Ok(());
    };
    for i in first..keys.len() {
        if let Err(e) = file.set(&keys[i], values[i]) {
            applied[i..].fill(f64::NAN);
            return Err(e);
        }
        applied[i] = values[i];
    }
    Ok(())
}
