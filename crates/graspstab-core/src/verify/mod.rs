//! An exact-energy verifier, independent of the paper's closed-form derivatives.
//!
//! The closed forms of [`crate::analysis`] (eqs 14-41 and Appendices A-D) are checked here
//! against the model itself: the exact nonlinear potential energy of the grasp (eq 38) is
//! evaluated at small object displacements ε = (x_o, y_o, ζ_o) and differentiated
//! numerically. Nothing of [`crate::analysis`] is used except its input check
//! [`crate::analysis::validate`].
//!
//! * The object moves as `Σ_o = Σ_bo · A_t([x_o, y_o]) · A_r(ζ_o)` (eq 2) and stores
//!   `U_go = −m_o p_goᵀ g` (eq 39).
//! * Finger k stores `U_k(q_d) = ½ (q_c + q_d)ᵀ S_k (q_c + q_d) − Σ_l m_kl p_gklᵀ g`
//!   (eqs 7-10). The preload q_c makes the finger exert its contact force at q_d = 0:
//!   `S_k q_c = τ_s = Jᵀ w − τ_g` (eq 41), where the twist Jacobian J (eq 14) and the
//!   gravity torque τ_g (eq 11) are themselves extrapolated finite differences of the
//!   forward kinematics and of the gravity energy. Relative to the initial point the
//!   spring energy is `τ_sᵀ q_d + ½ q_dᵀ S_k q_d`: the work of the preload that holds the
//!   initial contact force, plus the springs.
//! * The fingertip stays on the object surface: the closure of eq (12),
//!   `Σ_Lfk(q_d) A_C(κ_f, α_f) A_r(π) = Σ_bo A_t(x_o) A_r(ζ_o) ᵒA_Lok A_C(κ_o, α_o)`,
//!   with α_f = −α_o for rolling (eq 29) and α_o, α_f free for sliding.
//! * The reduced finger energy U_k*(ε) is the *stationary* value of U_k over the closure
//!   manifold (eqs 21, 23, 30, 31) — a minimum when the finger condition holds, a saddle
//!   otherwise — found by Newton's method on the Lagrange system, by continuation from
//!   ε = 0 where q_d = 0, α = 0 is the solution by construction. Any joint count n ≥ 1 with
//!   n + (free contact parameters) ≥ 3 is handled.
//! * G and H (eq 40) are central differences of U(ε) = U_go + Σ_k U_k*(ε) at ε = 0 over
//!   halving steps, extrapolated (Richardson, Ridders' tableau), with error estimates.
//!   Every energy is evaluated as a small motion relative to the initial configuration
//!   (no cancellation of absolute coordinates), which makes H good to ~1e-12 of its
//!   largest entry; [`VerifyOptions`] documents the steps and tolerances.
//! * [`compare`] puts a closed-form [`crate::analysis::GraspAnalysis`] next to the
//!   exact values, entry by entry (what `graspstab verify FILE` prints).
//!
//! Cost: one [`exact_derivatives`] is ~10⁵ energy evaluations, about 10-50 ms for the
//! paper's two-finger grasps on one core — a check, not a hot path.
//!
//! ```
//! use graspstab_core::examples::yamada_example;
//! use graspstab_core::verify::{exact_derivatives, VerifyOptions};
//! let grasp = yamada_example(1, 0.1).unwrap();
//! let exact = exact_derivatives(&grasp, &VerifyOptions::default()).unwrap();
//! // The paper's Example 1 is symmetric about the y axis: h12 = h23 = 0 (eq 44).
//! let scale = exact.stiffness.amax();
//! assert!(exact.stiffness[(0, 1)].abs() < 1e-11 * scale);
//! assert!(exact.wrench.norm() < 1e-12); // the paper's forces hold the object
//! assert!(exact.relative_error_estimate() < 1e-10);
//! ```

pub(crate) mod compare;
mod finger;
mod motion;
pub(crate) mod richardson;
mod worst;

pub use compare::{compare, comparison_of, Comparison, ComparisonEntry};
pub use worst::{max_abs, max_abs_diff, nan_max, Worst};

use nalgebra::{DVector, Matrix3, Vector3};

use crate::analysis::validate;
use crate::error::{GraspError, Result};
use crate::model::Grasp;
use finger::{FingerModel, Tolerances};
use richardson::extrapolate;

/// Each retry after a failed constrained solve divides the first step by this.
const STEP_RETRY_FACTOR: f64 = 4.0;
/// Retries for accuracy alone (an error estimate above the target) stop after this many:
/// smaller steps only add rounding error, which the estimate does not fully see. Retries
/// after failed solves go on to `step_retries`.
const ACCURACY_RETRIES: i32 = 3;

/// Step sizes and tolerances of the verifier.
///
/// # How the defaults were chosen
///
/// * **Steps.** G and H are central differences of U(ε) over `levels` step sizes
///   h, h/2, h/4, …, combined by Richardson extrapolation; the tableau entry with the
///   smallest error estimate is kept. The error of a second difference is truncation,
///   O(h^2k) after k extrapolations, plus rounding, ~δ/h² for an energy noise δ. The
///   energy is evaluated relative to the initial configuration (small motions, no
///   cancellation), so δ is ~1e-16 of the energy *change*, and large first steps are
///   best: a rotation of 1e-2 rad and a translation of 1e-2 × the grasp size (largest
///   object-to-contact distance) move every contact by a similar ~0.3 mm. Six levels go
///   down to ~3e-4 rad. On the reference vectors this gives H to ~4e-13 and G to ~1e-15
///   relative to their largest entries (finger stability conditions to ~1e-11).
/// * **Retries.** Close to a finger's stability boundary the constrained stationary point
///   moves fast with ε and may cease to exist (a fold) within the first step; a very
///   stiff finger may be nonlinear on a scale shorter than the first step. A solve that
///   does not converge, even along a bisected path, or an error estimate above
///   `target_relative_error` (1e-10) restarts the whole tableau with the steps divided
///   by 4: for accuracy at most 3 times, for solves that fail at most `step_retries` (6)
///   times, down to a first rotation step of 2.4e-6 rad. The result with the smallest
///   error estimate is returned, and the step it used is reported in
///   [`ExactDerivatives::first_rotation_step`]. (Three retries in all, the earlier
///   default, left 11 of 6 000 random grasps unverified: a finger's stationary point
///   folded away within 4-9 µm of object motion; with up to six, all 11 verify, at a first
///   step of 3.9e-5 or 9.8e-6 rad, and agree with the closed forms to 5e-10. More
///   retries for accuracy alone made one of the 6 000 worse: 1.5e-9 instead of ~3e-10.)
/// * **Tolerances.** Newton stops when the closure residual is below
///   `closure_tolerance` (1e-14: translation relative to the finger length, and angle;
///   a few units of rounding) and the Lagrange stationarity below
///   `stationarity_tolerance` (1e-9 relative to the finger's largest generalised force).
///   The energy used is the Lagrangian value U − λᵀc, stationary in both the unknowns
///   and the multipliers, so both residuals enter only squared: at the tolerances that
///   is far below the rounding noise.
///
/// ```
/// use graspstab_core::verify::VerifyOptions;
/// let coarse = VerifyOptions { levels: 4, ..VerifyOptions::default() };
/// assert_eq!(coarse.rotation_step, 1e-2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerifyOptions {
    /// Largest rotation step of the ε differences (rad). Each Richardson level halves it.
    pub rotation_step: f64,
    /// Largest translation step (m); `None` = `rotation_step` times the grasp size (the
    /// largest distance from the object frame to a contact), so that a rotation step and
    /// a translation step move the contacts by similar amounts.
    pub translation_step: Option<f64>,
    /// Number of Richardson levels (2-30).
    pub levels: usize,
    /// How often the tableau is restarted with 4× smaller steps when a constrained solve
    /// fails; when the error estimate is above `target_relative_error`, at most 3 times
    /// (or this, if fewer).
    pub step_retries: i32,
    /// The relative error estimate (of H against max|H|, of G against the largest finger
    /// wrench) below which no retry with smaller steps is made.
    pub target_relative_error: f64,
    /// Closure residual at which Newton stops: translation divided by the finger length,
    /// and angle (dimensionless).
    pub closure_tolerance: f64,
    /// Stationarity residual at which Newton stops, relative to the largest generalised
    /// force of the finger at ε = 0. The reduced energy is insensitive to it to first order.
    pub stationarity_tolerance: f64,
    /// Newton iterations per attempt (failed attempts are retried along a halved path).
    pub max_iterations: usize,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            rotation_step: 1e-2,
            translation_step: None,
            levels: 6,
            step_retries: 6,
            target_relative_error: 1e-10,
            closure_tolerance: 1e-14,
            stationarity_tolerance: 1e-9,
            max_iterations: 30,
        }
    }
}

impl VerifyOptions {
    fn tolerances(&self) -> Tolerances {
        Tolerances {
            closure: self.closure_tolerance,
            stationarity: self.stationarity_tolerance,
            max_iterations: self.max_iterations,
        }
    }
}

/// Estimated absolute errors of the extrapolated derivatives (largest entry).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ErrorEstimate {
    /// Of the wrench G.
    pub wrench: f64,
    /// Of the stiffness H.
    pub stiffness: f64,
}

/// One finger's part of the exact derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactFinger {
    /// Finger name.
    pub name: String,
    /// U_k*(0) = U_k(0): spring energy ½ q_cᵀ S_k q_c plus link gravity energy (J).
    pub energy: f64,
    /// G_k = ∂U_k*/∂ε at 0 (eqs 24, 32), in Σ_bo.
    pub wrench: nalgebra::Vector3<f64>,
    /// H_k = ∂²U_k*/∂ε² at 0 (eqs 25, 33), in Σ_bo.
    pub stiffness: Matrix3<f64>,
    /// Eigenvalues (ascending) of the Hessian of U_k on the closure manifold at ε = 0, in
    /// orthonormal tangent coordinates of (q_d, α) (rad, m): one for a three-joint rolling
    /// finger, two for a three-joint sliding one, empty when the manifold is a point. Their
    /// signs are the finger stability condition (eqs 21, 30).
    pub finger_condition_eigenvalues: Vec<f64>,
    /// For a three-joint finger: the same Hessian over the free contact parameters, the
    /// joints following through the closure (eq 13) — the paper's U^r_k,αα (1×1, over α_o,
    /// eq 30) for rolling or U_k,αα (2×2, over α_o, α_f, eq 21) for sliding. `None` for
    /// other joint counts, where only the orthonormal form is defined.
    pub finger_condition: Option<nalgebra::DMatrix<f64>>,
    /// τ_s = Jᵀ w − τ_g (eq 41), from numerically differentiated kinematics and gravity.
    pub joint_torques: DVector<f64>,
    /// q_c = S_k⁻¹ τ_s (eq 7).
    pub spring_preload: DVector<f64>,
    /// τ_g = ∂U_g/∂q_d at 0 (eq 11).
    pub gravity_torque: DVector<f64>,
    /// The twist Jacobian of Σ_Lfk (eq 14), 3×n, by extrapolated differences.
    pub jacobian: nalgebra::DMatrix<f64>,
    /// Error estimates of G_k and H_k.
    pub error_estimate: ErrorEstimate,
    /// |∇U_k − J_cᵀ λ|_∞ / |∇U_k|_∞ at ε = 0: how stationary the initial point is.
    pub stationarity_at_zero: f64,
}

/// The exact-energy derivatives of a grasp at ε = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactDerivatives {
    /// U(0) = U_go(0) + Σ_k U_k*(0) (J), absolute (eq 38).
    pub energy: f64,
    /// G = ∂U/∂ε at 0 (eq 40), in Σ_bo.
    pub wrench: Vector3<f64>,
    /// H = ∂²U/∂ε² at 0 (eq 40), in Σ_bo.
    pub stiffness: Matrix3<f64>,
    /// Eigenvalues of H, ascending.
    pub eigenvalues: Vector3<f64>,
    /// G_go (eq 39).
    pub object_wrench: Vector3<f64>,
    /// H_go (eq 39).
    pub object_stiffness: Matrix3<f64>,
    /// Per finger, in the grasp's order.
    pub fingers: Vec<ExactFinger>,
    /// Error estimates of G and H (sums over the parts): the difference between
    /// Richardson levels.
    pub error_estimate: ErrorEstimate,
    /// The largest closure residual of all constrained solves (dimensionless).
    pub max_closure_residual: f64,
    /// The largest relative stationarity residual of all constrained solves.
    pub max_stationarity_residual: f64,
    /// The first (largest) rotation step of the tableau actually used (rad): the option's
    /// `rotation_step`, or smaller after retries (see [`VerifyOptions`]).
    pub first_rotation_step: f64,
    /// The first translation step actually used (m).
    pub first_translation_step: f64,
}

impl ExactDerivatives {
    /// The larger of the relative error estimates of H (against max|H|) and of G
    /// (against the largest finger wrench; G itself is ~0 at equilibrium).
    ///
    /// ```
    /// use graspstab_core::verify::{exact_derivatives, VerifyOptions};
    /// let g = graspstab_core::examples::yamada_example(5, 0.2).unwrap();
    /// let exact = exact_derivatives(&g, &VerifyOptions::default()).unwrap();
    /// assert!(exact.relative_error_estimate() < 1e-10);
    /// ```
    pub fn relative_error_estimate(&self) -> f64 {
        let h_scale = max_abs(self.stiffness.iter().copied());
        let h = self.error_estimate.stiffness / nan_max(h_scale, f64::MIN_POSITIVE);
        let g_scale = max_abs(
            self.fingers
                .iter()
                .flat_map(|f| f.wrench.iter())
                .chain(self.wrench.iter())
                .copied(),
        );
        let g = self.error_estimate.wrench / nan_max(g_scale, f64::MIN_POSITIVE);
        nan_max(h, g)
    }
}

/// The object's gravity energy change `U_go(ε) − U_go(0)` (eq 39), written without
/// cancellation: `p_go(ε) − p_go(0) = R_bo (x_o + (Rot(ζ_o) − I) c)`.
fn object_energy_change(grasp: &Grasp, eps: &Vector3<f64>) -> f64 {
    let o = &grasp.object;
    let (s, c_half) = (eps.z.sin(), (0.5 * eps.z).sin());
    let cos_minus_one = -2.0 * c_half * c_half;
    let c = o.com;
    let moved = nalgebra::Vector2::new(
        eps.x + cos_minus_one * c.x - s * c.y,
        eps.y + s * c.x + cos_minus_one * c.y,
    );
    -o.mass * o.pose.transform_vector(&moved).dot(&grasp.gravity)
}

fn object_energy(grasp: &Grasp) -> f64 {
    let o = &grasp.object;
    -o.mass * o.pose.transform_point(&o.com).dot(&grasp.gravity)
}

/// The largest distance from the object frame to a contact point (≥ 1 mm).
fn grasp_size(grasp: &Grasp) -> f64 {
    grasp
        .fingers
        .iter()
        .map(|f| (f.contact_frame().translation() - grasp.object.pose.translation()).norm())
        .fold(1e-3, f64::max)
}

fn models(grasp: &Grasp) -> Result<Vec<FingerModel<'_>>> {
    validate(grasp, None)?;
    grasp
        .fingers
        .iter()
        .map(|f| FingerModel::new(f, grasp.object.pose, grasp.gravity))
        .collect()
}

/// The reduced energy U_k*(ε) of finger `finger_index` (absolute, J): the stationary value
/// of the finger energy (eqs 7-10) over the joint displacements and free contact parameters
/// that satisfy the closure of eq (12) with the object displaced by `eps` (eqs 21-23,
/// 29-31).
///
/// ```
/// use graspstab_core::verify::reduced_finger_energy;
/// use nalgebra::Vector3;
/// let g = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// let u0 = reduced_finger_energy(&g, 0, Vector3::zeros()).unwrap();
/// let u1 = reduced_finger_energy(&g, 0, Vector3::new(0.0, 1e-4, 0.0)).unwrap();
/// assert!((u1 - u0).abs() < 1e-3);
/// ```
pub fn reduced_finger_energy(grasp: &Grasp, finger_index: usize, eps: Vector3<f64>) -> Result<f64> {
    validate(grasp, None)?;
    let finger = grasp.fingers.get(finger_index).ok_or_else(|| {
        GraspError::Invalid(format!(
            "finger index {finger_index} is out of range: the grasp has {} fingers",
            grasp.fingers.len()
        ))
    })?;
    let model = FingerModel::new(finger, grasp.object.pose, grasp.gravity)?;
    let s = model.stationary(&eps, &VerifyOptions::default().tolerances())?;
    Ok(model.energy_at_zero + s.energy_change)
}

/// The grasp energy U(ε) = U_go(ε) + Σ_k U_k*(ε) of eq (38) (absolute, J).
///
/// ```
/// use graspstab_core::verify::grasp_energy;
/// use nalgebra::Vector3;
/// let g = graspstab_core::examples::yamada_example(2, 0.5).unwrap();
/// let u = grasp_energy(&g, Vector3::new(0.0, 0.0, 1e-3)).unwrap();
/// assert!(u.is_finite());
/// ```
pub fn grasp_energy(grasp: &Grasp, eps: Vector3<f64>) -> Result<f64> {
    let models = models(grasp)?;
    let tol = VerifyOptions::default().tolerances();
    let mut u = object_energy(grasp) + object_energy_change(grasp, &eps);
    for m in &models {
        u += m.energy_at_zero + m.stationary(&eps, &tol)?.energy_change;
    }
    Ok(u)
}

/// The grasp energy change U(ε) − U(0) (eq 38, J), computed without the absolute energies
/// (every part as a small motion from the initial point), so that it keeps its relative
/// precision for small ε: the function to differentiate for one's own finite differences.
///
/// ```
/// use graspstab_core::verify::grasp_energy_change;
/// use nalgebra::Vector3;
/// let g = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// // At equilibrium the change is second order: ½ h² H_yy for a small y step.
/// let h = 1e-5;
/// let du = grasp_energy_change(&g, Vector3::new(0.0, h, 0.0)).unwrap();
/// assert!(du > 0.0 && du < 1e-6);
/// ```
pub fn grasp_energy_change(grasp: &Grasp, eps: Vector3<f64>) -> Result<f64> {
    let models = models(grasp)?;
    let tol = VerifyOptions::default().tolerances();
    let mut residuals = Residuals::default();
    Ok(energy_changes(grasp, &models, &eps, &tol, &mut residuals)?
        .iter()
        .sum())
}

/// Finite-difference stencil of one Richardson level: gradient and Hessian estimates of
/// every energy part (object first, then the fingers).
struct Level {
    gradients: Vec<Vec<f64>>,
    hessians: Vec<Vec<f64>>,
}

/// Residual bookkeeping across all constrained solves.
#[derive(Default)]
struct Residuals {
    closure: f64,
    stationarity: f64,
}

/// The energy changes of all parts at `eps`: `[ΔU_go, ΔU_1*, ..., ΔU_K*]`.
fn energy_changes(
    grasp: &Grasp,
    models: &[FingerModel<'_>],
    eps: &Vector3<f64>,
    tol: &Tolerances,
    residuals: &mut Residuals,
) -> Result<Vec<f64>> {
    let mut out = Vec::with_capacity(models.len() + 1);
    out.push(object_energy_change(grasp, eps));
    for m in models {
        let s = m.stationary(eps, tol)?;
        residuals.closure = nan_max(residuals.closure, s.closure);
        residuals.stationarity = nan_max(residuals.stationarity, s.stationarity);
        out.push(s.energy_change);
    }
    Ok(out)
}

fn level(
    grasp: &Grasp,
    models: &[FingerModel<'_>],
    step: &Vector3<f64>,
    tol: &Tolerances,
    residuals: &mut Residuals,
) -> Result<Level> {
    let parts = models.len() + 1;
    let mut eval = |e: Vector3<f64>| energy_changes(grasp, models, &e, tol, residuals);
    let unit = |i: usize| {
        let mut v = Vector3::zeros();
        v[i] = step[i];
        v
    };
    let mut gradients = vec![vec![0.0; 3]; parts];
    let mut hessians = vec![vec![0.0; 6]; parts];
    // U(0) − U(0) = 0 for every part: the centre of the stencil is exactly zero.
    let mut plus = Vec::with_capacity(3);
    let mut minus = Vec::with_capacity(3);
    for i in 0..3 {
        plus.push(eval(unit(i))?);
        minus.push(eval(-unit(i))?);
    }
    let mut entry = 0;
    for i in 0..3 {
        for j in 0..=i {
            let (ui, uj) = (unit(i), unit(j));
            let corners = if i == j {
                None
            } else {
                Some([
                    eval(ui + uj)?,
                    eval(ui - uj)?,
                    eval(-ui + uj)?,
                    eval(-ui - uj)?,
                ])
            };
            for p in 0..parts {
                let value = match &corners {
                    None => (plus[i][p] + minus[i][p]) / (step[i] * step[i]),
                    Some([pp, pm, mp, mm]) => {
                        (pp[p] - pm[p] - mp[p] + mm[p]) / (4.0 * step[i] * step[j])
                    }
                };
                hessians[p][entry] = value;
            }
            entry += 1;
        }
        for p in 0..parts {
            gradients[p][i] = (plus[i][p] - minus[i][p]) / (2.0 * step[i]);
        }
    }
    Ok(Level {
        gradients,
        hessians,
    })
}

/// The stencils of all Richardson levels, the first with `first` and each next one with
/// half the step.
fn tableau(
    grasp: &Grasp,
    models: &[FingerModel<'_>],
    first: &Vector3<f64>,
    count: usize,
    tol: &Tolerances,
    residuals: &mut Residuals,
) -> Result<Vec<Level>> {
    (0..count)
        .map(|i| {
            let step = first / f64::from(1u32 << i);
            level(grasp, models, &step, tol, residuals)
        })
        .collect()
}

fn unpack_hessian([h00, h10, h11, h20, h21, h22]: [f64; 6]) -> Matrix3<f64> {
    // Lower triangle, row by row: (0,0), (1,0), (1,1), (2,0), (2,1), (2,2).
    Matrix3::new(h00, h10, h20, h10, h11, h21, h20, h21, h22)
}

/// The gradient G, Hessian H (eq 40) of the exact grasp energy at ε = 0, per part, with
/// error estimates; plus the finger-side quantities from definitions (τ_s, q_c, J, τ_g,
/// the finger stability condition on the closure manifold).
///
/// Errors: the input checks of [`crate::analysis::validate`] (any joint count), a finger
/// whose closure Jacobian is singular at the initial point, and
/// [`GraspError::NoConvergence`] when the constrained stationary point is not found at
/// some displacement of the stencil.
///
/// ```
/// use graspstab_core::verify::{exact_derivatives, VerifyOptions};
/// use graspstab_core::analysis::{analyse, Options};
/// let grasp = graspstab_core::examples::yamada_example(3, 0.25).unwrap();
/// let exact = exact_derivatives(&grasp, &VerifyOptions::default()).unwrap();
/// let closed = analyse(&grasp, &Options::default()).unwrap();
/// let scale = closed.stiffness.amax();
/// assert!((exact.stiffness - closed.stiffness).amax() < 1e-10 * scale);
/// ```
pub fn exact_derivatives(grasp: &Grasp, options: &VerifyOptions) -> Result<ExactDerivatives> {
    if !(options.rotation_step.is_finite() && options.rotation_step > 0.0) {
        return Err(GraspError::OutOfRange {
            key: "VerifyOptions.rotation_step".into(),
            reason: format!("must be a positive number (got {})", options.rotation_step),
        });
    }
    if let Some(t) = options.translation_step {
        if !(t.is_finite() && t > 0.0) {
            return Err(GraspError::OutOfRange {
                key: "VerifyOptions.translation_step".into(),
                reason: format!("must be a positive number (got {t})"),
            });
        }
    }
    if options.levels < 2 || options.levels > 30 {
        return Err(GraspError::OutOfRange {
            key: "VerifyOptions.levels".into(),
            reason: format!("must be in 2..=30 (got {})", options.levels),
        });
    }
    let models = models(grasp)?;
    let tol = options.tolerances();
    let base_step = Vector3::new(
        options
            .translation_step
            .unwrap_or(options.rotation_step * grasp_size(grasp)),
        options
            .translation_step
            .unwrap_or(options.rotation_step * grasp_size(grasp)),
        options.rotation_step,
    );
    let conditions = models
        .iter()
        .map(|m| m.condition())
        .collect::<Result<Vec<_>>>()?;
    let mut best: Option<ExactDerivatives> = None;
    let mut failure = None;
    for attempt in 0..=options.step_retries.max(0) {
        if attempt > ACCURACY_RETRIES && best.is_some() {
            break;
        }
        let first = base_step / STEP_RETRY_FACTOR.powi(attempt);
        let mut residuals = Residuals::default();
        match tableau(grasp, &models, &first, options.levels, &tol, &mut residuals) {
            Ok(levels) => {
                let result = assemble(grasp, &models, &conditions, &levels, residuals, &first)?;
                let error = result.relative_error_estimate();
                if best
                    .as_ref()
                    .is_none_or(|b| error < b.relative_error_estimate())
                {
                    best = Some(result);
                }
                if error <= options.target_relative_error {
                    break;
                }
            }
            Err(e @ GraspError::NoConvergence { .. }) => failure = Some(e),
            Err(e) => return Err(e),
        }
    }
    best.ok_or_else(|| {
        failure.unwrap_or_else(|| GraspError::Invalid("the verifier made no attempt".into()))
    })
}

/// G, H and the per-finger parts from the Richardson levels of one tableau.
fn assemble(
    grasp: &Grasp,
    models: &[FingerModel<'_>],
    conditions: &[finger::ManifoldCondition],
    levels: &[Level],
    mut residuals: Residuals,
    first_step: &Vector3<f64>,
) -> Result<ExactDerivatives> {
    let part = |p: usize| {
        let g: Vec<Vec<f64>> = levels
            .iter()
            .map(|l| l.gradients.get(p).cloned().unwrap_or_default())
            .collect();
        let h: Vec<Vec<f64>> = levels
            .iter()
            .map(|l| l.hessians.get(p).cloned().unwrap_or_default())
            .collect();
        let (g, h) = (extrapolate(&g), extrapolate(&h));
        Ok::<_, GraspError>((
            Vector3::from(g.entries::<3>("the energy gradient")?),
            unpack_hessian(h.entries("the energy Hessian")?),
            ErrorEstimate {
                wrench: g.error,
                stiffness: h.error,
            },
        ))
    };
    let (object_wrench, object_stiffness, object_error) = part(0)?;
    let mut wrench = object_wrench;
    let mut stiffness = object_stiffness;
    let mut error = object_error;
    let mut energy = object_energy(grasp);
    let mut fingers = Vec::with_capacity(models.len());
    for (k, m) in models.iter().enumerate() {
        let (g, h, e) = part(k + 1)?;
        wrench += g;
        stiffness += h;
        error.wrench += e.wrench;
        error.stiffness += e.stiffness;
        energy += m.energy_at_zero;
        residuals.stationarity = nan_max(residuals.stationarity, m.stationarity_at_zero);
        let condition = conditions
            .get(k)
            .cloned()
            .unwrap_or(finger::ManifoldCondition {
                eigenvalues: Vec::new(),
                in_contact_parameters: None,
            });
        fingers.push(ExactFinger {
            name: m.name().to_string(),
            energy: m.energy_at_zero,
            wrench: g,
            stiffness: h,
            finger_condition_eigenvalues: condition.eigenvalues,
            finger_condition: condition.in_contact_parameters,
            joint_torques: m.joint_torques.clone(),
            spring_preload: m.spring_preload.clone(),
            gravity_torque: m.gravity_torque.clone(),
            jacobian: m.jacobian.clone(),
            error_estimate: e,
            stationarity_at_zero: m.stationarity_at_zero,
        });
    }
    let mut eigenvalues: Vec<f64> = nalgebra::SymmetricEigen::new(stiffness)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    eigenvalues.sort_by(f64::total_cmp);
    Ok(ExactDerivatives {
        energy,
        wrench,
        stiffness,
        eigenvalues: Vector3::from_column_slice(&eigenvalues),
        object_wrench,
        object_stiffness,
        fingers,
        error_estimate: error,
        max_closure_residual: residuals.closure,
        max_stationarity_residual: residuals.stationarity,
        first_rotation_step: first_step.z,
        first_translation_step: first_step.x,
    })
}
