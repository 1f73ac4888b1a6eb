//! The legend rows of the grasp picture: symbols, scale bars, eigenvalues, verdict.

use super::grasp_layers::Annotations;
use super::legend::{LegendEntry, Swatch};
use super::palette::*;
use super::scene::{MetricMap, Scene};
use super::stiffness::inset_scale;
use super::{fmt_num, magnitude, nice_floor};
use crate::analysis::GraspAnalysis;
use crate::model::{Grasp, JointKind};

/// The rows for `grasp`: what is drawn, the scales (the stiffness inset's of its side,
/// pixels), and the analysis when given.
pub(super) fn legend_entries(
    grasp: &Grasp,
    analysis: Option<&GraspAnalysis>,
    scene: &Scene,
    notes: &Annotations,
    m: &MetricMap,
    stiffness_side: Option<f64>,
) -> Vec<LegendEntry> {
    let mut e = vec![
        LegendEntry::new(Swatch::Line(MECHANISM, 4), "link"),
        LegendEntry::new(Swatch::Joint, "revolute joint"),
    ];
    let has_prismatic = grasp
        .fingers
        .iter()
        .any(|f| f.joints.iter().any(|j| j.kind == JointKind::Prismatic));
    if has_prismatic {
        e.push(LegendEntry::new(Swatch::Slider, "prismatic joint"));
    }
    e.push(LegendEntry::new(
        Swatch::Line(MECHANISM_LIGHT, 4),
        "palm, finger bases",
    ));
    e.push(LegendEntry::new(Swatch::Tip, "fingertip"));
    let curvatures: Vec<String> = grasp
        .fingers
        .iter()
        .map(|f| fmt_num(f.contact.object_curvature))
        .collect();
    e.push(LegendEntry::new(
        Swatch::Line(OBJECT, 3),
        &format!("object surface, κ_o = {} 1/m", dedup_join(&curvatures)),
    ));
    e.push(LegendEntry::new(
        Swatch::Arrow(FRAME, 1.6),
        "contact frame Σ_Lfk (x: inward normal)",
    ));
    // A force scale bar: a round number of newtons.
    let max_force = notes
        .forces
        .iter()
        .map(|(_, f)| magnitude(f).min(f64::MAX))
        .fold(0.0, f64::max);
    if max_force > 0.0 {
        let unit = nice_floor(max_force);
        let px = unit * notes.force_scale * m.scale;
        e.push(LegendEntry::new(
            Swatch::ScaledArrow(FORCE, 3.5, px),
            &format!("contact force on object: {} N", fmt_num(unit)),
        ));
    } else {
        e.push(LegendEntry::new(
            Swatch::Arrow(FORCE, 3.5),
            "contact force (all zero)",
        ));
    }
    e.push(LegendEntry::new(Swatch::Com, "object centre of mass"));
    e.push(LegendEntry::new(
        Swatch::Arrow(GRAVITY, 2.5),
        "gravity direction",
    ));
    if let Some(s) = &notes.stiffness {
        let largest = s.axes.iter().map(|(v, _)| v.abs()).fold(0.0, f64::max);
        e.push(LegendEntry::new(
            Swatch::Ellipse(STIFFNESS),
            "stiffness ellipse {K u : |u| = 1}, K the translational block of H (in the framed inset, + at the object origin)",
        ));
        if let (true, Some(side)) = (largest > 0.0, stiffness_side) {
            let unit = nice_floor(largest);
            e.push(LegendEntry::new(
                Swatch::ScaledLine(STIFFNESS, 2, unit * s.scale * inset_scale(s, scene, side)),
                &format!("ellipse semi-axis scale: {} N/m", fmt_num(unit)),
            ));
        }
        e.push(LegendEntry::new(
            Swatch::Dashed(WARNING),
            "unstable direction (λ ≤ 0)",
        ));
    }
    e.push(LegendEntry::text(""));
    e.push(LegendEntry::text(&format!(
        "object mass m_o = {} kg, |g| = {} m/s²",
        fmt_num(grasp.object.mass),
        fmt_num(magnitude(&grasp.gravity))
    )));
    if let Some(a) = analysis {
        e.push(LegendEntry::text(&format!(
            "verdict: {}",
            if a.stable() { "stable" } else { "unstable" }
        )));
        for i in 0..3 {
            let v = a.eigenvectors.column(i);
            let what = if v[2].abs() > 0.5 {
                "N·m/rad, mostly ζ"
            } else if v[0].abs() > v[1].abs() {
                "N/m, mostly x"
            } else {
                "N/m, mostly y"
            };
            e.push(LegendEntry::warn(
                &format!("λ{} = {} ({what})", i + 1, fmt_num(a.eigenvalues[i])),
                !(a.eigenvalues[i] > 0.0),
            ));
        }
        for (k, f) in a.fingers.iter().enumerate() {
            let name = grasp.fingers.get(k).map(|f| f.name.as_str()).unwrap_or("?");
            if f.condition.eigenvalues().is_empty() {
                e.push(LegendEntry::text(&format!(
                    "{name}: finger condition holds (no free finger motion)"
                )));
            } else {
                let cond = f.condition.min_eigenvalue();
                e.push(LegendEntry::warn(
                    &format!("{name}: finger condition {}", fmt_num(cond)),
                    !(cond > 0.0),
                ));
            }
        }
    }
    e
}

/// One value when all are equal, else all of them separated by commas.
fn dedup_join(values: &[String]) -> String {
    if values.windows(2).all(|w| w[0] == w[1]) {
        values.first().cloned().unwrap_or_default()
    } else {
        values.join(", ")
    }
}
