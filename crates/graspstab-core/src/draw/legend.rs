//! The legend column of the grasp picture: a swatch and a text per row.

use plotters::style::{RGBColor, BLACK, WHITE};

use super::canvas::{Anchor, Canvas, Px};
#[cfg(feature = "plan")]
use super::hatch::Hatch;
#[cfg(feature = "plan")]
use super::palette::REJECTED_HATCH;
use super::palette::{MECHANISM, SLIDER_FILL, TIP_FILL, WARNING};
use crate::error::Result;

/// What a legend row shows left of its text.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Swatch {
    /// A line of a colour and width.
    Line(RGBColor, u32),
    /// A line of a given pixel length (a scale bar).
    ScaledLine(RGBColor, u32, f64),
    /// A dashed warning line.
    Dashed(RGBColor),
    /// An arrow of a colour and shaft width.
    Arrow(RGBColor, f64),
    /// An arrow of a given pixel length (a scale bar).
    ScaledArrow(RGBColor, f64, f64),
    /// A revolute joint.
    Joint,
    /// A prismatic slider.
    Slider,
    /// A fingertip.
    Tip,
    /// The centre-of-mass symbol.
    Com,
    #[cfg(feature = "plan")]
    /// A filled box with a hatch pattern (a region of the plan map).
    Area(RGBColor, Hatch),
    #[cfg(feature = "plan")]
    /// A numbered marker: a white disc with a black ring (a top grasp of a plan).
    Marker,
    #[cfg(feature = "plan")]
    /// A small ring, an arrow and a marker: from a sampled candidate to its refinement.
    Refinement,
}

/// One legend row.
#[derive(Clone, Debug)]
pub(crate) struct LegendEntry {
    swatch: Option<Swatch>,
    text: String,
    warning: bool,
}

impl LegendEntry {
    pub(crate) fn new(swatch: Swatch, text: &str) -> Self {
        LegendEntry {
            swatch: Some(swatch),
            text: text.into(),
            warning: false,
        }
    }

    pub(crate) fn text(text: &str) -> Self {
        LegendEntry {
            swatch: None,
            text: text.into(),
            warning: false,
        }
    }

    /// A text row, in the warning colour when `warning`.
    pub(crate) fn warn(text: &str, warning: bool) -> Self {
        LegendEntry {
            swatch: None,
            text: text.into(),
            warning,
        }
    }
}

/// Draws the rows from `origin` downwards in a column `width` pixels wide.
pub(crate) fn draw_legend(
    c: &Canvas,
    origin: Px,
    width: f64,
    font_size: u32,
    entries: &[LegendEntry],
) -> Result<()> {
    let row = 1.65 * font_size as f64;
    // Scale bars may be longer than the usual swatch.
    let swatch_w = entries
        .iter()
        .filter_map(|e| match e.swatch {
            Some(Swatch::ScaledLine(_, _, l)) | Some(Swatch::ScaledArrow(_, _, l)) => Some(l),
            _ => None,
        })
        .fold(36.0, f64::max)
        .min(0.45 * width);
    let fs = font_size.saturating_sub(2).max(6);
    for (i, e) in entries.iter().enumerate() {
        let y = origin.1 + row * (i as f64 + 0.5);
        let x = origin.0;
        let text_x = match e.swatch {
            Some(s) => {
                draw_swatch(c, s, (x, y), swatch_w)?;
                x + swatch_w + 10.0
            }
            None => x,
        };
        let colour = if e.warning { WARNING } else { BLACK };
        if !e.text.is_empty() {
            c.text("legend", &e.text, (text_x, y), fs, colour, Anchor::Left)?;
        }
    }
    Ok(())
}

fn draw_swatch(c: &Canvas, s: Swatch, at: Px, w: f64) -> Result<()> {
    let (x, y) = at;
    match s {
        Swatch::Line(colour, width) => c.polyline("legend", &[(x, y), (x + w, y)], colour, width),
        Swatch::ScaledLine(colour, width, len) => {
            let len = len.min(w);
            c.polyline("legend", &[(x, y), (x + len, y)], colour, width)?;
            for e in [x, x + len] {
                c.polyline("legend", &[(e, y - 5.0), (e, y + 5.0)], colour, width)?;
            }
            Ok(())
        }
        Swatch::Dashed(colour) => c.dashed("legend", &[(x, y), (x + w, y)], colour, 3, 8, 5),
        Swatch::Arrow(colour, width) => c.arrow("legend", (x, y), (x + w, y), colour, width, 10.0),
        Swatch::ScaledArrow(colour, width, len) => {
            c.arrow("legend", (x, y), (x + len.min(w), y), colour, width, 12.0)
        }
        Swatch::Joint => {
            let p = (x + 0.5 * w, y);
            c.polyline("legend", &[(x, y), (x + w, y)], MECHANISM, 4)?;
            c.circle("legend", p, 7.0, WHITE, true, 1)?;
            c.circle("legend", p, 7.0, BLACK, false, 2)
        }
        Swatch::Slider => {
            let r = [
                (x + 4.0, y - 6.0),
                (x + w - 4.0, y - 6.0),
                (x + w - 4.0, y + 6.0),
                (x + 4.0, y + 6.0),
            ];
            c.polygon("legend", &r, SLIDER_FILL, 1.0)?;
            let mut closed = r.to_vec();
            closed.push(r[0]);
            c.polyline("legend", &closed, BLACK, 2)
        }
        Swatch::Tip => {
            let p = (x + 0.5 * w, y);
            c.circle("legend", p, 8.0, TIP_FILL, true, 1)?;
            c.circle("legend", p, 8.0, MECHANISM, false, 2)
        }
        Swatch::Com => c.com_symbol("legend", (x + 0.5 * w, y), 7.0),
        #[cfg(feature = "plan")]
        Swatch::Area(fill, hatch) => {
            let r = [x + 2.0, y - 8.0, x + w - 2.0, y + 8.0];
            let corners = [(r[0], r[1]), (r[2], r[1]), (r[2], r[3]), (r[0], r[3])];
            c.polygon("legend", &corners, fill, 1.0)?;
            for s in hatch.segments(r, 6.0) {
                c.polyline("legend", &s, REJECTED_HATCH, 1)?;
            }
            let mut closed = corners.to_vec();
            closed.push(corners[0]);
            c.polyline("legend", &closed, REJECTED_HATCH, 1)
        }
        #[cfg(feature = "plan")]
        Swatch::Marker => {
            let p = (x + 0.5 * w, y);
            c.circle("legend", p, 8.0, WHITE, true, 1)?;
            c.circle("legend", p, 8.0, BLACK, false, 2)
        }
        #[cfg(feature = "plan")]
        Swatch::Refinement => {
            c.circle("legend", (x + 3.0, y), 3.0, BLACK, false, 1)?;
            c.arrow("legend", (x + 7.0, y), (x + w - 9.0, y), BLACK, 1.5, 6.0)?;
            c.circle("legend", (x + w - 5.0, y), 5.0, WHITE, true, 1)?;
            c.circle("legend", (x + w - 5.0, y), 5.0, BLACK, false, 2)
        }
    }
}
