//! The closed forms of an analysis side by side with the exact-energy verifier: what
//! `graspstab verify FILE` prints.

use nalgebra::{DMatrix, Matrix3};

use super::worst::{max_abs, nan_max, Worst};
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
    /// The largest `relative_diff` of all entries; NaN when any entry's is NaN (a NaN is
    /// never passed over, see [`super::Worst`]).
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
    /// True when every entry agrees to `relative_tolerance` of its scale (false when any
    /// difference is NaN).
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
pub(crate) enum Shape {
    Vector,
    /// A matrix with this many columns, given row by row.
    Matrix(usize),
}

/// Appends the entries of one vector or matrix, measured against `scale` (default: its
/// own largest closed-form magnitude, NaN when it holds a NaN).
pub(crate) fn push(
    entries: &mut Vec<ComparisonEntry>,
    name: &str,
    closed: &[f64],
    exact: &[f64],
    shape: Shape,
    scale: Option<f64>,
) {
    let scale = scale.unwrap_or_else(|| max_abs(closed.iter().copied()));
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
    let finger_wrench_scale = max_abs(
        analysis
            .fingers
            .iter()
            .flat_map(|f| f.wrench.iter())
            .chain(analysis.wrench.iter())
            .copied(),
    );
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
    let mut largest = Worst::default();
    for e in &entries {
        largest.record(e.relative_diff, || e.name.clone());
    }
    let h_scale = nan_max(max_abs(exact.stiffness.iter().copied()), f64::MIN_POSITIVE);
    Ok(Comparison {
        entries,
        largest_relative_diff: largest.value,
        largest_relative_diff_entry: largest.name,
        exact_stiffness_error_estimate: exact.error_estimate.stiffness / h_scale,
        max_closure_residual: exact.max_closure_residual,
        first_rotation_step: exact.first_rotation_step,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{analyse, Options};

    /// Example 1 (m_o = 0.5 kg), its closed forms and its verifier result.
    fn example_1() -> (GraspAnalysis, ExactDerivatives) {
        let grasp = crate::examples::yamada_example(1, 0.5).unwrap();
        let closed = analyse(&grasp, &Options::default()).unwrap();
        let exact = exact_derivatives(&grasp, &VerifyOptions::default()).unwrap();
        (closed, exact)
    }

    /// One NaN planted in any compared field of either side makes the comparison
    /// disagree, names that entry and reports NaN (the old `!(d <= m)` fold took a NaN
    /// and replaced it by the next finite entry: `agrees(1e-9)` stayed true).
    #[test]
    fn nan_difference_never_agrees() {
        let (closed, exact) = example_1();
        let clean = comparison_of(&closed, &exact).unwrap();
        assert!(clean.agrees(1e-9), "{clean}");
        type Plant = fn(&mut GraspAnalysis, &mut ExactDerivatives);
        let plants: [(&str, Plant); 22] = [
            ("G[1]", |_, x| x.wrench[1] = f64::NAN),
            ("H[1][1]", |_, x| x.stiffness[(1, 1)] = f64::NAN),
            ("eigenvalues[0]", |_, x| x.eigenvalues[0] = f64::NAN),
            ("finger[2].G[0]", |_, x| x.fingers[1].wrench[0] = f64::NAN),
            ("finger[2].H[0][0]", |_, x| {
                x.fingers[1].stiffness[(0, 0)] = f64::NAN
            }),
            ("finger[1].joint_torques[2]", |_, x| {
                x.fingers[0].joint_torques[2] = f64::NAN
            }),
            ("finger[1].spring_preload[0]", |_, x| {
                x.fingers[0].spring_preload[0] = f64::NAN
            }),
            ("finger[2].gravity_torque[1]", |_, x| {
                x.fingers[1].gravity_torque[1] = f64::NAN
            }),
            ("finger[2].jacobian[1][2]", |_, x| {
                x.fingers[1].jacobian[(1, 2)] = f64::NAN
            }),
            ("finger[1].stability_condition[0][0]", |_, x| {
                x.fingers[0].finger_condition.as_mut().unwrap()[(0, 0)] = f64::NAN
            }),
            // The tangent-eigenvalue form (fingers with other than three joints).
            ("finger[2].stability_condition_eigenvalues[0]", |_, x| {
                x.fingers[1].finger_condition = None;
                x.fingers[1].finger_condition_eigenvalues[0] = f64::NAN;
            }),
            // The closed-form side: a NaN there also poisons its block's scale.
            ("G[2]", |c, _| c.wrench[2] = f64::NAN),
            ("H[0][1]", |c, _| c.stiffness[(0, 1)] = f64::NAN),
            ("eigenvalues[2]", |c, _| c.eigenvalues[2] = f64::NAN),
            ("finger[1].G[2]", |c, _| c.fingers[0].wrench[2] = f64::NAN),
            ("finger[1].H[2][2]", |c, _| {
                c.fingers[0].stiffness[(2, 2)] = f64::NAN
            }),
            ("finger[2].joint_torques[0]", |c, _| {
                c.fingers[1].joint_torques[0] = f64::NAN
            }),
            ("finger[2].spring_preload[2]", |c, _| {
                c.fingers[1].spring_preload[2] = f64::NAN
            }),
            ("finger[1].gravity_torque[0]", |c, _| {
                c.fingers[0].gravity_torque[0] = f64::NAN
            }),
            ("finger[1].jacobian[0][1]", |c, _| {
                c.fingers[0].jacobian[(0, 1)] = f64::NAN
            }),
            ("finger[2].stability_condition[0][0]", |c, _| {
                if let StabilityCondition::Rolling(u) = &mut c.fingers[1].condition {
                    *u = f64::NAN;
                }
            }),
            // The issue's case: three NaNs in one result, the last followed by finite
            // entries.
            ("H[1][1]", |_, x| {
                x.stiffness[(1, 1)] = f64::NAN;
                x.fingers[1].stiffness[(0, 0)] = f64::NAN;
                x.fingers[1].jacobian[(1, 2)] = f64::NAN;
            }),
        ];
        for (first_nan, plant) in plants {
            let (mut c, mut x) = (closed.clone(), exact.clone());
            plant(&mut c, &mut x);
            let cmp = comparison_of(&c, &x).unwrap();
            assert!(!cmp.agrees(1e-9), "{first_nan}: a NaN agrees\n{cmp}");
            assert!(
                !cmp.agrees(f64::INFINITY),
                "{first_nan}: agrees at tolerance inf"
            );
            assert!(cmp.largest_relative_diff.is_nan(), "{first_nan}");
            let names: Vec<&str> = cmp
                .entries
                .iter()
                .filter(|e| e.relative_diff.is_nan())
                .map(|e| e.name.as_str())
                .collect();
            assert_eq!(
                cmp.largest_relative_diff_entry, names[0],
                "{first_nan}: the first NaN entry is the one named"
            );
            assert!(
                names.contains(&first_nan),
                "{first_nan}: not among the NaN entries {names:?}"
            );
        }
    }
}
