//! How the stiffness changes with curvature, contact condition and masses:
//! eqs (28), (36), (37) and Appendices E, F of Yamada 2015, generalised to any grasp.
//!
//! Every derivative below perturbs one parameter of a finger's energy while the
//! contact frame stays fixed, and propagates it through the reduction over the free
//! contact parameters: for `H = U_εε + Q U_εαᵀ` with `Q = −U_εα U_αα⁻¹`,
//! `dH = dU_εε + dU_εα Qᵀ + Q dU_εαᵀ + Q dU_αα Qᵀ` (E8, F4).
//!
//! * curvature (κ_o, κ_f): only the contact law changes; forces and frames stay fixed;
//! * object mass m_o: the contact forces follow the gravity-balancing part of
//!   [`crate::forces::balance`] (per kilogram) at fixed internal force — for the
//!   paper's examples exactly `∂Lf1 f/∂m_o = [0, s g/2]` (E1);
//! * link masses m_kl: the contact forces stay fixed (Appendix F).
//!
//! ```
//! use graspstab_core::analysis::{analyse, sensitivity::sensitivity, Options};
//! let g = graspstab_core::examples::yamada_example(1, 0.25).unwrap();
//! let a = analyse(&g, &Options::default()).unwrap();
//! let s = sensitivity(&g, &a).unwrap();
//! // Heavier objects make Example 1 less stiff (eq 46): ∂H/∂m_o is negative definite.
//! let dh = s.d_stiffness_d_object_mass.unwrap();
//! assert!(dh.symmetric_eigenvalues().max() < 0.0);
//! ```

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x2, Vector2, Vector3};

use super::chain::ChainN;
use super::general::{analyse_finger_general, d_curvature, d_hessian_load};
use super::{
    b_transpose_times, contact_matrix_transpose_times, curvature_block, times_b,
    times_contact_matrix, Chain3, FingerAnalysis, GraspAnalysis, StabilityCondition, Terms,
};
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Finger, Grasp};
use crate::se2::{Pose, OMEGA};

const Z: Vector2<f64> = Vector2::new(1.0, -1.0);

/// The derivatives of one finger's contribution.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerSensitivity {
    /// ∂H_k/∂κ_ok (eq 28 sliding, eq 36 rolling): negative semidefinite when pressing.
    pub d_stiffness_d_object_curvature: Matrix3<f64>,
    /// ∂H_k/∂κ_fk (eqs 28, 36).
    pub d_stiffness_d_finger_curvature: Matrix3<f64>,
    /// ∂(stability condition)/∂κ_ok ((C5), (D5)).
    pub d_condition_d_object_curvature: StabilityCondition,
    /// ∂(stability condition)/∂κ_fk ((C6), (D5)).
    pub d_condition_d_finger_curvature: StabilityCondition,
    /// H_k^fd = H_k^fr − H_k^fs (eq 37, corrected: rank one, ⪰ 0); `None` unless f_y = 0,
    /// the only case where both contact conditions hold the same force.
    pub contact_condition_difference: Option<Matrix3<f64>>,
    /// ∂τ_sk/∂m_o = Lfk Jᵀ [∂f/∂m_o; 0] (eq 42); `None` when no gravity-balancing forces exist.
    pub d_joint_torques_d_object_mass: Option<DVector<f64>>,
    /// ∂(stability condition)/∂m_o (eq 43, E6).
    pub d_condition_d_object_mass: Option<StabilityCondition>,
    /// ∂H_k/∂m_o (E8).
    pub d_stiffness_d_object_mass: Option<Matrix3<f64>>,
    /// ∂τ_sk/∂m when all links of this finger get heavier together (F1).
    pub d_joint_torques_d_link_mass: DVector<f64>,
    /// ∂(stability condition)/∂m for all links of this finger together (F3).
    pub d_condition_d_link_mass: StabilityCondition,
    /// ∂H_k/∂m for all links of this finger together (F4).
    pub d_stiffness_d_link_mass: Matrix3<f64>,
    /// ∂H_k/∂m_kl for each link l alone (F4 with ∂S_gk/∂m_kl from A4).
    pub d_stiffness_d_each_link_mass: Vec<Matrix3<f64>>,
}

/// The derivatives of the whole grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// Per finger.
    pub fingers: Vec<FingerSensitivity>,
    /// ∂H/∂m_o (eqs 46, 47, E9) with the forces following the gravity-balancing part.
    pub d_stiffness_d_object_mass: Option<Matrix3<f64>>,
    /// ∂Lfk f/∂m_o used for the object-mass derivatives (N/kg), per finger.
    pub d_force_d_object_mass: Option<Vec<Vector2<f64>>>,
    /// Why the object-mass derivatives are missing, when they are.
    pub object_mass_unavailable: Option<String>,
    /// ∂H/∂m_kl with every link of every finger changing together (eq 48, F7).
    pub d_stiffness_d_link_mass: Matrix3<f64>,
}

/// The change of one finger's energy blocks (eq 20) for a change `d_joint` of the
/// joint-space stiffness S_k + S_gk + S_Lfk and `df` of the contact force, propagated to
/// ∂H_k (E8/F4) and the stability condition.
fn directional(
    fa: &FingerAnalysis,
    d_joint: &Matrix3<f64>,
    df: &Vector2<f64>,
) -> (Matrix3<f64>, StabilityCondition) {
    let j_inv = fa.chain_inverse;
    let d_lfs = j_inv.transpose() * d_joint * j_inv;
    let b = fa.object_in_contact;
    // Lfk p_o from the last column of Lfk B_o = [[R, −Ω p], [0, 1]].
    let p_o = OMEGA * Vector2::new(b[(0, 2)], b[(1, 2)]);
    let (ko, kf) = (fa.object_curvature, fa.finger_curvature);
    let bt_d = b_transpose_times(&b, &d_lfs); // shared by U_εε and U_εα
    let mut d_ee = times_b(&bt_d, &b);
    d_ee[(2, 2)] += p_o.dot(df);
    let mut d_ea = times_contact_matrix(&bt_d, ko, kf);
    d_ea[(2, 0)] += df.x;
    d_ea[(2, 1)] += df.x;
    let ct_d = contact_matrix_transpose_times(&d_lfs, ko, kf);
    let d_aa = times_contact_matrix(&ct_d, ko, kf) + df.x * curvature_block(ko, kf);
    match fa.model {
        ContactModel::Rolling => {
            let q = fa.rolling_q();
            let du = d_ea * Z;
            let ds = Z.dot(&(d_aa * Z));
            let dh = d_ee + du * q.transpose() + q * du.transpose() + q * q.transpose() * ds;
            (sym(&dh), StabilityCondition::Rolling(ds))
        }
        ContactModel::Sliding => {
            let q: Matrix3x2<f64> = fa.dalpha_deps;
            let dh = d_ee + d_ea * q.transpose() + q * d_ea.transpose() + q * d_aa * q.transpose();
            (sym(&dh), StabilityCondition::Sliding(d_aa))
        }
    }
}

fn sym(m: &Matrix3<f64>) -> Matrix3<f64> {
    0.5 * (m + m.transpose())
}

/// ∂H_k/∂κ_o, ∂H_k/∂κ_f and the condition's derivatives.
type CurvatureEffects = (
    Matrix3<f64>,
    Matrix3<f64>,
    StabilityCondition,
    StabilityCondition,
);

/// Curvature effects of the closed forms (eqs 28, 36; C5, C6, D5); `None` for a
/// finger analysed by the general path.
fn curvature_effects(fa: &FingerAnalysis) -> Option<CurvatureEffects> {
    let fx = fa.force.x;
    let sum = fa.object_curvature + fa.finger_curvature;
    Some(match fa.condition {
        StabilityCondition::Tangent(_) => return None,
        StabilityCondition::Rolling(s) => {
            let q = fa.rolling_q();
            let dh = fx * q * q.transpose(); // eq (36)
            let dc = StabilityCondition::Rolling(2.0 * s / sum + fx); // (D5)
            (dh, dh, dc.clone(), dc)
        }
        StabilityCondition::Sliding(u) => {
            let q = fa.dalpha_deps;
            let q1 = q.column(0).into_owned();
            let q2 = q.column(1).into_owned();
            let uz = u * Z / sum;
            let e1 = Vector2::x();
            let e2 = Vector2::y();
            let dco = e1 * uz.transpose() + uz * e1.transpose() + fx * e1 * e1.transpose(); // (C5)
            let dcf = -(e2 * uz.transpose()) - uz * e2.transpose() + fx * e2 * e2.transpose(); // (C6)
            (
                fx * q1 * q1.transpose(), // eq (28)
                fx * q2 * q2.transpose(),
                StabilityCondition::Sliding(dco),
                StabilityCondition::Sliding(dcf),
            )
        }
    })
}

/// H^fd = (det U_αα / U^r_αα) (Q^fs \[1,1\]ᵀ)(Q^fs \[1,1\]ᵀ)ᵀ (eq 37 as corrected in the
/// theory notes), valid when f_y = 0 so both contact conditions are at equilibrium.
///
/// ```
/// use graspstab_core::analysis::{analyse, sensitivity::contact_condition_difference, Options};
/// let g = graspstab_core::examples::yamada_example(1, 0.0).unwrap(); // f_y = 0
/// let a = analyse(&g, &Options::default()).unwrap();
/// let d = contact_condition_difference(&a.fingers[0]).unwrap();
/// assert!(d.symmetric_eigenvalues().min() > -1e-9 * d.norm()); // ⪰ 0 (rank one)
/// ```
pub fn contact_condition_difference(fa: &FingerAnalysis) -> Option<Matrix3<f64>> {
    if fa.force.y.abs() > 1e-9 * fa.force.norm().max(1e-300) {
        return None;
    }
    let u = fa.energy.alpha_alpha;
    let det = u.determinant();
    let s = Z.dot(&(u * Z));
    let inv = u.try_inverse()?;
    if s == 0.0 || !det.is_finite() {
        return None;
    }
    let q_fs = -fa.energy.eps_alpha * inv;
    let v = q_fs * Vector2::new(1.0, 1.0);
    Some(det / s * v * v.transpose())
}

/// All sensitivities of an analysed grasp (three-joint closed forms, full terms).
///
/// `analysis` must come from [`super::analyse`] of the same `grasp` with
/// [`super::Terms::Full`]. [`sensitivity_into`] does the same into reused storage.
pub fn sensitivity(grasp: &Grasp, analysis: &GraspAnalysis) -> Result<Sensitivity> {
    let mut out = Sensitivity::default();
    sensitivity_into(grasp, analysis, &mut out)?;
    Ok(out)
}

/// [`sensitivity`] into `out`, reusing its storage: for three-joint fingers the
/// per-finger vectors and the force balance's per-unit-mass forces are overwritten in
/// place, so evaluating the same-shaped grasp again does not allocate (up to 8
/// three-joint fingers; `tests/alloc_free.rs`). On an error `out` is left partly updated.
///
/// ```
/// use graspstab_core::analysis::sensitivity::{sensitivity, sensitivity_into, Sensitivity};
/// use graspstab_core::analysis::{Evaluator, Options};
/// let g = graspstab_core::examples::yamada_example(1, 0.25).unwrap();
/// let mut ev = Evaluator::new(Options::default());
/// let mut s = Sensitivity::default();
/// sensitivity_into(&g, ev.evaluate(&g).unwrap(), &mut s).unwrap();
/// assert_eq!(s, sensitivity(&g, ev.last()).unwrap());
/// ```
pub fn sensitivity_into(
    grasp: &Grasp,
    analysis: &GraspAnalysis,
    out: &mut Sensitivity,
) -> Result<()> {
    if analysis.fingers.len() != grasp.fingers.len() {
        return Err(GraspError::Invalid(
            "the analysis does not belong to this grasp (finger count differs)".into(),
        ));
    }
    // The analysis's contact frames are those `balance_parts` would compute; the
    // previous call's vector is reused.
    let mut per_unit_mass = out.d_force_d_object_mass.take().unwrap_or_default();
    let frames = |k: usize| analysis.fingers[k].contact_frame;
    (out.d_force_d_object_mass, out.object_mass_unavailable) =
        match crate::forces::gravity_part_into(grasp, frames, &mut per_unit_mass) {
            Ok(()) => (Some(per_unit_mass), None),
            Err(e) => (None, Some(e.to_string())),
        };
    let mass_dir = out.d_force_d_object_mass.as_deref();
    let n = grasp.fingers.len();
    out.fingers.truncate(n);
    out.fingers.resize_with(n, FingerSensitivity::empty);
    let mut d_link_total = Matrix3::zeros();
    let mut d_mass_total =
        mass_dir.map(|_| super::grasp::object_gravity_terms_for_mass(grasp, 1.0).1);
    for (k, ((finger, fa), fs)) in grasp
        .fingers
        .iter()
        .zip(&analysis.fingers)
        .zip(out.fingers.iter_mut())
        .enumerate()
    {
        let df_dm = mass_dir.map(|d| d[k]);
        if finger.joints.len() == 3 {
            finger_sensitivity(finger, fa, &grasp.gravity, df_dm, fs)?;
        } else {
            *fs = finger_sensitivity_general(finger, &grasp.object.pose, &grasp.gravity, df_dm)?;
        }
        d_link_total += fs.d_stiffness_d_link_mass;
        if let (Some(total), Some(dh)) = (d_mass_total.as_mut(), fs.d_stiffness_d_object_mass) {
            *total += dh;
        }
    }
    out.d_stiffness_d_object_mass = d_mass_total;
    out.d_stiffness_d_link_mass = d_link_total;
    // Finite inputs can still overflow (as in the analysis): an error, never a NaN.
    if out.sum_of_all().is_finite() {
        return Ok(());
    }
    match out.first_non_finite() {
        None => Ok(()), // only the sum of finite numbers overflowed
        Some(quantity) => Err(super::overflow_error(grasp, quantity)),
    }
}

impl Sensitivity {
    /// Visits every derivative block once, with the finger it belongs to (`None` for the
    /// grasp's) and its field name.
    fn for_each_block(&self, mut visit: impl FnMut(Option<usize>, &'static str, &[f64])) {
        if let Some(m) = &self.d_stiffness_d_object_mass {
            visit(None, "d_stiffness_d_object_mass", m.as_slice());
        }
        for f in self.d_force_d_object_mass.iter().flatten() {
            visit(None, "d_force_d_object_mass", f.as_slice());
        }
        visit(
            None,
            "d_stiffness_d_link_mass",
            self.d_stiffness_d_link_mass.as_slice(),
        );
        for (k, f) in self.fingers.iter().enumerate() {
            let k = Some(k);
            let matrices = [
                (
                    "d_stiffness_d_object_curvature",
                    Some(&f.d_stiffness_d_object_curvature),
                ),
                (
                    "d_stiffness_d_finger_curvature",
                    Some(&f.d_stiffness_d_finger_curvature),
                ),
                (
                    "contact_condition_difference",
                    f.contact_condition_difference.as_ref(),
                ),
                (
                    "d_stiffness_d_object_mass",
                    f.d_stiffness_d_object_mass.as_ref(),
                ),
                ("d_stiffness_d_link_mass", Some(&f.d_stiffness_d_link_mass)),
            ];
            for (name, m) in matrices {
                if let Some(m) = m {
                    visit(k, name, m.as_slice());
                }
            }
            for m in &f.d_stiffness_d_each_link_mass {
                visit(k, "d_stiffness_d_each_link_mass", m.as_slice());
            }
            let conditions = [
                (
                    "d_condition_d_object_curvature",
                    Some(&f.d_condition_d_object_curvature),
                ),
                (
                    "d_condition_d_finger_curvature",
                    Some(&f.d_condition_d_finger_curvature),
                ),
                (
                    "d_condition_d_object_mass",
                    f.d_condition_d_object_mass.as_ref(),
                ),
                ("d_condition_d_link_mass", Some(&f.d_condition_d_link_mass)),
            ];
            for (name, c) in conditions {
                if let Some(c) = c {
                    visit(k, name, c.numbers());
                }
            }
            if let Some(v) = &f.d_joint_torques_d_object_mass {
                visit(k, "d_joint_torques_d_object_mass", v.as_slice());
            }
            visit(
                k,
                "d_joint_torques_d_link_mass",
                f.d_joint_torques_d_link_mass.as_slice(),
            );
        }
    }

    /// The sum of every derivative: finite when all are (an ∞ or a NaN makes it
    /// non-finite, as in validation), by one addition each.
    fn sum_of_all(&self) -> f64 {
        let mut total = 0.0;
        self.for_each_block(|_, _, xs| total += xs.iter().sum::<f64>());
        total
    }

    /// The name (as reported) of the first derivative that is not a finite number.
    #[cold]
    fn first_non_finite(&self) -> Option<String> {
        let mut first = None;
        self.for_each_block(|k, name, xs| {
            if first.is_none() && !xs.iter().all(|x| x.is_finite()) {
                first = Some(match k {
                    Some(k) => format!("sensitivity.fingers[{k}].{name}"),
                    None => format!("sensitivity.{name}"),
                });
            }
        });
        first
    }
}

impl Default for Sensitivity {
    /// No fingers, zero derivatives: storage for [`sensitivity_into`].
    fn default() -> Self {
        Sensitivity {
            fingers: Vec::new(),
            d_stiffness_d_object_mass: None,
            d_force_d_object_mass: None,
            object_mass_unavailable: None,
            d_stiffness_d_link_mass: Matrix3::zeros(),
        }
    }
}

impl FingerSensitivity {
    /// Placeholder storage (no heap allocation), overwritten by `finger_sensitivity`.
    fn empty() -> Self {
        FingerSensitivity {
            d_stiffness_d_object_curvature: Matrix3::zeros(),
            d_stiffness_d_finger_curvature: Matrix3::zeros(),
            d_condition_d_object_curvature: StabilityCondition::Rolling(0.0),
            d_condition_d_finger_curvature: StabilityCondition::Rolling(0.0),
            contact_condition_difference: None,
            d_joint_torques_d_object_mass: None,
            d_condition_d_object_mass: None,
            d_stiffness_d_object_mass: None,
            d_joint_torques_d_link_mass: DVector::zeros(0),
            d_condition_d_link_mass: StabilityCondition::Rolling(0.0),
            d_stiffness_d_link_mass: Matrix3::zeros(),
            d_stiffness_d_each_link_mass: Vec::new(),
        }
    }
}

/// `dst = src`, reusing `dst`'s storage when the lengths agree.
fn set_vector(dst: &mut DVector<f64>, src: &Vector3<f64>) {
    if dst.len() == 3 {
        dst.copy_from_slice(src.as_slice());
    } else {
        *dst = DVector::from_column_slice(src.as_slice());
    }
}

/// The sensitivities of a three-joint finger (closed forms) into `out`.
fn finger_sensitivity(
    finger: &Finger,
    fa: &FingerAnalysis,
    gravity: &Vector2<f64>,
    df_dm: Option<Vector2<f64>>,
    out: &mut FingerSensitivity,
) -> Result<()> {
    let Some((dko, dkf, dco, dcf)) = curvature_effects(fa) else {
        return Err(GraspError::Invalid(format!(
            "finger '{}': the analysis was not made by the three-joint closed forms",
            finger.name
        )));
    };
    // The analysis's kinematics of this finger (recomputed only for an analysis that
    // does not carry them).
    let chain = fa.chain.unwrap_or_else(|| Chain3::new(finger));
    let j = chain.jacobian();

    // Object mass: forces follow the gravity-balancing direction (E1-E9).
    let object = df_dm.map(|df| {
        let d_joint = chain.contact_term(&df); // S_Lfk is linear in f (B6, E2)
        let (dh, dc) = directional(fa, &d_joint, &df);
        let dtau = j.transpose() * Vector3::new(df.x, df.y, 0.0); // eq (42)
        (dh, dc, dtau)
    });

    // Link masses: S_gk and τ_gk are linear in them (A2, A4); forces fixed (F1-F4).
    out.d_stiffness_d_each_link_mass.resize(3, Matrix3::zeros());
    let mut d_sg_all = Matrix3::zeros();
    let mut d_tau_g_all = Vector3::zeros();
    for (l, slot) in out.d_stiffness_d_each_link_mass.iter_mut().enumerate() {
        let (dtau_g, d_sg) = chain.gravity_terms_per_unit_mass(finger, gravity, l);
        *slot = directional(fa, &d_sg, &Vector2::zeros()).0;
        d_sg_all += d_sg;
        d_tau_g_all += dtau_g;
    }
    let (d_link, d_link_cond) = directional(fa, &d_sg_all, &Vector2::zeros());

    out.d_stiffness_d_object_curvature = dko;
    out.d_stiffness_d_finger_curvature = dkf;
    out.d_condition_d_object_curvature = dco;
    out.d_condition_d_finger_curvature = dcf;
    out.contact_condition_difference = contact_condition_difference(fa);
    match object {
        Some((dh, dc, dtau)) => {
            match out.d_joint_torques_d_object_mass.as_mut() {
                Some(v) => set_vector(v, &dtau),
                None => {
                    out.d_joint_torques_d_object_mass =
                        Some(DVector::from_column_slice(dtau.as_slice()))
                }
            }
            out.d_condition_d_object_mass = Some(dc);
            out.d_stiffness_d_object_mass = Some(dh);
        }
        None => {
            out.d_joint_torques_d_object_mass = None;
            out.d_condition_d_object_mass = None;
            out.d_stiffness_d_object_mass = None;
        }
    }
    set_vector(&mut out.d_joint_torques_d_link_mass, &(-d_tau_g_all));
    out.d_condition_d_link_mass = d_link_cond;
    out.d_stiffness_d_link_mass = d_link;
    Ok(())
}

/// The sensitivities of a finger with any number of joints, from its bordered system
/// ([`super::general::Reduction::d_stiffness`], [`super::general::Reduction::d_condition`]): the same definitions as the
/// closed forms (for n = 3 both agree), the stability-condition derivatives given as
/// derivatives of the tangent-space eigenvalues.
fn finger_sensitivity_general(
    finger: &Finger,
    object_pose: &Pose,
    gravity: &Vector2<f64>,
    df_dm: Option<Vector2<f64>>,
) -> Result<FingerSensitivity> {
    let mut scratch = FingerAnalysis::empty();
    let red = analyse_finger_general(finger, object_pose, gravity, Terms::Full, &mut scratch)?;
    let chain = ChainN::new(finger);
    let model = finger.contact.model;
    let n = red.joints;
    let b_o = red.object_in_contact;
    let tangent = |dw: &DMatrix<f64>, da: Option<&DMatrix<f64>>| {
        StabilityCondition::Tangent(red.d_condition(dw, da))
    };

    // Curvatures (eqs 28, 36 generalised): the contact law and the closure change.
    let fx = finger.contact.force.x;
    let curvatures = (finger.contact.object_curvature, finger.tip.curvature());
    let (dw_o, da_o) = d_curvature(&red, model, fx, true);
    let (dw_f, da_f) = d_curvature(&red, model, fx, false);

    // Object mass: the forces follow the gravity-balancing direction (E1-E9).
    let object = df_dm.map(|df| {
        let dw = d_hessian_load(model, &chain.contact_term(&df), &df, &b_o, curvatures);
        let dtau = scratch.jacobian.transpose() * Vector3::new(df.x, df.y, 0.0); // eq (42)
        (red.d_stiffness(&dw, None), tangent(&dw, None), dtau)
    });

    // Link masses: S_gk and τ_gk are linear in them (A2, A4); forces fixed (F1-F4).
    let mut each = Vec::with_capacity(n);
    let mut dw_all = DMatrix::zeros(red.hessian.nrows(), red.hessian.ncols());
    let mut dtau_g_all = DVector::zeros(n);
    for l in 0..n {
        let (dtau_g, d_sg) = chain.gravity_terms(finger, gravity, Some(l));
        let dw = d_hessian_load(model, &d_sg, &Vector2::zeros(), &b_o, curvatures);
        each.push(red.d_stiffness(&dw, None));
        dw_all += dw;
        dtau_g_all += dtau_g;
    }

    Ok(FingerSensitivity {
        d_stiffness_d_object_curvature: red.d_stiffness(&dw_o, Some(&da_o)),
        d_stiffness_d_finger_curvature: red.d_stiffness(&dw_f, Some(&da_f)),
        d_condition_d_object_curvature: tangent(&dw_o, Some(&da_o)),
        d_condition_d_finger_curvature: tangent(&dw_f, Some(&da_f)),
        contact_condition_difference: general_contact_difference(finger, object_pose, gravity),
        d_joint_torques_d_object_mass: object.as_ref().map(|o| o.2.clone()),
        d_condition_d_object_mass: object.as_ref().map(|o| o.1.clone()),
        d_stiffness_d_object_mass: object.as_ref().map(|o| o.0),
        d_joint_torques_d_link_mass: -dtau_g_all,
        d_condition_d_link_mass: tangent(&dw_all, None),
        d_stiffness_d_link_mass: red.d_stiffness(&dw_all, None),
        d_stiffness_d_each_link_mass: each,
    })
}

/// [`finger_sensitivity_general`] for the general path's own tests (n = 3 included).
#[cfg(test)]
pub(crate) fn general_for_tests(
    finger: &Finger,
    object_pose: &Pose,
    gravity: &Vector2<f64>,
    df_dm: Option<Vector2<f64>>,
) -> FingerSensitivity {
    finger_sensitivity_general(finger, object_pose, gravity, df_dm).unwrap()
}

/// H^fd = H^fr − H^fs for a finger of any joint count (eq 37's definition), when f_y = 0
/// and a rolling contact has enough freedom (n ≥ 2).
fn general_contact_difference(
    finger: &Finger,
    object_pose: &Pose,
    gravity: &Vector2<f64>,
) -> Option<Matrix3<f64>> {
    let f = finger.contact.force;
    if f.y.abs() > 1e-9 * f.norm().max(1e-300) || finger.joints.len() < 2 {
        return None;
    }
    let mut variant = finger.clone();
    let mut h = |model| {
        variant.contact.model = model;
        let mut out = FingerAnalysis::empty();
        analyse_finger_general(&variant, object_pose, gravity, Terms::Full, &mut out)
            .ok()
            .map(|_| out.stiffness)
    };
    Some(h(ContactModel::Rolling)? - h(ContactModel::Sliding)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{analyse, Options};
    use crate::examples::yamada_example;

    /// Central difference of the closed-form H in one scalar parameter.
    fn fd(grasp: &Grasp, h: f64, set: impl Fn(&mut Grasp, f64)) -> Matrix3<f64> {
        let mut a = grasp.clone();
        set(&mut a, h);
        let mut b = grasp.clone();
        set(&mut b, -h);
        let ha = analyse(&a, &Options::default()).unwrap().stiffness;
        let hb = analyse(&b, &Options::default()).unwrap().stiffness;
        (ha - hb) / (2.0 * h)
    }

    #[test]
    fn link_and_curvature_derivatives_match_finite_differences_of_the_closed_forms() {
        let g = yamada_example(3, 0.3).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        let s = sensitivity(&g, &a).unwrap();
        let dm = fd(&g, 1e-6, |g, h| {
            for f in &mut g.fingers {
                for j in &mut f.joints {
                    j.mass += h;
                }
            }
        });
        assert!((dm - s.d_stiffness_d_link_mass).norm() < 1e-6 * dm.norm());
        let dk = fd(&g, 1e-2, |g, h| g.fingers[0].contact.object_curvature += h);
        let want = s.fingers[0].d_stiffness_d_object_curvature;
        assert!((dk - want).norm() < 1e-7 * want.norm(), "{dk} vs {want}");
    }

    #[test]
    fn reused_storage_gives_what_fresh_storage_gives() {
        let mut reused = Sensitivity::default();
        for (example, mass) in [(1, 0.5), (3, 0.0), (2, 0.25), (5, 0.1), (1, 0.0)] {
            let g = yamada_example(example, mass).unwrap();
            let a = analyse(&g, &Options::default()).unwrap();
            sensitivity_into(&g, &a, &mut reused).unwrap();
            assert_eq!(reused, sensitivity(&g, &a).unwrap(), "example {example}");
        }
    }

    #[test]
    fn object_mass_derivative_follows_the_balanced_forces() {
        let g = yamada_example(4, 0.3).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        let s = sensitivity(&g, &a).unwrap();
        let dm = fd(&g, 1e-6, |g, h| {
            g.object.mass += h;
            crate::forces::balance(g, crate::examples::GRIP).unwrap();
        });
        let want = s.d_stiffness_d_object_mass.unwrap();
        assert!((dm - want).norm() < 1e-6 * want.norm());
    }
}
