//! The translational stiffness ellipse and the unstable eigen-directions of H (eq 40).

use nalgebra::{SymmetricEigen, Vector2};

use plotters::style::{BLACK, WHITE};

use super::canvas::{Canvas, Drawn};
use super::geometry::Px;
use super::labels::{least_crowded, place_labels, Label};
use super::palette::{GRID_FRAME, STIFFNESS, WARNING};
use super::scene::{translational_block_in_base, MetricMap, Point, Scene};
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

/// The largest side of the square stiffness inset, in pixels, for a plot area
/// (left, top, right, bottom).
fn inset_side(area: [f64; 4]) -> f64 {
    0.34 * (area[2] - area[0]).min(area[3] - area[1])
}

/// The sides [`draw_stiffness`] tries, as shares of [`inset_side`]: the largest that
/// covers nothing drawn.
const INSET_SHARES: [f64; 5] = [1.0, 0.85, 0.72, 0.6, 0.5];

/// Metres (of the stiffness shape) to pixels of an inset of `side` pixels: the ellipse,
/// the unstable arrows and the rotation arc fill 0.36 of the side from its centre. The
/// legend's scale bar uses the same scale.
pub(super) fn inset_scale(s: &StiffnessShape, scene: &Scene, side: f64) -> f64 {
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
        0.36 * side / reach
    } else {
        1.0
    }
}

/// Draws the stiffness layer in an inset (a framed square in the plot area) where it
/// covers nothing drawn (the largest of [`INSET_SHARES`] of [`inset_side`] that has a free
/// place on the grid of [`least_crowded`], not on `avoid`, the zoom inset; else the least
/// crowded place at the largest side): the translational ellipse about the object origin
/// (a cross; the legend says so), its axes, the unstable directions and rotation, and
/// (with `labels`) their λ values. Returns the inset's side (pixels) and whether it
/// covers nothing.
pub(super) fn draw_stiffness(
    c: &Canvas,
    s: &StiffnessShape,
    scene: &Scene,
    fs: u32,
    area: [f64; 4],
    labels: bool,
    avoid: Option<[f64; 4]>,
) -> Result<(f64, bool)> {
    let largest = inset_side(area);
    let ((x, y), side, free) = INSET_SHARES
        .iter()
        .map(|share| {
            let side = share * largest;
            let (p, free) = least_crowded(c, area, (side, side), avoid);
            (p, side, free)
        })
        .find(|(_, _, free)| *free)
        .unwrap_or_else(|| {
            let (p, _) = least_crowded(c, area, (largest, largest), avoid);
            (p, largest, false)
        });
    let frame = [(x, y), (x + side, y), (x + side, y + side), (x, y + side)];
    c.polygon("stiffness-inset-fill", &frame, WHITE, 0.92)?;
    let mut closed = frame.to_vec();
    closed.push(frame[0]);
    c.polyline("stiffness-inset", &closed, GRID_FRAME, 1)?;
    let centre = (x + 0.5 * side, y + 0.5 * side);
    let im = MetricMap {
        x0: s.centre.x,
        y0: s.centre.y,
        scale: inset_scale(s, scene, side),
        left: centre.0,
        bottom: centre.1,
    };
    c.polyline("stiffness-ellipse", &im.all(&s.ellipse), STIFFNESS, 2)?;
    for (value, ends) in &s.axes {
        let pts = im.all(ends);
        if *value > 0.0 {
            c.polyline("eigen-direction", &pts, STIFFNESS, 1)?;
        } else {
            c.dashed("unstable-direction", &pts, WARNING, 3, 8, 5)?;
        }
    }
    // The object origin, over the axes.
    let arm = (0.5 * fs as f64).max(5.0);
    c.polyline(
        "inset-origin",
        &[(centre.0 - arm, centre.1), (centre.0 + arm, centre.1)],
        BLACK,
        2,
    )?;
    c.polyline(
        "inset-origin",
        &[(centre.0, centre.1 - arm), (centre.0, centre.1 + arm)],
        BLACK,
        2,
    )?;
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
    // The eigenvalue labels are placed now, in the inset when there is room (else beside
    // it: its frame is drawn, so no label straddles it); then the whole inset is kept
    // clear of the other labels.
    if labels {
        place_labels(c, area, &texts)?;
    }
    c.drawn
        .borrow_mut()
        .push(("stiffness-inset", Drawn::Box([x, y, x + side, y + side])));
    Ok((side, free))
}
