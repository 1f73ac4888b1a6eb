//! The results of one grid point, in the form both output formats write.

use graspstab_core::file::{FileError, GraspFile};
use graspstab_core::model::Grasp;
use graspstab_core::report::FrictionReport;
use graspstab_core::GraspAnalysis;

use crate::error::file_error;

/// The per-finger part of a row.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerRow {
    /// Lfk f = [f_x, f_y] (N).
    pub force: [f64; 2],
    /// τ_sk (eq 41).
    pub joint_torques: Vec<f64>,
    /// Eigenvalues of the finger stability condition, ascending.
    pub condition: Vec<f64>,
    /// −f_x > τ_f·F (the verdict's test).
    pub presses: bool,
    /// |f_y|/(−f_x) and whether the contact is inside its friction cone, for a contact
    /// with a friction coefficient.
    pub friction: Option<(f64, bool)>,
    /// Presses and the condition holds.
    pub stable: bool,
}

/// One reason of the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct RowReason {
    /// Machine-readable code, e.g. `non_positive_eigenvalue`.
    pub code: &'static str,
    /// Sentence naming the finger or direction.
    pub message: String,
}

/// The results of an analysed grid point.
#[derive(Clone, Debug, PartialEq)]
pub struct RowData {
    /// The verdict.
    pub stable: bool,
    /// G = 0 within tolerance.
    pub equilibrium: bool,
    /// Why not stable.
    pub reasons: Vec<RowReason>,
    /// G (eq 40).
    pub wrench: [f64; 3],
    /// Eigenvalues of H, ascending.
    pub eigenvalues: [f64; 3],
    /// `eigenvectors[i]` belongs to `eigenvalues[i]`.
    pub eigenvectors: [[f64; 3]; 3],
    /// The length L (m) of the scaled eigenvalues.
    pub length: f64,
    /// Eigenvalues of D H D (N/m), ascending.
    pub scaled_eigenvalues: [f64; 3],
    /// Per finger.
    pub fingers: Vec<FingerRow>,
}

/// A grid point: its results, or why it has none.
#[derive(Clone, Debug, PartialEq)]
pub enum RowOutcome {
    /// The grasp was analysed.
    Analysed(RowData),
    /// The parameter values make the grasp invalid.
    Failed(FileError),
}

impl RowData {
    /// The row of `analysis` of `grasp`; `names` are the finger names (for the reason
    /// messages).
    pub fn new(grasp: &Grasp, analysis: &GraspAnalysis, names: &[&str]) -> Self {
        let e = &analysis.eigenvectors;
        RowData {
            stable: analysis.stable(),
            equilibrium: analysis.equilibrium,
            reasons: analysis
                .reasons
                .iter()
                .map(|r| RowReason {
                    code: r.code(),
                    message: r.describe(names),
                })
                .collect(),
            wrench: analysis.wrench.into(),
            eigenvalues: analysis.eigenvalues.into(),
            eigenvectors: std::array::from_fn(|i| std::array::from_fn(|j| e[(j, i)])),
            length: analysis.length,
            scaled_eigenvalues: analysis.scaled_eigenvalues.into(),
            fingers: analysis
                .fingers
                .iter()
                .enumerate()
                .map(|(k, f)| FingerRow {
                    force: f.force.into(),
                    joint_torques: f.joint_torques.iter().copied().collect(),
                    condition: f.condition.eigenvalues(),
                    presses: f.presses,
                    friction: FrictionReport::of(grasp, analysis, k)
                        .map(|r| (r.ratio, r.inside_cone)),
                    stable: f.is_stable(),
                })
                .collect(),
        }
    }

    /// The name of the first NaN or infinite number of the row, if any.
    pub fn first_non_finite(&self) -> Option<String> {
        let bad = |xs: &[f64]| xs.iter().any(|x| !x.is_finite());
        if bad(&self.wrench) {
            return Some("wrench".into());
        }
        if bad(&self.eigenvalues) {
            return Some("eigenvalues".into());
        }
        if bad(&self.scaled_eigenvalues) {
            return Some("scaled_eigenvalues".into());
        }
        if self.eigenvectors.iter().any(|v| bad(v)) {
            return Some("eigenvectors".into());
        }
        for (k, f) in self.fingers.iter().enumerate() {
            for (what, xs) in [
                ("force", &f.force[..]),
                ("joint_torques", &f.joint_torques[..]),
                ("stability condition", &f.condition[..]),
            ] {
                if bad(xs) {
                    return Some(format!("finger[{}] {what}", k + 1));
                }
            }
        }
        None
    }
}

impl RowOutcome {
    /// The outcome of an evaluation of `file`'s grasp: an invalid grasp or a non-finite
    /// result becomes a failed row.
    pub fn from_result(
        file: &GraspFile,
        result: Result<&GraspAnalysis, graspstab_core::GraspError>,
        names: &[&str],
    ) -> Self {
        match result {
            Ok(analysis) => {
                let data = RowData::new(&file.grasp, analysis, names);
                match data.first_non_finite() {
                    None => RowOutcome::Analysed(data),
                    Some(what) => RowOutcome::Failed(file_error(
                        &file.origin,
                        "",
                        format!(
                            "the analysis gives a non-finite {what}; the grasp is degenerate here"
                        ),
                    )),
                }
            }
            Err(e) => RowOutcome::Failed(file.locate(&e)),
        }
    }
}
