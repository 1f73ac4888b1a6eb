//! What a ranked grasp of a plan should be read with: the searched parameters at a bound
//! of their range (the best may lie outside the box) and the fragile contacts (on a
//! sharply curved stretch of the outline, where a small error of the contact point
//! changes the normal a lot).
//!
//! ```
//! use graspstab_core::plan::flags::{Bound, BOUND_TOLERANCE, FRAGILE_CURVATURE};
//! assert_eq!(Bound::High.as_str(), "high");
//! assert_eq!((BOUND_TOLERANCE, FRAGILE_CURVATURE), (1e-3, 10.0));
//! ```

use super::space::Param;
use crate::model::Grasp;

/// A parameter is at a bound of its range when it is within this fraction of the range's
/// width of the bound (0.1 %: the grid's end points and the refinement's clamped steps
/// are exactly on it; a refinement converges to 10⁻⁶ of the width).
pub const BOUND_TOLERANCE: f64 = 1e-3;

/// A contact is fragile when κ_o·L exceeds this: κ_o the object's curvature at the
/// contact (1/m, positive where the outline is convex), L the plan's length (the grasp
/// size of the margins, m). κ_o·L = 10 is a fillet of radius L/10: a contact point off
/// by 1 % of L turns the contact normal by 0.1 rad, and H (eq 40) grows with κ_o, so
/// such a grasp's margin hinges on where exactly the fingertip lands.
pub const FRAGILE_CURVATURE: f64 = 10.0;

/// Which end of a range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bound {
    /// The lower end.
    Low,
    /// The upper end.
    High,
}

impl Bound {
    /// `low` or `high`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Bound::Low => "low",
            Bound::High => "high",
        }
    }
}

/// A searched parameter of a ranked grasp at a bound of its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtBound {
    /// The parameter's index in [`super::Planner::params`].
    pub param: usize,
    /// Which bound.
    pub bound: Bound,
}

/// A fragile contact of a ranked grasp ([`FRAGILE_CURVATURE`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragile {
    /// The finger's index in the grasp.
    pub finger: usize,
    /// κ_o (1/m), the object's curvature at the contact.
    pub object_curvature: f64,
    /// κ_o·L (L the plan's length).
    pub curvature_length: f64,
}

/// The searched parameters at a bound: `u` the unit coordinates (one per dimension),
/// `searched[j]` the index in `params` of dimension j. A whole loop (an angle range of
/// 2π, an s range of 1) has no bound.
pub(super) fn at_bounds(params: &[Param], searched: &[usize], u: &[f64]) -> Vec<AtBound> {
    searched
        .iter()
        .zip(u)
        .filter(|(&p, _)| !params[p].is_loop())
        .filter_map(|(&param, &x)| {
            let bound = if x <= BOUND_TOLERANCE {
                Bound::Low
            } else if x >= 1.0 - BOUND_TOLERANCE {
                Bound::High
            } else {
                return None;
            };
            Some(AtBound { param, bound })
        })
        .collect()
}

/// The fragile contacts of `grasp` with the plan's length `length`.
pub(super) fn fragile(grasp: &Grasp, length: f64) -> Vec<Fragile> {
    grasp
        .fingers
        .iter()
        .enumerate()
        .filter_map(|(finger, f)| {
            let object_curvature = f.contact.object_curvature;
            let curvature_length = object_curvature * length;
            (curvature_length > FRAGILE_CURVATURE).then_some(Fragile {
                finger,
                object_curvature,
                curvature_length,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::space::{ParamKind, Span};

    #[test]
    fn a_bound_is_within_a_thousandth_of_the_width_and_a_loop_has_none() {
        let range = |kind| Param {
            kind,
            span: Span::Range { lo: -1.0, hi: 2.0 },
        };
        let params = [
            range(ParamKind::TipAngle(0)),
            range(ParamKind::TipAngle(1)),
            range(ParamKind::Grip),
            range(ParamKind::Grip),
            Param {
                kind: ParamKind::S(2),
                span: Span::Range { lo: 0.25, hi: 1.25 },
            },
        ];
        let hits = at_bounds(
            &params,
            &[0, 1, 2, 3, 4],
            &[0.0009, 0.5, 0.9991, 0.998, 0.0],
        );
        assert_eq!(
            hits,
            [
                AtBound {
                    param: 0,
                    bound: Bound::Low
                },
                AtBound {
                    param: 2,
                    bound: Bound::High
                }
            ]
        );
    }
}
