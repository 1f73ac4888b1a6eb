//! The admissible range of every number of a grasp file that has one beyond being finite,
//! checked alike by the reader ([`super::parse`]) and by [`super::GraspFile::set`] (and so
//! by sweeps, boundary searches and the Python setters, which all set through it): a value
//! one route refuses, every route refuses, with the same reason.
//!
//! Checks that need more than one number (a positive definite stiffness matrix,
//! κ_o + κ_f > 0, a sliding contact's tangential force, a contact on the object's outline)
//! are the grasp's, in [`crate::analysis::validate`] and the geometry checks; both routes
//! run those too.

use crate::error::Shown;

/// A number with a range of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ranged {
    /// `forces.grip` (N), ≥ 0.
    Grip,
    /// `finger[k].joint[l].stiffness`, > 0.
    JointStiffness,
    /// `finger[k].place.at.s`, in [0, 1).
    PlaceS,
    /// `finger[k].joint[l].torque_limit`, > 0.
    TorqueLimit,
    /// `inertia` of the object or a link, > 0.
    Inertia,
}

/// `Ok` when the finite `value` is in the range of `what`, else the reason (without the
/// key: the caller names it).
pub(crate) fn check(what: Ranged, value: f64) -> Result<(), String> {
    let ok = match what {
        Ranged::Grip => value >= 0.0,
        Ranged::JointStiffness | Ranged::TorqueLimit | Ranged::Inertia => value > 0.0,
        Ranged::PlaceS => (0.0..1.0).contains(&value),
    };
    if ok {
        return Ok(());
    }
    let v = Shown(value);
    Err(match what {
        Ranged::Grip => format!("the grip must be >= 0 N (got {v})"),
        Ranged::JointStiffness => format!("a joint stiffness must be > 0 (got {v})"),
        Ranged::PlaceS => format!(
            "s is the fraction of the perimeter counter-clockwise from the outline's start point and must be in [0, 1), got {v}"
        ),
        Ranged::TorqueLimit => {
            format!("a torque limit must be > 0 (N m revolute, N prismatic; got {v})")
        }
        Ranged::Inertia => format!(
            "a moment of inertia must be > 0 kg m^2 (got {v}); leave the key out for the default"
        ),
    })
}

/// `[lower, upper]` of a joint's `limits` (already finite): lower < upper, else the reason.
pub(crate) fn check_limits(lower: f64, upper: f64, unit: &str) -> Result<(), String> {
    if lower < upper {
        Ok(())
    } else {
        Err(format!(
            "joint limits are [lower, upper] with lower < upper, got [{}, {}] {unit}",
            Shown(lower),
            Shown(upper)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_their_reasons() {
        assert!(check(Ranged::Grip, 0.0).is_ok());
        assert_eq!(
            check(Ranged::Grip, -5.0).unwrap_err(),
            "the grip must be >= 0 N (got -5)"
        );
        assert!(check(Ranged::JointStiffness, 0.0).is_err());
        assert!(check(Ranged::PlaceS, 0.0).is_ok());
        assert!(check(Ranged::PlaceS, 1.0).is_err());
        assert!(check(Ranged::TorqueLimit, 1e-300).is_ok());
        assert!(check(Ranged::Inertia, -0.0).is_err());
        assert!(check_limits(-1.0, 1.0, "rad").is_ok());
        assert!(check_limits(1.0, 1.0, "rad")
            .unwrap_err()
            .contains("[1, 1] rad"));
    }
}
