//! A planar Yamada grasp seen as constant forces: the "fingers as ideal force sources"
//! limit of the spring-finger model.

use nalgebra::Vector2;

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

/// The planar constant-force analysis of a grasp's contact forces with the object's mass
/// and the grasp's gravity: the rotational stiffness the contact forces alone give when
/// the fingers keep them constant (no finger compliance).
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
