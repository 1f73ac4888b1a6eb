//! `graspstab sweep FILE --vary KEY=FROM:TO:STEPS ...`: a parameter study over a grid.
//!
//! The file is parsed once; every grid point changes the varied numbers in place
//! ([`GraspFile::set`], which solves balance forces again and re-validates) and is
//! evaluated with one reused [`Evaluator`].
//!
//! Not `graspstab_core::batch`: it varies only joint positions, masses and grip (a sweep
//! takes any numeric key of the file) and returns no contact forces, no verdict reasons
//! and only the smallest eigenvalue of each finger condition, all of which a row shows.
//! Serially a point costs about 5 µs (10 000 points in ~60 ms, most of it re-balancing
//! and writing), so the sweep is not worth a second, parallel code path.

mod grid;
mod progress;
mod row;
mod sink;
mod units;

use graspstab_core::draw::{sweep_svg, SweepPlot};
use graspstab_core::file::{FileError, GraspFile};
use graspstab_core::{Evaluator, GraspAnalysis, Options, Terms};

use grid::Grid;
pub use grid::VarySpec;
use progress::Progress;
use row::RowOutcome;
use sink::{CsvSink, JsonSink, Layout, RowSink};

use crate::cli::{SweepArgs, SweepFormat};
use crate::error::{file_error, CliError};
use crate::input::read_grasp_file;
use crate::output::{stdout, warn, write_text_to};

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
    if args.plot.is_some() && args.vary.len() != 1 {
        return Err(CliError::Usage(format!(
            "--plot draws quantities against one parameter: give exactly one --vary (got {})",
            args.vary.len()
        )));
    }
    let mut file = read_grasp_file(&args.file)?;
    for key in &keys {
        // Unknown keys fail here, with a "did you mean" suggestion.
        file.get(key)?;
    }
    let layout = Layout::new(&file, keys);
    let terms = Terms::from(args.terms);
    let out = stdout();
    let mut analyses = args.plot.as_ref().map(|_| Vec::with_capacity(grid.rows()));
    let run = Run {
        grid: &grid,
        terms,
        no_progress: args.no_progress,
        analyses: analyses.as_mut(),
    };
    let summary = match args.format {
        SweepFormat::Csv => run.sweep(&mut file, CsvSink::new(out, layout)?)?,
        SweepFormat::Json => {
            let sink = JsonSink::new(out, layout, &file.origin.clone(), terms.as_str())?;
            run.sweep(&mut file, sink)?
        }
    };
    summary.into_result(grid.rows())?;
    if let (Some(path), Some(analyses)) = (&args.plot, analyses) {
        let svg = plot(&file, &args.vary[0], analyses)?;
        write_text_to(path, &svg)?;
    }
    Ok(())
}

/// The sweep plot (Yamada 2015, Figs 3c-h: contact forces, joint torques, finger
/// conditions and eigenvalues against the parameter) of a one-parameter sweep.
fn plot(
    file: &GraspFile,
    spec: &VarySpec,
    analyses: Vec<Option<GraspAnalysis>>,
) -> Result<String, CliError> {
    let values: Vec<f64> = (0..spec.steps).map(|i| spec.value(i)).collect();
    let names: Vec<&str> = file.grasp.fingers.iter().map(|f| f.name.as_str()).collect();
    let name = if file.grasp.name.is_empty() {
        &file.origin
    } else {
        &file.grasp.name
    };
    let title = format!("{name}: {} varied", spec.key);
    let unit = units::unit_of(file, &spec.key);
    SweepPlot::from_analyses(title, spec.key.as_str(), unit, values, &names, &analyses)
        .and_then(|p| sweep_svg(&p.with_joint_units(&file.grasp)))
        .map_err(|e| {
            CliError::Input(vec![file_error(
                &file.origin,
                "",
                format!("cannot draw the sweep plot: {e}"),
            )])
        })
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
                warn(&format!(
                    "graspstab: {} of {rows} grid points could not be evaluated (see `error` in their rows); the first: {first}",
                    self.failed
                ));
                Ok(())
            }
            None => Ok(()),
        }
    }
}

/// How to run a sweep.
struct Run<'a> {
    grid: &'a Grid<'a>,
    terms: Terms,
    no_progress: bool,
    /// When given, receives the analysis of every grid point (`None` where it failed).
    analyses: Option<&'a mut Vec<Option<GraspAnalysis>>>,
}

impl Run<'_> {
    /// Evaluates every grid point into `sink`.
    fn sweep(mut self, file: &mut GraspFile, mut sink: impl RowSink) -> Result<Summary, CliError> {
        let grid = self.grid;
        let names: Vec<String> = file.grasp.fingers.iter().map(|f| f.name.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let keys: Vec<String> = grid.keys().map(str::to_owned).collect();
        let mut evaluator = Evaluator::new(Options {
            terms: self.terms,
            ..Options::default()
        });
        let mut values = vec![0.0; keys.len()];
        // The value each key currently has in `file` (NaN: unknown, must be set).
        let mut applied = vec![f64::NAN; keys.len()];
        let mut progress = Progress::new(grid.rows(), self.no_progress);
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
            if let Some(analyses) = self.analyses.as_deref_mut() {
                let analysed = matches!(outcome, RowOutcome::Analysed(_));
                analyses.push(analysed.then(|| evaluator.last().clone()));
            }
            if let RowOutcome::Failed(error) = &outcome {
                summary.failed += 1;
                summary.first_error.get_or_insert_with(|| error.clone());
            }
            sink.row(&values, &outcome)?;
            progress.tick(row + 1);
        }
        progress.finish();
        sink.finish()?;
        Ok(summary)
    }
}

/// Sets the keys of a grid point: from the first key whose value changed on, every key is
/// set again in `--vary` order (so overlapping wildcard keys resolve as written), together
/// ([`GraspFile::set_many`]: no invalid in-between grasp). On an error those keys are
/// marked unknown, to be set at the next point.
fn apply(
    file: &mut GraspFile,
    keys: &[String],
    values: &[f64],
    applied: &mut [f64],
) -> Result<(), FileError> {
    let Some(first) = (0..keys.len()).find(|&i| applied[i] != values[i]) else {
        return Ok(());
    };
    // All changed keys at once: the grasp is checked only in its final state.
    let pairs: Vec<(&str, f64)> = (first..keys.len())
        .map(|i| (keys[i].as_str(), values[i]))
        .collect();
    if let Err(e) = file.set_many(&pairs) {
        applied[first..].fill(f64::NAN);
        return Err(e);
    }
    applied[first..].copy_from_slice(&values[first..]);
    Ok(())
}
