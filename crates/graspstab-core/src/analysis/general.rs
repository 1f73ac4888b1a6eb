//! Fingers with any number of joints n ≥ 1 (the paper's future work).
//!
//! A finger's internal coordinates are y = (q_d, α): its n joint displacements and its
//! free contact parameters (one for rolling, α_f = −α_o; two for sliding). Its reduced
//! energy is stationary over y subject to the three closure equations (eq 12), so its
//! stiffness is the reduced Hessian of the Lagrangian — a Schur complement of the
//! bordered (KKT) matrix — and its wrench is the closure multiplier.
//!
//! With the multiplier equal to the contact wrench `Lfk w = [f; 0]`, the Hessian of the
//! Lagrangian in (ε_o, q_d, α) is block diagonal up to the ζ–α coupling (this is what
//! eqs 19-20 and (B5) say for n = 3):
//!
//! * joints: `W_qq = S_k + S_gk + S_Lfk` (n×n; eqs 7, A4, B6 for n joints),
//! * object rotation and contact parameters: `S_κk` of (B6),
//!
//! and the linearised closure (eq 13) is `Lfk J dq − C_a dα − Lfk B_o dε = 0` with
//! `C = [[−u₂, −u₂], [κ_o, −κ_f]]` (`C_a = C [1, −1]ᵀ` for rolling). For n = 3 the
//! Jacobian is square and the reduction is exactly eqs (25), (33); the closed forms of
//! [`super::FingerAnalysis`] stay the default (faster) path for three joints.
//!
//! The finger stability condition for n ≠ 3 is the Hessian of the finger energy on its
//! closure manifold (fixed object) in orthonormal tangent coordinates: its eigenvalues,
//! none when the manifold is a point (n + free parameters = 3, e.g. two joints rolling).
//!
//! ```
//! use graspstab_core::analysis::{analyse, Options, StabilityCondition};
//! let mut grasp = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
//! // Drop the last joint of each finger and move the tip onto the second link:
//! // a two-joint rolling finger has a rigid closure manifold.
//! for f in &mut grasp.fingers {
//!     f.joints.pop();
//!     f.stiffness = f.stiffness.view((0, 0), (2, 2)).into_owned();
//! }
//! let a = analyse(&grasp, &Options::default()).unwrap();
//! assert!(matches!(&a.fingers[0].condition, StabilityCondition::Tangent(ev) if ev.is_empty()));
//! assert!((a.stiffness - a.stiffness.transpose()).norm() < 1e-9 * a.stiffness.norm());
//! ```

use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Matrix3x2, Vector2, Vector3};

use super::chain::ChainN;
use super::finger::{
    contact_matrix, curvature_block, EnergyDerivatives, FingerAnalysis, StabilityCondition,
};
use super::Terms;
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Finger};
use crate::se2::Pose;

/// Below this ratio of the smallest to the largest singular value of the closure
/// Jacobian `[J, −C_a]` the finger is called singular (it cannot follow the object).
pub const SINGULAR_CLOSURE: f64 = 1e-10;

/// Number of free contact parameters: 1 rolling (α_f = −α_o), 2 sliding.
pub fn free_contact_parameters(model: ContactModel) -> usize {
    match model {
        ContactModel::Rolling => 1,
        ContactModel::Sliding => 2,
    }
}

/// The bordered system of one finger and its solution, kept for sensitivities.
///
/// Coordinates are ordered (ε_o (3), q_d (n), α (a)).
#[derive(Clone, Debug)]
pub struct Reduction {
    /// Number of joints n.
    pub joints: usize,
    /// Free contact parameters a (1 rolling, 2 sliding).
    pub free: usize,
    /// The Hessian of the Lagrangian W ((3+n+a) square).
    pub hessian: DMatrix<f64>,
    /// The closure Jacobian in y, `A_y = [J, −C_a]` (3×(n+a)).
    pub closure: DMatrix<f64>,
    /// `Lfk B_o`: the closure Jacobian in ε is `−Lfk B_o`.
    pub object_in_contact: Matrix3<f64>,
    /// Y = ∂y/∂ε ((n+a)×3).
    pub response: DMatrix<f64>,
    /// Λ of the bordered solve, `μ = −Λ ε` the change of the closure multiplier (3×3).
    pub multiplier: Matrix3<f64>,
    /// Orthonormal basis of the closure manifold's tangent space at fixed ε ((n+a)×k).
    pub tangent: DMatrix<f64>,
    /// Orthonormal basis Q₁ of the row space of `A_y`, with `A_yᵀ = Q₁ R` ((n+a)×3).
    pub row_space: DMatrix<f64>,
    /// R of `A_yᵀ = Q₁ R` (upper triangular), so `A_y⁺ = Q₁ R⁻ᵀ`.
    pub row_space_r: Matrix3<f64>,
}

impl Reduction {
    /// Z = [I₃; Y]: ε ↦ (ε, y(ε)).
    fn z(&self) -> DMatrix<f64> {
        let m = self.joints + self.free;
        let mut z = DMatrix::zeros(3 + m, 3);
        z.view_mut((0, 0), (3, 3)).fill_with_identity();
        z.view_mut((3, 0), (m, 3)).copy_from(&self.response);
        z
    }

    /// The first-order change of the reduced stiffness H_k for a change `dw` of the
    /// Lagrangian Hessian and `da` of the closure Jacobian `A_y` (None: unchanged):
    /// `dH = Zᵀ dW Z + Λᵀ dA Y + Yᵀ dAᵀ Λ` (envelope theorem on the bordered system;
    /// for n = 3 this is (E8), (F4) and eqs 28, 36).
    pub fn d_stiffness(&self, dw: &DMatrix<f64>, da: Option<&DMatrix<f64>>) -> Matrix3<f64> {
        let z = self.z();
        let zt_dw_z = z.transpose() * dw * &z;
        let mut dh = Matrix3::from_fn(|r, c| zt_dw_z[(r, c)]);
        if let Some(da) = da {
            let t = da * &self.response; // 3×3
            let t = Matrix3::from_fn(|r, c| t[(r, c)]);
            let m = self.multiplier.transpose() * t;
            dh += m + m.transpose();
        }
        0.5 * (dh + dh.transpose())
    }

    /// The first-order change of the eigenvalues (ascending) of the tangent-space
    /// condition `Nᵀ W_yy N` for changes `dw` (of W) and `da` (of A_y):
    /// `dλ_i = v_iᵀ (Nᵀ dW_yy N + Nᵀ W_yy dN + dNᵀ W_yy N) v_i` with `dN = −A_y⁺ dA N`
    /// (the part of dN inside the tangent space only rotates the basis).
    pub fn d_condition(&self, dw: &DMatrix<f64>, da: Option<&DMatrix<f64>>) -> Vec<f64> {
        let k = self.tangent.ncols();
        if k == 0 {
            return Vec::new();
        }
        let m = self.joints + self.free;
        let w_yy = self.hessian.view((3, 3), (m, m)).into_owned();
        let dw_yy = dw.view((3, 3), (m, m)).into_owned();
        let n = &self.tangent;
        let mut dt = n.transpose() * &dw_yy * n;
        if let Some(da) = da {
            // A_y⁺ dA N = Q₁ R⁻ᵀ (dA N); R is invertible since A_y has full rank.
            if let Some(r_inv_t) = self.row_space_r.transpose().try_inverse() {
                let da_n = da * n;
                let r_inv_t = DMatrix::from_fn(3, 3, |i, j| r_inv_t[(i, j)]);
                let dn = -(&self.row_space * r_inv_t * da_n);
                let cross = n.transpose() * &w_yy * &dn;
                dt += &cross + cross.transpose();
            }
        }
        let (_, vectors) = sorted_eigen(n.transpose() * &w_yy * n);
        (0..k)
            .map(|i| {
                let v = vectors.column(i);
                (v.transpose() * &dt * v)[(0, 0)]
            })
            .collect()
    }
}

/// The ζζ entry, ζ–α column and αα block of S_κk (B6) for the free contact parameters
/// (rolling: α_f = −α_o folded in).
fn contact_law_blocks(
    model: ContactModel,
    fx: f64,
    p_f: f64,
    ko: f64,
    kf: f64,
) -> (f64, DVector<f64>, DMatrix<f64>) {
    match model {
        ContactModel::Rolling => (
            p_f,
            DVector::zeros(1),
            DMatrix::from_element(1, 1, -fx * (ko + kf)),
        ),
        ContactModel::Sliding => {
            let k = curvature_block(ko, kf);
            (
                p_f,
                DVector::from_element(2, fx),
                DMatrix::from_fn(2, 2, |r, c| fx * k[(r, c)]),
            )
        }
    }
}

/// The contact columns C_a: `C` (sliding) or `C [1, −1]ᵀ` (rolling), eq (13).
fn contact_columns(model: ContactModel, ko: f64, kf: f64) -> DMatrix<f64> {
    let c = contact_matrix(ko, kf);
    match model {
        ContactModel::Rolling => DMatrix::from_fn(3, 1, |r, _| c[(r, 0)] - c[(r, 1)]),
        ContactModel::Sliding => DMatrix::from_fn(3, 2, |r, col| c[(r, col)]),
    }
}

/// The Lagrangian Hessian W in (ε, q, α) for joint-space stiffness `w_qq`, contact force
/// `f` and curvatures. It is linear in (w_qq, f) and affine in (κ_o, κ_f), which the
/// sensitivities use.
fn lagrangian_hessian(
    model: ContactModel,
    w_qq: &DMatrix<f64>,
    fx: f64,
    p_f: f64,
    ko: f64,
    kf: f64,
) -> DMatrix<f64> {
    let n = w_qq.nrows();
    let a = free_contact_parameters(model);
    let (w_zz, w_za, w_aa) = contact_law_blocks(model, fx, p_f, ko, kf);
    let mut w = DMatrix::zeros(3 + n + a, 3 + n + a);
    w[(2, 2)] = w_zz;
    w.view_mut((3, 3), (n, n)).copy_from(w_qq);
    w.view_mut((3 + n, 3 + n), (a, a)).copy_from(&w_aa);
    for r in 0..a {
        w[(3 + n + r, 2)] = w_za[r];
        w[(2, 3 + n + r)] = w_za[r];
    }
    w
}

/// Eigen-decomposition with ascending eigenvalues and matching eigenvector columns.
fn sorted_eigen(m: DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    crate::linalg::symmetric_eigen(&m)
}

/// Orthonormal bases of the row space (Q₁, m×3, with `A_yᵀ = Q₁ R`) and of the null
/// space (N, m×(m−3)) of the 3×m closure Jacobian, from one Householder QR of `A_yᵀ`
/// padded to a square matrix (forming `A_yᵀ A_y` instead would square its condition
/// number). An error when `A_y` does not have full rank 3: the finger cannot follow
/// every object motion.
fn closure_bases(a: &DMatrix<f64>, length: f64, finger: &str) -> Result<ClosureBases> {
    // Make the translational rows dimensionless, so the rank test does not depend on units.
    let mut scaled = a.clone();
    for c in 0..a.ncols() {
        scaled[(0, c)] /= length;
        scaled[(1, c)] /= length;
    }
    // Finite inputs can overflow the kinematics; the SVD of a non-finite matrix has no
    // meaning (and nalgebra's panics sorting NaN singular values). The caller names the
    // largest input (`overflow_error`). Dividing by the largest entry first keeps the
    // SVD itself from overflowing on large finite entries (rcond does not change).
    let peak = scaled.amax();
    if !peak.is_finite() {
        return Err(GraspError::Overflow {
            quantity: format!("finger '{finger}': the closure Jacobian A_y (eq 12)"),
            largest_key: String::new(),
            largest_value: f64::NAN,
        });
    }
    if peak > 0.0 {
        scaled /= peak;
    }
    let sv = scaled.singular_values();
    let (lo, hi) = (sv.min(), sv.max());
    let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
    if !(rcond > SINGULAR_CLOSURE) {
        return Err(GraspError::SingularJacobian {
            finger: finger.to_string(),
            rcond,
        });
    }
    let m = a.ncols();
    let mut padded = DMatrix::zeros(m, m);
    padded.view_mut((0, 0), (m, 3)).copy_from(&a.transpose());
    let qr = padded.qr();
    let q = qr.q();
    let r = qr.r();
    Ok(ClosureBases {
        range: q.columns(0, 3).into_owned(),
        r: Matrix3::from_fn(|i, j| r[(i, j)]),
        null: q.columns(3, m - 3).into_owned(),
    })
}

/// See [`closure_bases`].
struct ClosureBases {
    range: DMatrix<f64>,
    r: Matrix3<f64>,
    null: DMatrix<f64>,
}

/// Solves the bordered system `[[W_yy, A_yᵀ], [A_y, 0]] [Y; Λ] = [−W_yε; B_o]` and
/// returns H_k = W_εε + W_εy Y − B_oᵀ Λ (the Schur complement; symmetric), Y and Λ.
fn solve_bordered(
    w: &DMatrix<f64>,
    a_y: &DMatrix<f64>,
    b_o: &Matrix3<f64>,
    finger: &str,
) -> Result<(Matrix3<f64>, DMatrix<f64>, Matrix3<f64>)> {
    let m = a_y.ncols();
    let mut kkt = DMatrix::zeros(m + 3, m + 3);
    kkt.view_mut((0, 0), (m, m))
        .copy_from(&w.view((3, 3), (m, m)));
    kkt.view_mut((0, m), (m, 3)).copy_from(&a_y.transpose());
    kkt.view_mut((m, 0), (3, m)).copy_from(a_y);
    let mut rhs = DMatrix::zeros(m + 3, 3);
    rhs.view_mut((0, 0), (m, 3))
        .copy_from(&(-w.view((3, 0), (m, 3))));
    rhs.view_mut((m, 0), (3, 3)).copy_from(b_o);
    let sol = kkt
        .lu()
        .solve(&rhs)
        .filter(|s| s.iter().all(|v| v.is_finite()))
        .ok_or_else(|| GraspError::DegenerateContact {
            finger: finger.to_string(),
            value: 0.0,
        })?;
    let y = sol.rows(0, m).into_owned();
    let lambda = Matrix3::from_fn(|r, c| sol[(m + r, c)]);
    let w_ey = w.view((0, 3), (3, m));
    let w_ey_y = w_ey * &y;
    let h = Matrix3::from_fn(|r, c| w[(r, c)] + w_ey_y[(r, c)]) - b_o.transpose() * lambda;
    Ok((0.5 * (h + h.transpose()), y, lambda))
}

/// Evaluates one finger with any number of joints by the bordered system (module doc)
/// into `out`, and returns the reduction for sensitivities.
///
/// For n = 3 the result equals the closed forms, with the α-parametrised stability
/// condition of eqs (21), (30); for n ≠ 3 the condition is
/// [`StabilityCondition::Tangent`]. The finger is assumed validated; finite inputs
/// whose kinematics overflow give [`GraspError::Overflow`] with an empty `largest_key`
/// (the finger alone does not know the grasp's inputs; [`crate::analyse`] fills it in).
pub fn analyse_finger_general(
    finger: &Finger,
    object_pose: &Pose,
    gravity: &Vector2<f64>,
    terms: Terms,
    out: &mut FingerAnalysis,
) -> Result<Reduction> {
    let chain = ChainN::new(finger);
    let n = chain.len();
    let f = finger.contact.force;
    let (ko, kf) = (finger.contact.object_curvature, finger.tip.curvature());
    let model = finger.contact.model;
    let a = free_contact_parameters(model);
    if n + a < 3 {
        return Err(GraspError::TooFewJoints {
            finger: finger.name.clone(),
            joints: n,
            contact_freedom: a,
        });
    }

    // Joint space: eq (14), (A2), (A4), (B6), eq (41), (7).
    let j = chain.jacobian();
    let (tau_g, s_g) = chain.gravity_terms(finger, gravity, None);
    let w = Vector3::new(f.x, f.y, 0.0);
    let tau_s = j.transpose() * w - &tau_g;
    let preload = nalgebra::Cholesky::new(finger.stiffness.clone())
        .map(|c| c.solve(&tau_s))
        .unwrap_or_else(|| DVector::zeros(n));
    let s_lf = chain.contact_term(&f);
    let w_qq = match terms {
        Terms::Full => &finger.stiffness + &s_g + &s_lf,
        Terms::Structural => finger.stiffness.clone(),
    };

    // The bordered system.
    let object_in_lf = chain.contact.inverse() * *object_pose;
    let b_o = object_in_lf.b_matrix();
    let (fx, p_f) = match terms {
        Terms::Full => (f.x, object_in_lf.translation().dot(&f)),
        Terms::Structural => (0.0, 0.0),
    };
    let hessian = lagrangian_hessian(model, &w_qq, fx, p_f, ko, kf);
    let c_a = contact_columns(model, ko, kf);
    let mut closure = DMatrix::zeros(3, n + a);
    closure.view_mut((0, 0), (3, n)).copy_from(&j);
    closure.view_mut((0, n), (3, a)).copy_from(&(-&c_a));
    let length = chain
        .in_contact
        .iter()
        .map(|p| p.translation().norm())
        .fold(0.0_f64, f64::max)
        .max(1e-9);
    let bases = closure_bases(&closure, length, &finger.name)?;
    let tangent = bases.null;
    let (h, y, lambda) = solve_bordered(&hessian, &closure, &b_o, &finger.name)?;

    // Q = ∂α/∂ε: the α rows of Y (rolling: α_f = −α_o).
    let mut q = Matrix3x2::zeros();
    for c in 0..3 {
        q[(c, 0)] = y[(n, c)];
        q[(c, 1)] = match model {
            ContactModel::Rolling => -y[(n, c)],
            ContactModel::Sliding => y[(n + 1, c)],
        };
    }

    let condition = if n == 3 {
        alpha_parametrised_condition(&j, &w_qq, &c_a, &hessian, model, &finger.name)?
    } else {
        let t = tangent.transpose() * hessian.view((3, 3), (n + a, n + a)) * &tangent;
        StabilityCondition::Tangent(sorted_eigen(t).0)
    };

    // The wrench (eqs 24, 32): a sliding contact transmits the normal force only.
    let g_k = match model {
        ContactModel::Rolling => b_o.transpose() * w,
        ContactModel::Sliding => b_o.transpose() * Vector3::new(f.x, 0.0, 0.0),
    };

    out.model = model;
    out.force = f;
    out.object_curvature = ko;
    out.finger_curvature = kf;
    out.contact_frame = chain.contact;
    out.object_contact_frame =
        object_pose.inverse() * chain.contact * Pose::rotation_of(std::f64::consts::PI);
    out.jacobian = j;
    out.gravity_torque = tau_g;
    out.gravity_stiffness = s_g;
    out.contact_stiffness = s_lf;
    out.joint_torques = tau_s;
    out.spring_preload = preload;
    out.object_in_contact = b_o;
    // Lfk S (eq 19) and the α-parametrised energy blocks (eq 20) need a square Jacobian.
    out.contact_space_stiffness = Matrix3::zeros();
    out.energy = EnergyDerivatives {
        eps: b_o.transpose() * w,
        alpha: Vector2::new(-f.y, -f.y),
        ..EnergyDerivatives::default()
    };
    out.dalpha_deps = q;
    out.wrench = g_k;
    out.stiffness = h;
    out.condition = condition;
    out.presses = f.x < 0.0;
    out.chain_inverse = Matrix3::zeros();

    Ok(Reduction {
        joints: n,
        free: a,
        hessian,
        closure,
        object_in_contact: b_o,
        response: y,
        multiplier: lambda,
        tangent,
        row_space: bases.range,
        row_space_r: bases.r,
    })
}

/// For n = 3: eliminate q through the square Jacobian and take the Hessian in α
/// (U^r_αα of eq 30 or U_αα of eq 21), the form the paper and the grasp-file output use.
fn alpha_parametrised_condition(
    j: &DMatrix<f64>,
    w_qq: &DMatrix<f64>,
    c_a: &DMatrix<f64>,
    hessian: &DMatrix<f64>,
    model: ContactModel,
    finger: &str,
) -> Result<StabilityCondition> {
    let dq = j
        .clone()
        .lu()
        .solve(c_a)
        .ok_or_else(|| GraspError::SingularJacobian {
            finger: finger.to_string(),
            rcond: 0.0,
        })?;
    let a = c_a.ncols();
    let w_aa = hessian.view((6, 6), (a, a));
    let u = dq.transpose() * w_qq * &dq + w_aa;
    Ok(match model {
        ContactModel::Rolling => StabilityCondition::Rolling(u[(0, 0)]),
        ContactModel::Sliding => {
            StabilityCondition::Sliding(Matrix2::new(u[(0, 0)], u[(0, 1)], u[(1, 0)], u[(1, 1)]))
        }
    })
}

/// The change of W for a change `dw_qq` of the joint-space stiffness and `df` of the
/// contact force at the finger's curvatures `(κ_o, κ_f)`, frames fixed. W is linear in
/// (w_qq, f) at fixed curvatures, so this is W evaluated at (dw_qq, df) — including the
/// contact law's `df_x [[κ_o, κ_o], [κ_o, −κ_f]]` (B6).
pub(crate) fn d_hessian_load(
    model: ContactModel,
    dw_qq: &DMatrix<f64>,
    df: &Vector2<f64>,
    object_in_contact: &Matrix3<f64>,
    curvatures: (f64, f64),
) -> DMatrix<f64> {
    // Lfk p_o from the last column of Lfk B_o = [[R, −Ω p], [0, 1]].
    let p_o = Vector2::new(-object_in_contact[(1, 2)], object_in_contact[(0, 2)]);
    let (ko, kf) = curvatures;
    lagrangian_hessian(model, dw_qq, df.x, p_o.dot(df), ko, kf)
}

/// dW and dA_y per unit κ_o (`object = true`) or κ_f: both are affine in κ.
pub(crate) fn d_curvature(
    reduction: &Reduction,
    model: ContactModel,
    fx: f64,
    object: bool,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = reduction.joints;
    let a = reduction.free;
    let (dko, dkf) = if object { (1.0, 0.0) } else { (0.0, 1.0) };
    let zero = DMatrix::zeros(n, n);
    let dw = lagrangian_hessian(model, &zero, fx, 0.0, dko, dkf)
        - lagrangian_hessian(model, &zero, fx, 0.0, 0.0, 0.0);
    let dc = contact_columns(model, dko, dkf) - contact_columns(model, 0.0, 0.0);
    let mut da = DMatrix::zeros(3, n + a);
    da.view_mut((0, n), (3, a)).copy_from(&(-dc));
    (dw, da)
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, Matrix3};

    use super::*;
    use crate::analysis::sensitivity::sensitivity;
    use crate::analysis::{analyse, Options};
    use crate::examples::{yamada_example, yamada_example_with, GRIP, LINK_MASS};
    use crate::model::{ContactModel, Grasp, Joint, JointKind};

    fn rel(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
        (a - b).amax() / b.amax().max(1e-300)
    }

    /// Every finger of `grasp` through the bordered system.
    fn general(grasp: &Grasp) -> Vec<FingerAnalysis> {
        grasp
            .fingers
            .iter()
            .map(|f| {
                let mut out = FingerAnalysis::empty();
                analyse_finger_general(
                    f,
                    &grasp.object.pose,
                    &grasp.gravity,
                    Terms::Full,
                    &mut out,
                )
                .unwrap();
                out
            })
            .collect()
    }

    fn paper_grasps() -> Vec<Grasp> {
        let mut all = Vec::new();
        for example in 1..=6 {
            for m in [0.0, 0.25, 1.0] {
                all.push(yamada_example(example, m).unwrap());
            }
            let mut sliding =
                yamada_example_with(example, 0.0, 0.0, ContactModel::Sliding).unwrap();
            sliding.gravity = nalgebra::Vector2::zeros();
            all.push(sliding);
        }
        all
    }

    #[test]
    fn three_joint_fingers_agree_with_the_closed_forms() {
        for grasp in paper_grasps() {
            let closed = analyse(&grasp, &Options::default()).unwrap();
            for (g, c) in general(&grasp).iter().zip(&closed.fingers) {
                assert!(rel(&g.stiffness, &c.stiffness) < 1e-10);
                assert!((g.wrench - c.wrench).amax() < 1e-10 * c.wrench.amax());
                let (gc, cc) = (
                    g.condition.as_rows().concat(),
                    c.condition.as_rows().concat(),
                );
                let scale = cc.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                for (x, y) in gc.iter().zip(&cc) {
                    assert!((x - y).abs() < 1e-10 * scale);
                }
                assert!((g.dalpha_deps - c.dalpha_deps).amax() < 1e-10 * c.dalpha_deps.amax());
            }
        }
    }

    #[test]
    fn three_joint_sensitivities_agree_with_the_closed_forms() {
        for grasp in paper_grasps() {
            let a = analyse(&grasp, &Options::default()).unwrap();
            let closed = sensitivity(&grasp, &a).unwrap();
            let parts = crate::forces::balance_parts(&grasp).ok();
            for (k, finger) in grasp.fingers.iter().enumerate() {
                let df = parts.as_ref().map(|p| p.per_unit_mass[k]);
                let g = crate::analysis::sensitivity::general_for_tests(
                    finger,
                    &grasp.object.pose,
                    &grasp.gravity,
                    df,
                );
                let c = &closed.fingers[k];
                let pairs = [
                    (
                        g.d_stiffness_d_object_curvature,
                        c.d_stiffness_d_object_curvature,
                    ),
                    (
                        g.d_stiffness_d_finger_curvature,
                        c.d_stiffness_d_finger_curvature,
                    ),
                    (g.d_stiffness_d_link_mass, c.d_stiffness_d_link_mass),
                ];
                for (x, y) in pairs {
                    assert!((x - y).amax() <= 1e-9 * y.amax().max(1e-12), "{x} vs {y}");
                }
                if let (Some(x), Some(y)) =
                    (g.d_stiffness_d_object_mass, c.d_stiffness_d_object_mass)
                {
                    assert!(rel(&x, &y) < 1e-9);
                }
                match (
                    g.contact_condition_difference,
                    c.contact_condition_difference,
                ) {
                    (Some(x), Some(y)) => assert!(rel(&x, &y) < 1e-8, "{x} vs {y}"),
                    (None, None) => {}
                    other => panic!("contact difference availability differs: {other:?}"),
                }
            }
        }
    }

    /// Example 1 with a fourth joint on each finger: a prismatic joint at the tip.
    fn with_extra_joint(stiffness: f64, m_o: f64) -> Grasp {
        let mut grasp = yamada_example(1, m_o).unwrap();
        for f in &mut grasp.fingers {
            f.joints
                .push(Joint::new(JointKind::Prismatic, Pose::identity(), 0.0));
            let s3 = f.stiffness.clone();
            f.stiffness = DMatrix::from_fn(4, 4, |r, c| match (r, c) {
                (3, 3) => stiffness,
                (3, _) | (_, 3) => 0.0,
                _ => s3[(r, c)],
            });
        }
        grasp
    }

    #[test]
    fn a_very_stiff_fourth_joint_tends_to_the_three_joint_result() {
        let three = analyse(&yamada_example(1, 0.25).unwrap(), &Options::default()).unwrap();
        let mut last = f64::INFINITY;
        // A spring of stiffness k in series: the relative change is about |H| / k.
        for k in [1e4, 1e6, 1e8, 1e10, 1e12] {
            let four = analyse(&with_extra_joint(k, 0.25), &Options::default()).unwrap();
            let d = rel(&four.stiffness, &three.stiffness);
            assert!(d < last, "not converging: {d} after {last}");
            last = d;
            assert!(
                matches!(four.fingers[0].condition, StabilityCondition::Tangent(ref ev) if ev.len() == 2)
            );
        }
        assert!(last < 1e-7, "{last}");
    }

    /// Central difference of the general-path finger stiffness in a parameter.
    fn fd_finger(
        grasp: &Grasp,
        k: usize,
        h: f64,
        set: impl Fn(&mut Grasp, f64),
    ) -> (Matrix3<f64>, Vec<f64>) {
        let eval = |s: f64| {
            let mut g = grasp.clone();
            set(&mut g, s);
            let out = &general(&g)[k];
            (out.stiffness, out.condition.eigenvalues())
        };
        let (hp, cp) = eval(h);
        let (hm, cm) = eval(-h);
        let dc = cp
            .iter()
            .zip(&cm)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        ((hp - hm) / (2.0 * h), dc)
    }

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-12);
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < tol * scale)
    }

    #[test]
    fn n_joint_sensitivities_match_finite_differences() {
        // Fingers with 4 and 5 joints, rolling and sliding.
        for (model, extra) in [(ContactModel::Rolling, 1), (ContactModel::Sliding, 2)] {
            let mut grasp = with_extra_joint(3.0, 0.2);
            grasp.fingers[1].joints.push(
                Joint::new(JointKind::Revolute, Pose::identity(), 0.0)
                    .with_mass(LINK_MASS, [0.0, 0.0]),
            );
            let s4 = grasp.fingers[1].stiffness.clone();
            grasp.fingers[1].stiffness = DMatrix::from_fn(5, 5, |r, c| {
                if r < 4 && c < 4 {
                    s4[(r, c)]
                } else if r == c {
                    2.0
                } else {
                    0.0
                }
            });
            for f in &mut grasp.fingers {
                f.contact.model = model;
            }
            if model == ContactModel::Sliding {
                grasp.gravity = nalgebra::Vector2::zeros();
                crate::forces::balance(&mut grasp, GRIP).unwrap();
            }
            let _ = extra;
            let a = analyse(&grasp, &Options::default()).unwrap();
            let s = sensitivity(&grasp, &a).unwrap();
            for k in 0..2 {
                let fs = &s.fingers[k];
                let (dh, dc) = fd_finger(&grasp, k, 1e-3, |g, h| {
                    g.fingers[k].contact.object_curvature += h
                });
                assert!(
                    rel(&fs.d_stiffness_d_object_curvature, &dh) < 1e-6,
                    "{model:?} k{k}"
                );
                assert!(close(
                    &fs.d_condition_d_object_curvature.eigenvalues(),
                    &dc,
                    1e-6
                ));
                let (dh, _) = fd_finger(&grasp, k, 1e-6, |g, h| {
                    for j in &mut g.fingers[k].joints {
                        j.mass += h;
                    }
                });
                if model == ContactModel::Rolling {
                    assert!(
                        rel(&fs.d_stiffness_d_link_mass, &dh) < 1e-6,
                        "{model:?} k{k}"
                    );
                }
            }
            // ∂H/∂κ ⪯ 0 for pressing fingers (eqs 28, 36 generalised).
            for fs in &s.fingers {
                let ev = fs.d_stiffness_d_object_curvature.symmetric_eigenvalues();
                assert!(ev.max() <= 1e-12 * ev.amax());
            }
        }
    }

    #[test]
    fn an_exactly_singular_finger_is_an_error_on_both_paths() {
        // A stretched finger touching straight ahead: all three joint axes see the
        // contact on one line, so J has no inverse (and [J, -C] loses rank).
        let mut grasp = yamada_example(1, 0.0).unwrap();
        let finger = &mut grasp.fingers[1];
        for j in &mut finger.joints {
            j.position = 0.0;
        }
        if let crate::model::Fingertip::Round { contact_angle, .. } = &mut finger.tip {
            *contact_angle = 0.0;
        }
        let name = finger.name.clone();
        match analyse(&grasp, &Options::default()) {
            Err(GraspError::SingularJacobian { finger, rcond }) => {
                assert_eq!(finger, name);
                assert!(rcond < 1e-10);
            }
            other => panic!("expected a singular finger, got {other:?}"),
        }
        let mut out = FingerAnalysis::empty();
        let general = analyse_finger_general(
            &grasp.fingers[1],
            &grasp.object.pose,
            &grasp.gravity,
            Terms::Full,
            &mut out,
        );
        assert!(matches!(general, Err(GraspError::SingularJacobian { .. })));
    }

    #[test]
    fn deficient_fingers_use_the_contact_freedom() {
        // One prismatic joint sliding: the contact's two parameters complete the closure.
        let mut grasp = yamada_example_with(1, 0.0, 0.0, ContactModel::Sliding).unwrap();
        grasp.gravity = nalgebra::Vector2::zeros();
        for f in &mut grasp.fingers {
            f.joints.truncate(2);
            f.stiffness = f.stiffness.view((0, 0), (2, 2)).into_owned();
        }
        let a = analyse(&grasp, &Options::default()).unwrap();
        assert!(
            matches!(&a.fingers[0].condition, StabilityCondition::Tangent(ev) if ev.len() == 1)
        );
        // One joint rolling has too little freedom: a typed error, not a panic.
        for f in &mut grasp.fingers {
            f.joints.truncate(1);
            f.stiffness = f.stiffness.view((0, 0), (1, 1)).into_owned();
            f.contact.model = ContactModel::Rolling;
        }
        assert!(matches!(
            analyse(&grasp, &Options::default()),
            Err(GraspError::TooFewJoints { joints: 1, .. })
        ));
    }
}
