//! The colours of all pictures (print-friendly, distinguishable in grey scale by line
//! width and dash as well).

use plotters::style::RGBColor;

/// Links, tips and their outlines: dark neutral.
pub(crate) const MECHANISM: RGBColor = RGBColor(38, 38, 38);
/// Palm and finger bases.
pub(crate) const MECHANISM_LIGHT: RGBColor = RGBColor(64, 64, 64);
/// Fingertip fill.
pub(crate) const TIP_FILL: RGBColor = RGBColor(217, 217, 217);
/// Prismatic slider fill.
pub(crate) const SLIDER_FILL: RGBColor = RGBColor(200, 200, 200);
/// Object surface near the contacts.
pub(crate) const OBJECT: RGBColor = RGBColor(33, 102, 172);
/// Object region between the contacts.
pub(crate) const OBJECT_FILL: RGBColor = RGBColor(222, 235, 247);
/// Contact frames.
pub(crate) const FRAME: RGBColor = RGBColor(118, 42, 131);
/// Contact forces.
pub(crate) const FORCE: RGBColor = RGBColor(26, 152, 80);
/// Gravity.
pub(crate) const GRAVITY: RGBColor = RGBColor(140, 81, 10);
/// Stiffness ellipse and stable eigen-directions.
pub(crate) const STIFFNESS: RGBColor = RGBColor(1, 102, 94);
/// Unstable directions, failed conditions, the unstable range of a sweep.
pub(crate) const WARNING: RGBColor = RGBColor(215, 25, 28);
/// Major grid lines.
pub(crate) const GRID_BOLD: RGBColor = RGBColor(222, 222, 222);
/// Minor grid lines.
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(242, 242, 242);
/// Series colours of sweep plots (Okabe-Ito).
pub(crate) const SERIES: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];
/// Samples of a sweep that were not evaluated: a grey band ...
pub(crate) const INVALID_FILL: RGBColor = RGBColor(232, 232, 232);
/// ... hatched in a darker grey.
pub(crate) const INVALID_HATCH: RGBColor = RGBColor(140, 140, 140);
/// The frame of an inset.
pub(crate) const GRID_FRAME: RGBColor = RGBColor(150, 150, 150);
