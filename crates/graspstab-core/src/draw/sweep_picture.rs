//! Sweep plots: one panel per quantity against the varied parameter (Yamada 2015,
//! Figs 3c-h), with a zero line, the unstable range shaded and the samples that were not
//! evaluated hatched.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::palette::{GRID_BOLD, GRID_LIGHT, INVALID_FILL, INVALID_HATCH, SERIES, WARNING};
use super::sweep::{SweepPanel, SweepPlot};
use super::tagged::{apply_tags, TaggedSvg, Tagger};
use super::{
    draw_error, fmt_num, set_display_size, tick_label, xml_escape, PlotOptions, SUPERSAMPLE,
};
use crate::error::{GraspError, Result};

/// [`sweep_svg_with`] with the default [`PlotOptions`].
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let masses: Vec<f64> = (0..=20).map(|i| 0.05 * i as f64).collect();
/// let plot = draw::sweep("Example 3", "m_o", "kg", masses, |m| yamada_example(3, m), &Default::default()).unwrap();
/// let svg = draw::sweep_svg(&plot).unwrap();
/// assert_eq!(svg.matches("class=\"panel-title\"").count(), plot.panels.len());
/// assert_eq!(svg.matches("class=\"stability-boundary\"").count() > 0, true); // unstable near 0.93 kg
/// ```
pub fn sweep_svg(plot: &SweepPlot) -> Result<String> {
    sweep_svg_with(plot, &PlotOptions::default())
}

/// Draws every panel of `plot` in a grid: the curves against the parameter, the zero
/// line (class `zero-line`), the samples where the grasp is unstable shaded (class
/// `unstable-range`) and each stability boundary as a vertical dashed line (class
/// `stability-boundary`, at the zero crossing of the quantity that changes sign there,
/// interpolated linearly). Curves have class `series`, panel titles `panel-title`; a sample
/// whose neighbours have no value is a dot (class `series-marker`), so a one-sample plot
/// shows its values. Samples that were not evaluated (no verdict, or a reason in
/// [`SweepPlot::failures`]) are grey and hatched (classes `invalid-range`,
/// `invalid-hatch`), and a line under the subtitle (class `invalid-legend`) says how many
/// and why the first failed.
///
/// Errors when the plot is inconsistent ([`SweepPlot::check`]) or has no panels.
pub fn sweep_svg_with(plot: &SweepPlot, options: &PlotOptions) -> Result<String> {
    plot.check()?;
    if options.font_size < 6 || options.panel_width < 160 || options.panel_height < 120 {
        return Err(GraspError::Invalid(format!(
            "sweep plot: panels of {}×{} pixels with {} px fonts are too small to read",
            options.panel_width, options.panel_height, options.font_size
        )));
    }
    let nominal = (options.panel_width, options.panel_height);
    // Drawn at SUPERSAMPLE times the size (plotters rounds to whole pixels) and shown
    // at the nominal size through the viewBox, so curves are smooth.
    let options = &PlotOptions {
        panel_width: SUPERSAMPLE * options.panel_width,
        panel_height: SUPERSAMPLE * options.panel_height,
        font_size: SUPERSAMPLE * options.font_size,
        ..options.clone()
    };
    if plot.panels.is_empty() {
        return Err(GraspError::Invalid("sweep plot: no panels to draw".into()));
    }
    let n = plot.panels.len();
    let cols = options
        .columns
        .unwrap_or(if n <= 4 { 2 } else { 3 })
        .clamp(1, n);
    let rows = n.div_ceil(cols);
    let invalid_note = invalid_legend(plot);
    let note_h = if invalid_note.is_some() {
        (1.4 * options.font_size as f64) as u32
    } else {
        0
    };
    let title_h = 3 * options.font_size + 8 * SUPERSAMPLE + note_h;
    let width = options.panel_width * cols as u32;
    let height = options.panel_height * rows as u32 + title_h;
    let boundaries = boundaries(plot);
    let shading = Shading {
        unstable: if plot.stable.is_empty() {
            Vec::new()
        } else {
            unstable_ranges(plot)
        },
        invalid: invalid_ranges(plot),
    };

    let tagger = Tagger::default();
    let mut buf = String::new();
    {
        let root = TaggedSvg::new(&mut buf, (width, height), tagger.clone()).into_drawing_area();
        tagger.set(None);
        root.fill(&WHITE).map_err(draw_error)?;
        let (top, body) = root.split_vertically(title_h);
        let title = options.title.clone().unwrap_or_else(|| plot.title.clone());
        tagger.set(Some("title"));
        let (tw, _) = top.dim_in_pixel();
        let centre = |size: f64| {
            ("sans-serif", size)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Center))
        };
        let fs = options.font_size as f64;
        top.draw(&Text::new(
            title,
            (tw as i32 / 2, (0.9 * fs) as i32),
            centre(1.3 * fs),
        ))
        .map_err(draw_error)?;
        tagger.set(Some("subtitle"));
        top.draw(&Text::new(
            subtitle(plot, &boundaries),
            (tw as i32 / 2, (2.2 * fs) as i32),
            centre(0.95 * fs),
        ))
        .map_err(draw_error)?;
        if let Some(note) = &invalid_note {
            let y = (3.4 * fs) as i32;
            let (sw, sh) = ((2.2 * fs) as i32, (0.9 * fs) as i32);
            let (text_w, _) = top
                .estimate_text_size(note, &TextStyle::from(("sans-serif", 0.9 * fs).into_font()))
                .map_err(draw_error)?;
            let x = (tw as i32 - sw - (0.5 * fs) as i32 - text_w as i32) / 2;
            tagger.set(Some("invalid-legend"));
            top.draw(&Rectangle::new(
                [(x, y - sh / 2), (x + sw, y + sh / 2)],
                INVALID_FILL.filled(),
            ))
            .map_err(draw_error)?;
            for j in 0..4 {
                let x0 = x + j * sw / 4;
                top.draw(&PathElement::new(
                    vec![(x0, y + sh / 2), (x0 + sw / 4, y - sh / 2)],
                    INVALID_HATCH.stroke_width(SUPERSAMPLE),
                ))
                .map_err(draw_error)?;
            }
            top.draw(&Text::new(
                note.clone(),
                (x + sw + (0.5 * fs) as i32, y),
                ("sans-serif", 0.9 * fs)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(draw_error)?;
        }
        let areas = body.split_evenly((rows, cols));
        for (panel, area) in plot.panels.iter().zip(&areas) {
            draw_panel(area, &tagger, plot, panel, &shading, &boundaries, options)?;
        }
        root.present().map_err(draw_error)?;
    }
    let attrs = root_attributes(plot, n, &boundaries);
    let svg = apply_tags(&buf, &tagger.take(), &attrs, None)?;
    let shown = (
        nominal.0 * cols as u32,
        (nominal.1 * rows as u32) + title_h / SUPERSAMPLE,
    );
    Ok(set_display_size(&svg, shown))
}

fn root_attributes(plot: &SweepPlot, n: usize, boundaries: &[f64]) -> String {
    format!(
        "data-parameter=\"{}\" data-panels=\"{}\" data-boundaries=\"{}\"",
        xml_escape(&plot.parameter),
        n,
        boundaries
            .iter()
            .map(|b| format!("{b}"))
            .collect::<Vec<_>>()
            .join(" ")
    )
}

/// What the shading and the dashed lines mean, with the boundary values.
fn subtitle(plot: &SweepPlot, boundaries: &[f64]) -> String {
    let unit = if plot.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", plot.unit)
    };
    if plot.stable.is_empty() {
        return String::new();
    }
    let evaluated: Vec<bool> = plot.stable.iter().flatten().copied().collect();
    let everywhere = if evaluated.len() == plot.stable.len() {
        "over the whole range"
    } else {
        "wherever evaluated"
    };
    if boundaries.is_empty() {
        return match (evaluated.iter().all(|s| *s), evaluated.iter().all(|s| !*s)) {
            (true, _) => format!("stable {everywhere}"),
            (_, true) => format!("unstable {everywhere} (shaded)"),
            _ => String::new(),
        };
    }
    let at: Vec<String> = boundaries
        .iter()
        .map(|b| format!("{} = {}{unit}", plot.parameter, fmt_num(*b)))
        .collect();
    format!(
        "shaded: unstable; dashed red: stability boundary at ≈ {} (interpolated between grid points; `graspstab boundary` bisects it)",
        at.join(", ")
    )
}

/// Parameter values where the verdict changes: at the interpolated zero crossing of a
/// stability quantity between the two samples, else half-way.
fn boundaries(plot: &SweepPlot) -> Vec<f64> {
    pair_boundaries(plot).into_iter().flatten().collect()
}

/// For each i ≥ 1, the boundary between samples i − 1 and i when both were evaluated and
/// their verdicts differ (index 0 is always `None`).
fn pair_boundaries(plot: &SweepPlot) -> Vec<Option<f64>> {
    let mut out = vec![None; plot.stable.len()];
    for (i, slot) in out.iter_mut().enumerate().skip(1) {
        let (Some(a), Some(b)) = (plot.stable[i - 1], plot.stable[i]) else {
            continue;
        };
        if a == b {
            continue;
        }
        let (x0, x1) = (plot.values[i - 1], plot.values[i]);
        let crossing = plot
            .panels
            .iter()
            .filter(|p| p.stability)
            .flat_map(|p| &p.series)
            .filter_map(|s| {
                let (y0, y1) = (s.values[i - 1], s.values[i]);
                let changes = (y0 > 0.0) != (y1 > 0.0);
                (changes && y0.is_finite() && y1.is_finite() && y0 != y1)
                    .then(|| x0 + (x1 - x0) * y0 / (y0 - y1))
            })
            .next();
        *slot = Some(crossing.unwrap_or(0.5 * (x0 + x1)));
    }
    out
}

/// The samples that were not evaluated: no verdict, or a failure reason.
fn invalid_samples(plot: &SweepPlot) -> Vec<bool> {
    (0..plot.values.len())
        .map(|i| {
            matches!(plot.stable.get(i), Some(None))
                || matches!(plot.failures.get(i), Some(Some(_)))
        })
        .collect()
}

/// The parameter range each sample stands for: from the boundary (or the midpoint) with
/// the previous sample to the one with the next, the ends of the sweep at the ends.
fn sample_bands(plot: &SweepPlot) -> Vec<(f64, f64)> {
    let v = &plot.values;
    let n = v.len();
    let pairs = pair_boundaries(plot);
    let edge = |i: usize| {
        pairs
            .get(i)
            .copied()
            .flatten()
            .unwrap_or(0.5 * (v[i - 1] + v[i]))
    };
    (0..n)
        .map(|i| {
            let lo = if i == 0 { v[0] } else { edge(i) };
            let hi = if i + 1 == n { v[n - 1] } else { edge(i + 1) };
            (lo, hi)
        })
        .collect()
}

/// The union of the bands of the samples where `pick` holds, as ordered ranges.
fn ranges_where(bands: &[(f64, f64)], pick: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut previous = false;
    for (i, &(lo, hi)) in bands.iter().enumerate() {
        let picked = pick(i);
        match out.last_mut() {
            Some(last) if picked && previous => last.1 = hi,
            _ if picked => out.push((lo, hi)),
            _ => {}
        }
        previous = picked;
    }
    out
}

/// The parameter ranges where the grasp is unstable, bounded by the stability boundaries,
/// by the samples that were not evaluated, or by the ends of the sweep.
fn unstable_ranges(plot: &SweepPlot) -> Vec<(f64, f64)> {
    ranges_where(&sample_bands(plot), |i| plot.stable[i] == Some(false))
}

/// The parameter ranges of the samples that were not evaluated (hatched).
fn invalid_ranges(plot: &SweepPlot) -> Vec<(f64, f64)> {
    let invalid = invalid_samples(plot);
    ranges_where(&sample_bands(plot), |i| invalid[i])
}

/// The legend line of the hatched samples: how many, and why the first one failed.
fn invalid_legend(plot: &SweepPlot) -> Option<String> {
    let invalid = invalid_samples(plot);
    let count = invalid.iter().filter(|b| **b).count();
    if count == 0 {
        return None;
    }
    let first = invalid.iter().position(|b| *b)?;
    let at = format!("{} = {}", plot.parameter, fmt_num(plot.values[first]));
    let reason = plot
        .failures
        .get(first)
        .cloned()
        .flatten()
        .map(|r| format!(": {}", shorten(&r, 110)))
        .unwrap_or_default();
    Some(format!(
        "hatched: not evaluated at {count} of {} points (first at {at}{reason})",
        plot.values.len()
    ))
}

/// `text` cut to at most `max` characters, with an ellipsis when cut.
fn shorten(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let cut: String = text.chars().take(max.saturating_sub(1)).collect();
        format!("{cut}…")
    }
}

/// The vertical range of a panel: its finite values padded by 8 %, including zero when
/// it is within one data span (so a distant zero does not flatten the trend).
fn y_range(panel: &SweepPanel) -> (f64, f64) {
    let finite = panel
        .series
        .iter()
        .flat_map(|s| &s.values)
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(*v), h.max(*v))
    });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if (lo > 0.0 && lo <= span) || (hi < 0.0 && -hi <= span) {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.08 * span
    } else {
        0.1 * lo.abs().max(1e-9)
    };
    (lo - pad, hi + pad)
}

fn draw_panel<DB>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    tagger: &Tagger,
    plot: &SweepPlot,
    panel: &SweepPanel,
    shading: &Shading,
    boundaries: &[f64],
    options: &PlotOptions,
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let fs = options.font_size;
    let k = SUPERSAMPLE;
    let font = "sans-serif";
    let (x_lo, x_hi) = plot
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    let (x_lo, x_hi) = if x_hi > x_lo {
        (x_lo, x_hi)
    } else {
        (x_lo - 0.5, x_lo + 0.5)
    };
    let (y_lo, y_hi) = y_range(panel);
    let caption = match (panel.stability, y_lo > 0.0, y_hi < 0.0) {
        (true, true, _) => format!("{}: > 0 throughout", panel.title),
        (true, _, true) => format!("{}: < 0 throughout", panel.title),
        _ => panel.title.clone(),
    };
    tagger.set(Some("panel-title"));
    let mut chart = ChartBuilder::on(area)
        .margin(8 * k)
        .margin_right(16 * k)
        .caption(&caption, (font, fs))
        .x_label_area_size(2 * fs + 12 * k)
        .y_label_area_size(4 * fs + 12 * k)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(draw_error)?;
    let x_desc = if plot.unit.is_empty() {
        plot.parameter.clone()
    } else {
        format!("{} ({})", plot.parameter, plot.unit)
    };
    tagger.set(Some("axis"));
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(panel.unit.clone())
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick_label(*v, (x_hi - x_lo) / 6.0, (x_lo, x_hi)))
        .y_label_formatter(&|v| tick_label(*v, (y_hi - y_lo) / 6.0, (y_lo, y_hi)))
        .label_style((font, fs - 3))
        .axis_desc_style((font, fs - 2))
        .bold_line_style(GRID_BOLD.stroke_width(k))
        .light_line_style(GRID_LIGHT.stroke_width(k))
        .axis_style(BLACK.stroke_width(k))
        .set_tick_mark_size(LabelAreaPosition::Left, 5 * k as i32)
        .set_tick_mark_size(LabelAreaPosition::Bottom, 5 * k as i32)
        .max_light_lines(4)
        .draw()
        .map_err(draw_error)?;
    tagger.set(Some("unstable-range"));
    for &(a, b) in &shading.unstable {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, y_lo), (b, y_hi)],
                WARNING.mix(0.10).filled(),
            )))
            .map_err(draw_error)?;
    }
    for &(a, b) in &shading.invalid {
        tagger.set(Some("invalid-range"));
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, y_lo), (b, y_hi)],
                INVALID_FILL.filled(),
            )))
            .map_err(draw_error)?;
        tagger.set(Some("invalid-hatch"));
        let hatch = hatch_lines((a, b), (x_lo, x_hi), (y_lo, y_hi));
        chart
            .draw_series(
                hatch
                    .into_iter()
                    .map(|l| PathElement::new(l.to_vec(), INVALID_HATCH.stroke_width(k))),
            )
            .map_err(draw_error)?;
    }
    if y_lo < 0.0 && y_hi > 0.0 {
        tagger.set(Some("zero-line"));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x_lo, 0.0), (x_hi, 0.0)],
                BLACK.stroke_width(k),
            )))
            .map_err(draw_error)?;
    }
    tagger.set(Some("stability-boundary"));
    for &x in boundaries {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                vec![(x, y_lo), (x, y_hi)],
                6 * k,
                4 * k,
                WARNING.stroke_width(2 * k),
            )))
            .map_err(draw_error)?;
    }
    let labelled = panel.series.len() > 1;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = SERIES[i % SERIES.len()];
        let segments = finite_runs(&plot.values, &s.values);
        // A sample with no finite neighbour is a marker: a line needs two points.
        tagger.set(Some("series-marker"));
        for seg in segments.iter().filter(|seg| seg.len() == 1) {
            chart
                .draw_series(std::iter::once(Circle::new(
                    seg[0],
                    (0.3 * fs as f64).max(3.0) as u32,
                    colour.filled(),
                )))
                .map_err(draw_error)?;
        }
        tagger.set(Some("series"));
        for (j, seg) in segments.into_iter().enumerate() {
            let anno = chart
                .draw_series(std::iter::once(PathElement::new(
                    seg,
                    colour.stroke_width(2 * k),
                )))
                .map_err(draw_error)?;
            if labelled && j == 0 {
                anno.label(s.name.clone()).legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 18 * k as i32, y)],
                        colour.stroke_width(2 * k),
                    )
                });
            }
        }
    }
    if labelled {
        tagger.set(Some("legend"));
        chart
            .configure_series_labels()
            .label_font((font, fs - 3))
            .legend_area_size(26 * k)
            .margin(6 * k)
            .background_style(WHITE.mix(0.85))
            .border_style(GRID_BOLD.stroke_width(k))
            .position(legend_corner(plot, panel, (x_lo, x_hi), (y_lo, y_hi)))
            .draw()
            .map_err(draw_error)?;
    }
    Ok(())
}

/// The corner of the panel with the fewest samples under a legend box.
fn legend_corner(
    plot: &SweepPlot,
    panel: &SweepPanel,
    x: (f64, f64),
    y: (f64, f64),
) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let covered = |right: bool, upper: bool| {
        panel
            .series
            .iter()
            .flat_map(|s| plot.values.iter().zip(&s.values))
            .filter(|(vx, vy)| {
                let fx = (*vx - x.0) / (x.1 - x.0);
                let fy = (*vy - y.0) / (y.1 - y.0);
                let in_x = if right { fx > 0.65 } else { fx < 0.35 };
                let in_y = if upper { fy > 0.75 } else { fy < 0.25 };
                in_x && in_y
            })
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|(_, r, u)| covered(*r, *u))
        .map(|(p, _, _)| p)
        .unwrap_or(SeriesLabelPosition::UpperRight)
}

/// The runs of consecutive finite samples as polylines.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (a, b) in x.iter().zip(y) {
        if b.is_finite() {
            current.push((*a, *b));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// The shaded parameter ranges of every panel.
struct Shading {
    /// Unstable samples (light red).
    unstable: Vec<(f64, f64)>,
    /// Samples that were not evaluated (grey, hatched).
    invalid: Vec<(f64, f64)>,
}

/// Slanted hatch lines over the band `x` (data units) of a panel spanning `xs` × `ys`:
/// 40 lines across the panel's width, each rising over the full height while moving
/// 0.6 of the width (about 45° in a panel of the default aspect).
fn hatch_lines(x: (f64, f64), xs: (f64, f64), ys: (f64, f64)) -> Vec<[(f64, f64); 2]> {
    let step = (xs.1 - xs.0) / 40.0;
    if !(step > 0.0) || !(x.1 > x.0) {
        return Vec::new();
    }
    let slant = 0.6 * (xs.1 - xs.0);
    let mut out = Vec::new();
    // Lines start at x0 on the bottom and end at x0 + slant on the top, clipped to x.
    let first = ((x.0 - slant - xs.0) / step).floor() as i64;
    let last = ((x.1 - xs.0) / step).ceil() as i64;
    for j in first..=last {
        let x0 = xs.0 + j as f64 * step;
        let t0 = ((x.0 - x0) / slant).max(0.0);
        let t1 = ((x.1 - x0) / slant).min(1.0);
        if t1 > t0 {
            let at = |t: f64| (x0 + t * slant, ys.0 + t * (ys.1 - ys.0));
            out.push([at(t0), at(t1)]);
        }
    }
    out
}
