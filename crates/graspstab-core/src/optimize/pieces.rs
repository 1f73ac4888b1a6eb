//! The force-dependent quantities of one finger as affine functions of its contact force
//! `Lfk f = [f_x, f_y]`, at the grasp's fixed configuration.
//!
//! * The energy Hessian `M(f)` in (ε_o, ξ), ξ the finger's internal coordinates. Three
//!   joints (the closed forms, eq 20): ξ = α_o for a rolling contact (α_f = −α_o, so the
//!   block is `[[U_εε, U_εα z], [zᵀ U_αε, zᵀ U_αα z]]` with z = [1, −1]ᵀ, eq 30) and
//!   ξ = (α_o, α_f) for a sliding one (`[[U_εε, U_εα], [U_αε, U_αα]]`, eq 21). Any other
//!   joint count (the bordered system of [`crate::analysis::general`]): the Hessian of the
//!   Lagrangian W in (ε, q_d, α) restricted to the linearised closure `A_y y = Lfk B_o ε`,
//!   `M = Tᵀ W T` with `T = [[I, 0], [A_y⁺ Lfk B_o, N]]`, N an orthonormal basis of the
//!   null space of A_y. T depends on the configuration only.
//! * The finger wrench G_k (eqs 24, 32) and the joint torques τ_sk = Lfk Jᵀ Lfk w − τ_gk
//!   (eq 41).
//!
//! Each is affine in f at a fixed configuration: `Lfk S` of eq (19) through S_Lfk (B6),
//! the `(u1ᵀ f)` and `(Lfk p_oᵀ f)` terms of eq (20), the multiplier terms of W. The
//! finger stiffness is the Schur complement `H_k = M_εε − M_εξ M_ξξ⁻¹ M_ξε` and the finger
//! condition is `M_ξξ ≻ 0` (congruent to U^r_αα, U_αα or the tangent-space condition), so
//! "D H D ⪰ t I with every M_ξξ ≻ 0" is a linear matrix inequality in (f, t).
//!
//! The pieces are read off the analysis itself at three probe forces (exact for an affine
//! function up to rounding); `tests/optimize_convexity.rs` checks the affinity and the
//! Schur complement at random forces against the analysis.

use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

use crate::analysis::general::analyse_finger_general;
use crate::analysis::{analyse_finger3, FingerAnalysis, Terms};
use crate::error::Result;
use crate::model::{ContactModel, Finger, Grasp};

/// The probe forces: f₀ = (−1, 0), f₀ − e_x, f₀ + e_y (N). Any three affinely independent
/// forces would do; these press, so the analysis takes its usual path.
const PROBES: [[f64; 2]; 3] = [[-1.0, 0.0], [-2.0, 0.0], [-1.0, 1.0]];

/// One finger's affine pieces: `X(f) = X₀ + f_x X_x + f_y X_y`.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerPieces {
    /// The contact model: a sliding contact carries no tangential force (f_y = 0).
    pub model: ContactModel,
    /// Number of internal coordinates ξ (the size of M_ξξ).
    pub internal: usize,
    /// `[M₀, M_x, M_y]`, each (3 + internal) square, ε first.
    pub hessian: [DMatrix<f64>; 3],
    /// `[G₀, G_x, G_y]` of the finger wrench G_k (eqs 24, 32); G₀ = 0.
    pub wrench: [Vector3<f64>; 3],
    /// `[τ₀, τ_x, τ_y]` of the joint torques τ_sk (eq 41); τ₀ = −τ_gk.
    pub torques: [DVector<f64>; 3],
}

impl FingerPieces {
    /// The pieces of `finger` in the grasp's configuration (errors are those of the
    /// analysis: a singular finger, a stiffness that is not positive definite, ...).
    pub fn new(grasp: &Grasp, finger: &Finger) -> Result<Self> {
        let mut probe = finger.clone();
        let mut out = FingerAnalysis::empty();
        let mut hessians: Vec<DMatrix<f64>> = Vec::with_capacity(3);
        let mut wrenches = [Vector3::zeros(); 3];
        let mut torques: Vec<DVector<f64>> = Vec::with_capacity(3);
        let mut basis: Option<DMatrix<f64>> = None;
        let probes = match finger.contact.model {
            ContactModel::Rolling => &PROBES[..],
            ContactModel::Sliding => &PROBES[..2],
        };
        for (i, p) in probes.iter().enumerate() {
            probe.contact.force = Vector2::new(p[0], p[1]);
            let m = if finger.joints.len() == 3 {
                analyse_finger3(
                    &probe,
                    &grasp.object.pose,
                    &grasp.gravity,
                    Terms::Full,
                    &mut out,
                )?;
                closed_form_hessian(&out)
            } else {
                let red = analyse_finger_general(
                    &probe,
                    &grasp.object.pose,
                    &grasp.gravity,
                    Terms::Full,
                    &mut out,
                )?;
                let t = basis.get_or_insert_with(|| {
                    let (pinv, _) = crate::linalg::pseudo_inverse(&red.closure, 1e-14);
                    let b = DMatrix::from_fn(3, 3, |r, c| red.object_in_contact[(r, c)]);
                    let y0 = pinv * b;
                    let (m, k) = (red.closure.ncols(), red.tangent.ncols());
                    let mut t = DMatrix::zeros(3 + m, 3 + k);
                    t.view_mut((0, 0), (3, 3)).fill_with_identity();
                    t.view_mut((3, 0), (m, 3)).copy_from(&y0);
                    t.view_mut((3, 3), (m, k)).copy_from(&red.tangent);
                    t
                });
                t.transpose() * &red.hessian * &*t
            };
            hessians.push(symmetrised(m));
            wrenches[i] = out.wrench;
            torques.push(out.joint_torques.clone());
        }
        let dim = hessians[0].nrows();
        let zero_m = DMatrix::zeros(dim, dim);
        let zero_t = DVector::zeros(torques[0].len());
        // X(f₀) = X₀ − X_x, so X₀ = X(f₀) + X_x.
        let hx = &hessians[0] - &hessians[1];
        let hy = hessians.get(2).map_or(zero_m, |h| h - &hessians[0]);
        let tx = &torques[0] - &torques[1];
        let ty = torques.get(2).map_or(zero_t, |t| t - &torques[0]);
        let gx = wrenches[0] - wrenches[1];
        let gy = if probes.len() == 3 {
            wrenches[2] - wrenches[0]
        } else {
            Vector3::zeros()
        };
        Ok(FingerPieces {
            model: finger.contact.model,
            internal: dim - 3,
            hessian: [&hessians[0] + &hx, hx, hy],
            wrench: [wrenches[0] + gx, gx, gy],
            torques: [&torques[0] + &tx, tx, ty],
        })
    }

    /// `M(f)`.
    pub fn hessian_at(&self, f: &Vector2<f64>) -> DMatrix<f64> {
        &self.hessian[0] + &self.hessian[1] * f.x + &self.hessian[2] * f.y
    }

    /// `G_k(f)`.
    pub fn wrench_at(&self, f: &Vector2<f64>) -> Vector3<f64> {
        self.wrench[0] + self.wrench[1] * f.x + self.wrench[2] * f.y
    }

    /// `τ_sk(f)`.
    pub fn torques_at(&self, f: &Vector2<f64>) -> DVector<f64> {
        &self.torques[0] + &self.torques[1] * f.x + &self.torques[2] * f.y
    }

    /// H_k(f) = M_εε − M_εξ M_ξξ⁻¹ M_ξε, or `None` when M_ξξ is singular.
    pub fn stiffness_at(&self, f: &Vector2<f64>) -> Option<Matrix3<f64>> {
        schur_complement(&self.hessian_at(f))
    }
}

/// The Schur complement of the trailing block of a symmetric `(3 + k)`-square matrix:
/// `M_εε − M_εξ M_ξξ⁻¹ M_ξε` (M_εε itself when k = 0), or `None` when M_ξξ is singular.
pub fn schur_complement(m: &DMatrix<f64>) -> Option<Matrix3<f64>> {
    let k = m.nrows() - 3;
    let m_ee = Matrix3::from_fn(|r, c| m[(r, c)]);
    if k == 0 {
        return Some(m_ee);
    }
    let m_xx = m.view((3, 3), (k, k)).into_owned();
    let m_xe = m.view((3, 0), (k, 3)).into_owned();
    let solved = m_xx.lu().solve(&m_xe)?;
    let h = m_ee - Matrix3::from_fn(|r, c| (m_xe.column(r).transpose() * solved.column(c))[0]);
    Some(0.5 * (h + h.transpose()))
}

/// The (ε_o, ξ) energy Hessian of a three-joint finger from its eq-(20) blocks.
fn closed_form_hessian(fa: &FingerAnalysis) -> DMatrix<f64> {
    let e = &fa.energy;
    match fa.model {
        ContactModel::Rolling => {
            let z = Vector2::new(1.0, -1.0);
            let u = e.eps_alpha * z;
            let s = z.dot(&(e.alpha_alpha * z));
            let mut m = DMatrix::zeros(4, 4);
            m.view_mut((0, 0), (3, 3)).copy_from(&e.eps_eps);
            for r in 0..3 {
                m[(r, 3)] = u[r];
                m[(3, r)] = u[r];
            }
            m[(3, 3)] = s;
            m
        }
        ContactModel::Sliding => {
            let mut m = DMatrix::zeros(5, 5);
            m.view_mut((0, 0), (3, 3)).copy_from(&e.eps_eps);
            m.view_mut((0, 3), (3, 2)).copy_from(&e.eps_alpha);
            m.view_mut((3, 0), (2, 3))
                .copy_from(&e.eps_alpha.transpose());
            m.view_mut((3, 3), (2, 2)).copy_from(&e.alpha_alpha);
            m
        }
    }
}

fn symmetrised(m: DMatrix<f64>) -> DMatrix<f64> {
    (&m + m.transpose()) * 0.5
}
