//! SVG pictures of grasps and of parameter sweeps (feature `draw`), drawn with
//! [plotters](https://docs.rs/plotters)' SVG backend into a `String`; PNG and PDF of them
//! with feature `render` ([`encode_picture`]).
//!
//! * [`grasp_svg`]: the mechanism (palm, links, joints, fingertips), the object surface
//!   near each contact, the contact frames Σ_Lfk, the contact forces on the object, the
//!   centre of mass, gravity and (optionally) the translational stiffness ellipse — like
//!   the grasp pictures of Yamada 2015, Figs 3a-7a.
//! * [`sweep_svg`]: one panel per quantity against a varied parameter, with the
//!   stability boundary marked — like Figs 3c-h. Fill a [`SweepPlot`] yourself, from
//!   analyses with [`SweepPlot::from_analyses`], or by evaluating grasps with [`sweep`].
//! * `PlanPicture` (with feature `plan`): the landscape of a grasp plan — a map of the
//!   ranking metric over two searched outline positions, or a histogram — with the
//!   rejections, the top grasps marked and the best drawn (`graspstab plan --picture`).
//!
//! Every drawn primitive of the grasp picture carries a `class` attribute (`link`,
//! `joint`, `tip`, `force-arrow`, …, listed at [`grasp_svg`]) so that tools and tests can
//! find them, and the root `<svg>` element carries `data-plot-area` (pixels: left, top,
//! right, bottom) and `data-extent` (metres: x_min, x_max, y_min, y_max) so that pixels
//! can be mapped back to metres.
//!
//! ```
//! use graspstab_core::{analyse, draw, examples::yamada_example};
//! let grasp = yamada_example(1, 0.5).unwrap();
//! let analysis = analyse(&grasp, &Default::default()).unwrap();
//! let options = draw::DrawOptions { stiffness: true, ..Default::default() };
//! let svg = draw::grasp_svg(&grasp, Some(&analysis), &options).unwrap();
//! assert_eq!(svg.matches("class=\"link\"").count(), 6); // 2 fingers × 3 links
//! ```
//!
//! # Layers of the module
//!
//! The files are layered: each uses only the helpers of this file (`mod.rs`: options,
//! number formats) and the files above it in this table, never one below it, so there is
//! no import cycle (the test `files_use_only_the_layers_below` checks every `super::`
//! path against this order).
//!
//! | layer | files (in order) | what |
//! |---|---|---|
//! | base | `geometry`, `palette`, `tagged`, `scene`, `sweep` | pixel boxes and intersection tests, colours, the tagging SVG backend, the grasp in metres (and its map to pixels), sweep data |
//! | canvas | `canvas`, `hatch` | tagged primitives in pixels, recording their footprints; hatch patterns |
//! | labels | `labels`, `legend` | placing labels and boxes clear of what is drawn; the legend column |
//! | layers | `stiffness`, `grasp_layers`, `zoom`, `grasp_legend` | the stiffness inset, the grasp's layers, the zoom inset, the grasp's legend rows |
//! | picture | `grasp_picture`, `sweep_picture`, `plan_picture`, `plan_render`, `render` | whole pictures: layout, axes, title, and PNG/PDF |

mod canvas;
mod geometry;
mod grasp_layers;
mod grasp_legend;
mod grasp_picture;
#[cfg(feature = "plan")]
mod hatch;
mod labels;
mod legend;
mod palette;
#[cfg(feature = "plan")]
mod plan_picture;
#[cfg(feature = "plan")]
mod plan_render;
#[cfg(feature = "render")]
mod render;
mod scene;
mod stiffness;
mod sweep;
mod sweep_picture;
mod tagged;
mod zoom;

pub use grasp_picture::grasp_svg;
#[cfg(feature = "plan")]
pub use plan_picture::{
    MapAxis, MapBinning, MapCell, PlanHistogram, PlanLayout, PlanMap, PlanPicture,
    PlanPictureOptions,
};
#[cfg(feature = "render")]
pub use render::{encode_picture, svg_to_pdf, svg_to_png, PictureFormat, PNG_SCALE};
pub use scene::{Bounds, FingerShape, JointShape, Point, Scene};
pub use sweep::{sweep, SweepPanel, SweepPlot, SweepSeries};
pub use sweep_picture::{sweep_svg, sweep_svg_with};

use crate::error::GraspError;

/// Options of [`grasp_svg`].
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let options = draw::DrawOptions { width: 800, height: 560, labels: false, ..Default::default() };
/// let svg = draw::grasp_svg(&yamada_example(5, 0.3).unwrap(), None, &options).unwrap();
/// assert!(svg.contains("width=\"800\""));
/// assert_eq!(svg.matches("class=\"label\"").count(), 0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DrawOptions {
    /// Picture width in pixels (the legend takes [`DrawOptions::legend_width`] of it).
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Width of the legend column at the right (pixels).
    pub legend_width: u32,
    /// Draw the translational stiffness ellipse and the unstable directions (needs the
    /// analysis).
    pub stiffness: bool,
    /// Metres of arrow per newton of contact force; `None`: the largest force is drawn
    /// 0.6 times as long as the largest contact-to-object-origin distance.
    pub force_scale: Option<f64>,
    /// Metres of ellipse semi-axis per N/m of stiffness; `None`: the largest semi-axis is
    /// 0.4 times the largest contact-to-object-origin distance.
    pub stiffness_scale: Option<f64>,
    /// Title; `None`: the grasp name and the verdict ("stable" / "unstable").
    pub title: Option<String>,
    /// Font size of labels in pixels. The title is 1.3 times larger (smaller when it would
    /// not fit the width); the legend's text is 2 px smaller, wrapped to its column, and
    /// smaller still (down to 6 px) when its rows would not fit the picture's height.
    pub font_size: u32,
    /// Write labels (finger names, force magnitudes, frame axes) into the picture.
    pub labels: bool,
    /// When to draw the zoom inset around the object (see [`Zoom`]).
    pub zoom: Zoom,
}

/// When [`grasp_svg`] draws the zoom inset: a framed box in the plot area showing the
/// object region (the object, the contacts with their frames and fingertips, the force
/// arrows, the centre of mass and gravity) magnified, with a scale bar and its
/// magnification, and a dashed box in the overview marking what it magnifies. The labels
/// of the contacts (tip radii, frame axes, forces, gravity) are then written in the
/// inset. The inset takes at most half the plot area's width and height.
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let mut grasp = yamada_example(1, 0.5).unwrap();
/// // Example 1's object spans about 40 % of the picture: no inset by default…
/// let svg = draw::grasp_svg(&grasp, None, &draw::DrawOptions::default()).unwrap();
/// assert!(!svg.contains("class=\"zoom-inset\""));
/// // …one when asked for.
/// let on = draw::DrawOptions { zoom: draw::Zoom::On, ..Default::default() };
/// let svg = draw::grasp_svg(&grasp, None, &on).unwrap();
/// assert_eq!(svg.matches("class=\"zoom-inset\"").count(), 1);
/// assert_eq!(svg.matches("class=\"zoom-force-arrow\"").count(), 2);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Zoom {
    /// Draw the inset when it magnifies the object region at least 2 times (the region
    /// then spans at most a quarter of the plot area's width or height).
    #[default]
    Auto,
    /// Always draw the inset.
    On,
    /// Never draw the inset.
    Off,
}

impl std::str::FromStr for Zoom {
    type Err = String;

    /// `"auto"`, `"on"` or `"off"`.
    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        match s {
            "auto" => Ok(Zoom::Auto),
            "on" => Ok(Zoom::On),
            "off" => Ok(Zoom::Off),
            other => Err(format!("zoom must be auto, on or off (got {other:?})")),
        }
    }
}

impl Default for DrawOptions {
    fn default() -> Self {
        DrawOptions {
            width: 1000,
            height: 680,
            legend_width: 330,
            stiffness: false,
            force_scale: None,
            stiffness_scale: None,
            title: None,
            font_size: 16,
            labels: true,
            zoom: Zoom::Auto,
        }
    }
}

/// Options of [`sweep_svg_with`].
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let plot = draw::sweep("Example 5", "m_o", "kg", vec![0.0, 0.5, 1.0], |m| yamada_example(5, m), &Default::default()).unwrap();
/// let options = draw::PlotOptions { columns: Some(1), ..Default::default() };
/// let svg = draw::sweep_svg_with(&plot, &options).unwrap();
/// // One column of 9 panels, each 320 pixels high, plus the title.
/// assert!(svg.contains("width=\"460\""));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Width of one panel in pixels.
    pub panel_width: u32,
    /// Height of one panel in pixels.
    pub panel_height: u32,
    /// Panels per row; `None`: 2 for up to 4 panels, else 3.
    pub columns: Option<usize>,
    /// Title above all panels; `None`: [`SweepPlot::title`].
    pub title: Option<String>,
    /// Font size of labels in pixels.
    pub font_size: u32,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            panel_width: 460,
            panel_height: 320,
            columns: None,
            title: None,
            font_size: 15,
        }
    }
}

/// Backend pixels per display pixel: pictures are drawn this much larger and shown at
/// their display size through the SVG viewBox, because plotters rounds coordinates to
/// whole pixels.
const SUPERSAMPLE: u32 = 2;

/// Replaces the root element's `width` and `height` (the viewBox is kept).
fn set_display_size(svg: &str, (w, h): (u32, u32)) -> String {
    let Some(end) = svg.find('>') else {
        return svg.to_string();
    };
    let (head, rest) = svg.split_at(end);
    let mut out = String::with_capacity(svg.len());
    let mut replaced = head.to_string();
    for (key, value) in [("width", w), ("height", h)] {
        let pat = format!(" {key}=\"");
        if let Some(i) = replaced.find(&pat) {
            let start = i + pat.len();
            if let Some(len) = replaced[start..].find('"') {
                replaced.replace_range(start..start + len, &value.to_string());
            }
        }
    }
    out.push_str(&replaced);
    out.push_str(rest);
    out
}

/// A plotters failure as a [`GraspError`].
fn draw_error(e: impl std::fmt::Display) -> GraspError {
    GraspError::Invalid(format!("drawing failed: {e}"))
}

/// Escapes text for an XML attribute value.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A "nice" number 1, 2 or 5 × 10^k not above `x` (x > 0).
fn nice_floor(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let nice = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    nice * p
}

/// The length of `v` by `hypot`: finite unless it exceeds the largest f64 (the sum of
/// squares overflows from 1.3e154 on).
fn magnitude(v: &nalgebra::Vector2<f64>) -> f64 {
    v.x.hypot(v.y)
}

/// Formats a number with 4 significant digits, trailing zeros removed, without exponent
/// in [1e-3, 1e5). A value that overflowed is said in words ("over 1.798e308"), never
/// drawn as `inf`; NaN is "undefined".
fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if v.is_nan() {
        "undefined".into()
    } else if v.is_infinite() {
        let max = fmt_num(f64::MAX);
        if v > 0.0 {
            format!("over {max}")
        } else {
            format!("below -{max}")
        }
    } else if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        trim_zeros(&format!("{v:.digits$}")).to_string()
    }
}

/// "10.20" → "10.2", "5.000" → "5"; integers are left alone.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A tick label for `v` on an axis over `range` whose ticks are about `step` apart, in
/// one format per axis: with an exponent on every tick when the axis's largest end lies
/// beyond [1e-3, 1e5) (the mantissa as many decimals as the step needs), else as many
/// decimals as the step needs on every tick; exactly "0" for round-off.
fn tick_label(v: f64, step: f64, range: (f64, f64)) -> String {
    let step = nice_floor(step.abs());
    if !(v.abs() > 1e-6 * step) {
        return "0".into();
    }
    let end = range.0.abs().max(range.1.abs());
    if end.is_finite() && !(1e-3..1e5).contains(&end) {
        let a = v.abs();
        let d = (a.log10().floor() - step.log10().floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.d$e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    let d = (-step.log10().floor()).clamp(0.0, 9.0) as usize;
    format!("{v:.d$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(fmt_num(10.2), "10.2");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(1.424e6), "1.424e6");
        assert_eq!(fmt_num(-0.1539), "-0.1539");
        assert_eq!(tick_label(-1.11e-16, 0.2, (0.0, 1.0)), "0");
        assert_eq!(tick_label(0.2, 0.2, (0.0, 1.0)), "0.2");
        assert_eq!(tick_label(5.0, 2.5, (0.0, 10.0)), "5");
        assert_eq!(tick_label(8e5, 2e5, (0.0, 1e6)), "8e5");
        assert_eq!(tick_label(1.5e-4, 5e-5, (0.0, 3e-4)), "1.5e-4");
        // One format per axis: an axis up to 1.2e5 writes 8e4, not 80000, beside 1.2e5.
        let axis = (0.0, 1.2e5);
        assert_eq!(tick_label(8e4, 2e4, axis), "8e4");
        assert_eq!(tick_label(1.2e5, 2e4, axis), "1.2e5");
        // And an axis up to 0.002 in steps of 5e-4 writes 0.0005 beside 0.0015.
        assert_eq!(tick_label(5e-4, 5e-4, (0.0, 0.002)), "0.0005");
        assert_eq!(fmt_num(f64::INFINITY), "over 1.798e308");
        assert_eq!(fmt_num(f64::NEG_INFINITY), "below -1.798e308");
        assert_eq!(fmt_num(f64::NAN), "undefined");
        let big = nalgebra::Vector2::new(1e308, -1e308);
        assert_eq!(fmt_num(magnitude(&big)), "1.414e308");
        assert!(big.norm().is_infinite()); // what the label said before
    }

    /// The files of the module in layer order (the table in the module doc).
    const LAYERS: [(&str, &str); 19] = [
        ("geometry", include_str!("geometry.rs")),
        ("palette", include_str!("palette.rs")),
        ("tagged", include_str!("tagged.rs")),
        ("scene", include_str!("scene.rs")),
        ("sweep", include_str!("sweep.rs")),
        ("canvas", include_str!("canvas.rs")),
        ("hatch", include_str!("hatch.rs")),
        ("labels", include_str!("labels.rs")),
        ("legend", include_str!("legend.rs")),
        ("stiffness", include_str!("stiffness.rs")),
        ("grasp_layers", include_str!("grasp_layers.rs")),
        ("zoom", include_str!("zoom.rs")),
        ("grasp_legend", include_str!("grasp_legend.rs")),
        ("grasp_picture", include_str!("grasp_picture.rs")),
        ("sweep_picture", include_str!("sweep_picture.rs")),
        ("plan_picture", include_str!("plan_picture.rs")),
        ("plan_render", include_str!("plan_render.rs")),
        ("render", include_str!("render.rs")),
        ("mod", include_str!("mod.rs")),
    ];

    /// The sibling modules a file names through `super::` (`super::x::…` and
    /// `super::{x::…, …}`).
    fn siblings_used(source: &str) -> Vec<&str> {
        let ident = |s: &str| {
            let end = s
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(s.len());
            s[..end].to_string()
        };
        let mut out = Vec::new();
        for (i, _) in source.match_indices("super::") {
            let rest = &source[i + "super::".len()..];
            let names: Vec<String> = match rest.strip_prefix('{') {
                Some(group) => {
                    let group = &group[..group.find('}').unwrap_or(group.len())];
                    group
                        .split(',')
                        .map(|item| item.trim())
                        .filter(|item| item.contains("::"))
                        .map(ident)
                        .collect()
                }
                None if ident(rest).len() < rest.len()
                    && rest[ident(rest).len()..].starts_with("::") =>
                {
                    vec![ident(rest)]
                }
                None => Vec::new(),
            };
            for n in names {
                if let Some((name, _)) = LAYERS.iter().find(|(m, _)| *m == n) {
                    out.push(*name);
                }
            }
        }
        out
    }

    #[test]
    fn files_use_only_the_layers_below() {
        let mut files: Vec<String> =
            std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/src/draw"))
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
        files.sort();
        let mut listed: Vec<String> = LAYERS.iter().map(|(m, _)| format!("{m}.rs")).collect();
        listed.sort();
        assert_eq!(files, listed, "every file of draw/ has its place in LAYERS");
        for (i, (name, source)) in LAYERS.iter().enumerate().take(LAYERS.len() - 1) {
            for used in siblings_used(source) {
                let j = LAYERS.iter().position(|(m, _)| *m == used).unwrap();
                assert!(j < i, "draw/{name}.rs uses {used}, which is not above it");
            }
        }
        // The check sees the forms the files use.
        assert_eq!(
            siblings_used("use super::canvas::{Anchor, Canvas};"),
            ["canvas"]
        );
        assert_eq!(siblings_used("use super::{fmt_num, zoom::plan};"), ["zoom"]);
        assert!(siblings_used("use super::{fmt_num, DrawOptions};").is_empty());
    }
}
