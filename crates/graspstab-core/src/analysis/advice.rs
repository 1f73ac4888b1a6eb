//! Plausibility warnings: values the analysis accepts (the model is exact for them) but
//! that a real grasp is unlikely to have, most often a unit slip (degrees in a radian key,
//! grams typed as kilograms, millimetres as metres), and the friction each rolling contact
//! needs.
//!
//! Warnings never make a grasp invalid or change a verdict; `graspstab check` prints them,
//! the JSON of `graspstab eval` lists them under `warnings`, Python returns them from
//! `Analysis.warnings`. Each names the file key it is about. The thresholds are constants
//! of this module, documented in docs/grasp-files.md ("Plausibility warnings"):
//!
//! | code | key | warns when |
//! |---|---|---|
//! | `required_friction` | `finger[k].contact.friction` | a rolling contact without `friction` needs \|f_y\|/(−f_x) > [`REQUIRED_FRICTION_WARNING`] |
//! | `friction_ignored` | `finger[k].contact.friction` | a sliding contact gives `friction` (sliding is frictionless in the model) |
//! | `joint_position_turns` | `finger[k].joint[l].position` | a revolute \|q\| > 2π |
//! | `gravity_magnitude` | `gravity` | \|g\| ≠ 0 outside [[`GRAVITY_RANGE`]] m/s² |
//! | `tip_radius_size` | `finger[k].tip.radius` | radius > [`SIZE_RATIO`]·L or < L/[`SIZE_RATIO_SMALL`] |
//! | `link_length_size` | `finger[k].joint[l].offset`, `finger[k].tip.offset` | a link length > [`SIZE_RATIO`]·L or in (0, L/[`SIZE_RATIO_SMALL`]) |
//! | `object_mass` | `object.mass` | m_o > [`MAX_DENSITY`]·(2L)³ |
//!
//! L is the grasp's size: its `length`, else R of the outline, else the contact length
//! ([`super::margin::resolve_length`] without a command-line override).
//!
//! ```
//! use graspstab_core::analysis::{advice::advise, analyse, Options};
//! let mut g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! assert!(advise(&g, &analyse(&g, &Options::default()).unwrap()).is_empty());
//! g.object.mass = 500.0; // grams typed as kilograms
//! graspstab_core::forces::balance(&mut g, 10.0).unwrap();
//! let warnings = advise(&g, &analyse(&g, &Options::default()).unwrap());
//! assert!(warnings.iter().any(|w| w.key == "object.mass"));
//! assert!(warnings.iter().any(|w| w.code == "required_friction"));
//! ```

use std::f64::consts::TAU;

use super::margin::resolve_length;
use super::{GraspAnalysis, Options};
use crate::model::{ContactModel, Fingertip, Grasp, JointKind};

/// The friction coefficient above which a rolling contact without `friction` is warned
/// about: μ = 1 is more than rubber gives on most dry surfaces (and than metal, wood or
/// plastic pairs give at all), so a contact that needs more is unlikely to roll without
/// slipping as the model assumes.
pub const REQUIRED_FRICTION_WARNING: f64 = 1.0;

/// The plausible range of a nonzero |g| (m/s²): from a tenth of a m/s² (below the Moon's
/// 1.6) to 100 (ten times the Earth's 9.8); 9800 is g in mm/s².
pub const GRAVITY_RANGE: [f64; 2] = [0.1, 100.0];

/// A tip radius or link length more than this many times the grasp size L is warned
/// about (a millimetre value typed in metres gives 1000×).
pub const SIZE_RATIO: f64 = 10.0;

/// A tip radius or a nonzero link length below L / this is warned about (a metre value
/// typed as if the unit were kilometres, or a slip of the decimal point by three places).
pub const SIZE_RATIO_SMALL: f64 = 1000.0;

/// The density (kg/m³) of osmium, the densest element: an object heavier than a cube of
/// side 2L of it is warned about (grams typed as kilograms give 1000× the mass).
pub const MAX_DENSITY: f64 = 22_590.0;

/// One plausibility warning.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Advice {
    /// A machine-readable tag (the module table).
    pub code: &'static str,
    /// The file key it is about, e.g. `finger[1].joint[2].position` (1-based indices).
    pub key: String,
    /// A sentence naming the finger or joint, the value and the threshold.
    pub message: String,
}

/// |f_y| / (−f_x): the least Coulomb coefficient that keeps the force `[f_x, f_y]` in its
/// cone; `None` when the finger does not press (f_x ≥ 0), 0 when f_y = 0.
///
/// ```
/// use graspstab_core::analysis::advice::required_friction;
/// assert_eq!(required_friction([-1.0, 2.45]), Some(2.45));
/// assert_eq!(required_friction([0.0, 1.0]), None);
/// ```
pub fn required_friction(force: [f64; 2]) -> Option<f64> {
    let [fx, fy] = force;
    if fy == 0.0 && fx <= 0.0 {
        return Some(0.0);
    }
    (fx < 0.0).then(|| (fy.abs() / -fx).min(f64::MAX))
}

/// The plausibility warnings of `grasp` and its analysis `analysis` (module doc), in the
/// order: gravity, object mass, then finger by finger (joints, tip, contact).
pub fn advise(grasp: &Grasp, analysis: &GraspAnalysis) -> Vec<Advice> {
    let mut out = Vec::new();
    let size = resolve_length(grasp, &Options::default());
    out.extend(gravity_advice(grasp.gravity.norm()));
    let heaviest = MAX_DENSITY * (2.0 * size).powi(3);
    if size > 0.0 && grasp.object.mass > heaviest {
        out.push(Advice {
            code: "object_mass",
            key: "object.mass".into(),
            message: format!(
                "{} kg is heavier than a cube of osmium (the densest element) of side \
                 2L = {} m ({heaviest:.3e} kg); masses are in kg (grams typed as kg?)",
                grasp.object.mass,
                2.0 * size
            ),
        });
    }
    for (k, finger) in grasp.fingers.iter().enumerate() {
        let who = format!("finger[{}] '{}'", k + 1, finger.name);
        let at = format!("finger[{}]", k + 1);
        for (l, joint) in finger.joints.iter().enumerate() {
            out.extend(joint_turns_advice(&who, &at, l, joint.kind, joint.position));
            if l > 0 {
                let length = joint.offset.translation().norm();
                let key = format!("{at}.joint[{}].offset", l + 1);
                link_length(&mut out, key, &who, length, size);
            }
        }
        if let Fingertip::Round { offset, radius, .. } = finger.tip {
            let length = offset.translation().norm();
            link_length(&mut out, format!("{at}.tip.offset"), &who, length, size);
            if size > 0.0 && (radius > SIZE_RATIO * size || radius < size / SIZE_RATIO_SMALL) {
                out.push(Advice {
                    code: "tip_radius_size",
                    key: format!("{at}.tip.radius"),
                    message: format!(
                        "{who}: tip radius {radius} m is far from the grasp size L = {size} m \
                         (plausible: L/{SIZE_RATIO_SMALL} to {SIZE_RATIO} L); lengths are in m"
                    ),
                });
            }
        }
        let contact = &finger.contact;
        let key = format!("{at}.contact.friction");
        match (contact.model, contact.friction) {
            (ContactModel::Sliding, Some(mu)) => out.push(friction_ignored_advice(&who, key, mu)),
            (ContactModel::Rolling, None) => {
                let Some(f) = analysis.fingers.get(k).map(|f| f.force) else {
                    continue;
                };
                match required_friction([f.x, f.y]) {
                    Some(mu) if mu > REQUIRED_FRICTION_WARNING => out.push(Advice {
                        code: "required_friction",
                        key,
                        message: format!(
                            "{who} needs mu >= {mu:.4} (|f_y| = {} N over -f_x = {} N) to roll \
                             without slipping, more than the {REQUIRED_FRICTION_WARNING} few \
                             real contacts exceed; give `friction` to check the cone, or \
                             squeeze harder",
                            f.y.abs(),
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

/// The `gravity_magnitude` warning for |g| = `g` (m/s²), if it is due.
pub(crate) fn gravity_advice(g: f64) -> Option<Advice> {
    (g != 0.0 && !(GRAVITY_RANGE[0]..=GRAVITY_RANGE[1]).contains(&g)).then(|| Advice {
        code: "gravity_magnitude",
        key: "gravity".into(),
        message: format!(
            "|g| = {g} m/s^2 is outside the plausible {}-{} m/s^2 (Earth: 9.8); \
             gravity is in m/s^2",
            GRAVITY_RANGE[0], GRAVITY_RANGE[1]
        ),
    })
}

/// The `joint_position_turns` warning of joint `l` (0-based) of the finger `who` (its key
/// prefix `at`), if it is due.
pub(crate) fn joint_turns_advice(
    who: &str,
    at: &str,
    l: usize,
    kind: JointKind,
    position: f64,
) -> Option<Advice> {
    (kind == JointKind::Revolute && position.abs() > TAU).then(|| Advice {
        code: "joint_position_turns",
        key: format!("{at}.joint[{}].position", l + 1),
        message: format!(
            "{who} joint {}: |q| = {} rad is more than a full turn (2 pi); \
             degrees? use position_deg",
            l + 1,
            position.abs()
        ),
    })
}

/// The `friction_ignored` warning of the sliding contact of finger `who` that gives μ.
pub(crate) fn friction_ignored_advice(who: &str, key: String, mu: f64) -> Advice {
    Advice {
        code: "friction_ignored",
        key,
        message: format!(
            "{who}: friction = {mu} is ignored: a sliding contact is frictionless \
             in the model (no tangential force); use model = \"rolling\" for a \
             contact that sticks"
        ),
    }
}

/// The warning for a link of length `length` far from the grasp size `size`.
fn link_length(out: &mut Vec<Advice>, key: String, who: &str, length: f64, size: f64) {
    if size > 0.0
        && (length > SIZE_RATIO * size || (length > 0.0 && length < size / SIZE_RATIO_SMALL))
    {
        out.push(Advice {
            code: "link_length_size",
            message: format!(
                "{who}: link length {length} m (`{key}`) is far from the grasp size L = {size} m \
                 (plausible: L/{SIZE_RATIO_SMALL} to {SIZE_RATIO} L); lengths are in m"
            ),
            key,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::analyse;
    use crate::examples::yamada_example;

    fn codes(g: &Grasp) -> Vec<(&'static str, String)> {
        let a = analyse(g, &Options::default()).unwrap();
        advise(g, &a).into_iter().map(|w| (w.code, w.key)).collect()
    }

    #[test]
    fn examples_are_plausible() {
        for n in 1..=6 {
            let g = yamada_example(n, 0.5).unwrap();
            assert!(codes(&g).is_empty(), "example {n}: {:?}", codes(&g));
        }
    }

    #[test]
    fn unit_slips_name_their_keys() {
        let mut g = yamada_example(1, 0.5).unwrap();
        g.fingers[0].joints[1].position = 45.0;
        g.gravity.y = -9800.0;
        // L given: without it L is the contact length, which a 5 m tip moves with it.
        g.length = Some(0.02);
        if let Fingertip::Round { radius, .. } = &mut g.fingers[1].tip {
            *radius = 5.0;
        }
        let got = codes(&g);
        for (code, key) in [
            ("gravity_magnitude", "gravity"),
            ("joint_position_turns", "finger[1].joint[2].position"),
            ("tip_radius_size", "finger[2].tip.radius"),
        ] {
            assert!(got.contains(&(code, key.to_string())), "{code}: {got:?}");
        }
    }

    #[test]
    fn friction_needed_above_the_threshold_is_named() {
        let mut g = yamada_example(1, 0.5).unwrap();
        // Example 1 balanced at grip 1 N: f_y = 2.45 N over f_x = -1 N.
        crate::forces::balance(&mut g, 1.0).unwrap();
        let got = codes(&g);
        assert!(got.contains(&("required_friction", "finger[1].contact.friction".into())));
        // A given friction is checked by the verdict instead.
        for f in &mut g.fingers {
            f.contact.friction = Some(3.0);
        }
        assert!(codes(&g).is_empty());
    }

    #[test]
    fn required_friction_of_a_force() {
        assert_eq!(required_friction([-2.0, -1.0]), Some(0.5));
        assert_eq!(required_friction([0.0, 0.0]), Some(0.0));
        assert_eq!(required_friction([1.0, 0.0]), None);
        assert_eq!(
            required_friction([-f64::MIN_POSITIVE, 1e300]),
            Some(f64::MAX)
        );
    }
}
