//! Plausibility warnings of a spatial grasp: format 1's rules ([`crate::analysis::advice`],
//! docs/grasp-files.md "Plausibility warnings") where they carry to 3-D. Warnings never
//! change a verdict; `graspstab check` prints them, `graspstab eval` lists them under
//! `warnings`.
//!
//! | code | key | warns when |
//! |---|---|---|
//! | `required_friction` | `finger[k].contact.friction` | a rolling contact without `friction` needs √(f_y² + f_z²)/(−f_x) > [`REQUIRED_FRICTION_WARNING`] |
//! | `friction_ignored` | `finger[k].contact.friction` | a sliding contact gives `friction` (sliding is frictionless in the model) |
//! | `joint_position_turns` | `finger[k].joint[l].position` | a revolute \|q\| > 2π |
//! | `gravity_magnitude` | `gravity` | \|g\| ≠ 0 outside [[`GRAVITY_RANGE`]] m/s² |
//!
//! ```
//! # #[cfg(feature = "toml")] {
//! use graspstab_core::analysis::Options;
//! use graspstab_core::spatial::{advice::advise, analyse};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/spatial/sphere-pinch.toml");
//! let mut file = graspstab_core::file::spatial::load(std::path::Path::new(path)).unwrap();
//! let a = analyse(&file.grasp, &Options::default()).unwrap();
//! assert!(advise(&file.grasp, &a).is_empty()); // both contacts give `friction`
//! file.grasp.fingers[0].contact.friction = None;
//! file.grasp.gravity.z = -9800.0; // mm/s² typed as m/s²
//! let codes: Vec<_> = advise(&file.grasp, &a).iter().map(|w| w.code).collect();
//! assert_eq!(codes, ["gravity_magnitude"]); // the pinch needs little friction
//! # }
//! ```

use super::model::SpatialGrasp;
use super::result::SpatialAnalysis;
use crate::analysis::advice::{friction_ignored_advice, gravity_advice, joint_turns_advice};
pub use crate::analysis::advice::{Advice, GRAVITY_RANGE, REQUIRED_FRICTION_WARNING};
use crate::model::ContactModel;

/// The friction a contact force `[f_x, f_y, f_z]` (Σ_Lfk) needs, √(f_y² + f_z²)/(−f_x);
/// `None` when the finger does not press (f_x ≥ 0) unless it has no tangential part (0).
///
/// ```
/// use graspstab_core::spatial::advice::required_friction;
/// assert_eq!(required_friction([-2.0, 0.6, 0.8]), Some(0.5));
/// assert_eq!(required_friction([0.0, 1.0, 0.0]), None);
/// ```
pub fn required_friction(force: [f64; 3]) -> Option<f64> {
    let [fx, fy, fz] = force;
    let tangential = fy.hypot(fz);
    if tangential == 0.0 && fx <= 0.0 {
        return Some(0.0);
    }
    (fx < 0.0).then(|| (tangential / -fx).min(f64::MAX))
}

/// The plausibility warnings of `grasp` and its analysis (module doc), in the order:
/// gravity, then finger by finger (joints, contact).
pub fn advise(grasp: &SpatialGrasp, analysis: &SpatialAnalysis) -> Vec<Advice> {
    let mut out = Vec::new();
    out.extend(gravity_advice(crate::linalg::norm_of(
        grasp.gravity.as_slice(),
    )));
    for (k, finger) in grasp.fingers.iter().enumerate() {
        let who = format!("finger[{}] '{}'", k + 1, finger.name);
        let at = format!("finger[{}]", k + 1);
        for (l, joint) in finger.joints.iter().enumerate() {
            out.extend(joint_turns_advice(&who, &at, l, joint.kind, joint.position));
        }
        let key = format!("{at}.contact.friction");
        match (finger.contact.model, finger.contact.friction) {
            (ContactModel::Sliding, Some(mu)) => out.push(friction_ignored_advice(&who, key, mu)),
            (ContactModel::Rolling, None) => {
                let Some(f) = analysis.fingers.get(k).map(|f| f.force) else {
                    continue;
                };
                match required_friction([f.x, f.y, f.z]) {
                    Some(mu) if mu > REQUIRED_FRICTION_WARNING => out.push(Advice {
                        code: "required_friction",
                        key,
                        message: format!(
                            "{who} needs mu >= {mu:.4} (sqrt(f_y^2 + f_z^2) = {} N over \
                             -f_x = {} N) to roll without slipping, more than the \
                             {REQUIRED_FRICTION_WARNING} few real contacts exceed; give \
                             `friction` to check the cone, or squeeze harder",
                            f.y.hypot(f.z),
                            -f.x
                        ),
                    }),
                    _ => {}
                }
            }
            _ => {}
        }
    }
    out
}
