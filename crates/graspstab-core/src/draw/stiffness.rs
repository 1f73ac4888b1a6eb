//! The translational stiffness ellipse and the unstable eigen-directions of H (eq 40).

use nalgebra::{SymmetricEigen, Vector2};

use plotters::style::{BLACK, WHITE};

use super::canvas::{Canvas, Drawn, Px};
use super::grasp_picture::MetricMap;
use super::labels::{place_labels, Label};
use super::palette::{GRID_FRAME, STIFFNESS, WARNING};
use super::scene::{translational_block_in_base, Point, Scene};
use super::{fmt_num, DrawOptions};
use crate::analysis::GraspAnalysis;
use crate::error::{GraspError, Result};

/// The translational stiffness ellipse and the eigen-directions of H.
pub(super) struct StiffnessShape {
    pub(super) centre: Point,
    pub(super) ellipse: Vec<Point>,
    /// Ellipse axes: eigenvalue of the translational block and the axis end points.
    pub(super) axes: Vec<(f64, [Point; 2])>,
    /// Metres per N/m.
    pub(super) scale: f64,
    /// Unstable eigenvalues of H: index, value, translational part (base frame, unit or
    /// zero), rotational share.
    pub(super) unstable: Vec<(usize, f64, Vector2<f64>, f64)>,
}

/// The ellipse of the translational block of H and the unstable eigenvalues of H.
pub(super) fn stiffness_shape(
    scene: &Scene,
    analysis: &GraspAnalysis,
    options: &DrawOptions,
) -> Result<StiffnessShape> {
    let k = translational_block_in_base(&analysis.stiffness, &scene.object_pose);
    if !k.iter().all(|v| v.is_finite()) {
        return Err(GraspError::NonFinite {
            key: "analysis.stiffness".into(),
            value: k
                .iter()
                .copied()
                .find(|v| !v.is_finite())
                .unwrap_or(f64::NAN),
        });
    }
    let eig = SymmetricEigen::new(k);
    let largest = eig.eigenvalues.abs().max();
    let scale = options.stiffness_scale.unwrap_or(if largest > 0.0 {
        0.4 * scene.size / largest
    } else {
        1.0
    });
    let centre = scene.object_pose.translation();
    let (e1, e2) = (eig.eigenvectors.column(0), eig.eigenvectors.column(1));
    let (a1, a2) = (eig.eigenvalues[0].abs(), eig.eigenvalues[1].abs());
    let ellipse = (0..=96)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 96.0;
            centre + scale * (a1 * t.cos() * e1 + a2 * t.sin() * e2)
        })
        .collect();
    let axes = (0..2)
        .map(|i| {
            let half = scale * eig.eigenvalues[i].abs() * eig.eigenvectors.column(i);
            (eig.eigenvalues[i], [centre - half, centre + half])
        })
        .collect();
    let max_lambda = analysis.eigenvalues.abs().max();
    let unstable = (0..3)
        .filter(|&i| !(analysis.eigenvalues[i] > 1e-12 * max_lambda))
        .map(|i| {
            let v = analysis.eigenvectors.column(i);
            let t = scene
                .object_pose
                .transform_vector(&Vector2::new(v[0], v[1]));
            let t = if t.norm() > 0.2 {
                t / t.norm()
            } else {
                Vector2::zeros()
            };
            (i, analysis.eigenvalues[i], t, v[2])
        })
        .collect();
    Ok(StiffnessShape {
        centre,
        ellipse,
        axes,
        scale,
        unstable,
    })
}

/// The side of the square stiffness inset, in pixels, for a plot area
/// (left, top, right, bottom).
fn inset_side(area: [f64; 4]) -> f64 {
    0.34 * (area[2] - area[0]).min(area[3] - area[1])
}

/// Metres (of the stiffness shape) to inset pixels: the ellipse, the unstable arrows and
/// the rotation arc fill 0.36 of the inset's side from its centre. The legend's scale bar
/// uses the same scale.
pub(super) fn inset_scale(s: &StiffnessShape, scene: &Scene, area: [f64; 4]) -> f64 {
    let semi = s
        .axes
        .iter()
        .map(|(v, _)| v.abs() * s.scale)
        .fold(0.0, f64::max);
    let reach = semi.max(if s.unstable.is_empty() {
        0.0
    } else {
        0.45 * scene.size
    });
    if reach > 0.0 {
        0.36 * inset_side(area) / reach
    } else {
        1.0
    }
}

/// The top-left corner of a `size` (w, h) pixel box in `area`: of the positions on a
/// 9 × 9 grid over the area (6 px from its edges), the one that covers the fewest drawn
/// elements (never within 12 px of `avoid` when another position can), nearest to a corner among equals.
pub(super) fn least_crowded(
    c: &Canvas,
    area: [f64; 4],
    (w, h): (f64, f64),
    avoid: Option<[f64; 4]>,
) -> Px {
    let margin = 6.0;
    let (x_lo, x_hi) = (
        area[0] + margin,
        (area[2] - margin - w).max(area[0] + margin),
    );
    let (y_lo, y_hi) = (
        area[1] + margin,
        (area[3] - margin - h).max(area[1] + margin),
    );
    let grid = (0..9).flat_map(|i| (0..9).map(move |j| (i, j)));
    let crowding = |(x, y): (f64, f64)| {
        let b = [x, y, x + w, y + h];
        // At least 12 px from `avoid`.
        let hidden = avoid.is_some_and(|a| {
            super::labels::rects_meet(&[a[0] - 12.0, a[1] - 12.0, a[2] + 12.0, a[3] + 12.0], &b)
        });
        let covered = c.drawn.borrow().iter().filter(|(_, d)| d.meets(&b)).count();
        (hidden, covered)
    };
    grid.map(|(i, j)| {
        let p = (
            x_lo + (x_hi - x_lo) * i as f64 / 8.0,
            y_lo + (y_hi - y_lo) * j as f64 / 8.0,
        );
        let to_corner = (i.min(8 - i) + j.min(8 - j)) as usize;
        (crowding(p), to_corner, p)
    })
    .min_by_key(|(n, d, _)| (*n, *d))
    .map(|(_, _, p)| p)
    .unwrap_or((x_lo, y_lo))
}

/// Draws the stiffness layer in an inset (a framed square in the plot area), so that it covers neither the centre of mass nor the
/// gravity arrow (a place on a 9 × 9 grid covering the fewest drawn elements, and not
/// `avoid`, the zoom inset): the translational ellipse about the object origin (a cross; the legend
/// says so), its axes,
/// the unstable directions and rotation, and (with `labels`) their λ values.
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_stiffness(
    c: &Canvas,
    _m: &MetricMap,
    s: &StiffnessShape,
    scene: &Scene,
    fs: u32,
    area: [f64; 4],
    labels: bool,
    avoid: Option<[f64; 4]>,
) -> Result<()> {
    let side = inset_side(area);
    let (x, y) = least_crowded(c, area, (side, side), avoid);
    let frame = [(x, y), (x + side, y), (x + side, y + side), (x, y + side)];
    c.polygon("stiffness-inset-fill", &frame, WHITE, 0.92)?;
    let mut closed = frame.to_vec();
    closed.push(frame[0]);
    c.polyline("stiffness-inset", &closed, GRID_FRAME, 1)?;
    let centre = (x + 0.5 * side, y + 0.5 * side);
    let im = MetricMap {
        x0: s.centre.x,
        y0: s.centre.y,
        scale: inset_scale(s, scene, area),
        left: centre.0,
        bottom: centre.1,
    };
    let arm = 0.35 * fs as f64;
    c.polyline(
        "inset-origin",
        &[(centre.0 - arm, centre.1), (centre.0 + arm, centre.1)],
        BLACK,
        1,
    )?;
    c.polyline(
        "inset-origin",
        &[(centre.0, centre.1 - arm), (centre.0, centre.1 + arm)],
        BLACK,
        1,
    )?;
    c.polyline("stiffness-ellipse", &im.all(&s.ellipse), STIFFNESS, 2)?;
    for (value, ends) in &s.axes {
        let pts = im.all(ends);
        if *value > 0.0 {
            c.polyline("eigen-direction", &pts, STIFFNESS, 1)?;
        } else {
            c.dashed("unstable-direction", &pts, WARNING, 3, 8, 5)?;
        }
    }
    let len = 0.45 * scene.size * im.scale;
    let mut texts = Vec::new();
    for (i, value, t, rot) in &s.unstable {
        let mut label_at = centre;
        let mut towards = (1.0, -1.0);
        if t.norm() > 0.0 {
            let end = (centre.0 + t.x * len, centre.1 - t.y * len);
            c.arrow("unstable-direction", centre, end, WARNING, 3.0, 12.0)?;
            label_at = end;
            towards = (t.x, -t.y);
        }
        if rot.abs() > 0.2 {
            // An arc of 100° about the object origin, arrow head in the rotation sense.
            let r = 0.3 * scene.size * im.scale;
            let sign = rot.signum();
            let arc: Vec<Px> = (0..=24)
                .map(|j| {
                    let a = 0.3 + sign * 1.75 * j as f64 / 24.0;
                    (centre.0 + r * a.cos(), centre.1 - r * a.sin())
                })
                .collect();
            c.polyline("unstable-rotation", &arc[..arc.len() - 1], WARNING, 3)?;
            c.arrow(
                "unstable-rotation",
                arc[arc.len() - 3],
                arc[arc.len() - 1],
                WARNING,
                3.0,
                12.0,
            )?;
            label_at = arc[if sign > 0.0 { arc.len() - 1 } else { 0 }];
            towards = (label_at.0 - centre.0, label_at.1 - centre.1);
        }
        texts.push(Label {
            text: format!("λ{} = {}", i + 1, fmt_num(*value)),
            size: fs - 2,
            colour: WARNING,
            anchor: label_at,
            towards,
            gap: 4.0,
        });
    }
    // The eigenvalue labels go inside the inset now; then the whole inset is kept clear
    // of the other labels.
    if labels {
        place_labels(c, [x, y, x + side, y + side], &texts)?;
    }
    c.drawn
        .borrow_mut()
        .push(("stiffness-inset", Drawn::Box([x, y, x + side, y + side])));
    Ok(())
}
