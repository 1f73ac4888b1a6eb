//! `graspstab sweep FILE --vary KEY=FROM:TO:STEPS ...`: a parameter study over a grid.
//!
//! The file is parsed once. The grid points run in blocks, each block split into chunks
//! of consecutive points on all cores ([`graspstab_core::batch::map_rows_into`]); a chunk
//! works on its own copy of the file with its own [`Evaluator`], changing the varied
//! numbers in place ([`GraspFile::set_many`], which solves balance forces again and
//! re-validates). Rows are written in grid order as each block completes, so the output
//! does not depend on the thread count and memory stays bounded for long sweeps.
//!
//! Not [`graspstab_core::batch::evaluate_batch`]: that varies only joint positions, masses
//! and grip (a sweep takes any numeric key of the file) and returns no contact forces, no
//! verdict reasons and only the smallest eigenvalue of each finger condition, all of which
//! a row shows.

mod grid;
mod row;
mod sink;

use graspstab_core::batch::map_rows_into;
use graspstab_core::draw::{sweep_svg_with, PlotOptions, SweepPlot};
use graspstab_core::file::{FileError, GraspFile};
use graspstab_core::{Evaluator, GraspAnalysis, Options, Terms};

use grid::Grid;
pub use grid::{short, VarySpec};
use row::RowOutcome;
use sink::{CsvSink, JsonSink, Layout, RowFormat, RowSink};

use crate::cli::{SweepArgs, SweepFormat};
use crate::error::{file_error, CliError};
use crate::input::read_planar_file;
use crate::output::{picture_format, stdout, warn, write_picture_to};
use crate::progress::Progress;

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
    if args.plot.is_some() && args.vary[0].steps < 2 {
        return Err(CliError::Usage(format!(
            "--plot draws curves against {}: give at least 2 steps (got {}); for one value use `graspstab eval` or `graspstab draw`",
            args.vary[0].key, args.vary[0].steps
        )));
    }
    let plot_format = match &args.plot {
        Some(path) => Some(picture_format("--plot", path)?),
        None => None,
    };
    let mut file = read_planar_file(&args.file, "sweep")?;
    if args.length.is_some() {
        // --length overrides the file's `length` (the analysis options have none here).
        file.grasp.length = args.length;
    }
    for key in &keys {
        // Unknown keys fail here, with a "did you mean" suggestion, and so do keys that
        // cannot be set (a placed finger's joint positions).
        file.get(key)?;
        file.settable(key)?;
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
        SweepFormat::Csv => run.sweep(&file, CsvSink::new(out, layout)?)?,
        SweepFormat::Json => {
            let sink = JsonSink::new(out, layout, &file.origin.clone(), terms.as_str())?;
            run.sweep(&file, sink)?
        }
    };
    summary.into_result(grid.rows())?;
    if let (Some(path), Some(format), Some(analyses)) = (&args.plot, plot_format, analyses) {
        let svg = plot(&file, &args.vary[0], analyses, args.font_size)?;
        write_picture_to(path, &svg, format)?;
    }
    Ok(())
}

/// The sweep plot (Yamada 2015, Figs 3c-h: contact forces, joint torques, finger
/// conditions and eigenvalues against the parameter) of a one-parameter sweep.
fn plot(
    file: &GraspFile,
    spec: &VarySpec,
    samples: Vec<Result<GraspAnalysis, String>>,
    font_size: u32,
) -> Result<String, CliError> {
    let values: Vec<f64> = (0..spec.steps).map(|i| spec.value(i)).collect();
    let title = graspstab_core::file::sweep_title(file, &spec.key);
    let unit = graspstab_core::file::unit_of(file, &spec.key);
    // The samples were evaluated on the grid (rows and plot alike); the plot is made from
    // them as `draw::sweep` makes it.
    SweepPlot::from_samples(title, spec.key.as_str(), unit, values, &file.grasp, samples)
        .and_then(|p| {
            let options = PlotOptions {
                font_size,
                ..PlotOptions::default()
            };
            sweep_svg_with(&p, &options)
        })
        .map_err(|e| {
            CliError::Input(vec![file_error(
                &file.origin,
                "",
                format!("cannot draw the sweep plot: {e}"),
            )])
        })
}

/// Why a grid point failed, as the sweep plot's legend names it (which already gives the
/// parameter value): the reason without its "after setting KEY = VALUE: " prefix.
fn plot_reason(e: &FileError) -> String {
    match e.reason.strip_prefix("after setting ") {
        Some(rest) => rest.split_once(": ").map_or(rest, |(_, r)| r).to_string(),
        None => e.reason.clone(),
    }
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

/// Grid points evaluated between two writes of rows: large enough to keep the cores busy,
/// small enough that a long sweep's rows are not all held in memory.
const BLOCK_ROWS: usize = 4096;

/// How to run a sweep.
struct Run<'a> {
    grid: &'a Grid<'a>,
    terms: Terms,
    no_progress: bool,
    /// When given, receives the analysis of every grid point, or why it failed.
    analyses: Option<&'a mut Vec<Result<GraspAnalysis, String>>>,
}

/// What one chunk of grid points works on.
struct ChunkState<F> {
    file: GraspFile,
    evaluator: Evaluator,
    format: F,
    values: Vec<f64>,
    /// The value each key currently has in `file` (NaN: unknown, must be set).
    applied: Vec<f64>,
}

/// A grid point: its formatted row, why it failed (if it did), and its analysis when the
/// sweep is plotted.
#[derive(Default)]
struct Point {
    row: Vec<u8>,
    failure: Option<FileError>,
    analysis: Option<GraspAnalysis>,
}

impl Run<'_> {
    /// Evaluates every grid point into `sink`, in grid order.
    fn sweep(mut self, file: &GraspFile, mut sink: impl RowSink) -> Result<Summary, CliError> {
        let grid = self.grid;
        let names: Vec<&str> = file.grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        let keys: Vec<String> = grid.keys().map(str::to_owned).collect();
        let keep_analyses = self.analyses.is_some();
        let options = Options {
            terms: self.terms,
            ..Options::default()
        };
        let format = sink.format();
        let init = || ChunkState {
            file: file.clone(),
            evaluator: Evaluator::new(options),
            format: format.clone(),
            values: vec![0.0; keys.len()],
            applied: vec![f64::NAN; keys.len()],
        };
        let progress = Progress::new(grid.rows(), "grid points", self.no_progress);
        let mut summary = Summary {
            failed: 0,
            first_error: None,
        };
        let mut block: Vec<Result<Point, CliError>> = Vec::new();
        for start in (0..grid.rows()).step_by(BLOCK_ROWS) {
            let len = BLOCK_ROWS.min(grid.rows() - start);
            block.clear();
            block.resize_with(len, || Ok(Point::default()));
            map_rows_into(&mut block, init, |state, i| {
                evaluate_point(state, grid, &keys, &names, start + i, keep_analyses)
            });
            for point in block.drain(..) {
                let point = point?;
                if let Some(analyses) = self.analyses.as_deref_mut() {
                    let reason = point.failure.as_ref().map(plot_reason);
                    analyses.push(point.analysis.ok_or_else(|| reason.unwrap_or_default()));
                }
                if let Some(error) = point.failure {
                    summary.failed += 1;
                    summary.first_error.get_or_insert(error);
                }
                sink.write_row(&point.row)?;
            }
            progress.tick(start + len);
        }
        progress.finish();
        sink.finish()?;
        Ok(summary)
    }
}

/// Sets grid point `row` on the chunk's file, evaluates and formats it.
fn evaluate_point<F: RowFormat>(
    state: &mut ChunkState<F>,
    grid: &Grid,
    keys: &[String],
    names: &[&str],
    row: usize,
    keep_analysis: bool,
) -> Result<Point, CliError> {
    let ChunkState {
        file,
        evaluator,
        format,
        values,
        applied,
    } = state;
    grid.values(row, values);
    let outcome = match apply(file, keys, values, applied) {
        Err(e) => RowOutcome::Failed(e),
        Ok(()) => RowOutcome::from_result(file, evaluator.evaluate(&file.grasp), names),
    };
    let mut bytes = Vec::new();
    format.row(values, &outcome, &mut bytes)?;
    let analysis = (keep_analysis && matches!(outcome, RowOutcome::Analysed(_)))
        .then(|| evaluator.last().clone());
    let failure = match outcome {
        RowOutcome::Failed(error) => Some(error),
        RowOutcome::Analysed(_) => None,
    };
    Ok(Point {
        row: bytes,
        failure,
        analysis,
    })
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
