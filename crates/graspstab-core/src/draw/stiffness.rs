//! The translational stiffness ellipse and the unstable eigen-directions of H (eq 40).

use nalgebra::{SymmetricEigen, Vector2};

use super::canvas::{Canvas, Px};
use super::grasp_layers::anchor_for;
use super::grasp_picture::MetricMap;
use super::palette::{STIFFNESS, WARNING};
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

pub(super) fn draw_stiffness(
    c: &Canvas,
    m: &MetricMap,
    s: &StiffnessShape,
    scene: &Scene,
    fs: u32,
    labels: bool,
) -> Result<()> {
    c.polyline("stiffness-ellipse", &m.all(&s.ellipse), STIFFNESS, 2)?;
    for (value, ends) in &s.axes {
        let pts = m.all(ends);
        if *value > 0.0 {
            c.polyline("eigen-direction", &pts, STIFFNESS, 1)?;
        } else {
            c.dashed("unstable-direction", &pts, WARNING, 3, 8, 5)?;
        }
    }
    let centre = m.px(&s.centre);
    let len = 0.45 * scene.size * m.scale;
    for (i, value, t, rot) in &s.unstable {
        let mut label_at = centre;
        if t.norm() > 0.0 {
            let end = (centre.0 + t.x * len, centre.1 - t.y * len);
            c.arrow("unstable-direction", centre, end, WARNING, 3.0, 12.0)?;
            label_at = end;
        }
        if rot.abs() > 0.2 {
            // An arc of 100° about the object origin, arrow head in the rotation sense.
            let r = 0.3 * scene.size * m.scale;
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
        }
        if labels {
            let dx = label_at.0 - centre.0;
            let shift = if dx >= 0.0 { 8.0 } else { -8.0 };
            c.text(
                "label",
                &format!("λ{} = {}", i + 1, fmt_num(*value)),
                (label_at.0 + shift, label_at.1 - 0.6 * fs as f64),
                fs - 2,
                WARNING,
                anchor_for(dx),
            )?;
        }
    }
    Ok(())
}
