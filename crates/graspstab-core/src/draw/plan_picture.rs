//! The picture of a plan (features `draw` and `plan`): where the stable grasps are in the
//! search space, why the others were rejected, and drawings of the best.
//! The layout rules are documented at [`PlanPicture`]; the drawing is `plan_render`.

use super::geometry::Px;
use super::hatch::Hatch;
use crate::error::{GraspError, Result};
use crate::plan::{Param, ParamKind, PlanResult, Planner, Rank, Rejection, SamplingKind};

/// Options of [`PlanPicture`].
///
/// ```
/// use graspstab_core::draw::PlanPictureOptions;
/// let options = PlanPictureOptions { drawings: 1, ..Default::default() };
/// assert_eq!(options.max_cells, 100);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PlanPictureOptions {
    /// How many of the top grasps to draw beside the map or histogram (0 to 6).
    pub drawings: usize,
    /// Font size of the map, the legend and the list in pixels (8 to 32).
    pub font_size: u32,
    /// The most cells of the map along each axis (1 to 400): a finer grid is drawn in
    /// blocks of grid points, each showing the best of its points.
    pub max_cells: usize,
    /// Title; `None`: the grasp name and what the picture shows.
    pub title: Option<String>,
}

impl Default for PlanPictureOptions {
    /// Three drawings, 14 px fonts, at most 100 cells per axis, the default title.
    fn default() -> Self {
        PlanPictureOptions {
            drawings: 3,
            font_size: 14,
            max_cells: 100,
            title: None,
        }
    }
}

/// What one cell of a [`PlanMap`] shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MapCell {
    /// The best ranking metric among the stable candidates in the cell.
    Value(f64),
    /// No stable candidate: the rejection of most of the cell's candidates.
    Rejected(Rejection),
    /// No candidate falls in the cell.
    Empty,
}

/// One axis of a [`PlanMap`].
#[derive(Clone, Debug, PartialEq)]
pub struct MapAxis {
    /// The dimension it shows: an index into [`PlanResult::dims`].
    pub dim: usize,
    /// The parameter.
    pub param: Param,
    /// The cell boundaries along the axis, ascending, one more than the cells, in the
    /// parameter's unit (rad, perimeter fraction, N); an s range across 1.0 is unwrapped
    /// (1.05 is s = 0.05). A grid's cells are centred on its points, so the outer
    /// boundaries lie half a grid step beyond the range.
    pub edges: Vec<f64>,
}

impl MapAxis {
    /// The number of cells along the axis.
    pub fn cells(&self) -> usize {
        self.edges.len() - 1
    }
}

/// How the candidates of a [`PlanMap`] fall into its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapBinning {
    /// The cells are the points of a grid sampling, or blocks of them: `block` grid
    /// points per cell along x and along y (1: one grid point per cell).
    Grid {
        /// Grid points per cell along (x, y).
        block: (usize, usize),
    },
    /// The samples are scattered (a Kronecker sequence): the cells are a raster over
    /// the two parameters, each holding the candidates whose two values fall in it.
    Raster,
}

/// The map of the ranking metric over two parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanMap {
    /// The horizontal axis.
    pub x: MapAxis,
    /// The vertical axis.
    pub y: MapAxis,
    /// The other searched dimensions (indices into [`PlanResult::dims`]) each cell takes
    /// the best over; empty when the plan has just the two.
    pub over: Vec<usize>,
    /// How the candidates fall into the cells.
    pub binning: MapBinning,
    /// The cells, row by row from the bottom (`cells[iy * x.cells() + ix]`).
    pub cells: Vec<MapCell>,
}

impl PlanMap {
    /// The cell in column `ix` and row `iy` (from the bottom left).
    pub fn cell(&self, ix: usize, iy: usize) -> Option<MapCell> {
        (ix < self.x.cells())
            .then(|| self.cells.get(iy * self.x.cells() + ix).copied())
            .flatten()
    }
}

/// The histogram of the ranking metric over the stable candidates.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanHistogram {
    /// The bin boundaries, ascending, one more than the bins (empty without a stable
    /// candidate with a finite metric).
    pub edges: Vec<f64>,
    /// The stable candidates in each bin (the last bin includes its upper boundary).
    pub counts: Vec<usize>,
}

/// What a [`PlanPicture`] shows besides the drawings.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanLayout {
    /// A map over two parameters.
    Map(PlanMap),
    /// A histogram of the metric.
    Histogram(PlanHistogram),
}

/// The picture of a plan: a map or a histogram of the ranking metric, the rejections,
/// the top grasps marked, and drawings of the best.
///
/// [`PlanPicture::new`] decides the layout from the plan's searched parameters (its
/// dimensions, [`PlanResult::dims`]):
///
/// * **Map** ([`PlanLayout::Map`]) when exactly two of the dimensions are outline
///   positions (the ray angles or perimeter fractions of two placed fingers), over those
///   two; else, when the plan has exactly two dimensions whatever they are (two tip
///   angles, a position and a tip angle, a position and the grip), over those two. The
///   map is a raster of cells over the two parameters. For a grid sampling the cells are
///   the grid's own points (blocks of them beyond [`PlanPictureOptions::max_cells`] per
///   axis); for a Kronecker sampling a raster of m × m cells, each candidate in the cell
///   its two coordinates fall in: m = ⌊√(N/4)⌋ (about four candidates per cell) bounded
///   by `max_cells`, made coarser while more than 1 % of the cells hold no candidate (the
///   two-dimensional projections of a Kronecker sequence are lattices, whose rows can
///   leave whole rows of a fine raster empty). When the plan searches more than the two
///   mapped parameters (tip angles, the grip: [`PlanMap::over`]) each cell shows the
///   **best over the other dimensions**: the largest ranking metric among the stable
///   candidates in the cell.
///   A cell without a stable candidate shows the rejection most of its candidates had
///   (ties: the earlier check), a cell without any candidate is empty.
/// * **Histogram** ([`PlanLayout::Histogram`]) otherwise (one, three or more dimensions
///   that are not two outline positions, e.g. three placed fingers): the distribution of
///   the ranking metric over the stable candidates, ⌈√n⌉ bins (at most 40) of equal
///   width.
///
/// The metric is the one the plan ranks by ([`crate::plan::PlanOptions::rank`]): the
/// stability margin by default (N/m, the smallest eigenvalue of D H D with
/// D = diag(1, 1, 1/L), eq 40 scaled as in [`crate::analysis::margin`]), or the finger
/// margin (N/m, eqs 21, 30), the Ferrari-Canny ε (per newton of normal force) or σ_min of
/// the grasp matrix (dimensionless), all with the plan's one L.
///
/// [`PlanPicture::to_svg`] draws the map or the histogram, a legend (the colour scale of
/// the metric with its unit, one entry per rejection reason that occurs with its count,
/// the top markers), the list of the top grasps, and beside them the grasp drawings
/// ([`grasp_svg`](super::grasp_svg)) of the first [`PlanPictureOptions::drawings`] top
/// grasps.
///
/// ```
/// use graspstab_core::draw::{PlanLayout, PlanPicture, PlanPictureOptions};
/// use graspstab_core::examples::yamada_example;
/// use graspstab_core::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
/// use graspstab_core::shape::Shape;
/// use std::f64::consts::PI;
/// // Example 1's stadium, the two tip angles searched on a 6 × 6 grid.
/// let mut template = yamada_example(1, 0.0).unwrap();
/// template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
/// let deg = PI / 180.0;
/// let finger = |at: f64, lo: f64, hi: f64| Some(FingerSearch {
///     at: PositionSpan::Angle(Span::Fixed(at)),
///     tip_angle: Some(Span::Range { lo: lo * deg, hi: hi * deg }),
/// });
/// let space = SearchSpace {
///     fingers: vec![finger(0.0, 0.0, 90.0), finger(PI, -90.0, 0.0)],
///     grip: Span::Fixed(10.0),
/// };
/// let options = PlanOptions { samples: 36, top: 2, refine_evaluations: 20, ..PlanOptions::default() };
/// let planner = Planner::new(&template, &space, options).unwrap();
/// let result = planner.run();
/// let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
/// let PlanLayout::Map(map) = picture.layout() else { panic!("two dimensions: a map") };
/// assert_eq!((map.x.cells(), map.y.cells()), (6, 6));
/// let svg = picture.to_svg().unwrap();
/// assert_eq!(svg.matches("class=\"map-cell\"").count(), 36);
/// assert_eq!(svg.matches("class=\"top-grasp\"").count(), 2); // two drawings
/// assert!(!svg.contains("NaN") && !svg.contains("inf"));
/// ```
#[derive(Clone, Debug)]
pub struct PlanPicture<'a> {
    pub(super) planner: &'a Planner,
    pub(super) result: &'a PlanResult,
    pub(super) options: PlanPictureOptions,
    pub(super) layout: PlanLayout,
}

impl<'a> PlanPicture<'a> {
    /// The picture of `result`, the outcome of `planner` ([`Planner::run`]).
    ///
    /// # Errors
    /// [`GraspError::OutOfRange`] naming the option (`drawings`, `font_size`,
    /// `max_cells`) outside its range; [`GraspError::Invalid`] when `result` is not a
    /// result of `planner` (other dimensions, or arrays of the wrong length).
    pub fn new(
        planner: &'a Planner,
        result: &'a PlanResult,
        options: &PlanPictureOptions,
    ) -> Result<Self> {
        check_options(options)?;
        check_result(planner, result)?;
        let layout = match map_axes(&result.dims) {
            Some((x, y)) => {
                PlanLayout::Map(plan_map(result, planner.options().rank, x, y, options))
            }
            None => PlanLayout::Histogram(histogram(result, planner.options().rank)),
        };
        Ok(PlanPicture {
            planner,
            result,
            options: options.clone(),
            layout,
        })
    }

    /// The map or the histogram.
    pub fn layout(&self) -> &PlanLayout {
        &self.layout
    }

    /// The metric shown: the one the plan ranks by.
    pub fn metric(&self) -> Rank {
        self.planner.options().rank
    }
}

fn check_options(options: &PlanPictureOptions) -> Result<()> {
    let out_of_range = |key: &str, reason: String| {
        Err(GraspError::OutOfRange {
            key: key.into(),
            reason,
        })
    };
    if options.drawings > 6 {
        return out_of_range(
            "drawings",
            format!("at most 6 grasps are drawn, not {}", options.drawings),
        );
    }
    if !(8..=32).contains(&options.font_size) {
        return out_of_range(
            "font_size",
            format!("must be 8 to 32 px, not {}", options.font_size),
        );
    }
    if !(1..=400).contains(&options.max_cells) {
        return out_of_range(
            "max_cells",
            format!("must be 1 to 400 cells per axis, not {}", options.max_cells),
        );
    }
    Ok(())
}

fn check_result(planner: &Planner, result: &PlanResult) -> Result<()> {
    let dims: Vec<Param> = planner.dims().copied().collect();
    let n = result.candidates;
    let d = dims.len();
    let consistent = result.dims == dims
        && result.sampling == planner.sampling()
        && n == planner.candidates()
        && result.values.len() == n * d
        && result.rejections.len() == n
        && result.metrics.len() == n
        && result
            .top
            .iter()
            .all(|g| g.values.len() == planner.params().len());
    if consistent {
        Ok(())
    } else {
        Err(GraspError::Invalid(
            "plan picture: the result is not one of this planner (its dimensions, sampling or array lengths differ)".into(),
        ))
    }
}

/// The two dimensions a map shows, if any.
fn map_axes(dims: &[Param]) -> Option<(usize, usize)> {
    let positions: Vec<usize> = (0..dims.len())
        .filter(|&j| matches!(dims[j].kind, ParamKind::Angle(_) | ParamKind::S(_)))
        .collect();
    match (positions.as_slice(), dims.len()) {
        (&[x, y], _) => Some((x, y)),
        (_, 2) => Some((0, 1)),
        _ => None,
    }
}

/// Why there is no map, for the subtitle.
pub(super) fn no_map_reason(dims: &[Param]) -> String {
    let positions = dims
        .iter()
        .filter(|p| matches!(p.kind, ParamKind::Angle(_) | ParamKind::S(_)))
        .count();
    match dims.len() {
        0 => "nothing is searched".into(),
        1 => "one searched parameter".into(),
        d => format!(
            "{d} searched parameters, {positions} of them outline positions (a map needs two)"
        ),
    }
}

/// `(x − lo) / (hi − lo)` without overflow for any finite ends (NaN for a zero span).
pub(super) fn unit(x: f64, lo: f64, hi: f64) -> f64 {
    (0.5 * x - 0.5 * lo) / (0.5 * hi - 0.5 * lo)
}

/// `lo + t (hi − lo)` without overflow for any finite ends.
pub(super) fn lerp(lo: f64, hi: f64, t: f64) -> f64 {
    lo * (1.0 - t) + hi * t
}

/// A parameter value on its axis: an s that wrapped past 1.0 back above the range's low end.
pub(super) fn unwrapped(param: &Param, v: f64) -> f64 {
    let (lo, _) = param.span.bounds();
    match param.kind {
        ParamKind::S(_) if v < lo => v + 1.0,
        _ => v,
    }
}

/// How candidates fall into the cells of one axis.
enum Binning {
    /// Grid points: the digit of this dimension (stride in the candidate index) in blocks.
    Grid {
        stride: usize,
        n: usize,
        block: usize,
    },
    /// A raster of the unit coordinate.
    Raster { cells: usize },
}

/// The binning of dimension `dim`: a grid's points in blocks of at most `max_cells` per
/// axis, or a raster of `raster` cells.
fn binning(
    result: &PlanResult,
    dim: usize,
    max_cells: usize,
    raster: usize,
) -> (Binning, Vec<f64>) {
    let param = &result.dims[dim];
    let (lo, hi) = param.span.bounds();
    let d = result.dims.len();
    match result.sampling {
        SamplingKind::Grid { per_axis: n } => {
            let stride = (dim + 1..d).fold(1usize, |s, _| s.saturating_mul(n));
            let block = n.div_ceil(max_cells).max(1);
            let cells = n.div_ceil(block);
            let looped = param.is_loop();
            // The unit coordinate of grid point t and the grid step (as `space` draws them).
            let u = |t: usize| {
                if looped {
                    t as f64 / n as f64
                } else if n == 1 {
                    0.5
                } else {
                    t as f64 / (n - 1) as f64
                }
            };
            let h = if looped {
                1.0 / n as f64
            } else if n == 1 {
                1.0
            } else {
                1.0 / (n - 1) as f64
            };
            let mut edges: Vec<f64> = (0..cells)
                .map(|c| lerp(lo, hi, u(c * block) - 0.5 * h))
                .collect();
            edges.push(lerp(lo, hi, u(n - 1) + 0.5 * h));
            (Binning::Grid { stride, n, block }, edges)
        }
        _ => {
            let edges = (0..=raster)
                .map(|c| lerp(lo, hi, c as f64 / raster as f64))
                .collect();
            (Binning::Raster { cells: raster }, edges)
        }
    }
}

/// The side m of the m × m raster of scattered samples over dimensions `x` and `y`:
/// ⌊√(N/4)⌋ bounded by `max_cells`, reduced while more than 1 % of its cells are empty.
fn raster_side(result: &PlanResult, x: usize, y: usize, max_cells: usize) -> usize {
    let d = result.dims.len();
    let (px, py) = (&result.dims[x], &result.dims[y]);
    let ((xlo, xhi), (ylo, yhi)) = (px.span.bounds(), py.span.bounds());
    let mut m = (((result.candidates / 4) as f64).sqrt().floor() as usize).clamp(1, max_cells);
    let mut hit = Vec::new();
    while m > 1 {
        let bin = Binning::Raster { cells: m };
        hit.clear();
        hit.resize(m * m, false);
        for i in 0..result.candidates {
            let cx = bin.cell(i, unwrapped(px, result.values[i * d + x]), xlo, xhi);
            let cy = bin.cell(i, unwrapped(py, result.values[i * d + y]), ylo, yhi);
            hit[cy * m + cx] = true;
        }
        let empty = hit.iter().filter(|h| !**h).count();
        if empty * 100 <= m * m {
            break;
        }
        m -= 1;
    }
    m
}

impl Binning {
    /// Grid points per cell (0 for a raster).
    fn block(&self) -> usize {
        match *self {
            Binning::Grid { block, .. } => block,
            Binning::Raster { .. } => 0,
        }
    }

    /// The cell of candidate `index` whose value of this dimension is `v` (unwrapped).
    fn cell(&self, index: usize, v: f64, lo: f64, hi: f64) -> usize {
        match *self {
            Binning::Grid { stride, n, block } => (index / stride) % n / block,
            Binning::Raster { cells } => {
                let t = unit(v, lo, hi);
                if t.is_nan() {
                    0
                } else {
                    ((t * cells as f64).floor().max(0.0) as usize).min(cells - 1)
                }
            }
        }
    }
}

/// The map over dimensions `x` and `y`.
fn plan_map(
    result: &PlanResult,
    rank: Rank,
    x: usize,
    y: usize,
    options: &PlanPictureOptions,
) -> PlanMap {
    let d = result.dims.len();
    let raster = match result.sampling {
        SamplingKind::Grid { .. } => 1,
        _ => raster_side(result, x, y, options.max_cells),
    };
    let (bx, ex) = binning(result, x, options.max_cells, raster);
    let (by, ey) = binning(result, y, options.max_cells, raster);
    let (nx, ny) = (ex.len() - 1, ey.len() - 1);
    let (px, py) = (&result.dims[x], &result.dims[y]);
    let ((xlo, xhi), (ylo, yhi)) = (px.span.bounds(), py.span.bounds());
    // Per cell: the best metric of its stable candidates, and its rejection counts.
    let mut best = vec![None::<f64>; nx * ny];
    let mut reasons = vec![[0usize; Rejection::ALL.len()]; nx * ny];
    for i in 0..result.candidates {
        let vx = unwrapped(px, result.values[i * d + x]);
        let vy = unwrapped(py, result.values[i * d + y]);
        let c = by.cell(i, vy, ylo, yhi) * nx + bx.cell(i, vx, xlo, xhi);
        match result.rejections[i] {
            Some(r) => reasons[c][r.index()] += 1,
            None => {
                let m = rank.value(&result.metrics[i]);
                if !m.is_nan() && best[c].is_none_or(|b| m > b) {
                    best[c] = Some(m);
                }
            }
        }
    }
    let cells = best
        .iter()
        .zip(&reasons)
        .map(|(b, r)| match b {
            Some(v) => MapCell::Value(*v),
            None => {
                // The most frequent reason, the earlier check on a tie.
                let (k, count) =
                    r.iter().enumerate().fold(
                        (0, 0),
                        |(bk, bc), (k, &c)| if c > bc { (k, c) } else { (bk, bc) },
                    );
                if count > 0 {
                    MapCell::Rejected(Rejection::ALL[k])
                } else {
                    MapCell::Empty
                }
            }
        })
        .collect();
    PlanMap {
        x: MapAxis {
            dim: x,
            param: *px,
            edges: ex,
        },
        y: MapAxis {
            dim: y,
            param: *py,
            edges: ey,
        },
        over: (0..d).filter(|&j| j != x && j != y).collect(),
        binning: match result.sampling {
            SamplingKind::Grid { .. } => MapBinning::Grid {
                block: (bx.block(), by.block()),
            },
            _ => MapBinning::Raster,
        },
        cells,
    }
}

/// The most bins of a histogram.
const MAX_BINS: usize = 40;

/// The histogram of the finite metrics of the stable candidates.
fn histogram(result: &PlanResult, rank: Rank) -> PlanHistogram {
    let values: Vec<f64> = result
        .rejections
        .iter()
        .zip(&result.metrics)
        .filter(|(r, _)| r.is_none())
        .map(|(_, m)| rank.value(m))
        .filter(|v| v.is_finite())
        .collect();
    if values.is_empty() {
        return PlanHistogram {
            edges: Vec::new(),
            counts: Vec::new(),
        };
    }
    let (lo, hi) = padded_range(&values);
    let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(1, MAX_BINS);
    let edges: Vec<f64> = (0..=bins)
        .map(|k| lerp(lo, hi, k as f64 / bins as f64))
        .collect();
    let mut counts = vec![0; bins];
    for v in values {
        let t = unit(v, lo, hi);
        counts[((t * bins as f64).floor().max(0.0) as usize).min(bins - 1)] += 1;
    }
    PlanHistogram { edges, counts }
}

/// The range of finite `values` (not empty), widened around a single value.
pub(super) fn padded_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo == 0.0 { 0.5 } else { 0.05 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// The fill and hatch of the cells rejected for each reason (indexed like
/// [`Rejection::ALL`]): pale tints under the saturated colour scale, told apart in grey
/// scale by their hatching.
pub(super) fn rejection_style(reason: Rejection) -> (plotters::style::RGBColor, Hatch) {
    use plotters::style::RGBColor;
    match reason {
        Rejection::Unreachable => (RGBColor(217, 217, 217), Hatch::None),
        Rejection::JointLimit => (RGBColor(189, 189, 189), Hatch::Vertical),
        Rejection::Penetration => (RGBColor(253, 208, 162), Hatch::Cross),
        Rejection::FingerCollision => (RGBColor(218, 202, 230), Hatch::Backward),
        Rejection::NoBalancingForces => (RGBColor(255, 237, 160), Hatch::Horizontal),
        Rejection::NotAnalysable => (RGBColor(198, 219, 239), Hatch::Vertical),
        Rejection::Torque => (RGBColor(229, 245, 224), Hatch::Cross),
        Rejection::OutsideFrictionCone => (RGBColor(204, 236, 230), Hatch::Grid),
        Rejection::Unstable => (RGBColor(252, 187, 161), Hatch::Forward),
    }
}

/// The metric's name and unit.
pub(super) fn metric_label(rank: Rank) -> (&'static str, &'static str) {
    match rank {
        Rank::Margin => ("stability margin", "N/m"),
        Rank::FingerMargin => ("finger margin", "N/m"),
        Rank::Epsilon => ("Ferrari-Canny ε", "per N of normal force"),
        Rank::SigmaMin => ("σ_min of the grasp matrix", "dimensionless"),
    }
}

/// A parameter's axis: its key with its display unit, and the factor from its own unit
/// to the display unit (angles in degrees).
pub(super) fn axis_label(param: &Param) -> (String, f64) {
    let key = param.kind.key();
    match param.kind {
        ParamKind::Angle(_) | ParamKind::TipAngle(_) => {
            (format!("{key} (deg)"), 180.0 / std::f64::consts::PI)
        }
        ParamKind::S(_) => (format!("{key} (perimeter fraction)"), 1.0),
        ParamKind::Grip => (format!("{key} (N)"), 1.0),
    }
}

/// A pixel point of a value pair (display units) on a plot area spanning `extent`.
pub(super) fn to_px(area: [f64; 4], extent: [f64; 4], x: f64, y: f64) -> Px {
    (
        lerp(area[0], area[2], unit(x, extent[0], extent[1])),
        lerp(area[3], area[1], unit(y, extent[2], extent[3])),
    )
}
