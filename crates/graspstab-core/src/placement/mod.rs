//! Finger placement (inverse kinematics): the joint positions (and the tip angle θ_k of a
//! round tip, when asked) that put a finger's contact frame Σ_Lfk (eq 3, Table 2) on a
//! target point of the object, with Σ_Lfk's x axis equal to minus the object's outward
//! normal there (the normals opposed, eq 12), for any finger the core analyses: any number
//! of revolute and prismatic joints, round tips (θ_k kept or solved) and frame + curvature
//! tips.
//!
//! Where several postures touch (a redundant finger, θ_k solved, elbow branches) the one
//! nearest the initial guesses (the finger's current positions) is taken, by the metric
//! `Σ ((x_i − x⁰_i) / w_i)²` with revolute differences and the θ_k difference wrapped into
//! (−π, π] and w = 1 rad, prismatic w = R (the object size). Reported revolute positions
//! are the guess plus the wrapped difference. The search is deterministic: a local solve
//! from the guesses themselves, then from [`PlaceOptions::starts`] − 1 quasi-random
//! starts (a Kronecker sequence) spread over (−π, π] around each angle and ±2R around
//! each prismatic position. Each start first reaches the target (Levenberg-Marquardt on
//! the closure), then, for a redundant finger (more than three unknowns), slides along
//! the closure to the nearest posture (Newton on the KKT conditions); candidates nearer
//! by less than 1e-9 (relative) than an earlier one do not replace it.
//!
//! Joint limits ([`crate::model::Joint::limits`]): a posture with a joint outside its
//! limits is no candidate (a revolute joint is first turned by the fewest whole turns that
//! bring it inside, where some do), so the nearest posture within the limits is taken;
//! when postures touch but none found is within them, the error
//! ([`PlacementError::JointLimits`]) names the joint of the nearest. The local solves do
//! not know the limits: a redundant finger's slide to the nearest posture can leave them
//! where a posture within them exists on the same branch, which the other starts may miss.
//!
//! A multi-start search cannot prove that no posture is nearer. Of 4000 seeded random
//! fingers (2-5 joints, guesses near a solution or anywhere), one, a five-joint finger
//! whose guesses were about 2 rad from every posture, had a nearer posture that the 32
//! starts missed (with 24 starts, the first miss came within 1456 cases); raise
//! [`PlaceOptions::starts`] where that matters more than time.
//!
//! The residual of a placement is `max(|p − p*|, R·|ψ − ψ*|)` in metres (p the contact
//! point, ψ the angle of Σ_Lfk). A target is reached when the residual is at most
//! [`PlaceOptions::tolerance`]·R (and never asked below 64 ulps of the lengths the forward
//! kinematics adds up); otherwise the error says how far the closest posture found is.
//!
//! [`outline`] places on a point of the object's outline ([`crate::shape::Shape`]), with
//! κ_o from the outline; [`grasp`] places every placed finger of a grasp from a template's
//! guesses (what a sweep over a contact position re-runs at each value).
//! The geometry checks of a grasp whose object has an outline (contacts on it, links and
//! fingertip discs outside it) are in [`geometry`].
//!
//! A [`Placer`] keeps every buffer: after the first solve of a finger of a given joint
//! count, placing again allocates nothing (errors aside).
//!
//! ```
//! use graspstab_core::examples::yamada_example;
//! use graspstab_core::placement::{Placer, PlaceOptions, Target, TipAngle};
//! use nalgebra::Vector2;
//!
//! // Example 1's right finger, guesses near Table 2's posture (45°, 45°, 45°).
//! let mut finger = yamada_example(1, 0.0).unwrap().fingers[0].clone();
//! for (joint, guess) in finger.joints.iter_mut().zip([0.5, 0.9, 0.7]) {
//!     joint.position = guess;
//! }
//! // The stadium's right end, 0.03 (1 + √2) above the base, outward normal +x.
//! let target = Target {
//!     point: Vector2::new(0.02, 0.03 * (1.0 + 2f64.sqrt())),
//!     normal: Vector2::new(1.0, 0.0),
//!     size: 0.02,
//! };
//! let mut placer = Placer::new(PlaceOptions::default());
//! let placed = placer.place(&finger, &target, TipAngle::Keep).unwrap();
//! for q in placed.joint_positions {
//!     assert!((q - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
//! }
//! assert!(placed.residual <= 1e-12);
//! ```

mod dense;
mod error;
pub mod geometry;
pub mod grasp;
mod kinematics;
mod local;
pub mod outline;
pub mod snap;

use nalgebra::{UnitComplex, Vector2};

pub use error::PlacementError;

use crate::model::{Finger, Fingertip};
use kinematics::{residual, Problem, Unknown};
use local::{Local, Tolerances};

/// Where a finger must touch, in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// p*: the contact point on the object's outline (m).
    pub point: Vector2<f64>,
    /// The object's outward normal at `point` (any length > 0; Σ_Lfk's x axis is to be
    /// its opposite).
    pub normal: Vector2<f64>,
    /// R, the object size (m, > 0): the weight of prismatic joints in the nearest-posture
    /// metric, and the length that turns the normal's angle error into metres.
    pub size: f64,
}

/// What happens to θ_k of a round tip.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TipAngle {
    /// θ_k stays the tip's `contact_angle` (a frame + curvature tip always keeps its frame).
    #[default]
    Keep,
    /// θ_k is solved too, starting from (and counted against) the tip's `contact_angle`.
    Solve,
}

/// How hard a [`Placer`] searches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaceOptions {
    /// Local solves per placement (≥ 1): the first from the guesses, the others from
    /// deterministic quasi-random starts. More starts find the nearest of many posture
    /// branches more surely; each costs about the same.
    pub starts: usize,
    /// A target counts as reached when the residual is at most `tolerance`·R.
    pub tolerance: f64,
    /// Iteration cap of each local loop.
    pub iterations: usize,
}

impl Default for PlaceOptions {
    /// 32 starts, tolerance 1e-11 (1e-13 m on a 1 cm object), 100 iterations.
    fn default() -> Self {
        PlaceOptions {
            starts: 32,
            tolerance: 1e-11,
            iterations: 100,
        }
    }
}

/// A solved placement, borrowing the [`Placer`]'s buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement<'a> {
    /// The joint positions from the base outwards (rad or m).
    pub joint_positions: &'a [f64],
    /// θ_k of a round tip (solved or kept); `None` for a frame + curvature tip.
    pub tip_angle: Option<f64>,
    /// The contact point reached, in the base frame (m).
    pub contact_point: Vector2<f64>,
    /// `max(|p − p*|, R·|normal angle error|)` at the reported positions (m).
    pub residual: f64,
    /// `Σ ((x_i − x⁰_i) / w_i)²` of the solution (wrapped differences).
    pub metric: f64,
}

impl Placement<'_> {
    /// Writes the solved joint positions (and θ_k of a round tip) into `finger`.
    pub fn apply_to(&self, finger: &mut Finger) {
        for (joint, q) in finger.joints.iter_mut().zip(self.joint_positions) {
            joint.position = *q;
        }
        if let (Fingertip::Round { contact_angle, .. }, Some(theta)) =
            (&mut finger.tip, self.tip_angle)
        {
            *contact_angle = theta;
        }
    }
}

/// The placement solver and its workspace: reuse one for many placements.
#[derive(Clone, Debug, Default)]
pub struct Placer {
    options: PlaceOptions,
    local: Local,
    z: Vec<f64>,
    best: Vec<f64>,
    steps: Vec<f64>,
    positions: Vec<f64>,
}

impl Placer {
    /// A solver with these options (no buffers yet: the first placement sizes them).
    pub fn new(options: PlaceOptions) -> Self {
        Placer {
            options,
            ..Placer::default()
        }
    }

    /// The options in force.
    pub fn options(&self) -> &PlaceOptions {
        &self.options
    }

    /// Places `finger` on `target`: its joint positions (and its round tip's
    /// `contact_angle` with [`TipAngle::Solve`]) are the initial guesses; the finger
    /// itself is not changed (see [`Placement::apply_to`]).
    ///
    /// # Errors
    /// [`PlacementError::Unreachable`] with the distance left when no start touches the
    /// target; [`PlacementError::NonFinite`] / [`PlacementError::OutOfRange`] for a NaN,
    /// a non-positive size or tip radius, or a zero normal; [`PlacementError::NoTipAngle`]
    /// for [`TipAngle::Solve`] on a frame + curvature tip.
    pub fn place(
        &mut self,
        finger: &Finger,
        target: &Target,
        tip: TipAngle,
    ) -> Result<Placement<'_>, PlacementError> {
        let problem = problem_of(finger, target, tip)?;
        let m = problem.unknowns();
        self.local.resize(m);
        self.z.resize(m, 0.0);
        self.best.resize(m, 0.0);
        self.steps.resize(m, 0.0);
        self.positions.resize(finger.joints.len(), 0.0);
        let tol = Tolerances {
            stop: 16.0 * f64::EPSILON * problem.length_scale(),
            accept: (self.options.tolerance * target.size)
                .max(64.0 * f64::EPSILON * problem.length_scale()),
            iterations: self.options.iterations.max(1),
        };
        kronecker_steps(&mut self.steps[..m]);

        let mut best_metric = f64::INFINITY;
        let mut closest = f64::INFINITY;
        // The nearest posture that touches but leaves a joint's limits: (metric, joint,
        // position).
        let mut limited: Option<(f64, usize, f64)> = None;
        for start in 0..self.options.starts.max(1) {
            for i in 0..m {
                // Start 0 is the guess itself; start k is frac(½ + k·α_i) mapped to
                // (−π, π] for angles and ±2 (i.e. ±2R) for prismatic joints.
                let u = (0.5 + start as f64 * self.steps[i]).fract() - 0.5;
                self.z[i] = match problem.kind(i) {
                    Unknown::Prismatic => 4.0 * u,
                    _ => std::f64::consts::TAU * u,
                };
            }
            let r = self.local.reach(&problem, &mut self.z[..m], &tol);
            closest = closest.min(r);
            if r > tol.accept || !r.is_finite() {
                continue;
            }
            if m > 3 {
                self.local.descend(&problem, &mut self.z[..m], &tol);
            }
            for i in 0..m {
                if problem.kind(i).is_angle() {
                    self.z[i] = wrap(self.z[i]);
                }
            }
            let metric = local::norm_squared(&self.z[..m]);
            if let Err((l, q)) = into_limits(&problem, &mut self.z[..m]) {
                if limited.is_none_or(|(nearest, ..)| metric < nearest) {
                    limited = Some((metric, l, q));
                }
                continue;
            }
            if !best_metric.is_finite() || metric < best_metric - 1e-9 * (1.0 + best_metric) {
                best_metric = metric;
                self.best.copy_from_slice(&self.z[..m]);
            }
        }
        if !best_metric.is_finite() {
            if let Some((_, l, position)) = limited {
                let [lower, upper] = finger.joints[l].limits.unwrap_or([f64::NAN; 2]);
                return Err(PlacementError::JointLimits {
                    finger: finger.name.clone(),
                    joint: l + 1,
                    position,
                    lower,
                    upper,
                });
            }
            return Err(PlacementError::Unreachable {
                finger: finger.name.clone(),
                distance: closest,
            });
        }
        let c = self.local.kinematics.evaluate(&problem, &self.best[..m]);
        let n = finger.joints.len();
        for (l, q) in self.positions.iter_mut().enumerate() {
            *q = problem.value(l, self.best[l]);
        }
        let tip_angle = match finger.tip {
            Fingertip::Round { contact_angle, .. } => Some(if problem.free_tip {
                problem.value(n, self.best[n])
            } else {
                contact_angle
            }),
            Fingertip::Frame { .. } => None,
        };
        Ok(Placement {
            joint_positions: &self.positions,
            tip_angle,
            contact_point: self.local.kinematics.contact,
            residual: residual(&c),
            metric: best_metric,
        })
    }
}

/// Checks the input and builds the problem.
fn problem_of<'a>(
    finger: &'a Finger,
    target: &Target,
    tip: TipAngle,
) -> Result<Problem<'a>, PlacementError> {
    let non_finite = |what: String| PlacementError::NonFinite {
        finger: finger.name.clone(),
        what,
    };
    let out_of_range = |what: String| PlacementError::OutOfRange {
        finger: finger.name.clone(),
        what,
    };
    if !finger.base.is_finite() {
        return Err(non_finite("base".into()));
    }
    for (l, joint) in finger.joints.iter().enumerate() {
        if !joint.offset.is_finite() {
            return Err(non_finite(format!("joint[{}].offset", l + 1)));
        }
        if !joint.position.is_finite() {
            return Err(non_finite(format!("joint[{}].position", l + 1)));
        }
    }
    let free_tip = match (finger.tip, tip) {
        (
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            },
            _,
        ) => {
            if !offset.is_finite() || !contact_angle.is_finite() || !radius.is_finite() {
                return Err(non_finite("tip".into()));
            }
            if !(radius > 0.0) {
                return Err(out_of_range(format!(
                    "the tip radius must be > 0, not {radius}"
                )));
            }
            tip == TipAngle::Solve
        }
        (Fingertip::Frame { frame, .. }, TipAngle::Keep) => {
            if !frame.is_finite() {
                return Err(non_finite("tip.frame".into()));
            }
            false
        }
        (Fingertip::Frame { .. }, TipAngle::Solve) => {
            return Err(PlacementError::NoTipAngle {
                finger: finger.name.clone(),
            })
        }
    };
    if !(target.point.x.is_finite() && target.point.y.is_finite()) {
        return Err(non_finite("the target point".into()));
    }
    if !(target.size > 0.0) || !target.size.is_finite() {
        return Err(out_of_range(format!(
            "the object size R must be a finite number > 0, not {}",
            target.size
        )));
    }
    let normal = target.normal;
    if !(normal.norm() > 0.0) || !normal.norm().is_finite() {
        return Err(out_of_range(format!(
            "the target normal must be a finite nonzero vector, not [{}, {}]",
            normal.x, normal.y
        )));
    }
    Ok(Problem {
        finger,
        point: target.point,
        rotation: UnitComplex::new((-normal.y).atan2(-normal.x)),
        size: target.size,
        free_tip,
    })
}

/// Puts a solution `z` (wrapped differences from the guesses) within the joints'
/// [`crate::model::Joint::limits`]: a revolute joint outside them is turned by the fewest
/// whole turns that bring it inside, when some do. `Err((l, q))`: joint `l` (0-based) is
/// outside its limits at position `q` whatever the turn.
fn into_limits(problem: &Problem, z: &mut [f64]) -> Result<(), (usize, f64)> {
    use std::f64::consts::TAU;
    for (l, joint) in problem.finger.joints.iter().enumerate() {
        let Some([lower, upper]) = joint.limits else {
            continue;
        };
        let q = problem.value(l, z[l]);
        let turns = match problem.kind(l) {
            Unknown::Revolute if q < lower => ((lower - q) / TAU).ceil(),
            Unknown::Revolute if q > upper => ((upper - q) / TAU).floor(),
            _ => 0.0,
        };
        let turned = q + turns * TAU;
        if !(lower <= turned && turned <= upper) {
            return Err((l, q));
        }
        z[l] += turns * TAU;
    }
    Ok(())
}

/// Wraps an angle into (−π, π].
#[inline]
fn wrap(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = angle - TAU * (angle / TAU).round();
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The steps α_i = φ_m^−(i+1) of the m-dimensional Kronecker sequence of the generalised
/// golden ratio φ_m (the root > 1 of x^(m+1) = x + 1), whose points spread evenly.
pub(crate) fn kronecker_steps(steps: &mut [f64]) {
    let m = steps.len();
    let mut phi = 2.0_f64;
    for _ in 0..60 {
        phi = (1.0 + phi).powf(1.0 / (m as f64 + 1.0));
    }
    let mut a = 1.0;
    for s in steps.iter_mut() {
        a /= phi;
        *s = a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_the_half_open_interval() {
        use std::f64::consts::PI;
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap(-7.0) - (-7.0 + std::f64::consts::TAU)).abs() < 1e-15);
    }

    #[test]
    fn kronecker_steps_of_one_dimension_are_the_golden_ratio() {
        let mut s = [0.0];
        kronecker_steps(&mut s);
        assert!((s[0] - 2.0 / (1.0 + 5f64.sqrt())).abs() < 1e-15);
    }
}
