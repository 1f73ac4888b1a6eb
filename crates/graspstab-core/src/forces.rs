//! Contact forces that hold the object: the grasp files' `forces.mode = "balance"`.
//!
//! The forces are the Svinin decomposition (eqs 12, 13) of the contact forces on the
//! object, expressed back as `Lfk f` (the force of the object on finger k, in Σ_Lfk):
//!
//! * **gravity part**: the minimum-norm forces that hold the object's weight (eq 12);
//! * **internal part**: the internal-force projection P_I (eq 13) of equal inward pushes
//!   along every contact normal, scaled so that the *mean normal component of the
//!   internal part over all fingers equals `grip`*. For two fingers pressing along the
//!   line through both contacts (the paper's examples) this is a squeeze of exactly
//!   `grip` at each, so `Lf1 f = [−grip, m_o g/2]`, `Lf2 f = [−grip, −m_o g/2]`.
//! * **sliding contacts** carry normal force only: both parts are corrected by the
//!   smallest internal force that cancels their tangential components. When none exists
//!   the error says which finger would have to carry what.

use nalgebra::{DMatrix, DVector, Vector2};

use crate::constant_force::{planar_gravity_part, planar_internal_part};
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Grasp};
use crate::se2::Pose;

/// Up to this many fingers the balance needs no heap allocation (rolling contacts).
const STACK_FINGERS: usize = 8;

/// The two parts of balancing contact forces, as `Lfk f` per finger.
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceParts {
    /// Gravity-balancing forces per kilogram of object mass (N/kg).
    pub per_unit_mass: Vec<Vector2<f64>>,
    /// Internal forces per newton of grip (N/N).
    pub per_unit_grip: Vec<Vector2<f64>>,
}

/// Computes the gravity-balancing part (per unit object mass) and the internal part
/// (per unit grip) of the balancing forces, in each finger's contact frame.
///
/// The gravity part is computed whatever the object mass, so sliding contacts that cannot
/// hold a weight fail here even for `m_o = 0`; [`balance`] skips it for a weightless object.
///
/// ```
/// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let parts = graspstab_core::forces::balance_parts(&g).unwrap();
/// assert!((parts.per_unit_mass[0] - nalgebra::Vector2::new(0.0, 4.9)).norm() < 1e-12);
/// assert!((parts.per_unit_grip[0] - nalgebra::Vector2::new(-1.0, 0.0)).norm() < 1e-12);
/// ```
pub fn balance_parts(grasp: &Grasp) -> Result<BalanceParts> {
    let n = grasp.fingers.len();
    let mut per_unit_mass = vec![Vector2::zeros(); n];
    let mut per_unit_grip = vec![Vector2::zeros(); n];
    parts_into(
        grasp,
        |k| grasp.fingers[k].contact_frame(),
        &mut per_unit_mass,
        &mut per_unit_grip,
        true,
    )?;
    Ok(BalanceParts {
        per_unit_mass,
        per_unit_grip,
    })
}

/// The gravity part of [`balance_parts`] alone, into `per_unit_mass` (resized to the
/// finger count, its storage reused), with finger k's contact frame Σ_Lfk given by
/// `contact_frame(k)`: the sensitivities pass the frames their analysis already
/// computed, saving the forward kinematics and its sines and cosines.
pub(crate) fn gravity_part_into(
    grasp: &Grasp,
    contact_frame: impl Fn(usize) -> Pose,
    per_unit_mass: &mut Vec<Vector2<f64>>,
) -> Result<()> {
    let n = grasp.fingers.len();
    per_unit_mass.clear();
    per_unit_mass.resize(n, Vector2::zeros());
    if n <= STACK_FINGERS {
        let mut grip = [Vector2::zeros(); STACK_FINGERS];
        parts_into(grasp, contact_frame, per_unit_mass, &mut grip[..n], true)
    } else {
        let mut grip = vec![Vector2::zeros(); n];
        parts_into(grasp, contact_frame, per_unit_mass, &mut grip, true)
    }
}

/// Sets every finger's contact force to the balancing forces with the given `grip` (N).
///
/// ```
/// let mut g = graspstab_core::examples::yamada_example(2, 0.5).unwrap();
/// graspstab_core::forces::balance(&mut g, 10.0).unwrap();
/// let f = g.fingers[0].contact.force;
/// assert!((f - nalgebra::Vector2::new(-10.0, -2.45)).norm() < 1e-12); // under the palm
/// ```
pub fn balance(grasp: &mut Grasp, grip: f64) -> Result<()> {
    if !grip.is_finite() {
        return Err(GraspError::NonFinite {
            key: "forces.grip".into(),
            value: grip,
        });
    }
    let n = grasp.fingers.len();
    // A weightless object needs no gravity part (sliding contacts could not carry one).
    let weighs = grasp.object.mass != 0.0;
    let frame_of = |k: usize| grasp.fingers[k].contact_frame();
    if n <= STACK_FINGERS {
        let mut a = [Vector2::zeros(); STACK_FINGERS];
        let mut b = [Vector2::zeros(); STACK_FINGERS];
        parts_into(grasp, frame_of, &mut a[..n], &mut b[..n], weighs)?;
        set_forces(grasp, grip, &a[..n], &b[..n])
    } else {
        let mut a = vec![Vector2::zeros(); n];
        let mut b = vec![Vector2::zeros(); n];
        parts_into(grasp, frame_of, &mut a, &mut b, weighs)?;
        set_forces(grasp, grip, &a, &b)
    }
}

/// Sets finger k's force to `m_o · mass_part[k] + grip · grip_part[k]`; when a force would
/// not be finite (a mass or grip too large for double precision), nothing is set and the
/// error names the input whose product overflowed (`object.mass` or `forces.grip`).
fn set_forces(
    grasp: &mut Grasp,
    grip: f64,
    mass_part: &[Vector2<f64>],
    grip_part: &[Vector2<f64>],
) -> Result<()> {
    let m = grasp.object.mass;
    if !m.is_finite() {
        // NaN or infinite: named as such, not as an overflow of finite inputs.
        return Err(GraspError::NonFinite {
            key: "object.mass".into(),
            value: m,
        });
    }
    for (k, (a, b)) in mass_part.iter().zip(grip_part).enumerate() {
        let (gravity, squeeze) = (m * a, grip * b);
        if !(gravity + squeeze).iter().all(|x| x.is_finite()) {
            let (key, value) = if !gravity.iter().all(|x| x.is_finite()) {
                ("object.mass", m)
            } else if !squeeze.iter().all(|x| x.is_finite()) {
                ("forces.grip", grip)
            } else {
                // Each part is finite, their sum is not: both are near the largest f64.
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
    }
    for ((finger, a), b) in grasp.fingers.iter_mut().zip(mass_part).zip(grip_part) {
        finger.contact.force = m * a + grip * b;
    }
    Ok(())
}

/// The two parts into `mass_part` and `grip_part`, with finger k's contact frame
/// `contact_frame(k)`; with `gravity = false` the gravity part is left zero (a
/// weightless object).
fn parts_into(
    grasp: &Grasp,
    contact_frame: impl Fn(usize) -> Pose,
    mass_part: &mut [Vector2<f64>],
    grip_part: &mut [Vector2<f64>],
    gravity: bool,
) -> Result<()> {
    let n = grasp.fingers.len();
    if n == 0 {
        return Err(GraspError::NoFingers);
    }
    if n == 1 {
        return Err(GraspError::InfeasibleBalance {
            reason: "one finger cannot squeeze the object; balance needs at least 2 fingers".into(),
        });
    }
    let com = grasp.object.pose.transform_point(&grasp.object.com);
    let mut pts = [Vector2::zeros(); STACK_FINGERS];
    let mut normals = [Vector2::zeros(); STACK_FINGERS];
    let mut frames = [crate::se2::Pose::identity(); STACK_FINGERS];
    let mut heap_pts = Vec::new();
    let mut heap_normals = Vec::new();
    let mut heap_frames = Vec::new();
    let (pts, normals, frames) = if n <= STACK_FINGERS {
        (&mut pts[..n], &mut normals[..n], &mut frames[..n])
    } else {
        heap_pts.resize(n, Vector2::zeros());
        heap_normals.resize(n, Vector2::zeros());
        heap_frames.resize(n, crate::se2::Pose::identity());
        (
            &mut heap_pts[..],
            &mut heap_normals[..],
            &mut heap_frames[..],
        )
    };
    for k in 0..n {
        let lf = contact_frame(k);
        frames[k] = lf;
        pts[k] = lf.translation() - com;
        // The finger pushes the object along the x axis of Σ_Lfk (into the object).
        normals[k] = lf.transform_vector(&Vector2::x());
    }
    // Before any validation (the balance runs first): a NaN or infinite input, or finite
    // ones whose kinematics overflow, named by the grasp's keys.
    let finite = |v: &Vector2<f64>| v.x.is_finite() && v.y.is_finite();
    if !(pts.iter().all(finite) && normals.iter().all(finite)) {
        return Err(crate::analysis::overflow_error(
            grasp,
            "the contact points".into(),
        ));
    }
    // Forces on the object, base frame: gravity part per kg (eq 12), internal part of
    // unit inward pushes (eq 13).
    if gravity {
        planar_gravity_part(pts, 1.0, grasp.gravity, mass_part)?;
    } else {
        mass_part.iter_mut().for_each(|f| *f = Vector2::zeros());
    }
    planar_internal_part(pts, normals, grip_part)?;

    let sliding: Vec<usize> = grasp
        .fingers
        .iter()
        .enumerate()
        .filter(|(_, f)| f.contact.model == ContactModel::Sliding)
        .map(|(k, _)| k)
        .collect();
    if !sliding.is_empty() && gravity {
        remove_tangential(
            grasp,
            pts,
            frames,
            &sliding,
            mass_part,
            grasp.object.mass,
            "gravity",
        )?;
    }
    if !sliding.is_empty() {
        remove_tangential(grasp, pts, frames, &sliding, grip_part, 1.0, "grip")?;
    }

    // Scale the internal part: mean normal component = 1 (per unit grip).
    let mean_normal: f64 = grip_part
        .iter()
        .zip(normals.iter())
        .map(|(f, nrm)| f.dot(nrm))
        .sum::<f64>()
        / n as f64;
    if !(mean_normal > 1e-9) {
        return Err(GraspError::InfeasibleBalance {
            reason: "no internal force presses the fingers along their contact normals (the normals do not oppose each other)".into(),
        });
    }
    for f in grip_part.iter_mut() {
        *f /= mean_normal;
    }
    // Back to Lfk f: the force of the object on the finger, in Σ_Lfk.
    for k in 0..n {
        mass_part[k] = -frames[k].inverse_transform_vector(&mass_part[k]);
        grip_part[k] = -frames[k].inverse_transform_vector(&grip_part[k]);
        if grasp.fingers[k].contact.model == ContactModel::Sliding {
            mass_part[k].y = 0.0;
            grip_part[k].y = 0.0;
        }
    }
    // Finite inputs can still overflow here (a gravity of 1e300): an error, not NaN forces.
    let finite = |parts: &[Vector2<f64>]| parts.iter().all(|f| f.x.is_finite() && f.y.is_finite());
    if !(finite(mass_part) && finite(grip_part)) {
        return Err(crate::analysis::overflow_error(
            grasp,
            "the balancing contact forces".into(),
        ));
    }
    Ok(())
}

/// Adds to `forces` (on the object, base frame) the smallest internal force that
/// cancels their tangential components at sliding contacts; errors if none exists.
/// `scale` turns per-unit forces into newtons for the error message.
fn remove_tangential(
    grasp: &Grasp,
    pts: &[Vector2<f64>],
    frames: &[crate::se2::Pose],
    sliding: &[usize],
    forces: &mut [Vector2<f64>],
    scale: f64,
    what: &str,
) -> Result<()> {
    let n = pts.len();
    // P_I as a 2n×2n matrix, column by column from eq (13).
    let mut p_i = DMatrix::zeros(2 * n, 2 * n);
    let mut unit = vec![Vector2::zeros(); n];
    let mut col = vec![Vector2::zeros(); n];
    for c in 0..2 * n {
        unit.iter_mut().for_each(|u| *u = Vector2::zeros());
        unit[c / 2][c % 2] = 1.0;
        planar_internal_part(pts, &unit, &mut col)?;
        for (k, v) in col.iter().enumerate() {
            p_i[(2 * k, c)] = v.x;
            p_i[(2 * k + 1, c)] = v.y;
        }
    }
    // T: the tangential (y of Σ_Lfk) components of sliding contacts.
    let mut t = DMatrix::zeros(sliding.len(), 2 * n);
    for (row, &k) in sliding.iter().enumerate() {
        let tangent = frames[k].transform_vector(&Vector2::y());
        t[(row, 2 * k)] = tangent.x;
        t[(row, 2 * k + 1)] = tangent.y;
    }
    let f = DVector::from_iterator(2 * n, forces.iter().flat_map(|v| [v.x, v.y]));
    let tf = &t * &f;
    let size = f.norm().max(1e-300);
    if !(tf.amax() > 1e-12 * size) {
        // Already normal (e.g. a squeeze along the line through two contacts).
        return Ok(());
    }
    let m = &t * &p_i;
    // T has unit rows and P_I is a projector: singular values of M far below 1 are
    // round-off (internal forces with no tangential effect), not directions to use.
    let x = m
        .clone()
        .pseudo_inverse(1e-10 * p_i.norm().max(1.0))
        .map_err(|e| GraspError::Invalid(e.to_string()))?
        * (-&tf);
    let corrected = &f + &x;
    let residual = &t * &corrected;
    if residual.amax() > 1e-9 * size {
        let names: Vec<String> = sliding
            .iter()
            .zip(tf.iter())
            .filter(|(_, v)| v.abs() > 1e-9 * size)
            .map(|(&k, v)| {
                format!(
                    "finger '{}' (sliding) would have to carry a tangential force of {:.6} N",
                    grasp.fingers[k].name,
                    v.abs() * scale
                )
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
        *v = Vector2::new(corrected[2 * k], corrected[2 * k + 1]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::yamada_example;

    /// A NaN or infinite input reaches the balance before any validation: it is named as
    /// the input it is, not as an overflow of finite inputs.
    #[test]
    fn a_non_finite_input_is_named_not_called_an_overflow() {
        type Spoil = fn(&mut Grasp);
        let cases: [(&str, Spoil); 3] = [
            ("object.mass", |g| g.object.mass = f64::NAN),
            ("object.mass", |g| g.object.mass = f64::INFINITY),
            ("finger[1].joint[2].position", |g| {
                g.fingers[0].joints[1].position = f64::NAN
            }),
        ];
        for (key, spoil) in cases {
            let mut g = yamada_example(1, 0.5).unwrap();
            spoil(&mut g);
            match balance(&mut g, 10.0) {
                Err(GraspError::NonFinite { key: k, .. }) => assert_eq!(k, key),
                other => panic!("{key}: {other:?}"),
            }
        }
        // Finite inputs that overflow are still an overflow, naming the largest.
        let mut g = yamada_example(1, 0.5).unwrap();
        g.object.mass = 1e308;
        assert!(
            matches!(balance(&mut g, 10.0), Err(GraspError::Overflow { ref largest_key, .. }) if largest_key == "object.mass")
        );
    }
}
