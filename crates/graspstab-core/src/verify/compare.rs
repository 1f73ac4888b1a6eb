//! The closed forms of an analysis side by side with the exact-energy verifier: what
//! `graspstab verify FILE` prints.

use nalgebra::{DMatrix, Matrix3};

use super::{exact_derivatives, ExactDerivatives, VerifyOptions};
use crate::analysis::{GraspAnalysis, StabilityCondition};
use crate::error::{GraspError, Result};
use crate::model::Grasp;

/// One compared number.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ComparisonEntry {
    /// What it is, e.g. `H[0][1]`, `finger[2].joint_torques[1]` (0-based indices; fingers
    /// 1-based as in the grasp file's key paths).
    pub name: String,
    /// The closed-form value of the analysis.
    pub closed_form: f64,
    /// The exact-energy value.
    pub exact: f64,
    /// |closed_form − exact|.
    pub abs_diff: f64,
    /// The scale the difference is measured against: the largest magnitude in the same
    /// matrix or vector (the convention of the reference vectors' tolerances).
    pub scale: f64,
    /// `abs_diff / scale` (0 when both are 0).
    pub relative_diff: f64,
}

/// The closed forms against the exact energy, entry by entry.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    /// Every compared entry: G, H, the eigenvalues of H, then per finger G_k, H_k, τ_s,
    /// q_c, τ_g, Lfk J and the stability condition (three joints: U^r_αα or U_αα over
    /// the contact parameters; otherwise its eigenvalues in orthonormal tangent
    /// coordinates).
    pub entries: Vec<ComparisonEntry>,
    /// The largest `relative_diff` of all entries.
    pub largest_relative_diff: f64,
    /// The name of that entry.
    pub largest_relative_diff_entry: String,
    /// The verifier's own error estimate for H, relative to max|H|.
    pub exact_stiffness_error_estimate: f64,
    /// The largest closure residual of the verifier's constrained solves.
    pub max_closure_residual: f64,
    /// The first rotation step (rad) of the differences the verifier kept
    /// ([`ExactDerivatives::first_rotation_step`]): the default 1e-2, or smaller after
    /// retries, when with the larger steps a finger's stationary point was not found
    /// (it folds away nearby) or the differences did not reach the target accuracy.
    pub first_rotation_step: f64,
}

impl Comparison {
    /// True when every entry agrees to `relative_tolerance` of its scale.
    pub fn agrees(&self, relative_tolerance: f64) -> bool {
        self.largest_relative_diff <= relative_tolerance
    }
}

/// A table, one entry a line, and the largest difference:
///
/// ```text
/// entry                                closed form            exact     |diff|  rel. diff
/// H[0][0]                         2.10371811615e2  2.10371811615e2    3.4e-12    1.4e-15
/// ...
/// largest relative difference 2.1e-13 at finger[1].H[1][1] (verifier error estimate 1.9e-13)
/// ```
impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let width = self
            .entries
            .iter()
            .map(|e| e.name.chars().count())
            .fold(5, usize::max);
        writeln!(
            f,
            "{:width$}  {:>17}  {:>17}  {:>9}  {:>9}",
            "entry", "closed form", "exact", "|diff|", "rel. diff"
        )?;
        for e in &self.entries {
            writeln!(
                f,
                "{:width$}  {:>17.11e}  {:>17.11e}  {:>9.1e}  {:>9.1e}",
                e.name, e.closed_form, e.exact, e.abs_diff, e.relative_diff
            )?;
        }
        write!(
            f,
            "largest relative difference {:.1e} at {} (verifier error estimate {:.1e})",
            self.largest_relative_diff,
            self.largest_relative_diff_entry,
            self.exact_stiffness_error_estimate
        )
    }
}

/// The shape of a compared block: its entries are labelled `name[i]` or `name[r][c]`.
#[derive(Clone, Copy)]
enum Shape {
    Vector,
    /// A matrix with this many columns, given row by row.
    Matrix(usize),
}

/// Appends the entries of one vector or matrix, measured against `scale` (default: its
/// own largest closed-form magnitude).
fn push(
    entries: &mut Vec<ComparisonEntry>,
    name: &str,
    closed: &[f64],
    exact: &[f64],
    shape: Shape,
    scale: Option<f64>,
) {
    let scale = scale.unwrap_or_else(|| max_abs(closed));
    for (i, (c, e)) in closed.iter().zip(exact).enumerate() {
        let name = match shape {
            Shape::Vector => format!("{name}[{i}]"),
            Shape::Matrix(cols) => format!("{name}[{}][{}]", i / cols.max(1), i % cols.max(1)),
        };
        let abs_diff = (c - e).abs();
        let relative_diff = if abs_diff == 0.0 {
            0.0
        } else {
            abs_diff / scale
        };
        entries.push(ComparisonEntry {
            name,
            closed_form: *c,
            exact: *e,
            abs_diff,
            scale,
            relative_diff,
        });
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn rows3(m: &Matrix3<f64>) -> Vec<f64> {
    (0..3)
        .flat_map(|r| (0..3).map(move |c| m[(r, c)]))
        .collect()
}

fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

fn check_len(finger: usize, what: &str, closed: usize, exact: usize) -> Result<()> {
    if closed == exact {
        Ok(())
    } else {
        Err(GraspError::Invalid(format!(
            "finger[{}]: the analysis has {closed} entries of {what} but the grasp gives {exact}; \
             the analysis does not belong to this grasp",
            finger + 1
        )))
    }
}

/// Compares a closed-form analysis with the exact-energy verifier on the same grasp.
///
/// `analysis` must be the full-terms analysis ([`crate::analysis::Terms::Full`]) of
/// `grasp`; the verifier is run with `options`. Each entry's difference is measured
/// against the largest magnitude of its own matrix or vector, except G, which is ~0 at
/// equilibrium and is measured against the largest finger wrench |G_k|, and the
/// eigenvalues, measured against max|λ|. With the default options the verifier is
/// accurate to ~1e-12 of that scale; the reference vectors' tolerance is 1e-9.
///
/// ```
/// use graspstab_core::analysis::{analyse, Options};
/// use graspstab_core::verify::{compare, VerifyOptions};
/// let grasp = graspstab_core::examples::yamada_example(4, 0.5).unwrap();
/// let closed = analyse(&grasp, &Options::default()).unwrap();
/// let c = compare(&grasp, &closed, &VerifyOptions::default()).unwrap();
/// assert!(c.agrees(1e-9), "{} differs by {:e}", c.largest_relative_diff_entry, c.largest_relative_diff);
/// assert!(c.entries.iter().any(|e| e.name == "H[2][2]"));
/// println!("{c}"); // the side-by-side table of `graspstab verify`
/// ```
pub fn compare(
    grasp: &Grasp,
    analysis: &GraspAnalysis,
    options: &VerifyOptions,
) -> Result<Comparison> {
    if analysis.fingers.len() != grasp.fingers.len() {
        return Err(GraspError::Invalid(format!(
            "the analysis has {} fingers but the grasp has {}: it does not belong to this grasp",
            analysis.fingers.len(),
            grasp.fingers.len()
        )));
    }
    let exact = exact_derivatives(grasp, options)?;
    comparison_of(analysis, &exact)
}

/// The entries of [`compare`] for an already computed [`ExactDerivatives`].
pub fn comparison_of(analysis: &GraspAnalysis, exact: &ExactDerivatives) -> Result<Comparison> {
    if analysis.fingers.len() != exact.fingers.len() {
        return Err(GraspError::Invalid(format!(
            "the analysis has {} fingers but the exact derivatives have {}",
            analysis.fingers.len(),
            exact.fingers.len()
        )));
    }
    let mut entries = Vec::new();
    let e = &mut entries;
    let finger_wrench_scale = analysis
        .fingers
        .iter()
        .map(|f| f.wrench.amax())
        .fold(analysis.wrench.amax(), f64::max);
    let (v, m3) = (Shape::Vector, Shape::Matrix(3));
    push(
        e,
        "G",
        analysis.wrench.as_slice(),
        exact.wrench.as_slice(),
        v,
        Some(finger_wrench_scale),
    );
    push(
        e,
        "H",
        &rows3(&analysis.stiffness),
        &rows3(&exact.stiffness),
        m3,
        None,
    );
    let (ec, ee) = (
        analysis.eigenvalues.as_slice(),
        exact.eigenvalues.as_slice(),
    );
    push(e, "eigenvalues", ec, ee, v, None);
    for (k, (fa, fe)) in analysis.fingers.iter().zip(&exact.fingers).enumerate() {
        let name = |what: &str| format!("finger[{}].{what}", k + 1);
        push(
            e,
            &name("G"),
            fa.wrench.as_slice(),
            fe.wrench.as_slice(),
            v,
            None,
        );
        push(
            e,
            &name("H"),
            &rows3(&fa.stiffness),
            &rows3(&fe.stiffness),
            m3,
            None,
        );
        let joint_vectors = [
            ("joint_torques", &fa.joint_torques, &fe.joint_torques),
            ("spring_preload", &fa.spring_preload, &fe.spring_preload),
            ("gravity_torque", &fa.gravity_torque, &fe.gravity_torque),
        ];
        for (what, c, x) in joint_vectors {
            check_len(k, what, c.len(), x.len())?;
            push(e, &name(what), c.as_slice(), x.as_slice(), v, None);
        }
        check_len(k, "jacobian", fa.jacobian.len(), fe.jacobian.len())?;
        let cols = Shape::Matrix(fa.jacobian.ncols());
        push(
            e,
            &name("jacobian"),
            &rows(&fa.jacobian),
            &rows(&fe.jacobian),
            cols,
            None,
        );
        match (&fe.finger_condition, &fa.condition) {
            // Three joints: the condition over the contact parameters (eqs 21, 30).
            (Some(cond), StabilityCondition::Rolling(_) | StabilityCondition::Sliding(_)) => {
                let closed: Vec<f64> = fa.condition.as_rows().into_iter().flatten().collect();
                check_len(k, "stability_condition", closed.len(), cond.len())?;
                let shape = Shape::Matrix(cond.ncols());
                push(
                    e,
                    &name("stability_condition"),
                    &closed,
                    &rows(cond),
                    shape,
                    None,
                );
            }
            // Otherwise: its eigenvalues in orthonormal tangent coordinates.
            _ => {
                let closed = fa.condition.eigenvalues();
                let exact = &fe.finger_condition_eigenvalues;
                check_len(
                    k,
                    "stability_condition_eigenvalues",
                    closed.len(),
                    exact.len(),
                )?;
                push(
                    e,
                    &name("stability_condition_eigenvalues"),
                    &closed,
                    exact,
                    v,
                    None,
                );
            }
        }
    }
    let (largest, which) = entries.iter().fold((0.0_f64, String::new()), |(m, n), e| {
        // `!(e ≤ m)` also picks a NaN difference, which must not hide.
        if !(e.relative_diff <= m) {
            (e.relative_diff, e.name.clone())
        } else {
            (m, n)
        }
    });
    let h_scale = exact.stiffness.amax().max(f64::MIN_POSITIVE);
    Ok(Comparison {
        entries,
        largest_relative_diff: largest,
        largest_relative_diff_entry: which,
        exact_stiffness_error_estimate: exact.error_estimate.stiffness / h_scale,
        max_closure_residual: exact.max_closure_residual,
        first_rotation_step: exact.first_rotation_step,
    })
}
