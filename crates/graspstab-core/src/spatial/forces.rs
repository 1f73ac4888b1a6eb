//! Contact forces that hold a spatial object: format 2's `forces.mode = "balance"`.
//!
//! The rule of format 1 ([`crate::forces`]) in space, with 3-component point-contact
//! forces (Svinin's decomposition, eqs 12-13, in [`crate::constant_force`]):
//!
//! * **gravity part**: the minimum-norm contact forces on the object that hold its weight,
//!   f_G = B_o⁺ Φ_o (eq 12, [`crate::constant_force::spatial_gravity_part`]);
//! * **internal part**: the projection P_I (eq 13, the null space of the grasp map of the
//!   contact forces) of unit inward pushes along every contact normal
//!   ([`crate::constant_force::spatial_internal_part`]), scaled so that the mean normal
//!   component over all fingers is `grip`;
//! * **sliding contacts** carry normal force only: both parts are corrected by the
//!   smallest internal force that cancels their two tangential components (the y and z
//!   axes of Σ_Lfk); when none exists the error names the fingers.
//!
//! Friction is not imposed: it is checked afterwards, as for explicit forces. Two
//! contacts cannot hold a weight with a moment about the line through them (an error
//! naming that moment); one finger cannot squeeze.
//!
//! In the plane (the embedding of a format 1 grasp) these are exactly format 1's forces:
//! the reflection z → −z maps the problem to itself, so the minimum-norm solutions and the
//! orthogonal projections of in-plane data are in-plane, and there they are the planar ones.

use nalgebra::{DMatrix, DVector, Vector3};

use crate::constant_force::{spatial_gravity_part, spatial_internal_part};
use crate::error::{GraspError, Result};
use crate::model::ContactModel;
use crate::spatial::model::SpatialGrasp;

/// The two parts of balancing contact forces, as `Lfk f` (the force of the object on
/// finger k, in Σ_Lfk) per finger.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialBalanceParts {
    /// Gravity-balancing forces per kilogram of object mass (N/kg); zero for a weightless
    /// object.
    pub per_unit_mass: Vec<Vector3<f64>>,
    /// Internal forces per newton of grip (N/N).
    pub per_unit_grip: Vec<Vector3<f64>>,
}

/// The gravity part (per unit object mass) and the internal part (per unit grip) of the
/// balancing forces, in each finger's contact frame. A weightless object (m_o = 0) gets no
/// gravity part (so frictionless contacts that could not carry a weight do not fail).
pub fn balance_parts(grasp: &SpatialGrasp) -> Result<SpatialBalanceParts> {
    let n = grasp.fingers.len();
    if n == 0 {
        return Err(GraspError::NoFingers);
    }
    if n == 1 {
        return Err(GraspError::InfeasibleBalance {
            reason: "one finger cannot squeeze the object; balance needs at least 2 fingers".into(),
        });
    }
    let mass = grasp.object.mass;
    if !mass.is_finite() {
        return Err(GraspError::NonFinite {
            key: "object.mass".into(),
            value: mass,
        });
    }
    let com = grasp.object.pose * nalgebra::Point3::from(grasp.object.com);
    let frames: Vec<_> = grasp.fingers.iter().map(|f| f.contact_frame()).collect();
    let pts: Vec<Vector3<f64>> = frames
        .iter()
        .map(|c| c.translation.vector - com.coords)
        .collect();
    // The finger pushes the object along the x axis of Σ_Lfk (into the object).
    let normals: Vec<Vector3<f64>> = frames.iter().map(|c| c.rotation * Vector3::x()).collect();
    let finite = |v: &[Vector3<f64>]| v.iter().all(|x| x.iter().all(|c| c.is_finite()));
    if !(finite(&pts) && finite(&normals)) {
        return Err(GraspError::Invalid(
            "the contact points of the balance are not finite numbers".into(),
        ));
    }
    let mut mass_part = vec![Vector3::zeros(); n];
    if mass != 0.0 {
        spatial_gravity_part(&pts, 1.0, grasp.gravity, &mut mass_part).map_err(infeasible)?;
    }
    let mut grip_part = vec![Vector3::zeros(); n];
    spatial_internal_part(&pts, &normals, &mut grip_part).map_err(infeasible)?;

    let sliding: Vec<usize> = (0..n)
        .filter(|&k| grasp.fingers[k].contact.model == ContactModel::Sliding)
        .collect();
    if !sliding.is_empty() {
        let tangents: Vec<[Vector3<f64>; 2]> = frames
            .iter()
            .map(|c| [c.rotation * Vector3::y(), c.rotation * Vector3::z()])
            .collect();
        let p_i = internal_projector(&pts)?;
        if mass != 0.0 {
            remove_tangential(
                grasp,
                &p_i,
                &tangents,
                &sliding,
                &mut mass_part,
                mass,
                "gravity",
            )?;
        }
        remove_tangential(
            grasp,
            &p_i,
            &tangents,
            &sliding,
            &mut grip_part,
            1.0,
            "grip",
        )?;
    }
    let mean_normal: f64 = grip_part
        .iter()
        .zip(&normals)
        .map(|(f, nrm)| f.dot(nrm))
        .sum::<f64>()
        / n as f64;
    if !(mean_normal > 1e-9) {
        return Err(GraspError::InfeasibleBalance {
            reason: "no internal force presses the fingers along their contact normals (the normals do not oppose each other)".into(),
        });
    }
    for (k, frame) in frames.iter().enumerate() {
        let to_finger = |f: &Vector3<f64>| -(frame.rotation.inverse() * f);
        mass_part[k] = to_finger(&mass_part[k]);
        grip_part[k] = to_finger(&(grip_part[k] / mean_normal));
        if grasp.fingers[k].contact.model == ContactModel::Sliding {
            mass_part[k].y = 0.0;
            mass_part[k].z = 0.0;
            grip_part[k].y = 0.0;
            grip_part[k].z = 0.0;
        }
    }
    if !(finite(&mass_part) && finite(&grip_part)) {
        return Err(GraspError::Invalid(
            "the balancing contact forces are not finite numbers (the contact geometry overflows)"
                .into(),
        ));
    }
    Ok(SpatialBalanceParts {
        per_unit_mass: mass_part,
        per_unit_grip: grip_part,
    })
}

/// Sets every finger's contact force to the balancing forces with the given `grip` (N):
/// `m_o · per_unit_mass + grip · per_unit_grip` of [`balance_parts`].
///
/// ```
/// // Example 1 of Yamada et al., embedded: the planar balance [-grip, m_o g/2, 0].
/// let planar = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let mut g = graspstab_core::spatial::embed::embed(&planar, None).unwrap();
/// graspstab_core::spatial::forces::balance(&mut g, 10.0).unwrap();
/// let f = g.fingers[0].contact.force;
/// assert!((f - nalgebra::Vector3::new(-10.0, 2.45, 0.0)).norm() < 1e-12);
/// ```
pub fn balance(grasp: &mut SpatialGrasp, grip: f64) -> Result<()> {
    if !grip.is_finite() {
        return Err(GraspError::NonFinite {
            key: "forces.grip".into(),
            value: grip,
        });
    }
    let parts = balance_parts(grasp)?;
    let m = grasp.object.mass;
    let forces: Vec<Vector3<f64>> = parts
        .per_unit_mass
        .iter()
        .zip(&parts.per_unit_grip)
        .map(|(a, b)| m * a + grip * b)
        .collect();
    if let Some(k) = forces.iter().position(|f| !f.iter().all(|x| x.is_finite())) {
        let (key, value) = if (m * parts.per_unit_mass[k]).iter().all(|x| x.is_finite()) {
            ("forces.grip", grip)
        } else {
            ("object.mass", m)
        };
        return Err(GraspError::Overflow {
            quantity: format!(
                "the balancing contact force of finger '{}'",
                grasp.fingers[k].name
            ),
            largest_key: key.into(),
            largest_value: value,
        });
    }
    for (finger, f) in grasp.fingers.iter_mut().zip(forces) {
        finger.contact.force = f;
    }
    Ok(())
}

/// A contact-set error of the decomposition (collinear contacts, coinciding points) as the
/// balance's error.
fn infeasible(e: GraspError) -> GraspError {
    match e {
        GraspError::InfeasibleBalance { .. } => e,
        other => GraspError::InfeasibleBalance {
            reason: other.to_string(),
        },
    }
}

/// P_I (eq 13) as a 3n×3n matrix, column by column.
fn internal_projector(pts: &[Vector3<f64>]) -> Result<DMatrix<f64>> {
    let n = pts.len();
    let mut p_i = DMatrix::zeros(3 * n, 3 * n);
    let mut unit = vec![Vector3::zeros(); n];
    let mut col = vec![Vector3::zeros(); n];
    for c in 0..3 * n {
        unit.iter_mut().for_each(|u| *u = Vector3::zeros());
        unit[c / 3][c % 3] = 1.0;
        spatial_internal_part(pts, &unit, &mut col).map_err(infeasible)?;
        for (k, v) in col.iter().enumerate() {
            for i in 0..3 {
                p_i[(3 * k + i, c)] = v[i];
            }
        }
    }
    Ok(p_i)
}

/// Adds to `forces` (on the object, base frame) the smallest internal force that cancels
/// their tangential components at sliding contacts; errors if none exists. `scale` turns
/// per-unit forces into newtons for the error message.
fn remove_tangential(
    grasp: &SpatialGrasp,
    p_i: &DMatrix<f64>,
    tangents: &[[Vector3<f64>; 2]],
    sliding: &[usize],
    forces: &mut [Vector3<f64>],
    scale: f64,
    what: &str,
) -> Result<()> {
    let n = forces.len();
    let mut t = DMatrix::zeros(2 * sliding.len(), 3 * n);
    for (row, &k) in sliding.iter().enumerate() {
        for (a, tangent) in tangents[k].iter().enumerate() {
            for i in 0..3 {
                t[(2 * row + a, 3 * k + i)] = tangent[i];
            }
        }
    }
    let f = DVector::from_iterator(3 * n, forces.iter().flat_map(|v| [v.x, v.y, v.z]));
    let tf = &t * &f;
    let size = f.norm().max(1e-300);
    if !(tf.amax() > 1e-12 * size) {
        return Ok(());
    }
    let m = &t * p_i;
    // nalgebra's SVD (in `pseudo_inverse`) does not return on a matrix holding NaN or inf.
    if !m.iter().chain(tf.iter()).all(|v| v.is_finite()) {
        return Err(GraspError::Invalid(
            "the balancing forces are not finite (the grasp's coordinates overflow)".into(),
        ));
    }
    // T has unit rows and P_I is a projector: singular values far below 1 are round-off.
    let x = m
        .pseudo_inverse(1e-10 * p_i.norm().max(1.0))
        .map_err(|e| GraspError::Invalid(e.to_string()))?
        * (-&tf);
    let corrected = &f + &x;
    let residual = &t * &corrected;
    if residual.amax() > 1e-9 * size {
        let names: Vec<String> = sliding
            .iter()
            .enumerate()
            .filter_map(|(row, &k)| {
                let v = Vector3::new(0.0, tf[2 * row], tf[2 * row + 1]).norm();
                (v > 1e-9 * size).then(|| {
                    format!(
                        "finger '{}' (sliding) would have to carry a tangential force of {:.6} N",
                        grasp.fingers[k].name,
                        v * scale
                    )
                })
            })
            .collect();
        return Err(GraspError::InfeasibleBalance {
            reason: format!(
                "frictionless sliding contacts cannot hold the {what} load: {}",
                if names.is_empty() {
                    "the contact normals do not span the load".into()
                } else {
                    names.join("; ")
                }
            ),
        });
    }
    for (k, v) in forces.iter_mut().enumerate() {
        *v = Vector3::new(corrected[3 * k], corrected[3 * k + 1], corrected[3 * k + 2]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::embed::embed;

    #[test]
    fn embedded_planar_balances_are_the_planar_ones() {
        for (example, mass) in [(1, 0.5), (2, 0.5), (3, 0.25), (4, 1.0), (5, 0.1)] {
            let mut planar = crate::examples::yamada_example(example, mass).unwrap();
            crate::forces::balance(&mut planar, 7.0).unwrap();
            let mut spatial = embed(&planar, None).unwrap();
            balance(&mut spatial, 7.0).unwrap();
            for (p, s) in planar.fingers.iter().zip(&spatial.fingers) {
                let (fp, fs) = (p.contact.force, s.contact.force);
                assert!(
                    (fs.xy() - fp).norm() <= 1e-12 * fp.norm() && fs.z.abs() <= 1e-12 * fp.norm(),
                    "example {example}: {fp:?} vs {fs:?}"
                );
            }
        }
    }

    #[test]
    fn two_contacts_and_a_moment_about_their_line_cannot_be_balanced() {
        let planar = crate::examples::yamada_example(1, 0.5).unwrap();
        let mut spatial = embed(&planar, None).unwrap();
        // Gravity along z, the centre of mass off the line through the two contacts.
        spatial.gravity = Vector3::new(0.0, 0.0, -9.8);
        spatial.object.com = Vector3::new(0.0, 0.01, 0.0);
        let err = balance(&mut spatial, 10.0).unwrap_err();
        let GraspError::InfeasibleBalance { reason } = err else {
            panic!("{err:?}")
        };
        assert!(
            reason.contains("moment") && reason.contains("line"),
            "{reason}"
        );
    }

    #[test]
    fn one_finger_cannot_squeeze() {
        let planar = crate::examples::yamada_example(1, 0.5).unwrap();
        let mut spatial = embed(&planar, None).unwrap();
        spatial.fingers.truncate(1);
        assert!(matches!(
            balance(&mut spatial, 10.0),
            Err(GraspError::InfeasibleBalance { .. })
        ));
    }
}
