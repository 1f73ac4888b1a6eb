//! The grasp wrench and stiffness (eqs 38-40), the eigen-decomposition and the verdict.

use nalgebra::{Matrix3, Vector2, Vector3};

use super::finger::{analyse_finger3, FingerAnalysis};
use super::general::analyse_finger_general;
use super::validate::validate_for_closed_forms;
use super::{validate, Options};
use crate::error::{GraspError, Result};
use crate::model::Grasp;
use crate::se2::OMEGA;

/// Why a grasp is not stable. A grasp may have several reasons at once.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Reason {
    /// G ≠ 0: the forces do not hold the object (eq 40).
    NotInEquilibrium {
        /// The residual wrench G.
        residual: Vector3<f64>,
    },
    /// A scaled eigenvalue (of D H D, [`super::margin`]) is ≤ 0: the object is not held
    /// against a displacement along `direction`.
    NonPositiveEigenvalue {
        /// Index in the ascending scaled eigenvalues.
        index: usize,
        /// The scaled eigenvalue (N/m).
        value: f64,
        /// Its unit eigenvector in (x_o, y_o, L·ζ_o) (Σ_bo, L the analysis's length).
        direction: Vector3<f64>,
    },
    /// A scaled eigenvalue is positive but not above `threshold` =
    /// [`Options::eigen_tolerance`](super::Options::eigen_tolerance) · max|λ̃|: too small
    /// against the largest to count as positive (round-off of H could change its sign).
    EigenvalueBelowTolerance {
        /// Index in the ascending scaled eigenvalues.
        index: usize,
        /// The scaled eigenvalue (N/m), > 0.
        value: f64,
        /// τ · max|λ̃| (N/m).
        threshold: f64,
        /// Its unit eigenvector in (x_o, y_o, L·ζ_o).
        direction: Vector3<f64>,
    },
    /// A finger's stability condition (eqs 21, 30) is not positive definite: the
    /// finger's joints would move away by themselves.
    FingerConditionFails {
        /// Finger index.
        finger: usize,
        /// The smallest eigenvalue of the condition.
        min_eigenvalue: f64,
    },
    /// A finger pulls on the object (f_x > τ_f·F, [`Options::normal_force_tolerance`](super::Options::normal_force_tolerance)) instead of pressing.
    FingerPulls {
        /// Finger index.
        finger: usize,
        /// Its normal force f_x.
        normal_force: f64,
    },
    /// A finger's normal force is zero within the tolerance of the forces:
    /// |f_x| ≤ τ_f·F ([`Options::normal_force_tolerance`](super::Options::normal_force_tolerance)).
    /// Nothing presses the contact, so whatever it carries sideways round-off decides.
    NoNormalForce {
        /// Finger index.
        finger: usize,
        /// Its normal force f_x (N).
        normal_force: f64,
        /// τ_f·F (N).
        threshold: f64,
    },
    /// A contact with a friction coefficient μ is outside its cone:
    /// |f_y| > μ·(−f_x) + τ_f·F. It slips, so the rolling (or sliding) model does not hold.
    OutsideFrictionCone {
        /// Finger index.
        finger: usize,
        /// |f_y| / (−f_x) (+∞ when the finger does not press).
        ratio: f64,
        /// μ.
        friction: f64,
    },
}

impl Reason {
    /// A short human-readable sentence; `names` are the finger names.
    pub fn describe(&self, names: &[&str]) -> String {
        let name = |k: usize| names.get(k).copied().unwrap_or("?").to_string();
        match *self {
            Reason::NotInEquilibrium { residual } => format!(
                "not in equilibrium: residual wrench G = [{:.3e}, {:.3e}, {:.3e}] (N, N, N m)",
                residual.x, residual.y, residual.z
            ),
            Reason::NonPositiveEigenvalue {
                index,
                value,
                direction,
            } => format!(
                "scaled eigenvalue {} of H is {:.6e} N/m <= 0 along (x, y, L*zeta) = [{:.4}, {:.4}, {:.4}]",
                index + 1,
                value,
                direction.x,
                direction.y,
                direction.z
            ),
            Reason::EigenvalueBelowTolerance {
                index,
                value,
                threshold,
                direction,
            } => format!(
                "scaled eigenvalue {} of H is {:.6e} N/m: positive, but not above the tolerance {:.3e} N/m (tau times the largest in magnitude), so it does not count as positive; along (x, y, L*zeta) = [{:.4}, {:.4}, {:.4}]",
                index + 1,
                value,
                threshold,
                direction.x,
                direction.y,
                direction.z
            ),
            Reason::FingerConditionFails {
                finger,
                min_eigenvalue,
            } => format!(
                "finger '{}': stability condition fails (smallest eigenvalue {:.6e} <= 0)",
                name(finger),
                min_eigenvalue
            ),
            Reason::FingerPulls {
                finger,
                normal_force,
            } => format!(
                "finger '{}' pulls on the object (f_x = {} N > 0)",
                name(finger),
                normal_force
            ),
            Reason::NoNormalForce {
                finger,
                normal_force,
                threshold,
            } => format!(
                "finger '{}' does not press on the object: its normal force f_x = {:.3e} N is zero within the tolerance {:.3e} N of the forces (tau_f times the force scale F)",
                name(finger),
                normal_force,
                threshold
            ),
            Reason::OutsideFrictionCone {
                finger,
                ratio,
                friction,
            } => format!(
                "finger '{}' is outside its friction cone: |f_y|/(-f_x) = {} > mu = {} (it slips)",
                name(finger),
                if ratio.is_finite() {
                    format!("{ratio:.6e}")
                } else {
                    "inf (no normal force)".to_string()
                },
                friction
            ),
        }
    }

    /// A stable machine-readable tag.
    pub fn code(&self) -> &'static str {
        match self {
            Reason::NotInEquilibrium { .. } => "not_in_equilibrium",
            Reason::NonPositiveEigenvalue { .. } => "non_positive_eigenvalue",
            Reason::EigenvalueBelowTolerance { .. } => "eigenvalue_below_tolerance",
            Reason::FingerConditionFails { .. } => "finger_condition_fails",
            Reason::FingerPulls { .. } => "finger_pulls",
            Reason::NoNormalForce { .. } => "no_normal_force",
            Reason::OutsideFrictionCone { .. } => "outside_friction_cone",
        }
    }

    /// The kind of the reason as a flag of [`ReasonCodes`].
    pub fn flag(&self) -> ReasonCodes {
        match self {
            Reason::NotInEquilibrium { .. } => ReasonCodes::NOT_IN_EQUILIBRIUM,
            Reason::NonPositiveEigenvalue { .. } => ReasonCodes::NON_POSITIVE_EIGENVALUE,
            Reason::EigenvalueBelowTolerance { .. } => ReasonCodes::EIGENVALUE_BELOW_TOLERANCE,
            Reason::FingerConditionFails { .. } => ReasonCodes::FINGER_CONDITION_FAILS,
            Reason::FingerPulls { .. } => ReasonCodes::FINGER_PULLS,
            Reason::NoNormalForce { .. } => ReasonCodes::NO_NORMAL_FORCE,
            Reason::OutsideFrictionCone { .. } => ReasonCodes::OUTSIDE_FRICTION_CONE,
        }
    }
}

bitflags::bitflags! {
    /// The kinds of [`Reason`] a verdict gives, one bit each, without their numbers: what
    /// a batch keeps per sample ([`crate::batch::BatchResults::reasons`]). Empty for a
    /// stable grasp. The bits are fixed (they are part of the Python API's `reason_flags`):
    /// bit i is the i-th of [`ReasonCodes::CODES`].
    ///
    /// ```
    /// use graspstab_core::analysis::{analyse, Options, ReasonCodes};
    /// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
    /// let codes = analyse(&g, &Options::default()).unwrap().reason_codes();
    /// assert_eq!(codes, ReasonCodes::NON_POSITIVE_EIGENVALUE); // it tips over
    /// assert_eq!(codes.names().collect::<Vec<_>>(), ["non_positive_eigenvalue"]);
    /// ```
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub struct ReasonCodes: u8 {
        /// [`Reason::NotInEquilibrium`].
        const NOT_IN_EQUILIBRIUM = 1;
        /// [`Reason::NonPositiveEigenvalue`].
        const NON_POSITIVE_EIGENVALUE = 1 << 1;
        /// [`Reason::FingerConditionFails`].
        const FINGER_CONDITION_FAILS = 1 << 2;
        /// [`Reason::FingerPulls`].
        const FINGER_PULLS = 1 << 3;
        /// [`Reason::EigenvalueBelowTolerance`].
        const EIGENVALUE_BELOW_TOLERANCE = 1 << 4;
        /// [`Reason::NoNormalForce`].
        const NO_NORMAL_FORCE = 1 << 5;
        /// [`Reason::OutsideFrictionCone`].
        const OUTSIDE_FRICTION_CONE = 1 << 6;
    }
}

impl ReasonCodes {
    /// The [`Reason::code`] of each bit, from bit 0 up.
    pub const CODES: [&'static str; 7] = [
        "not_in_equilibrium",
        "non_positive_eigenvalue",
        "finger_condition_fails",
        "finger_pulls",
        "eigenvalue_below_tolerance",
        "no_normal_force",
        "outside_friction_cone",
    ];

    /// The flag of a [`Reason::code`], `None` for an unknown code.
    pub fn from_code(code: &str) -> Option<Self> {
        let bit = Self::CODES.iter().position(|c| *c == code)?;
        Self::from_bits(1 << bit)
    }

    /// The codes of the set flags, in bit order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::CODES
            .into_iter()
            .enumerate()
            .filter(move |(bit, _)| self.bits() & (1 << bit) != 0)
            .map(|(_, code)| code)
    }
}

/// The analysis of a grasp: G, H (eq 40) in Σ_bo, their eigen-structure, per-finger
/// results and the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspAnalysis {
    /// G = G_go + Σ G_k (eq 40).
    pub wrench: Vector3<f64>,
    /// H = H_go + Σ H_k (eq 40).
    pub stiffness: Matrix3<f64>,
    /// G_go: the object's weight as a wrench in Σ_bo (eq 39).
    pub object_wrench: Vector3<f64>,
    /// H_go: nonzero when the centre of mass is away from the object frame (eq 39).
    pub object_stiffness: Matrix3<f64>,
    /// Eigenvalues of H, ascending.
    pub eigenvalues: Vector3<f64>,
    /// Unit eigenvectors as columns (`eigenvectors.column(i)` belongs to
    /// `eigenvalues[i]`), each signed so its largest-magnitude component is positive.
    pub eigenvectors: Matrix3<f64>,
    /// The length L (m) of the scaled eigenvalues ([`super::margin::resolve_length`]).
    pub length: f64,
    /// Eigenvalues of D H D, D = diag(1, 1, 1/L), ascending, all in N/m: the verdict's
    /// "positive" test is on these ([`super::margin`]).
    pub scaled_eigenvalues: Vector3<f64>,
    /// Their unit eigenvectors as columns, in (x_o, y_o, L·ζ_o), signed like
    /// [`GraspAnalysis::eigenvectors`]. The object displacement of column i is
    /// D · column i.
    pub scaled_eigenvectors: Matrix3<f64>,
    /// True when G is zero within the tolerance of [`Options::equilibrium_tolerance`].
    pub equilibrium: bool,
    /// Per-finger results, in the order of the grasp's fingers.
    pub fingers: Vec<FingerAnalysis>,
    /// Why the grasp is not stable (empty when it is).
    pub reasons: Vec<Reason>,
}

impl Default for GraspAnalysis {
    fn default() -> Self {
        GraspAnalysis {
            wrench: Vector3::zeros(),
            stiffness: Matrix3::zeros(),
            object_wrench: Vector3::zeros(),
            object_stiffness: Matrix3::zeros(),
            eigenvalues: Vector3::zeros(),
            eigenvectors: Matrix3::identity(),
            length: 1.0,
            scaled_eigenvalues: Vector3::zeros(),
            scaled_eigenvectors: Matrix3::identity(),
            equilibrium: false,
            fingers: Vec::new(),
            reasons: Vec::new(),
        }
    }
}

impl GraspAnalysis {
    /// Stable: in equilibrium, every scaled eigenvalue of H above the tolerance, every
    /// finger condition positive definite and every finger pressing.
    pub fn stable(&self) -> bool {
        self.reasons.is_empty()
    }

    /// The unit-free stability margin: the smallest scaled eigenvalue (N/m).
    ///
    /// ```
    /// use graspstab_core::analysis::{analyse, Options};
    /// let g = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
    /// let a = analyse(&g, &Options::default()).unwrap();
    /// assert_eq!(a.margin(), a.scaled_eigenvalues[0]);
    /// assert!(a.margin() > 0.0 && a.stable());
    /// ```
    pub fn margin(&self) -> f64 {
        self.scaled_eigenvalues[0]
    }

    /// The kinds of the [`reasons`](GraspAnalysis::reasons), as flags.
    pub fn reason_codes(&self) -> ReasonCodes {
        self.reasons
            .iter()
            .fold(ReasonCodes::empty(), |set, r| set | r.flag())
    }
}

/// G_go and H_go of the object's weight (eq 39): with `U_go = −m_o p_goᵀ g` and
/// `p_go = p_bo + R_bo (x_o + Rot(ζ_o) c)`.
///
/// ```
/// use graspstab_core::analysis::object_gravity_terms;
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let (w, h) = object_gravity_terms(&g);
/// assert!((w.y - 0.5 * 9.8).abs() < 1e-12); // G_go = m_o g [u2; 0]
/// assert_eq!(h.norm(), 0.0);
/// ```
pub fn object_gravity_terms(grasp: &Grasp) -> (Vector3<f64>, Matrix3<f64>) {
    object_gravity_terms_for_mass(grasp, grasp.object.mass)
}

/// [`object_gravity_terms`] for an object of mass `mass` instead of the grasp's (both
/// terms are linear in it: `mass = 1` gives ∂/∂m_o).
pub(crate) fn object_gravity_terms_for_mass(
    grasp: &Grasp,
    mass: f64,
) -> (Vector3<f64>, Matrix3<f64>) {
    let o = &grasp.object;
    let g_o = o.pose.inverse_transform_vector(&grasp.gravity); // gravity in Σ_bo
    let force = -mass * g_o;
    let moment = -mass * g_o.dot(&(OMEGA * o.com));
    let mut h = Matrix3::zeros();
    h[(2, 2)] = mass * g_o.dot(&o.com);
    (Vector3::new(force.x, force.y, moment), h)
}

/// Reusable evaluation state: evaluating the same-shaped grasp again does not allocate.
///
/// ```
/// use graspstab_core::analysis::{Evaluator, Options};
/// let mut grasp = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// let mut ev = Evaluator::new(Options::default());
/// let stable_before = ev.evaluate(&grasp).unwrap().stable();
/// grasp.fingers[0].joints[0].position += 0.01; // planners change values in place
/// let _ = ev.evaluate(&grasp); // and evaluate again, reusing the buffers
/// assert!(stable_before);
/// ```
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    /// The options used by [`Evaluator::evaluate`].
    pub options: Options,
    analysis: GraspAnalysis,
}

impl Evaluator {
    /// A new evaluator.
    pub fn new(options: Options) -> Self {
        Evaluator {
            options,
            analysis: GraspAnalysis::default(),
        }
    }

    /// Evaluates the grasp and returns the analysis (three-joint fingers by the closed
    /// forms, others by the bordered system of [`super::general`]), which
    /// stays valid until the next call.
    pub fn evaluate(&mut self, grasp: &Grasp) -> Result<&GraspAnalysis> {
        evaluate_into(grasp, &self.options, &mut self.analysis)?;
        Ok(&self.analysis)
    }

    /// [`Evaluator::evaluate`] without its input validation, for a `grasp` that passes
    /// [`validate`]`(grasp, None)`; the batch establishes that once for its template and
    /// per sample for the values it sets ([`super::validate::sample_values_pass`]).
    /// Given that, the result and any error are those of [`Evaluator::evaluate`]: its
    /// validation would pass, and an error of the analysis would be returned unchanged.
    pub(crate) fn evaluate_prevalidated(&mut self, grasp: &Grasp) -> Result<&GraspAnalysis> {
        analyse_validated(grasp, &self.options, &mut self.analysis)?;
        Ok(&self.analysis)
    }

    /// The analysis of the last call of [`Evaluator::evaluate`]: complete when that call
    /// succeeded; after an error found during the analysis (a singular finger, a
    /// stiffness that is not positive definite, ...) partly overwritten.
    pub fn last(&self) -> &GraspAnalysis {
        &self.analysis
    }
}

/// Evaluates `grasp` into `out`, reusing its buffers. On an error `out` may be partly
/// overwritten.
pub fn evaluate_into(grasp: &Grasp, options: &Options, out: &mut GraspAnalysis) -> Result<()> {
    validate_for_closed_forms(grasp)?;
    analyse_validated(grasp, options, out).map_err(|e| match validate(grasp, None) {
        // Inputs a full validation rejects: its error, as if it had run first.
        Err(invalid) => invalid,
        Ok(()) => e,
    })
}

/// [`evaluate_into`] after [`validate_for_closed_forms`]: a three-joint stiffness that
/// is not positive definite is reported by `analyse_finger3`. Always inlined into its
/// two callers ([`evaluate_into`] and [`Evaluator::evaluate_prevalidated`]): one shared
/// copy out of line cost [`Evaluator::evaluate`] 17 instructions.
#[inline(always)]
fn analyse_validated(grasp: &Grasp, options: &Options, out: &mut GraspAnalysis) -> Result<()> {
    let n = grasp.fingers.len();
    if out.fingers.len() > n {
        out.fingers.truncate(n);
    }
    while out.fingers.len() < n {
        out.fingers.push(FingerAnalysis::empty());
    }
    let object_pose = grasp.object.pose;
    let (mut g, mut h) = match options.terms {
        super::Terms::Full => object_gravity_terms(grasp),
        super::Terms::Structural => {
            let (w, _) = object_gravity_terms(grasp);
            (w, Matrix3::zeros())
        }
    };
    out.object_wrench = g;
    out.object_stiffness = h;
    // Finite when every result is (an ∞ or a NaN makes a sum non-finite, as in
    // validation); a sum of finite values can overflow too, which only sends the check
    // to `overflow`.
    let mut check = 0.0;
    for (finger, fa) in grasp.fingers.iter().zip(out.fingers.iter_mut()) {
        if finger.joints.len() == 3 {
            check += analyse_finger3(finger, &object_pose, &grasp.gravity, options.terms, fa)?;
        } else {
            analyse_finger_general(finger, &object_pose, &grasp.gravity, options.terms, fa)
                .map_err(|e| match e {
                    GraspError::Overflow { quantity, .. } => {
                        super::validate::overflow_error(grasp, quantity)
                    }
                    e => e,
                })?;
            for (_, values) in fa.checked_results() {
                check += values.iter().sum::<f64>();
            }
        }
        g += fa.wrench;
        h += fa.stiffness;
    }
    out.wrench = g;
    out.stiffness = h;
    let (values, vectors) = crate::linalg::sorted_eigen3(&h);
    out.eigenvalues = values;
    out.eigenvectors = vectors;
    let fingers = &out.fingers;
    out.length = super::margin::resolve_length_with(grasp, options, || {
        fingers
            .iter()
            .map(|f| f.object_contact_frame.translation().norm())
            .fold(0.0, f64::max)
    });
    let (scaled, scaled_vectors) = super::margin::scaled_eigen(&h, out.length);
    out.scaled_eigenvalues = scaled;
    out.scaled_eigenvectors = scaled_vectors;
    // Finite inputs can still overflow (lengths of 1e300 squared): an error, never an
    // infinity or a NaN in an `Ok` analysis.
    check += g.sum() + h.sum() + values.sum() + scaled.sum();
    if !check.is_finite() {
        if let Some(e) = overflow(grasp, out) {
            return Err(e);
        }
    }
    let force_scale = force_scale(grasp, out);
    out.equilibrium = in_equilibrium(grasp, out, force_scale, options.equilibrium_tolerance);
    let normal_threshold = options.normal_force_tolerance * force_scale;
    for fa in out.fingers.iter_mut() {
        fa.presses = -fa.force.x > normal_threshold;
    }
    judge(grasp, out, options.eigen_tolerance, normal_threshold);
    Ok(())
}

/// Analyses a grasp with the three-joint closed forms of Yamada 2015.
///
/// ```
/// use graspstab_core::analysis::{analyse, Options};
/// let g = graspstab_core::examples::yamada_example(2, 0.5).unwrap();
/// let a = analyse(&g, &Options::default()).unwrap();
/// assert!(a.stable()); // grasped under the palm: a pendulum, stable
/// ```
pub fn analyse(grasp: &Grasp, options: &Options) -> Result<GraspAnalysis> {
    let mut out = GraspAnalysis::default();
    evaluate_into(grasp, options, &mut out)?;
    Ok(out)
}

/// The [`GraspError::Overflow`] naming the first result that is not finite, or `None`
/// when every one is (the quick sum of `analyse_validated` itself overflowed).
#[cold]
#[inline(never)]
fn overflow(grasp: &Grasp, a: &GraspAnalysis) -> Option<GraspError> {
    let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
    let grasp_results = [
        ("wrench".to_owned(), a.wrench.as_slice()),
        ("stiffness".to_owned(), a.stiffness.as_slice()),
        ("eigenvalues".to_owned(), a.eigenvalues.as_slice()),
        (
            "scaled_eigenvalues".to_owned(),
            a.scaled_eigenvalues.as_slice(),
        ),
    ];
    let finger_results = a.fingers.iter().enumerate().flat_map(|(k, f)| {
        f.checked_results()
            .map(|(what, values)| (format!("finger[{}].{what}", k + 1), values))
    });
    let (quantity, _) = grasp_results
        .into_iter()
        .chain(finger_results)
        .find(|(_, values)| !finite(values))?;
    Some(super::validate::overflow_error(grasp, quantity))
}

/// The force scale F = m_o |g| + Σ |f_k| (N) of the tolerances on forces.
#[inline(always)]
fn force_scale(grasp: &Grasp, a: &GraspAnalysis) -> f64 {
    let weight = grasp.object.mass * grasp.gravity.norm();
    a.fingers.iter().fold(weight, |sum, f| sum + f.force.norm())
}

fn in_equilibrium(grasp: &Grasp, a: &GraspAnalysis, force: f64, tol: f64) -> bool {
    let mut length = grasp.object.com.norm();
    for f in &a.fingers {
        length = length.max(f.object_contact_frame.translation().norm());
    }
    let force = force.max(1e-300);
    let length = length.max(1e-300);
    let r = a.wrench;
    Vector2::new(r.x, r.y).norm() <= tol * force && r.z.abs() <= tol * force * length
}

/// Always inlined, like its caller [`analyse_validated`]: left out of line once that had
/// two callers, it cost [`Evaluator::evaluate`] 23 instructions.
#[inline(always)]
fn judge(grasp: &Grasp, a: &mut GraspAnalysis, eigen_tol: f64, normal_threshold: f64) {
    a.reasons.clear();
    // Room for every reason at once, so a changing verdict never allocates again.
    a.reasons.reserve(1 + 3 + 3 * a.fingers.len());
    if !a.equilibrium {
        a.reasons
            .push(Reason::NotInEquilibrium { residual: a.wrench });
    }
    let threshold = eigen_tol * a.scaled_eigenvalues.amax();
    for i in 0..3 {
        let value = a.scaled_eigenvalues[i];
        if !(value > threshold) {
            let direction = a.scaled_eigenvectors.column(i).into_owned();
            a.reasons.push(if value > 0.0 {
                Reason::EigenvalueBelowTolerance {
                    index: i,
                    value,
                    threshold,
                    direction,
                }
            } else {
                Reason::NonPositiveEigenvalue {
                    index: i,
                    value,
                    direction,
                }
            });
        }
    }
    for (k, (f, finger)) in a.fingers.iter().zip(&grasp.fingers).enumerate() {
        if !f.presses {
            a.reasons.push(if f.force.x > normal_threshold {
                Reason::FingerPulls {
                    finger: k,
                    normal_force: f.force.x,
                }
            } else {
                Reason::NoNormalForce {
                    finger: k,
                    normal_force: f.force.x,
                    threshold: normal_threshold,
                }
            });
        }
        if let Some(mu) = finger.contact.friction {
            let (tangential, normal) = (f.force.y.abs(), -f.force.x);
            if tangential > mu * normal + normal_threshold {
                a.reasons.push(Reason::OutsideFrictionCone {
                    finger: k,
                    ratio: if normal > 0.0 {
                        tangential / normal
                    } else {
                        f64::INFINITY
                    },
                    friction: mu,
                });
            }
        }
        if !f.condition.holds() {
            a.reasons.push(Reason::FingerConditionFails {
                finger: k,
                min_eigenvalue: f.condition.min_eigenvalue(),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_reason_flag_is_the_bit_of_its_code() {
        let reasons = [
            Reason::NotInEquilibrium {
                residual: Vector3::zeros(),
            },
            Reason::NonPositiveEigenvalue {
                index: 0,
                value: -1.0,
                direction: Vector3::x(),
            },
            Reason::FingerConditionFails {
                finger: 0,
                min_eigenvalue: -1.0,
            },
            Reason::FingerPulls {
                finger: 1,
                normal_force: 1.0,
            },
            Reason::EigenvalueBelowTolerance {
                index: 0,
                value: 1e-20,
                threshold: 1e-9,
                direction: Vector3::z(),
            },
            Reason::NoNormalForce {
                finger: 0,
                normal_force: 1e-16,
                threshold: 1e-9,
            },
            Reason::OutsideFrictionCone {
                finger: 0,
                ratio: 2.0,
                friction: 0.5,
            },
        ];
        for (bit, r) in reasons.iter().enumerate() {
            assert_eq!(r.flag().bits(), 1 << bit);
            assert_eq!(ReasonCodes::CODES[bit], r.code());
            assert_eq!(ReasonCodes::from_code(r.code()), Some(r.flag()));
            assert_eq!(r.flag().names().collect::<Vec<_>>(), [r.code()]);
        }
        assert_eq!(ReasonCodes::all().names().count(), reasons.len());
        assert_eq!(ReasonCodes::from_code("stable"), None);
    }
}
