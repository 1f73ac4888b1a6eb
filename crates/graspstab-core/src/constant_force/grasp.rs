//! A planar Yamada grasp seen as constant forces: the "fingers as ideal force sources"
//! limit of the spring-finger model.

use nalgebra::Vector2;

use crate::analysis::GraspAnalysis;
use crate::constant_force::analysis::{analyse_planar, ConstantForceAnalysis};
use crate::error::Result;
use crate::model::Grasp;

/// The contact points relative to the object's centre of mass and the contact forces
/// *on the object*, both in the base frame: `ρ_k = p(Σ_Lfk) − p_com` and
/// `f_k = −R_Lfk · Lfk f` (Lfk f is the force of the object on finger k in Σ_Lfk).
///
/// ```
/// use graspstab_core::constant_force::grasp_contact_forces;
/// let g = graspstab_core::examples::yamada_example(1, 0.1).unwrap();
/// let (rho, f) = grasp_contact_forces(&g);
/// let total: nalgebra::Vector2<f64> = f.iter().sum();
/// assert!((total - nalgebra::Vector2::new(0.0, 0.98)).norm() < 1e-12); // holds 0.1 kg
/// assert!((rho[0].norm() - 0.02).abs() < 1e-12);
/// ```
pub fn grasp_contact_forces(grasp: &Grasp) -> (Vec<Vector2<f64>>, Vec<Vector2<f64>>) {
    let com = grasp.object.pose.transform_point(&grasp.object.com);
    grasp
        .fingers
        .iter()
        .map(|finger| {
            let frame = finger.contact_frame();
            (
                frame.translation() - com,
                -frame.transform_vector(&finger.contact.force),
            )
        })
        .unzip()
}

/// The planar constant-force analysis (eqs 6, 12-14, 22, 27) of a grasp's contact forces
/// with the object's mass and the grasp's gravity: the rotational stiffness the contact
/// forces alone give when the fingers keep them constant (no finger compliance, contact
/// points fixed on the object).
///
/// ```
/// let g = graspstab_core::examples::yamada_example(1, 0.1).unwrap();
/// let a = graspstab_core::constant_force::analyse_grasp_forces(&g).unwrap();
/// assert!((a.stiffness[(0, 0)] + 0.4).abs() < 1e-12); // −f · 2 l_o
/// ```
pub fn analyse_grasp_forces(grasp: &Grasp) -> Result<ConstantForceAnalysis> {
    let (points, forces) = grasp_contact_forces(grasp);
    analyse_planar(&points, &forces, grasp.object.mass, grasp.gravity)
}

/// The constant-force part of a grasp report: how stiff the grasp would be in rotation if
/// the fingers were ideal force sources, next to the spring-finger model's value.
///
/// With the object's weight included, the rotational stiffness of constant forces in
/// equilibrium is the same about every point, so `stiffness` (K of eq 6, about the centre
/// of mass) compares directly with H_ζζ (Yamada eq 40, about the object frame origin).
///
/// ```
/// use graspstab_core::{analyse, examples::yamada_example, Options};
/// use graspstab_core::constant_force::ConstantForceSummary;
/// let g = yamada_example(1, 0.1).unwrap();
/// let h = analyse(&g, &Options::default()).unwrap();
/// let s = ConstantForceSummary::of_grasp(&g, &h).unwrap();
/// assert!((s.stiffness + 0.4).abs() < 1e-12 && !s.stable);
/// assert!((s.stiffness + s.added_by_finger_model - h.stiffness[(2, 2)]).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ConstantForceSummary {
    /// K = Σ ρ_kᵀ f_k (eq 6), N·m/rad.
    pub stiffness: f64,
    /// K_G = ρ_cᵀ f_c (eq 22): the part of the weight-holding forces.
    pub gravity_part: f64,
    /// K_I = (1/n) Σ α_ij (eq 27): the part of the internal (squeezing) forces.
    pub internal_part: f64,
    /// H_ζζ of the spring-finger model (Yamada eq 40).
    pub spring_model_stiffness: f64,
    /// H_ζζ − K: what finger compliance and rolling add to the constant-force value.
    pub added_by_finger_model: f64,
    /// K > 0 and the contact forces balance the object.
    pub stable: bool,
    /// The contact forces satisfy the static equations (2).
    pub equilibrium: bool,
    /// The verdict's reasons (conditions (22), (27)).
    pub reasons: Vec<String>,
}

impl ConstantForceSummary {
    /// Summarises `analysis` (of a planar force set) next to the spring-model value `h_zz`.
    ///
    /// ```
    /// use graspstab_core::constant_force::{analyse_planar, ConstantForceSummary};
    /// use nalgebra::Vector2;
    /// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
    /// let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)];
    /// let a = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8)).unwrap();
    /// let s = ConstantForceSummary::new(&a, 0.1);
    /// assert!((s.added_by_finger_model - 0.5).abs() < 1e-12);
    /// ```
    pub fn new(analysis: &ConstantForceAnalysis, h_zz: f64) -> Self {
        let k = analysis.stiffness[(0, 0)];
        ConstantForceSummary {
            stiffness: k,
            gravity_part: analysis.k_gravity[(0, 0)],
            internal_part: analysis.k_internal[(0, 0)],
            spring_model_stiffness: h_zz,
            added_by_finger_model: h_zz - k,
            stable: analysis.verdict.stable,
            equilibrium: analysis.verdict.equilibrium,
            reasons: analysis.verdict.reasons.clone(),
        }
    }

    /// [`analyse_grasp_forces`] of `grasp` summarised next to its spring-model analysis.
    ///
    /// ```
    /// use graspstab_core::{analyse, examples::yamada_example, Options};
    /// use graspstab_core::constant_force::ConstantForceSummary;
    /// let g = yamada_example(2, 0.5).unwrap(); // under the palm
    /// let s = ConstantForceSummary::of_grasp(&g, &analyse(&g, &Options::default()).unwrap()).unwrap();
    /// assert!(s.equilibrium && s.internal_part < 0.0);
    /// ```
    pub fn of_grasp(grasp: &Grasp, analysis: &GraspAnalysis) -> Result<Self> {
        Ok(Self::new(
            &analyse_grasp_forces(grasp)?,
            analysis.stiffness[(2, 2)],
        ))
    }
}
