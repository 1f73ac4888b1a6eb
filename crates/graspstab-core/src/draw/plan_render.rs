//! Drawing a [`PlanPicture`]: the map or histogram with plotters' axes, the cells, bins
//! and markers on the pixel [`Canvas`], the legend of [`draw_legend`], and the grasp
//! drawings of [`grasp_svg`] nested as `<svg>` elements.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::canvas::{Anchor, Canvas};
use super::geometry::Px;
use super::hatch::Hatch;
use super::legend::{draw_legend, LegendEntry, Swatch};
use super::palette::{viridis, GRID_BOLD, GRID_FRAME, REJECTED_HATCH};
use super::plan_picture::{
    axis_label, lerp, metric_label, no_map_reason, padded_range, rejection_style, to_px, unit,
    unwrapped, MapBinning, MapCell, PlanHistogram, PlanLayout, PlanMap, PlanPicture,
};
use super::tagged::{apply_tags, TaggedSvg, Tagger};
use super::{
    draw_error, fmt_num, grasp_svg, nice_floor, set_display_size, tick_label, xml_escape,
    DrawOptions, Zoom, SUPERSAMPLE,
};
use crate::error::{GraspError, Result};
use crate::plan::{PlanResult, Rejection, SamplingKind};

/// Rows of the top list at most (the JSON has them all).
const LISTED: usize = 10;

/// The sizes of the picture, in display pixels, from the font size.
struct Layout {
    fs: f64,
    /// Width of the left column (map or histogram, legend, list).
    left_w: f64,
    /// Height of the title block.
    title_h: f64,
    /// Height of the map or histogram.
    chart_h: f64,
    /// Each drawing's size.
    drawing: (u32, u32),
    /// The drawings shown.
    drawings: usize,
}

impl Layout {
    fn new(p: &PlanPicture, subtitle_lines: usize) -> Self {
        let fs = p.options.font_size as f64;
        let drawings = p.options.drawings.min(p.result.top.len());
        Layout {
            fs,
            left_w: (52.0 * fs).round(),
            title_h: ((2.2 + 1.3 * subtitle_lines as f64) * fs).round(),
            chart_h: (48.0 * fs).round(),
            drawing: ((46.0 * fs).round() as u32, (30.0 * fs).round() as u32),
            drawings,
        }
    }

    /// The left edge of the drawings column.
    fn drawings_x(&self) -> f64 {
        self.left_w + self.fs
    }

    fn width(&self) -> f64 {
        // The column is kept when nothing can be drawn, to say so.
        self.drawings_x() + self.drawing.0 as f64
    }
}

// In this file, not in plan_picture.rs: the data sits below its drawing (see the layers
// in mod.rs).
impl PlanPicture<'_> {
    /// The picture as an SVG document (the layout of [`PlanPicture`]).
    ///
    /// The root element carries `data-layout` (`map` or `histogram`), `data-candidates`,
    /// `data-accepted`, `data-rejected` (`code:count` for each reason that occurs),
    /// `data-plot-area` (the map's or histogram's plot area in pixels: left top right
    /// bottom) and `data-extent` (what it spans in the axes' display units, degrees for
    /// angles: x_min x_max y_min y_max); a map also `data-cells` (columns rows) and
    /// `data-axes` (the two keys), a histogram `data-counts` (the bins' counts).
    ///
    /// Classes: `map-cell` (one per cell), `map-hatch`, `histogram-bin` (one per bin),
    /// `colour-bar`, `colour-bar-label`, `top-marker` (one ring per top grasp: the refined
    /// point on a map, the refined metric on a histogram), `top-marker-fill`, `top-label`,
    /// `top-line` (a histogram's dashed line at each top metric), `top-sample` and
    /// `refine-arrow` (the sampled candidate and the way refinement moved it, on a map),
    /// `top-list` (one row per listed top grasp), `note`, `title`, `subtitle`, `legend`,
    /// `axis`; each drawing is a nested `<svg class="top-grasp" data-rank="k">` holding
    /// the classes of [`super::grasp_svg`].
    ///
    /// # Errors
    /// A drawing that fails ([`super::grasp_svg`]), named by its rank.
    pub fn to_svg(&self) -> Result<String> {
        render(self)
    }
}

/// Draws the picture (see [`PlanPicture::to_svg`]).
pub(super) fn render(p: &PlanPicture) -> Result<String> {
    let result = p.result;
    let subtitle = subtitle(p);
    let layout = Layout::new(p, subtitle.len());
    let legend = legend_entries(p);
    let listed = result.top.len().min(LISTED);
    let list_rows = listed + usize::from(result.top.len() > LISTED);
    let fs = layout.fs;
    let bar_h = if colour_range(p).is_some() {
        5.0 * fs
    } else {
        0.0
    };
    let legend_h = 1.65 * fs * legend.len() as f64;
    let list_h = if list_rows > 0 {
        1.45 * fs * (list_rows + 1) as f64
    } else {
        0.0
    };
    let left_h = layout.title_h + layout.chart_h + bar_h + legend_h + list_h + fs;
    let right_h = layout.title_h
        + (layout.drawings.max(1) as f64) * (layout.drawing.1 as f64 + 0.5 * fs)
        + fs;
    let (w, h) = (layout.width(), left_h.max(right_h).ceil());
    let k = SUPERSAMPLE as f64;
    let tagger = Tagger::default();
    let mut buf = String::new();
    let (plot_area, extent);
    {
        let size = ((w * k) as u32, (h * k) as u32);
        let root = TaggedSvg::new(&mut buf, size, tagger.clone()).into_drawing_area();
        tagger.set(None);
        root.fill(&WHITE).map_err(draw_error)?;
        let canvas = Canvas {
            area: &root,
            tagger: tagger.clone(),
            font: "sans-serif",
            k,
            drawn: Default::default(),
        };
        let title = p.options.title.clone().unwrap_or_else(|| default_title(p));
        canvas.text(
            "title",
            &title,
            (0.5 * w, 1.1 * fs),
            (1.3 * fs) as u32,
            BLACK,
            Anchor::Centre,
        )?;
        for (i, line) in subtitle.iter().enumerate() {
            canvas.text(
                "subtitle",
                line,
                (0.5 * w, (2.4 + 1.3 * i as f64) * fs),
                (0.95 * fs) as u32,
                BLACK,
                Anchor::Centre,
            )?;
        }
        let chart_area = root.clone().shrink(
            (0, (layout.title_h * k) as u32),
            ((layout.left_w * k) as u32, (layout.chart_h * k) as u32),
        );
        (plot_area, extent) = match &p.layout {
            PlanLayout::Map(map) => draw_map(&canvas, &chart_area, p, map)?,
            PlanLayout::Histogram(hist) => draw_histogram(&canvas, &chart_area, p, hist)?,
        };
        let mut y = layout.title_h + layout.chart_h;
        if let Some(range) = colour_range(p) {
            draw_colour_bar(&canvas, p, range, (2.0 * fs, y), layout.left_w - 4.0 * fs)?;
            y += bar_h;
        }
        draw_legend(
            &canvas,
            (2.0 * fs, y),
            layout.left_w - 4.0 * fs,
            p.options.font_size,
            &legend,
        )?;
        y += legend_h;
        draw_top_list(&canvas, p, (2.0 * fs, y + 0.7 * fs), listed)?;
        if layout.drawings == 0 {
            let text = if result.top.is_empty() {
                "no stable candidate: no grasp to draw"
            } else {
                "drawings: none asked for"
            };
            canvas.text(
                "note",
                text,
                (
                    layout.drawings_x() + 0.5 * layout.drawing.0 as f64,
                    layout.title_h + 3.0 * fs,
                ),
                p.options.font_size,
                BLACK,
                Anchor::Centre,
            )?;
        }
        root.present().map_err(draw_error)?;
    }
    let attrs = root_attributes(p, plot_area, extent);
    let svg = apply_tags(&buf, &tagger.take(), &attrs, None)?;
    let mut svg = set_display_size(&svg, (w as u32, h as u32));
    let drawings = drawings(p, &layout, k)?;
    match svg.rfind("</svg>") {
        Some(end) => svg.insert_str(end, &drawings),
        None => return Err(draw_error("the SVG has no closing tag")),
    }
    Ok(svg)
}

fn default_title(p: &PlanPicture) -> String {
    let name = &p.planner.template().name;
    let name = if name.is_empty() { "plan" } else { name };
    let (metric, _) = metric_label(p.metric());
    match &p.layout {
        PlanLayout::Map(m) => format!(
            "{name}: the {metric} over {} and {}",
            m.x.param.kind.key(),
            m.y.param.kind.key()
        ),
        PlanLayout::Histogram(_) => format!("{name}: the {metric} of the stable candidates"),
    }
}

/// What the picture shows, one line each.
fn subtitle(p: &PlanPicture) -> Vec<String> {
    let r = p.result;
    let (metric, unit) = metric_label(p.metric());
    let sampling = match r.sampling {
        SamplingKind::Grid { per_axis } => {
            let d = r.dims.len();
            format!(
                "a grid of {per_axis} per parameter, {d} parameter{}",
                plural(d)
            )
        }
        SamplingKind::Kronecker { seed } => format!("Kronecker sequence, seed {seed}"),
        SamplingKind::Single => "nothing searched".into(),
    };
    let mut lines = vec![format!(
        "{} candidate{} ({sampling}), {} stable; ranked by the {metric} ({unit}), L = {} m",
        r.candidates,
        plural(r.candidates),
        r.accepted(),
        fmt_num(r.length)
    )];
    lines.push(match &p.layout {
        PlanLayout::Map(_) if r.accepted() == 0 => {
            "no stable candidate: the map shows the rejections only".into()
        }
        PlanLayout::Map(m) => {
            let keys: Vec<String> = m.over.iter().map(|&j| r.dims[j].kind.key()).collect();
            let over = if keys.is_empty() {
                String::new()
            } else {
                format!(" over {}", keys.join(", "))
            };
            let (nx, ny) = (m.x.cells(), m.y.cells());
            match m.binning {
                MapBinning::Grid { block: (1, 1) } if keys.is_empty() => {
                    format!("each cell: the {metric} of its grid point, or why it was rejected")
                }
                MapBinning::Grid { block: (1, 1) } => format!(
                    "each cell: the best {metric}{over} at its grid point; else the most frequent rejection"
                ),
                MapBinning::Grid { block: (bx, by) } => format!(
                    "each cell: the best {metric}{over} of the grid points in it (blocks of {bx} × {by}); else the most frequent rejection"
                ),
                MapBinning::Raster => format!(
                    "each cell: the best {metric}{over} of the candidates in it (scattered samples on a {nx} × {ny} raster, about {} per cell); else the most frequent rejection",
                    fmt_num(r.candidates as f64 / (nx * ny) as f64)
                ),
            }
        }
        PlanLayout::Histogram(_) if r.accepted() == 0 => format!(
            "no stable candidate: nothing to count (no map: {})",
            no_map_reason(&r.dims)
        ),
        PlanLayout::Histogram(_) => format!(
            "a histogram of the {metric} of the stable candidates (no map: {})",
            no_map_reason(&r.dims)
        ),
    });
    lines
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// The metric's value range of the map's colour scale: its finite cell values.
fn colour_range(p: &PlanPicture) -> Option<(f64, f64)> {
    let PlanLayout::Map(map) = &p.layout else {
        return None;
    };
    let values: Vec<f64> = map
        .cells
        .iter()
        .filter_map(|c| match c {
            MapCell::Value(v) if v.is_finite() => Some(*v),
            _ => None,
        })
        .collect();
    (!values.is_empty()).then(|| padded_range(&values))
}

/// The colour of a metric value on the scale `range`.
fn colour_of(v: f64, range: (f64, f64)) -> RGBColor {
    match v {
        v if v == f64::INFINITY => viridis(1.0),
        v if v == f64::NEG_INFINITY => viridis(0.0),
        v => viridis(unit(v, range.0, range.1)),
    }
}

/// Builds the chart's axes on `area` over `x` × `y` (display units) and returns the plot
/// area in display pixels.
fn axes(
    area: &DrawingArea<TaggedSvg, Shift>,
    c: &Canvas,
    fs: f64,
    (x, y): ((f64, f64), (f64, f64)),
    (x_desc, y_desc): (&str, &str),
    y_integer: bool,
) -> Result<[f64; 4]> {
    let k = c.k as u32;
    let fsu = fs as u32;
    c.tagger.set(Some("axis"));
    let mut chart = ChartBuilder::on(area)
        .margin(k * fsu)
        .margin_right(2 * k * fsu)
        .x_label_area_size(k * (2 * fsu + 16))
        .y_label_area_size(k * (4 * fsu + 20))
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(draw_error)?;
    let (xs, ys) = ((x.1 - x.0) / 8.0, (y.1 - y.0) / 8.0);
    let fx = move |v: &f64| tick_label(*v, xs, x);
    let fy = move |v: &f64| {
        if y_integer {
            format!("{}", v.round())
        } else {
            tick_label(*v, ys, y)
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(("sans-serif", k * (fsu - 2)))
        .axis_desc_style(("sans-serif", k * fsu))
        .axis_style(BLACK.stroke_width(k))
        .set_tick_mark_size(LabelAreaPosition::Left, 5 * k as i32)
        .set_tick_mark_size(LabelAreaPosition::Bottom, 5 * k as i32);
    if y_integer {
        mesh.disable_x_mesh()
            .bold_line_style(GRID_BOLD.stroke_width(k))
            .max_light_lines(0);
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(draw_error)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok([
        xr.start as f64 / c.k,
        yr.start as f64 / c.k,
        xr.end as f64 / c.k,
        yr.end as f64 / c.k,
    ])
}

/// The corners of a pixel rectangle.
fn corners(r: [f64; 4]) -> [Px; 4] {
    [(r[0], r[1]), (r[2], r[1]), (r[2], r[3]), (r[0], r[3])]
}

/// Draws the map: cells, hatching, frame, top markers. Returns the plot area (pixels)
/// and the extent (display units).
fn draw_map(
    c: &Canvas,
    area: &DrawingArea<TaggedSvg, Shift>,
    p: &PlanPicture,
    map: &PlanMap,
) -> Result<([f64; 4], [f64; 4])> {
    let fs = p.options.font_size as f64;
    let (x_desc, fx) = axis_label(&map.x.param);
    let (y_desc, fy) = axis_label(&map.y.param);
    let ex: Vec<f64> = map.x.edges.iter().map(|e| finite(e * fx)).collect();
    let ey: Vec<f64> = map.y.edges.iter().map(|e| finite(e * fy)).collect();
    let extent = [ex[0], ex[ex.len() - 1], ey[0], ey[ey.len() - 1]];
    let plot = axes(
        area,
        c,
        fs,
        ((extent[0], extent[1]), (extent[2], extent[3])),
        (&x_desc, &y_desc),
        false,
    )?;
    let px = |x: f64, y: f64| to_px(plot, extent, x, y);
    let range = colour_range(p);
    let nx = map.x.cells();
    for (i, cell) in map.cells.iter().enumerate() {
        let (ix, iy) = (i % nx, i / nx);
        let (a, b) = (px(ex[ix], ey[iy]), px(ex[ix + 1], ey[iy + 1]));
        let fill = match (cell, range) {
            (MapCell::Value(v), Some(range)) => colour_of(*v, range),
            (MapCell::Value(_), None) => viridis(0.5),
            (MapCell::Rejected(r), _) => rejection_style(*r).0,
            (MapCell::Empty, _) => WHITE,
        };
        c.polygon("map-cell", &corners([a.0, b.1, b.0, a.1]), fill, 1.0)?;
    }
    // The hatching of each run of equally rejected cells in a row, as one pattern.
    for iy in 0..map.y.cells() {
        let mut ix = 0;
        while ix < nx {
            let cell = map.cells[iy * nx + ix];
            let run = (ix..nx)
                .take_while(|&j| map.cells[iy * nx + j] == cell)
                .count();
            if let MapCell::Rejected(r) = cell {
                let (a, b) = (px(ex[ix], ey[iy]), px(ex[ix + run], ey[iy + 1]));
                for s in rejection_style(r)
                    .1
                    .segments([a.0, b.1, b.0, a.1], 0.55 * fs)
                {
                    c.polyline("map-hatch", &s, REJECTED_HATCH, 1)?;
                }
            }
            ix += run;
        }
    }
    let mut frame = corners(plot).to_vec();
    frame.push(frame[0]);
    c.polyline("axis", &frame, GRID_FRAME, 1)?;
    draw_map_markers(c, p, map, (fx, fy), &px)?;
    Ok((plot, extent))
}

/// A finite stand-in for an overflowed display value (the largest double).
fn finite(v: f64) -> f64 {
    v.clamp(-f64::MAX, f64::MAX)
}

/// The sampled point, the refinement's arrow and the numbered marker of each top grasp.
fn draw_map_markers(
    c: &Canvas,
    p: &PlanPicture,
    map: &PlanMap,
    (fx, fy): (f64, f64),
    px: &dyn Fn(f64, f64) -> Px,
) -> Result<()> {
    let r = p.result;
    let d = r.dims.len();
    let fs = p.options.font_size as f64;
    let params = p.planner.params();
    let position = |dim: usize| {
        params
            .iter()
            .position(|q| q.kind == r.dims[dim].kind)
            .unwrap_or(0)
    };
    let (ix, iy) = (position(map.x.dim), position(map.y.dim));
    let points: Vec<(Px, Px, bool)> = r
        .top
        .iter()
        .map(|g| {
            let sampled = (
                unwrapped(&map.x.param, r.values[g.sample * d + map.x.dim]),
                unwrapped(&map.y.param, r.values[g.sample * d + map.y.dim]),
            );
            let refined = (
                unwrapped(&map.x.param, g.values[ix]),
                unwrapped(&map.y.param, g.values[iy]),
            );
            // Refinement across the seam of a whole loop: no arrow across the map.
            let seam = [
                (&map.x.param, sampled.0, refined.0),
                (&map.y.param, sampled.1, refined.1),
            ]
            .iter()
            .any(|(q, a, b)| {
                let (lo, hi) = q.span.bounds();
                q.is_loop() && (unit(*b, lo, hi) - unit(*a, lo, hi)).abs() > 0.5
            });
            (
                px(finite(sampled.0 * fx), finite(sampled.1 * fy)),
                px(finite(refined.0 * fx), finite(refined.1 * fy)),
                !seam,
            )
        })
        .collect();
    let radius = 0.72 * fs;
    for &(s, t, arrow) in &points {
        c.circle("top-sample", s, 0.25 * fs, BLACK, false, 2)?;
        let length = (t.0 - s.0).hypot(t.1 - s.1);
        if arrow && length > radius + 0.5 * fs {
            let end = (
                t.0 - (t.0 - s.0) * radius / length,
                t.1 - (t.1 - s.1) * radius / length,
            );
            c.arrow("refine-arrow", s, end, BLACK, 1.5, 0.6 * fs)?;
        }
    }
    for (rank, &(_, t, _)) in points.iter().enumerate().rev() {
        c.circle("top-marker-fill", t, radius, WHITE, true, 1)?;
        c.circle("top-marker", t, radius, BLACK, false, 2)?;
        c.text(
            "top-label",
            &(rank + 1).to_string(),
            t,
            (0.95 * fs) as u32,
            BLACK,
            Anchor::Centre,
        )?;
    }
    Ok(())
}

/// Draws the histogram: the bins coloured by their metric, the top grasps' metrics.
fn draw_histogram(
    c: &Canvas,
    area: &DrawingArea<TaggedSvg, Shift>,
    p: &PlanPicture,
    hist: &PlanHistogram,
) -> Result<([f64; 4], [f64; 4])> {
    let fs = p.options.font_size as f64;
    let (metric, unit_name) = metric_label(p.metric());
    let rank = p.metric();
    let tops: Vec<f64> = p
        .result
        .top
        .iter()
        .map(|g| rank.value(&g.metrics))
        .filter(|v| v.is_finite())
        .collect();
    let mut ends: Vec<f64> = hist.edges.clone();
    ends.extend(&tops);
    let (x0, x1) = if ends.is_empty() {
        (0.0, 1.0)
    } else {
        let (lo, hi) = padded_range(&ends);
        let pad = 0.04 * (0.5 * hi - 0.5 * lo);
        (finite(lo - pad), finite(hi + pad))
    };
    let most = hist.counts.iter().copied().max().unwrap_or(0).max(1);
    let y1 = (most as f64 * 1.18).ceil().max(2.0);
    let extent = [x0, x1, 0.0, y1];
    let plot = axes(
        area,
        c,
        fs,
        ((x0, x1), (0.0, y1)),
        (&format!("{metric} ({unit_name})"), "stable candidates"),
        true,
    )?;
    let px = |x: f64, y: f64| to_px(plot, extent, x, y);
    let span = match (hist.edges.first(), hist.edges.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 1.0),
    };
    for (j, &count) in hist.counts.iter().enumerate() {
        let (lo, hi) = (hist.edges[j], hist.edges[j + 1]);
        let (a, b) = (px(lo, 0.0), px(hi, count as f64));
        let colour = viridis(unit(0.5 * lo + 0.5 * hi, span.0, span.1));
        c.polygon("histogram-bin", &corners([a.0, b.1, b.0, a.1]), colour, 1.0)?;
    }
    if hist.counts.is_empty() {
        c.text(
            "note",
            "no stable candidate",
            (0.5 * (plot[0] + plot[2]), 0.5 * (plot[1] + plot[3])),
            p.options.font_size,
            BLACK,
            Anchor::Centre,
        )?;
    }
    let radius = 0.72 * fs;
    for (rank, g) in p.result.top.iter().enumerate().rev() {
        let v = p.metric().value(&g.metrics);
        if !v.is_finite() {
            continue;
        }
        let x = px(v, 0.0).0;
        let top = plot[1] + radius + 2.0 + (rank % 3) as f64 * 2.1 * radius;
        c.dashed(
            "top-line",
            &[(x, plot[3]), (x, top + radius)],
            BLACK,
            1,
            6,
            4,
        )?;
        c.circle("top-marker-fill", (x, top), radius, WHITE, true, 1)?;
        c.circle("top-marker", (x, top), radius, BLACK, false, 2)?;
        c.text(
            "top-label",
            &(rank + 1).to_string(),
            (x, top),
            (0.95 * fs) as u32,
            BLACK,
            Anchor::Centre,
        )?;
    }
    Ok((plot, extent))
}

/// The horizontal colour bar of the map's metric, with ticks and its unit.
fn draw_colour_bar(
    c: &Canvas,
    p: &PlanPicture,
    (lo, hi): (f64, f64),
    origin: Px,
    width: f64,
) -> Result<()> {
    let fs = p.options.font_size as f64;
    let (metric, unit_name) = metric_label(p.metric());
    c.text(
        "colour-bar-label",
        &format!("{metric} ({unit_name}), L = {} m", fmt_num(p.result.length)),
        (origin.0, origin.1 + 0.9 * fs),
        (fs - 1.0) as u32,
        BLACK,
        Anchor::Left,
    )?;
    let (top, bottom) = (origin.1 + 1.7 * fs, origin.1 + 2.9 * fs);
    let w = width.min(32.0 * fs);
    let steps = 64;
    for j in 0..steps {
        let (a, b) = (
            origin.0 + w * j as f64 / steps as f64,
            origin.0 + w * (j + 1) as f64 / steps as f64,
        );
        let t = (j as f64 + 0.5) / steps as f64;
        c.polygon(
            "colour-bar",
            &corners([a, top, b + 0.3, bottom]),
            viridis(t),
            1.0,
        )?;
    }
    let mut frame = corners([origin.0, top, origin.0 + w, bottom]).to_vec();
    frame.push(frame[0]);
    c.polyline("colour-bar", &frame, GRID_FRAME, 1)?;
    let step = nice_floor((0.5 * hi - 0.5 * lo) / 2.5);
    let first = (lo / step).ceil();
    for i in 0..=12 {
        let v = (first + i as f64) * step;
        if !(v <= hi) || !v.is_finite() {
            break;
        }
        let x = lerp(origin.0, origin.0 + w, unit(v, lo, hi));
        c.polyline(
            "colour-bar",
            &[(x, bottom), (x, bottom + 0.35 * fs)],
            BLACK,
            1,
        )?;
        c.text(
            "colour-bar-label",
            &tick_label(v, step, (lo, hi)),
            (x, bottom + 1.0 * fs),
            (fs - 2.0) as u32,
            BLACK,
            Anchor::Centre,
        )?;
    }
    Ok(())
}

/// The legend rows: stable, each rejection reason that occurs with its count, empty
/// cells, the markers.
fn legend_entries(p: &PlanPicture) -> Vec<LegendEntry> {
    let r = p.result;
    let map = matches!(p.layout, PlanLayout::Map(_));
    let mut e = Vec::new();
    if r.accepted() > 0 {
        let what = if map {
            "stable (coloured by the scale)"
        } else {
            "stable (the histogram)"
        };
        e.push(LegendEntry::new(
            Swatch::Area(viridis(0.7), Hatch::None),
            &format!("{what}: {}", r.accepted()),
        ));
    }
    for reason in Rejection::ALL {
        let count = r.count(reason);
        if count > 0 {
            let (fill, hatch) = rejection_style(reason);
            e.push(LegendEntry::new(
                Swatch::Area(fill, hatch),
                &format!("{}: {count}", reason.code()),
            ));
        }
    }
    if let PlanLayout::Map(m) = &p.layout {
        let empty = m.cells.iter().filter(|c| **c == MapCell::Empty).count();
        if empty > 0 {
            e.push(LegendEntry::new(
                Swatch::Area(WHITE, Hatch::None),
                &format!("cells without a candidate: {empty}"),
            ));
        }
    }
    if !r.top.is_empty() {
        e.push(LegendEntry::new(
            Swatch::Marker,
            &match r.top.len() {
                1 => "1: the top grasp, after refinement".to_string(),
                n => format!("1 … {n}: the top grasps, after refinement"),
            },
        ));
        if map {
            e.push(LegendEntry::new(
                Swatch::Refinement,
                "from the sampled candidate to the refined grasp",
            ));
        }
    }
    if map {
        e.push(LegendEntry::text(&format!(
            "counts are of candidates ({} in all)",
            r.candidates
        )));
    }
    e
}

/// The first `listed` top grasps, a row each, and how many more there are.
fn draw_top_list(c: &Canvas, p: &PlanPicture, origin: Px, listed: usize) -> Result<()> {
    let r = p.result;
    if r.top.is_empty() {
        return Ok(());
    }
    let fs = p.options.font_size as f64;
    let size = (fs - 1.0) as u32;
    let rank = p.metric();
    let (metric, unit_name) = metric_label(rank);
    c.text(
        "top-list",
        &match r.top.len() {
            1 => format!("the top grasp by the {metric} ({unit_name}):"),
            n => format!("the top {n} by the {metric} ({unit_name}):"),
        },
        origin,
        size,
        BLACK,
        Anchor::Left,
    )?;
    for (i, g) in r.top.iter().take(listed).enumerate() {
        let (refined, sampled) = (rank.value(&g.metrics), rank.value(&g.sampled));
        let text = format!(
            "{}.  {}  (candidate {}: {}, refined in {} evaluations)",
            i + 1,
            fmt_num(refined),
            g.sample,
            fmt_num(sampled),
            g.evaluations
        );
        c.text(
            "top-list",
            &text,
            (origin.0 + fs, origin.1 + 1.45 * fs * (i + 1) as f64),
            size,
            BLACK,
            Anchor::Left,
        )?;
    }
    if r.top.len() > listed {
        c.text(
            "top-list",
            &format!(
                "… and {} more (graspstab plan's JSON lists them all)",
                r.top.len() - listed
            ),
            (origin.0 + fs, origin.1 + 1.45 * fs * (listed + 1) as f64),
            size,
            BLACK,
            Anchor::Left,
        )?;
    }
    Ok(())
}

fn root_attributes(p: &PlanPicture, plot: [f64; 4], extent: [f64; 4]) -> String {
    let r: &PlanResult = p.result;
    let rejected: Vec<String> = Rejection::ALL
        .iter()
        .filter(|reason| r.count(**reason) > 0)
        .map(|reason| format!("{}:{}", reason.code(), r.count(*reason)))
        .collect();
    let mut attrs = format!(
        "data-candidates=\"{}\" data-accepted=\"{}\" data-rejected=\"{}\" data-plot-area=\"{} {} {} {}\" data-extent=\"{} {} {} {}\"",
        r.candidates,
        r.accepted(),
        rejected.join(" "),
        plot[0],
        plot[1],
        plot[2],
        plot[3],
        extent[0],
        extent[1],
        extent[2],
        extent[3],
    );
    match &p.layout {
        PlanLayout::Map(m) => attrs.push_str(&format!(
            " data-layout=\"map\" data-cells=\"{} {}\" data-axes=\"{} {}\"",
            m.x.cells(),
            m.y.cells(),
            xml_escape(&m.x.param.kind.key()),
            xml_escape(&m.y.param.kind.key())
        )),
        PlanLayout::Histogram(h) => {
            let counts: Vec<String> = h.counts.iter().map(|c| c.to_string()).collect();
            attrs.push_str(&format!(
                " data-layout=\"histogram\" data-counts=\"{}\"",
                counts.join(" ")
            ));
        }
    }
    attrs
}

/// The drawings of the first top grasps as nested `<svg>` elements in the right column.
fn drawings(p: &PlanPicture, layout: &Layout, k: f64) -> Result<String> {
    let mut out = String::new();
    let (metric, unit_name) = metric_label(p.metric());
    for (i, g) in p.result.top.iter().take(layout.drawings).enumerate() {
        let rank = i + 1;
        let options = DrawOptions {
            width: layout.drawing.0,
            height: layout.drawing.1,
            legend_width: (19.0 * layout.fs).round() as u32,
            font_size: p.options.font_size.saturating_sub(2),
            title: Some(format!(
                "{rank}. {metric} {} {unit_name}",
                fmt_num(p.metric().value(&g.metrics))
            )),
            zoom: Zoom::Auto,
            ..DrawOptions::default()
        };
        let svg = grasp_svg(&g.grasp, Some(&g.analysis), &options).map_err(|e| {
            GraspError::Invalid(format!(
                "plan picture: the drawing of top grasp {rank}: {e}"
            ))
        })?;
        let x = layout.drawings_x();
        let y = layout.title_h + i as f64 * (layout.drawing.1 as f64 + 0.5 * layout.fs);
        out.push_str(&nest(&svg, (x * k, y * k), rank));
        out.push('\n');
    }
    Ok(out)
}

/// `svg` (a document of [`grasp_svg`]) as a nested `<svg>` at `at` (the outer picture's
/// user units), its size in those units, its clip path's id made unique by `rank`.
fn nest(svg: &str, at: Px, rank: usize) -> String {
    let k = SUPERSAMPLE;
    let size = root_size(svg)
        .map(|(w, h)| (w * k, h * k))
        .unwrap_or((0, 0));
    let sized = set_display_size(svg, size)
        .replace("id=\"zoom-clip\"", &format!("id=\"zoom-clip-{rank}\""))
        .replace("url(#zoom-clip)", &format!("url(#zoom-clip-{rank})"));
    let body = sized.strip_prefix("<svg").unwrap_or(&sized);
    format!(
        "<svg class=\"top-grasp\" data-rank=\"{rank}\" x=\"{}\" y=\"{}\"{body}",
        at.0, at.1
    )
}

/// The root element's `width` and `height`.
fn root_size(svg: &str) -> Option<(u32, u32)> {
    let head = &svg[..svg.find('>')?];
    let attr = |key: &str| -> Option<u32> {
        let start = head.find(&format!(" {key}=\""))? + key.len() + 3;
        head[start..].split('"').next()?.parse().ok()
    };
    Some((attr("width")?, attr("height")?))
}
