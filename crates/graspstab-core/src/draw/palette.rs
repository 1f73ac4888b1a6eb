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
/// The outlines and hatching of the plan map's rejected cells.
#[cfg(feature = "plan")]
pub(crate) const REJECTED_HATCH: RGBColor = RGBColor(110, 110, 110);

#[cfg(feature = "plan")]
/// The viridis colour map (van der Walt & Smith, matplotlib 2.0's default; perceptually
/// uniform, readable with colour-blindness and in grey scale as a lightness ramp), at
/// t = 0, 0.1, ..., 1.
const VIRIDIS: [RGBColor; 11] = [
    RGBColor(68, 1, 84),
    RGBColor(72, 36, 117),
    RGBColor(65, 68, 135),
    RGBColor(53, 95, 141),
    RGBColor(42, 120, 142),
    RGBColor(33, 145, 140),
    RGBColor(34, 168, 132),
    RGBColor(68, 191, 112),
    RGBColor(122, 209, 81),
    RGBColor(189, 223, 38),
    RGBColor(253, 231, 37),
];

#[cfg(feature = "plan")]
/// The viridis colour at `t` ∈ [0, 1] (clamped; NaN is the low end), interpolated
/// linearly between the tabulated colours.
pub(crate) fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(all(test, feature = "plan"))]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_purple_to_yellow_and_clamps() {
        assert_eq!(viridis(0.0), VIRIDIS[0]);
        assert_eq!(viridis(1.0), VIRIDIS[10]);
        assert_eq!(viridis(0.5), VIRIDIS[5]);
        assert_eq!(viridis(-3.0), VIRIDIS[0]);
        assert_eq!(viridis(f64::NAN), VIRIDIS[0]);
        assert_eq!(viridis(f64::INFINITY), VIRIDIS[10]);
        assert_eq!(viridis(0.05), RGBColor(70, 19, 101));
    }
}
