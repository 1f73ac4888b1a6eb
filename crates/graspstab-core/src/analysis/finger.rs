//! One finger's wrench and stiffness on the object: eqs (17)-(34), (41) of Yamada 2015.

use nalgebra::{
    Cholesky, DMatrix, DVector, Matrix2, Matrix3, Matrix3x2, SMatrix, Vector2, Vector3,
};

use super::chain::Chain3;
use super::Terms;
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Finger};
use crate::se2::{Pose, RotationCache};

/// z = [1, −1]ᵀ: pure rolling moves α = z α_o (D1).
const Z: Vector2<f64> = Vector2::new(1.0, -1.0);

/// The finger stability condition: the Hessian of the finger energy in its free contact
/// parameters must be positive definite (eqs 21, 30).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum StabilityCondition {
    /// `U^r_k,αα = zᵀ U_k,αα z` (eq 30, D2): one number for a rolling contact.
    Rolling(f64),
    /// `U_k,αα` (eq 21): the 2×2 matrix for a sliding contact.
    Sliding(Matrix2<f64>),
    /// Fingers with n ≠ 3 joints: the eigenvalues (ascending) of the Hessian of the
    /// finger energy on its closure manifold in orthonormal tangent coordinates; empty
    /// (and holding) when the manifold is a point, e.g. two joints and rolling.
    Tangent(Vec<f64>),
}

impl StabilityCondition {
    /// True when the condition is positive definite.
    pub fn holds(&self) -> bool {
        self.min_eigenvalue() > 0.0
    }

    /// The smallest eigenvalue of the condition.
    pub fn min_eigenvalue(&self) -> f64 {
        match self {
            StabilityCondition::Rolling(v) => *v,
            StabilityCondition::Sliding(m) => sym2_eigenvalues(m).0,
            StabilityCondition::Tangent(ev) => ev.first().copied().unwrap_or(f64::INFINITY),
        }
    }

    /// The condition's stored numbers: the value, the 2×2 matrix (column-major) or the
    /// eigenvalues (none for a point manifold). No allocation.
    pub(crate) fn numbers(&self) -> &[f64] {
        match self {
            StabilityCondition::Rolling(v) => std::slice::from_ref(v),
            StabilityCondition::Sliding(m) => m.as_slice(),
            StabilityCondition::Tangent(ev) => ev,
        }
    }

    /// Eigenvalues, ascending.
    pub fn eigenvalues(&self) -> Vec<f64> {
        match self {
            StabilityCondition::Rolling(v) => vec![*v],
            StabilityCondition::Sliding(m) => {
                let (a, b) = sym2_eigenvalues(m);
                vec![a, b]
            }
            StabilityCondition::Tangent(ev) => ev.clone(),
        }
    }

    /// The condition as a row-major square matrix (1×1 or 2×2; diagonal k×k for
    /// [`StabilityCondition::Tangent`]).
    pub fn as_rows(&self) -> Vec<Vec<f64>> {
        match self {
            StabilityCondition::Rolling(v) => vec![vec![*v]],
            StabilityCondition::Sliding(m) => {
                vec![vec![m[(0, 0)], m[(0, 1)]], vec![m[(1, 0)], m[(1, 1)]]]
            }
            // Diagonal in its own eigenbasis: only the eigenvalues are meaningful.
            StabilityCondition::Tangent(ev) => (0..ev.len())
                .map(|r| {
                    (0..ev.len())
                        .map(|c| if r == c { ev[r] } else { 0.0 })
                        .collect()
                })
                .collect(),
        }
    }
}

/// Eigenvalues of a symmetric 2×2 matrix, ascending.
pub(crate) fn sym2_eigenvalues(m: &Matrix2<f64>) -> (f64, f64) {
    let (big, small) = sym2_eigenvalues_by_magnitude(m);
    (big.min(small), big.max(small))
}

/// The symmetric part's entries (a, b, d) of a 2×2 matrix.
fn sym2_entries(m: &Matrix2<f64>) -> (f64, f64, f64) {
    (m[(0, 0)], 0.5 * (m[(0, 1)] + m[(1, 0)]), m[(1, 1)])
}

/// Eigenvalues of a symmetric 2×2 matrix (its off-diagonal averaged), the one of larger
/// magnitude first. That one is `mean ± radius` with the sign of the mean (no
/// cancellation), the other `det / it`, so a small eigenvalue of an ill-conditioned
/// matrix keeps the relative accuracy of the determinant instead of losing the digits of
/// the large one.
fn sym2_eigenvalues_by_magnitude(m: &Matrix2<f64>) -> (f64, f64) {
    let (a, b, d) = sym2_entries(m);
    let (mean, half_gap) = (0.5 * (a + d), 0.5 * (a - d));
    let radius = half_gap.hypot(b);
    let big = if mean >= 0.0 {
        mean + radius
    } else {
        mean - radius
    };
    let small = if big != 0.0 {
        (a * d - b * b) / big
    } else {
        0.0
    };
    (big, small)
}

/// [`sym2_eigenvalues_by_magnitude`] with their unit eigenvectors.
pub(crate) fn sym2_eigen(m: &Matrix2<f64>) -> [(f64, Vector2<f64>); 2] {
    let (a, b, d) = sym2_entries(m);
    let (big, small) = sym2_eigenvalues_by_magnitude(m);
    // The eigenvector of `big` from the better of the two rows of (m − big·I) (m = a·I:
    // any basis).
    let (r1, r2) = (Vector2::new(b, big - a), Vector2::new(big - d, b));
    let v = if r1.norm_squared() >= r2.norm_squared() {
        r1
    } else {
        r2
    };
    let v1 = if v.norm_squared() > 0.0 {
        v.normalize()
    } else {
        Vector2::x()
    };
    [(big, v1), (small, Vector2::new(-v1.y, v1.x))]
}

/// The energy derivatives of eq (20) at the initial point, over ε_o = (x_o, y_o, ζ_o) and
/// α_k = (α_ok, α_fk).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EnergyDerivatives {
    /// U_k,ε = Lfk B_oᵀ Lfk w.
    pub eps: Vector3<f64>,
    /// U_k,α = [[−u₂ᵀ, κ_o], [−u₂ᵀ, −κ_f]] Lfk w = [−f_y, −f_y].
    pub alpha: Vector2<f64>,
    /// U_k,εε.
    pub eps_eps: Matrix3<f64>,
    /// U_k,εα (3×2).
    pub eps_alpha: Matrix3x2<f64>,
    /// U_k,αα (2×2).
    pub alpha_alpha: Matrix2<f64>,
}

/// Everything the closed forms give for one finger.
///
/// Joint-space quantities are `n`-vectors and `n×n` matrices; their storage is reused
/// when a grasp is evaluated again, so repeated evaluation does not allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerAnalysis {
    /// Rolling or sliding.
    pub model: ContactModel,
    /// `Lfk f` used (N), in Σ_Lfk.
    pub force: Vector2<f64>,
    /// κ_o at the contact.
    pub object_curvature: f64,
    /// κ_f at the contact.
    pub finger_curvature: f64,
    /// Σ_Lfk in the base frame.
    pub contact_frame: Pose,
    /// Σ_Lok = Σ_Lfk A_r(π) (eq 12) in the object frame Σ_bo.
    pub object_contact_frame: Pose,
    /// `Lfk J` (3×n), eq (14).
    pub jacobian: DMatrix<f64>,
    /// τ_gk (A2).
    pub gravity_torque: DVector<f64>,
    /// S_gk (A4).
    pub gravity_stiffness: DMatrix<f64>,
    /// S_Lfk (B6).
    pub contact_stiffness: DMatrix<f64>,
    /// τ_sk = Lfk Jᵀ Lfk w − τ_gk (eq 41): the spring torques holding the grasp.
    pub joint_torques: DVector<f64>,
    /// q_ck = S_k⁻¹ τ_sk: the spring preload (eq 7).
    pub spring_preload: DVector<f64>,
    /// `Lfk B_o`: object motions seen at the contact frame.
    pub object_in_contact: Matrix3<f64>,
    /// `Lfk S` of eq (19).
    pub contact_space_stiffness: Matrix3<f64>,
    /// The energy derivatives of eq (20).
    pub energy: EnergyDerivatives,
    /// Q_k = ∂α_kᵀ/∂ε_o (eqs 26, 34): 3×2 for sliding, first column for rolling
    /// (∂α_ok/∂ε_o; the second column is then its negative, ∂α_fk/∂ε_o).
    pub dalpha_deps: Matrix3x2<f64>,
    /// G_k (eqs 24, 32).
    pub wrench: Vector3<f64>,
    /// H_k (eqs 25, 33).
    pub stiffness: Matrix3<f64>,
    /// The finger stability condition (eqs 21, 30).
    pub condition: StabilityCondition,
    /// True when the finger presses: −f_x > τ_f·F ([`super::Options::normal_force_tolerance`];
    /// the grasp analysis sets it, knowing the force scale F).
    pub presses: bool,
    pub(crate) chain_inverse: Matrix3<f64>,
    /// The forward kinematics of a three-joint finger, kept for the sensitivities (which
    /// would otherwise evaluate the joints' sines and cosines again).
    pub(crate) chain: Option<Chain3>,
    /// The joints' and the round tip's rotations of the last evaluation, so evaluating
    /// unchanged angles again skips their `sin_cos` (see [`RotationCache`]).
    pub(crate) rotations: RotationCache<4>,
}

impl FingerAnalysis {
    pub(crate) fn empty() -> Self {
        FingerAnalysis {
            model: ContactModel::Rolling,
            force: Vector2::zeros(),
            object_curvature: 0.0,
            finger_curvature: 0.0,
            contact_frame: Pose::identity(),
            object_contact_frame: Pose::identity(),
            jacobian: DMatrix::zeros(3, 3),
            gravity_torque: DVector::zeros(3),
            gravity_stiffness: DMatrix::zeros(3, 3),
            contact_stiffness: DMatrix::zeros(3, 3),
            joint_torques: DVector::zeros(3),
            spring_preload: DVector::zeros(3),
            object_in_contact: Matrix3::zeros(),
            contact_space_stiffness: Matrix3::zeros(),
            energy: EnergyDerivatives::default(),
            dalpha_deps: Matrix3x2::zeros(),
            wrench: Vector3::zeros(),
            stiffness: Matrix3::zeros(),
            condition: StabilityCondition::Rolling(0.0),
            presses: false,
            chain_inverse: Matrix3::zeros(),
            chain: None,
            rotations: RotationCache::default(),
        }
    }

    /// The finger's own results that the grasp's overflow check covers besides G_k and
    /// H_k (which enter G and H), by their report names.
    pub(crate) fn checked_results(&self) -> [(&'static str, &[f64]); 3] {
        [
            ("joint_torques", self.joint_torques.as_slice()),
            ("spring_preload", self.spring_preload.as_slice()),
            ("stability_condition", self.condition.numbers()),
        ]
    }

    /// True when the finger presses and its stability condition holds.
    pub fn is_stable(&self) -> bool {
        self.presses && self.condition.holds()
    }

    /// `∂α_ok/∂ε_o` for rolling (eq 34) — the paper's Q^fr.
    pub fn rolling_q(&self) -> Vector3<f64> {
        self.dalpha_deps.column(0).into_owned()
    }
}

/// The contact matrix `[[−u₂, −u₂], [κ_o, −κ_f]]` (3×2) of eqs (13), (20).
#[inline]
pub(crate) fn contact_matrix(kappa_o: f64, kappa_f: f64) -> Matrix3x2<f64> {
    Matrix3x2::new(0.0, 0.0, -1.0, -1.0, kappa_o, -kappa_f)
}

/// `m · C` with C the [`contact_matrix`], skipping the products with its constant
/// zeros and ones: the same numbers as the full product (only the sign of a zero may
/// differ).
#[inline]
pub(crate) fn times_contact_matrix<const R: usize>(
    m: &SMatrix<f64, R, 3>,
    kappa_o: f64,
    kappa_f: f64,
) -> SMatrix<f64, R, 2> {
    let (m1, m2) = (m.column(1), m.column(2));
    SMatrix::from_columns(&[-m1 + m2 * kappa_o, -m1 - m2 * kappa_f])
}

/// `Cᵀ · x` with C the [`contact_matrix`], like [`times_contact_matrix`].
#[inline]
pub(crate) fn contact_matrix_transpose_times<const C: usize>(
    x: &SMatrix<f64, 3, C>,
    kappa_o: f64,
    kappa_f: f64,
) -> SMatrix<f64, 2, C> {
    let (x1, x2) = (x.row(1), x.row(2));
    SMatrix::from_rows(&[-x1 + x2 * kappa_o, -x1 - x2 * kappa_f])
}

/// `bᵀ · x` for a `b = aB_b` of eq (1), whose last row is `[0, 0, 1]`, skipping the
/// products with those constants: the same numbers as the full product (only the sign
/// of a zero may differ).
#[inline]
pub(crate) fn b_transpose_times<const C: usize>(
    b: &Matrix3<f64>,
    x: &SMatrix<f64, 3, C>,
) -> SMatrix<f64, 3, C> {
    debug_assert!(b[(2, 0)] == 0.0 && b[(2, 1)] == 0.0 && b[(2, 2)] == 1.0);
    SMatrix::from_fn(|r, j| {
        let (x0, x1) = (x[(0, j)], x[(1, j)]);
        let head = b[(0, r)] * x0 + b[(1, r)] * x1;
        if r == 2 {
            head + x[(2, j)]
        } else {
            head
        }
    })
}

/// `m · b` for a `b = aB_b` of eq (1), like [`b_transpose_times`].
#[inline]
pub(crate) fn times_b(m: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    debug_assert!(b[(2, 0)] == 0.0 && b[(2, 1)] == 0.0 && b[(2, 2)] == 1.0);
    let (m0, m1, m2) = (m.column(0), m.column(1), m.column(2));
    Matrix3::from_columns(&[
        m0 * b[(0, 0)] + m1 * b[(1, 0)],
        m0 * b[(0, 1)] + m1 * b[(1, 1)],
        m0 * b[(0, 2)] + m1 * b[(1, 2)] + m2,
    ])
}

/// `[[κ_o, κ_o], [κ_o, −κ_f]]` of U_αα in eq (20).
#[inline]
pub(crate) fn curvature_block(kappa_o: f64, kappa_f: f64) -> Matrix2<f64> {
    Matrix2::new(kappa_o, kappa_o, kappa_o, -kappa_f)
}

/// Q = −U_εα U_αα⁻¹ and H_k = U_εε + Q U_εαᵀ of a sliding contact (eqs 25, 26), or
/// `None` when U_αα is singular (or not finite).
///
/// U_αα⁻¹ is applied through the eigenvectors v₁, v₂ of the symmetric U_αα, the eigenvalue
/// of larger magnitude first: `Q = −Σ (U_εα vᵢ) vᵢᵀ / λᵢ`, `H_k = U_εε − Σ (U_εα vᵢ)(U_εα
/// vᵢ)ᵀ / λᵢ`. The same numbers as `adj(U_αα) / det U_αα` in exact arithmetic, but
/// when U_αα is ill-conditioned (large curvatures make its entries ~1e9 while its small
/// eigenvalue is ~1e2) the rounding error of `det U_αα = ad − b²` then stays in the small
/// eigenvalue's term, instead of scaling the large term that cancels most of U_εε: on a
/// random grasp with cond U_αα = 1.5e7 the inverse gave H_k to 4.6e-5 of its largest
/// entry, this to 4.7e-10 (both against the exact energy; `tests/random_grasps.rs`).
/// U_αα that is not a finite number: the curvatures (times the contact force, eqs 20, 30)
/// exceed double precision; not a stability boundary.
#[cold]
fn contact_overflow(finger: &Finger, kappa_o: f64, kappa_f: f64) -> GraspError {
    GraspError::ContactOverflow {
        finger: finger.name.clone(),
        object_curvature: kappa_o,
        finger_curvature: kappa_f,
    }
}

fn sliding_reduction(
    u_ee: &Matrix3<f64>,
    u_ea: &Matrix3x2<f64>,
    u_aa: &Matrix2<f64>,
) -> Option<(Matrix3x2<f64>, Matrix3<f64>)> {
    let eigen = sym2_eigen(u_aa);
    if !eigen
        .iter()
        .all(|(lambda, _)| lambda.is_finite() && *lambda != 0.0)
    {
        return None;
    }
    let mut q = Matrix3x2::zeros();
    let mut h = *u_ee;
    for (lambda, v) in eigen {
        let c = u_ea * v;
        q -= c * v.transpose() / lambda;
        h -= c * c.transpose() / lambda;
    }
    Some((q, h))
}

/// A reciprocal condition number of the finger Jacobian with its translational rows
/// made dimensionless by the finger's length scale, so the test does not depend on units.
///
/// With `D = diag(1/L, 1/L, 1)` this is `1 / (‖D J‖₁ ‖J⁻¹ D⁻¹‖₁)` (largest column sums);
/// the diagonal scalings are applied to rows and columns directly instead of as
/// matrix products.
fn jacobian_rcond(j: &Matrix3<f64>, j_inv: &Matrix3<f64>, length: f64) -> f64 {
    let row_scale = [1.0 / length, 1.0 / length, 1.0]; // D
    let col_scale = [length, length, 1.0]; // D⁻¹
    let mut norm_a = 0.0_f64;
    let mut norm_ai = 0.0_f64;
    for c in 0..3 {
        let mut col_a = 0.0;
        let mut col_ai = 0.0;
        for r in 0..3 {
            col_a += (row_scale[r] * j[(r, c)]).abs();
            col_ai += (j_inv[(r, c)] * col_scale[c]).abs();
        }
        norm_a = norm_a.max(col_a);
        norm_ai = norm_ai.max(col_ai);
    }
    1.0 / (norm_a * norm_ai).max(f64::MIN_POSITIVE)
}

/// Below this reciprocal condition number the finger Jacobian is called singular.
pub const SINGULAR_RCOND: f64 = 1e-10;

#[inline]
fn write_vec(dst: &mut DVector<f64>, src: &Vector3<f64>) {
    if dst.len() != 3 {
        *dst = DVector::zeros(3);
    }
    dst.copy_from_slice(src.as_slice());
}

#[inline]
fn write_mat(dst: &mut DMatrix<f64>, src: &Matrix3<f64>) {
    if dst.shape() != (3, 3) {
        *dst = DMatrix::zeros(3, 3);
    }
    dst.copy_from(src);
}

/// Evaluates the closed forms of one three-joint finger into `out`.
///
/// `object_pose` is Σ_bo in the base frame, `gravity` in the base frame. The finger is
/// assumed validated (three joints, symmetric stiffness, finite numbers, κ_o + κ_f > 0);
/// a stiffness that is not positive definite is an error. Returns the sum of the joint
/// torques, the preload and the stability condition ([`FingerAnalysis::checked_results`],
/// summed from the locals), which is finite when they all are (the grasp's overflow
/// check; the finger's wrench and stiffness are checked in G, H).
pub(crate) fn analyse_finger3(
    finger: &Finger,
    object_pose: &Pose,
    gravity: &Vector2<f64>,
    terms: Terms,
    out: &mut FingerAnalysis,
) -> Result<f64> {
    // Built in place in `out` (kept for the sensitivities) rather than moved there at the end.
    let chain = &*out
        .chain
        .insert(Chain3::with_rotations(finger, &mut out.rotations));
    let f = finger.contact.force;
    let (kappa_o, kappa_f) = (finger.contact.object_curvature, finger.tip.curvature());
    let model = finger.contact.model;

    // Eq (14) and its inverse; a singular finger cannot follow the object.
    let j = chain.jacobian();
    let length = chain
        .in_contact
        .iter()
        .map(|p| p.translation().norm())
        .fold(0.0_f64, f64::max)
        .max(1e-9);
    // An exactly singular J has no inverse: its reciprocal condition number is 0.
    let (j_inv, rcond) = match j.try_inverse() {
        Some(inv) => (inv, jacobian_rcond(&j, &inv, length)),
        None => (Matrix3::zeros(), 0.0),
    };
    if !(rcond > SINGULAR_RCOND) {
        return Err(GraspError::SingularJacobian {
            finger: finger.name.clone(),
            rcond,
        });
    }

    // Gravity (A2, A4) and the joint torques of eq (41).
    let (tau_g, s_g) = chain.gravity_terms(finger, gravity);
    let w = Vector3::new(f.x, f.y, 0.0); // Lfk w with Lfk n = 0 (rolling, D3; sliding, C1)
    let tau_s = j.transpose() * w - tau_g;
    let s_k = Matrix3::from_column_slice(finger.stiffness.as_slice());
    // The only positive-definiteness check of a three-joint stiffness on the path of
    // `evaluate_into` (see `validate_for_closed_forms`).
    let Some(cholesky) = Cholesky::new(s_k) else {
        return Err(GraspError::StiffnessNotSpd {
            finger: finger.name.clone(),
            reason: "it has an eigenvalue <= 0".into(),
        });
    };
    let preload = cholesky.solve(&tau_s);

    // Eq (19): the joint-space stiffness seen at the contact.
    let s_lf = chain.contact_term(&f);
    let joint_space = match terms {
        Terms::Full => s_k + s_g + s_lf,
        Terms::Structural => s_k,
    };
    let lf_s = j_inv.transpose() * joint_space * j_inv;

    // Object motion at the contact, Lfk B_o, and the contact matrix of eq (13).
    let object_in_lf = chain.contact.inverse() * *object_pose;
    let b_o = object_in_lf.b_matrix();
    let p_o = object_in_lf.translation();

    // Eq (20). The force terms vanish in the structural model.
    let (fx, p_f) = match terms {
        Terms::Full => (f.x, p_o.dot(&f)),
        Terms::Structural => (0.0, 0.0),
    };
    let sb = times_b(&lf_s, &b_o);
    let sc = times_contact_matrix(&lf_s, kappa_o, kappa_f);
    let mut u_ee = b_transpose_times(&b_o, &sb);
    u_ee[(2, 2)] += p_f;
    let mut u_ea = b_transpose_times(&b_o, &sc);
    u_ea[(2, 0)] += fx;
    u_ea[(2, 1)] += fx;
    let u_aa = contact_matrix_transpose_times(&sc, kappa_o, kappa_f)
        + fx * curvature_block(kappa_o, kappa_f);
    let energy = EnergyDerivatives {
        eps: b_transpose_times(&b_o, &w),
        alpha: Vector2::new(-f.y, -f.y),
        eps_eps: u_ee,
        eps_alpha: u_ea,
        alpha_alpha: u_aa,
    };

    let (q, h, g_k, condition, condition_sum) = match model {
        ContactModel::Rolling => {
            // Eqs (32)-(34), (D2): one free parameter α_o with α_f = −α_o.
            let u = u_ea * Z;
            let s = Z.dot(&(u_aa * Z));
            if !s.is_finite() {
                return Err(contact_overflow(finger, kappa_o, kappa_f));
            }
            if !(s.abs() > 1e-300) {
                return Err(GraspError::DegenerateContact {
                    finger: finger.name.clone(),
                    value: s,
                });
            }
            let q = -u / s;
            let h = u_ee + q * u.transpose();
            let mut q2 = Matrix3x2::zeros();
            q2.set_column(0, &q);
            q2.set_column(1, &(-q));
            let g_k = b_transpose_times(&b_o, &w);
            (q2, h, g_k, StabilityCondition::Rolling(s), s)
        }
        ContactModel::Sliding => {
            // Eqs (24)-(26): both parameters free, f_y = 0.
            if !u_aa.iter().all(|x| x.is_finite()) {
                return Err(contact_overflow(finger, kappa_o, kappa_f));
            }
            let Some((q, h)) = sliding_reduction(&u_ee, &u_ea, &u_aa) else {
                return Err(GraspError::DegenerateContact {
                    finger: finger.name.clone(),
                    value: u_aa.determinant(),
                });
            };
            let w_s = Vector3::new(f.x, 0.0, 0.0);
            (
                q,
                h,
                b_transpose_times(&b_o, &w_s),
                StabilityCondition::Sliding(u_aa),
                u_aa.sum(),
            )
        }
    };

    out.model = model;
    out.force = f;
    out.object_curvature = kappa_o;
    out.finger_curvature = kappa_f;
    out.contact_frame = chain.contact;
    out.object_contact_frame = object_pose.inverse() * chain.contact * Pose::half_turn();
    write_mat(&mut out.jacobian, &j);
    write_vec(&mut out.gravity_torque, &tau_g);
    write_mat(&mut out.gravity_stiffness, &s_g);
    write_mat(&mut out.contact_stiffness, &s_lf);
    write_vec(&mut out.joint_torques, &tau_s);
    write_vec(&mut out.spring_preload, &preload);
    out.object_in_contact = b_o;
    out.contact_space_stiffness = lf_s;
    out.energy = energy;
    out.dalpha_deps = q;
    out.wrench = g_k;
    out.stiffness = 0.5 * (h + h.transpose());
    out.condition = condition;
    out.presses = f.x < 0.0;
    out.chain_inverse = j_inv;
    Ok(tau_s.sum() + preload.sum() + condition_sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliding_reduction_is_the_schur_complement_of_u_alpha_alpha() {
        let u_ee = Matrix3::new(9.0, 1.0, -2.0, 1.0, 7.0, 0.5, -2.0, 0.5, 3.0);
        let u_ea = Matrix3x2::new(1.0, -0.5, 2.0, 0.3, -1.0, 4.0);
        // Positive definite, indefinite, diagonal, a multiple of the identity.
        for u_aa in [
            Matrix2::new(5.0, 1.5, 1.5, 2.0),
            Matrix2::new(-3.0, 2.0, 2.0, 1.0),
            Matrix2::new(4.0, 0.0, 0.0, -0.5),
            Matrix2::new(2.5, 0.0, 0.0, 2.5),
        ] {
            let inv = u_aa.try_inverse().unwrap();
            let (q, h) = sliding_reduction(&u_ee, &u_ea, &u_aa).unwrap();
            assert!((q - (-u_ea * inv)).amax() < 1e-14, "{u_aa}");
            assert!(
                (h - (u_ee - u_ea * inv * u_ea.transpose())).amax() < 1e-13,
                "{u_aa}"
            );
            assert_eq!(h, h.transpose());
        }
        let singular = Matrix2::new(1.0, 2.0, 2.0, 4.0);
        assert!(sliding_reduction(&u_ee, &u_ea, &singular).is_none());
        let not_finite = Matrix2::new(f64::NAN, 0.0, 0.0, 1.0);
        assert!(sliding_reduction(&u_ee, &u_ea, &not_finite).is_none());
    }

    #[test]
    fn contact_matrix_products_equal_the_full_products() {
        let m = Matrix3::new(2.0, -0.3, 0.7, 0.1, 5.0, -1.1, 0.4, 0.9, 3.0);
        let (ko, kf) = (12.5, -40.0);
        let c = contact_matrix(ko, kf);
        assert_eq!(times_contact_matrix(&m, ko, kf), m * c);
        let x = m * c;
        assert_eq!(
            contact_matrix_transpose_times(&x, ko, kf),
            c.transpose() * x
        );
    }

    #[test]
    fn b_matrix_products_equal_the_full_products() {
        let b = Pose::new(0.03, -0.071, 2.3).b_matrix();
        let m = Matrix3::new(2.0, -0.3, 0.7, 0.1, 5.0, -1.1, 0.4, 0.9, 3.0);
        assert_eq!(times_b(&m, &b), m * b);
        assert_eq!(b_transpose_times(&b, &m), b.transpose() * m);
        let x = Matrix3x2::new(1.5, -2.0, 0.25, 7.0, -3.0, 0.5);
        assert_eq!(b_transpose_times(&b, &x), b.transpose() * x);
        let w = Vector3::new(-10.0, 2.45, 0.0);
        assert_eq!(b_transpose_times(&b, &w), b.transpose() * w);
    }
}
