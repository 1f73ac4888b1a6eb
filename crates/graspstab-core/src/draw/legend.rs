//! The legend column of the grasp picture: a swatch and a text per row.

use plotters::style::{RGBColor, BLACK, WHITE};

use super::canvas::{Anchor, Canvas};
use super::geometry::{Px, WIDE_EM};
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
    /// A flat ellipse with its axes and a cross at its centre (the stiffness ellipse).
    Ellipse(RGBColor),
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

/// Draws the rows from `origin` downwards in a column `width` pixels wide, one line per
/// row, `1.65 font_size` apart, the texts `font_size - 2` px.
#[cfg(feature = "plan")]
pub(crate) fn draw_legend(
    c: &Canvas,
    origin: Px,
    width: f64,
    font_size: u32,
    entries: &[LegendEntry],
) -> Result<()> {
    let fs = font_size.saturating_sub(2).max(6);
    let lines: Vec<Vec<String>> = entries.iter().map(|e| vec![e.text.clone()]).collect();
    let rows = Rows {
        fs,
        row: 1.65 * font_size as f64,
        line: 0.0,
        lines,
    };
    draw_rows(c, origin, width, &rows, entries)
}

/// The smallest text size [`draw_legend_within`] shrinks to (pixels).
const MIN_FONT: u32 = 6;

/// Room kept for a swatch: rows are at least this high (pixels), so that the swatches
/// (at most 18 px high) never meet.
const MIN_ROW: f64 = 20.0;

/// Draws the rows from `origin` downwards within `width` × `height` pixels: texts of
/// `font_size - 2` px wrapped at spaces to the column's width (by the upper estimate of a
/// glyph's width, [`WIDE_EM`]), and when the rows are then higher than `height`, in
/// smaller fonts (down to [`MIN_FONT`] px) until they fit. Returns the text size used.
pub(crate) fn draw_legend_within(
    c: &Canvas,
    origin: Px,
    (width, height): (f64, f64),
    font_size: u32,
    entries: &[LegendEntry],
) -> Result<u32> {
    let swatch_w = swatch_width(entries, width);
    let mut fs = font_size.saturating_sub(2).max(MIN_FONT);
    loop {
        let rows = wrapped_rows(entries, fs, width - swatch_w - SWATCH_GAP);
        if rows.height() <= height || fs <= MIN_FONT {
            draw_rows(c, origin, width, &rows, entries)?;
            return Ok(fs);
        }
        fs -= 1;
    }
}

/// Pixels between a swatch and its text.
const SWATCH_GAP: f64 = 10.0;

/// The laid-out rows: text size, the distance of one entry's first line from the
/// previous entry's last, the distance of its further lines, and each entry's lines.
struct Rows {
    fs: u32,
    row: f64,
    line: f64,
    lines: Vec<Vec<String>>,
}

impl Rows {
    fn height(&self) -> f64 {
        self.lines
            .iter()
            .map(|l| self.row + self.line * l.len().saturating_sub(1) as f64)
            .sum()
    }
}

/// The entries' texts in `fs` px wrapped to `room` pixels (a text row with no swatch has
/// the swatch's room too).
fn wrapped_rows(entries: &[LegendEntry], fs: u32, room: f64) -> Rows {
    let per_char = WIDE_EM * fs as f64;
    let lines = entries
        .iter()
        .map(|e| {
            let room = if e.swatch.is_some() {
                room
            } else {
                room + SWATCH_GAP
            };
            wrap(&e.text, ((room / per_char).floor() as usize).max(1))
        })
        .collect();
    Rows {
        fs,
        row: (1.65 * (fs + 2) as f64).max(MIN_ROW),
        line: 1.2 * fs as f64,
        lines,
    }
}

/// `text` in lines of at most `max` characters, broken at spaces (a longer word is cut).
fn wrap(text: &str, max: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        let len = line.chars().count();
        if len > 0 && len + 1 + word.len() <= max {
            line.push(' ');
            line.extend(word);
            continue;
        }
        if len > 0 {
            lines.push(std::mem::take(&mut line));
        }
        while word.len() > max {
            lines.push(word.drain(..max).collect());
        }
        line = word.into_iter().collect();
    }
    lines.push(line);
    lines
}

/// The width of the swatch column: 36 px, or a longer scale bar, at most 0.45 `width`.
fn swatch_width(entries: &[LegendEntry], width: f64) -> f64 {
    entries
        .iter()
        .filter_map(|e| match e.swatch {
            Some(Swatch::ScaledLine(_, _, l)) | Some(Swatch::ScaledArrow(_, _, l)) => Some(l),
            _ => None,
        })
        .fold(36.0, f64::max)
        .min(0.45 * width)
}

fn draw_rows(
    c: &Canvas,
    origin: Px,
    width: f64,
    rows: &Rows,
    entries: &[LegendEntry],
) -> Result<()> {
    // Scale bars may be longer than the usual swatch.
    let swatch_w = swatch_width(entries, width);
    let mut y = origin.1 + 0.5 * rows.row;
    for (e, lines) in entries.iter().zip(&rows.lines) {
        let x = origin.0;
        let text_x = match e.swatch {
            Some(s) => {
                draw_swatch(c, s, (x, y), swatch_w)?;
                x + swatch_w + SWATCH_GAP
            }
            None => x,
        };
        let colour = if e.warning { WARNING } else { BLACK };
        for (i, text) in lines.iter().enumerate() {
            if i > 0 {
                y += rows.line;
            }
            if !text.is_empty() {
                c.text("legend", text, (text_x, y), rows.fs, colour, Anchor::Left)?;
            }
        }
        y += rows.row;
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
        Swatch::Ellipse(colour) => {
            let (cx, a, b) = (x + 0.5 * w, 0.45 * w, 6.0);
            let ring: Vec<Px> = (0..=32)
                .map(|j| {
                    let t = std::f64::consts::TAU * j as f64 / 32.0;
                    (cx + a * t.cos(), y + b * t.sin())
                })
                .collect();
            c.polyline("legend", &ring, colour, 2)?;
            c.polyline("legend", &[(cx - a, y), (cx + a, y)], colour, 1)?;
            c.polyline("legend", &[(cx - 4.0, y), (cx + 4.0, y)], BLACK, 2)?;
            c.polyline("legend", &[(cx, y - 4.0), (cx, y + 4.0)], BLACK, 2)
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texts_wrap_at_spaces() {
        assert_eq!(
            wrap("object mass m_o = 0.5 kg", 12),
            ["object mass", "m_o = 0.5 kg"]
        );
        assert_eq!(wrap("abcdefgh", 3), ["abc", "def", "gh"]);
        assert_eq!(wrap("", 5), [""]);
        assert!(wrap("a bb ccc dddd eeeee", 6)
            .iter()
            .all(|l| l.chars().count() <= 6));
    }
}
