//! Tagged drawing primitives in pixel coordinates on top of a plotters drawing area.
//!
//! Every primitive takes the `class` it is written with (see [`super::tagged`]) and
//! coordinates and sizes in display pixels as `f64`; they are multiplied by the canvas
//! scale `k` (the drawing is made `k` times larger and shown at display size through the
//! SVG viewBox) and rounded only when handed to plotters, which works in whole pixels.

use std::cell::RefCell;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::draw_error;
use super::geometry::{bounds, inside, rects_meet, segment_meets, text_box, touch, Px, Rect};
use super::tagged::{TaggedSvg, Tagger};
use crate::error::Result;

/// The drawing area of a picture in screen coordinates, with its tagger.
pub(crate) struct Canvas<'a, 'b> {
    pub(crate) area: &'b DrawingArea<TaggedSvg<'a>, Shift>,
    pub(crate) tagger: Tagger,
    pub(crate) font: &'static str,
    /// Backend pixels per display pixel.
    pub(crate) k: f64,
    /// Everything drawn so far (display pixels) with its class, except backgrounds
    /// ([`BACKGROUNDS`]): what labels must keep clear of.
    pub(crate) drawn: RefCell<Vec<(&'static str, Drawn)>>,
}

/// Classes drawn under everything else, which labels may cover.
const BACKGROUNDS: [&str; 3] = ["object-fill", "stiffness-inset-fill", "zoom-inset-fill"];

/// The footprint of a drawn element, in display pixels.
#[derive(Clone, Debug)]
pub(crate) enum Drawn {
    /// A polyline, its stroke width and its points' bounding box ([`bounds`]).
    Path(Vec<Px>, f64, Rect),
    /// A filled polygon and its bounding box.
    Area(Vec<Px>, Rect),
    /// A circle (filled or not) of a radius.
    Disc(Px, f64),
    /// A text's box: left, top, right, bottom.
    Box([f64; 4]),
}

/// Where a text is anchored.
#[derive(Clone, Copy)]
pub(crate) enum Anchor {
    /// Left end, vertically centred.
    Left,
    /// Centre.
    Centre,
}

impl Canvas<'_, '_> {
    fn record(&self, tag: &'static str, d: Drawn) {
        if !BACKGROUNDS.contains(&tag) {
            self.drawn.borrow_mut().push((tag, d));
        }
    }

    fn px(&self, p: Px) -> (i32, i32) {
        ((p.0 * self.k).round() as i32, (p.1 * self.k).round() as i32)
    }

    fn size(&self, v: f64) -> u32 {
        (v * self.k).round().max(1.0) as u32
    }

    /// A polyline of `width` pixels.
    pub(crate) fn polyline(
        &self,
        tag: &'static str,
        points: &[Px],
        colour: RGBColor,
        width: u32,
    ) -> Result<()> {
        self.tagger.set(Some(tag));
        self.record(
            tag,
            Drawn::Path(points.to_vec(), width as f64, bounds(points)),
        );
        let pts: Vec<(i32, i32)> = points.iter().map(|p| self.px(*p)).collect();
        self.area
            .draw(&PathElement::new(
                pts,
                colour.stroke_width(self.size(width as f64)),
            ))
            .map_err(draw_error)
    }

    /// A dashed polyline (`dash` pixels on, `gap` off).
    pub(crate) fn dashed(
        &self,
        tag: &'static str,
        points: &[Px],
        colour: RGBColor,
        width: u32,
        dash: u32,
        gap: u32,
    ) -> Result<()> {
        self.tagger.set(Some(tag));
        self.record(
            tag,
            Drawn::Path(points.to_vec(), width as f64, bounds(points)),
        );
        let pts: Vec<(i32, i32)> = points.iter().map(|p| self.px(*p)).collect();
        self.area
            .draw(&DashedPathElement::new(
                pts,
                self.size(dash as f64),
                self.size(gap as f64),
                colour.stroke_width(self.size(width as f64)),
            ))
            .map_err(draw_error)
    }

    /// A filled polygon (`opacity` in [0, 1]).
    pub(crate) fn polygon(
        &self,
        tag: &'static str,
        points: &[Px],
        colour: RGBColor,
        opacity: f64,
    ) -> Result<()> {
        self.tagger.set(Some(tag));
        self.record(tag, Drawn::Area(points.to_vec(), bounds(points)));
        let pts: Vec<(i32, i32)> = points.iter().map(|p| self.px(*p)).collect();
        self.area
            .draw(&Polygon::new(pts, colour.mix(opacity).filled()))
            .map_err(draw_error)
    }

    /// A circle of `radius` pixels: filled, or outlined with `width` pixels.
    pub(crate) fn circle(
        &self,
        tag: &'static str,
        centre: Px,
        radius: f64,
        colour: RGBColor,
        fill: bool,
        width: u32,
    ) -> Result<()> {
        self.tagger.set(Some(tag));
        let reach = if fill {
            radius
        } else {
            radius + 0.5 * width as f64
        };
        self.record(tag, Drawn::Disc(centre, reach));
        let style = if fill {
            colour.filled()
        } else {
            colour.stroke_width(self.size(width as f64))
        };
        self.area
            .draw(&Circle::new(self.px(centre), self.size(radius), style))
            .map_err(draw_error)
    }

    /// A text of `size` pixels.
    pub(crate) fn text(
        &self,
        tag: &'static str,
        text: &str,
        at: Px,
        size: u32,
        colour: RGBColor,
        anchor: Anchor,
    ) -> Result<()> {
        self.tagger.set(Some(tag));
        let b = text_box(text, size, at);
        let (w, shift) = (b[2] - b[0], 0.5 * (b[2] - b[0]));
        let left = match anchor {
            Anchor::Left => at.0,
            Anchor::Centre => at.0 - shift,
        };
        self.record(tag, Drawn::Box([left, b[1], left + w, b[3]]));
        let h = match anchor {
            Anchor::Left => HPos::Left,
            Anchor::Centre => HPos::Center,
        };
        let style = (self.font, self.size(size as f64))
            .into_font()
            .color(&colour)
            .pos(Pos::new(h, VPos::Center));
        self.area
            .draw(&Text::new(text.to_string(), self.px(at), style))
            .map_err(draw_error)
    }

    /// An arrow from `from` to `to` as one filled polygon (shaft `width` pixels wide,
    /// head `head` pixels long). Nothing is drawn for an arrow shorter than a pixel.
    pub(crate) fn arrow(
        &self,
        tag: &'static str,
        from: Px,
        to: Px,
        colour: RGBColor,
        width: f64,
        head: f64,
    ) -> Result<()> {
        match arrow_outline(from, to, width, head) {
            Some(outline) => self.polygon(tag, &outline, colour, 1.0),
            None => Ok(()),
        }
    }
}

impl Canvas<'_, '_> {
    /// The centre-of-mass symbol: a circle of `r` pixels with two filled quadrants.
    pub(crate) fn com_symbol(&self, tag: &'static str, at: Px, r: f64) -> Result<()> {
        self.circle(tag, at, r, WHITE, true, 1)?;
        for q in [0.0, std::f64::consts::PI] {
            let mut pts = vec![at];
            pts.extend((0..=8).map(|j| {
                let a = q + std::f64::consts::FRAC_PI_2 * j as f64 / 8.0;
                (at.0 + r * a.cos(), at.1 - r * a.sin())
            }));
            self.polygon(tag, &pts, BLACK, 1.0)?;
        }
        self.circle(tag, at, r, BLACK, false, 1)
    }
}

/// The outline of an arrow: a shaft of `width` and a head of `head` length and
/// 0.9 `head` width (the head shrinks for arrows shorter than 1.5 heads).
pub(crate) fn arrow_outline(from: Px, to: Px, width: f64, head: f64) -> Option<Vec<Px>> {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let len = (dx * dx + dy * dy).sqrt();
    if !(len >= 1.0) {
        return None;
    }
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy, ux);
    let head = head.min(len / 1.5);
    let hw = 0.45 * head.max(width * 2.2);
    let w = 0.5 * width;
    let base = (to.0 - ux * head, to.1 - uy * head);
    Some(vec![
        (from.0 + nx * w, from.1 + ny * w),
        (base.0 + nx * w, base.1 + ny * w),
        (base.0 + nx * hw, base.1 + ny * hw),
        to,
        (base.0 - nx * hw, base.1 - ny * hw),
        (base.0 - nx * w, base.1 - ny * w),
        (from.0 - nx * w, from.1 - ny * w),
    ])
}

impl Drawn {
    /// Whether this drawn element meets the box `r`.
    pub(crate) fn meets(&self, r: &Rect) -> bool {
        match self {
            // The bounding box first: an outline of 720 points is tested against every
            // candidate box of every label, and most candidates are far from most paths.
            Drawn::Path(pts, width, bounds) => {
                let grow = 0.5 * width;
                let r = [r[0] - grow, r[1] - grow, r[2] + grow, r[3] + grow];
                touch(bounds, &r)
                    && (pts.windows(2).any(|w| segment_meets(w[0], w[1], &r))
                        || (pts.len() == 1 && segment_meets(pts[0], pts[0], &r)))
            }
            Drawn::Area(pts, bounds) => {
                let n = pts.len();
                touch(bounds, r)
                    && ((0..n).any(|i| segment_meets(pts[i], pts[(i + 1) % n], r))
                        || inside(pts, (0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]))))
            }
            Drawn::Disc(c, radius) => {
                // max/min, not clamp: a non-finite rectangle (an overflowing label
                // position) must not panic; it meets nothing it should not.
                let x = c.0.max(r[0]).min(r[2]);
                let y = c.1.max(r[1]).min(r[3]);
                (x - c.0).powi(2) + (y - c.1).powi(2) <= radius * radius
            }
            Drawn::Box(b) => rects_meet(b, r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprints_meet_boxes() {
        let r = [0.0, 0.0, 10.0, 10.0];
        assert!(Drawn::Disc((12.0, 5.0), 2.5).meets(&r));
        assert!(!Drawn::Disc((13.0, 13.0), 3.0).meets(&r));
        // A label rectangle that overflowed (hypothesis: force_scale = 5.6e306 made a force
        // label's position inf, its rectangle NaN): no panic.
        let nan = [f64::NAN, f64::NAN, f64::NAN, f64::NAN];
        let _ = Drawn::Disc((1.0, 1.0), 1.0).meets(&nan);
        let _ = Drawn::Disc((1.0, 1.0), 1.0).meets(&[f64::INFINITY, 0.0, f64::NEG_INFINITY, 1.0]);
    }
}
