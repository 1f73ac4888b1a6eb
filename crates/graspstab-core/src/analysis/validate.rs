//! Input checks that turn every would-be NaN, panic or division by zero into a
//! [`GraspError`] naming the key.

use crate::error::{GraspError, Result, Shown};
use crate::model::{ContactModel, Fingertip, Grasp};
use crate::se2::Pose;

/// `Ok` for a finite `v`; the key is only built (on the cold path) when it is not.
#[inline(always)]
fn finite(key: impl FnOnce() -> String, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(non_finite(key(), v))
    }
}

#[cold]
#[inline(never)]
fn non_finite(key: String, value: f64) -> GraspError {
    GraspError::NonFinite { key, value }
}

#[inline]
fn finite_pose(key: &dyn Fn() -> String, p: &Pose) -> Result<()> {
    let v = p.translation();
    finite(|| format!("{}.x", key()), v.x)?;
    finite(|| format!("{}.y", key()), v.y)?;
    finite(|| format!("{}.angle", key()), p.0.rotation.re)?;
    finite(|| format!("{}.angle", key()), p.0.rotation.im)
}

/// Checks a grasp for the closed-form (three-joint) analysis: no fingers, non-finite
/// numbers, negative masses, non-SPD stiffness, κ_o + κ_f ≤ 0, a sliding contact with
/// tangential force. Kinematic singularities are found during evaluation.
///
/// `joints` restricts the allowed joint count (`Some(3)` for the closed forms).
///
/// ```
/// use graspstab_core::analysis::validate;
/// let mut g = graspstab_core::examples::yamada_example(1, 0.1).unwrap();
/// g.fingers[0].contact.object_curvature = -300.0;
/// assert!(validate(&g, Some(3)).is_err());
/// ```
pub fn validate(grasp: &Grasp, joints: Option<usize>) -> Result<()> {
    if inputs_pass(grasp, joints, StiffnessCheck::Full) {
        return Ok(());
    }
    explain(grasp, joints)
}

/// [`validate`] for [`super::grasp::evaluate_into`]: the positive definiteness of a
/// three-joint finger's stiffness is left to the Cholesky factorisation the closed forms
/// need anyway (`analyse_finger3` reports a failed one). On any error the caller runs
/// [`validate`], so the error returned is the same as with a full validation first.
pub(crate) fn validate_for_closed_forms(grasp: &Grasp) -> Result<()> {
    if inputs_pass(grasp, None, StiffnessCheck::DeferCholesky3) {
        return Ok(());
    }
    explain(grasp, None)
}

/// A length L of the scaled eigenvalues ([`super::margin`]) is finite and > 0.
pub(crate) fn length_passes(l: f64) -> bool {
    l > 0.0 && l.is_finite()
}

/// Whether the positive definiteness of a stiffness matrix is checked here.
#[derive(Clone, Copy, PartialEq)]
enum StiffnessCheck {
    /// Every stiffness is factorised.
    Full,
    /// Three-joint stiffnesses are not factorised (the analysis does it).
    DeferCholesky3,
}

/// Sums the values: the sum is finite when every value is (an ∞ or a NaN makes it ∞ or
/// NaN), so many values are checked with one addition each and no branch. A sum of
/// finite values can still overflow (values near 1e308); that only sends the caller to
/// the detailed checks, which then pass.
#[derive(Default)]
struct FiniteSum(f64);

impl FiniteSum {
    #[inline(always)]
    fn add(&mut self, v: f64) {
        self.0 += v;
    }

    #[inline(always)]
    fn add_pose(&mut self, p: &Pose) {
        let t = p.translation();
        self.add(t.x);
        self.add(t.y);
        self.add(p.0.rotation.re);
        self.add(p.0.rotation.im);
    }

    #[inline(always)]
    fn all_finite(&self) -> bool {
        self.0.is_finite()
    }
}

/// The success path of the checks of [`explain`]: the same conditions as one boolean,
/// with no error values, keys or messages built. `true` only when [`explain`] would
/// return `Ok` (a `false` merely sends the caller to [`explain`] for the error).
fn inputs_pass(grasp: &Grasp, joints: Option<usize>, stiffness: StiffnessCheck) -> bool {
    if grasp.fingers.is_empty() {
        return false;
    }
    let mut sum = FiniteSum::default();
    sum.add(grasp.gravity.x);
    sum.add(grasp.gravity.y);
    sum.add(grasp.object.mass);
    sum.add(grasp.object.com.x);
    sum.add(grasp.object.com.y);
    sum.add_pose(&grasp.object.pose);
    let mut pass = grasp.object.mass >= 0.0 && grasp.length.is_none_or(length_passes);
    for finger in &grasp.fingers {
        let n = finger.joints.len();
        let freedom = match finger.contact.model {
            ContactModel::Rolling => 1,
            ContactModel::Sliding => 2,
        };
        pass &= joints.is_none_or(|want| n == want) && n + freedom >= 3;
        sum.add_pose(&finger.base);
        for joint in &finger.joints {
            sum.add_pose(&joint.offset);
            sum.add(joint.position);
            sum.add(joint.mass);
            sum.add(joint.com.x);
            sum.add(joint.com.y);
            pass &= joint.mass >= 0.0;
        }
        let s = &finger.stiffness;
        if s.shape() != (n, n) {
            return false;
        }
        let entries = s.as_slice();
        let mut scale = 0.0_f64;
        for v in entries {
            sum.add(*v);
            scale = scale.max(v.abs());
        }
        if !sum.all_finite() || scale == 0.0 || !is_symmetric(entries, n, scale) {
            return false;
        }
        let factorise = n != 3 || stiffness == StiffnessCheck::Full;
        if factorise && !is_positive_definite(s) {
            return false;
        }
        match finger.tip {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => {
                sum.add_pose(&offset);
                sum.add(contact_angle);
                sum.add(radius);
                pass &= radius > 0.0;
            }
            Fingertip::Frame { frame, curvature } => {
                sum.add_pose(&frame);
                sum.add(curvature);
            }
        }
        let c = &finger.contact;
        sum.add(c.object_curvature);
        sum.add(c.force.x);
        sum.add(c.force.y);
        pass &= c.object_curvature + finger.tip.curvature() > 0.0;
        pass &= !sliding_with_tangential_force(c);
        if let Some(mu) = c.friction {
            sum.add(mu);
            pass &= mu >= 0.0;
        }
    }
    pass && sum.all_finite()
}

/// The checks of [`explain`] on the values a batch sample sets (see
/// [`crate::batch`]): the object mass, every joint position and link mass, every contact
/// force. `true` only when none of these checks fails; every other check of [`validate`]
/// reads none of these values, so a grasp that passed [`validate`] still passes it after
/// values that pass here are written into it. A `false` merely sends the caller to the
/// full validation for the error. Finiteness as in [`inputs_pass`], by one sum.
pub(crate) fn sample_values_pass(grasp: &Grasp) -> bool {
    let mut sum = FiniteSum::default();
    sum.add(grasp.object.mass);
    let mut pass = grasp.object.mass >= 0.0;
    for finger in &grasp.fingers {
        for joint in &finger.joints {
            sum.add(joint.position);
            sum.add(joint.mass);
            pass &= joint.mass >= 0.0;
        }
        let c = &finger.contact;
        sum.add(c.force.x);
        sum.add(c.force.y);
        pass &= !sliding_with_tangential_force(c);
    }
    pass && sum.all_finite()
}

/// Symmetry of the column-major `n×n` `entries` to 1e-12 of the largest magnitude `scale`.
#[inline]
pub(crate) fn is_symmetric(entries: &[f64], n: usize, scale: f64) -> bool {
    (0..n).all(|r| (0..r).all(|c| (entries[c * n + r] - entries[r * n + c]).abs() <= 1e-12 * scale))
}

/// A Cholesky factorisation exists (on the stack for three joints: no allocation).
pub(crate) fn is_positive_definite(s: &nalgebra::DMatrix<f64>) -> bool {
    if s.nrows() == 3 {
        nalgebra::Cholesky::new(nalgebra::Matrix3::from_column_slice(s.as_slice())).is_some()
    } else {
        nalgebra::Cholesky::new(s.clone()).is_some()
    }
}

#[inline]
fn sliding_with_tangential_force(c: &crate::model::Contact) -> bool {
    c.model == ContactModel::Sliding && c.force.y.abs() > 1e-9 * c.force.norm().max(1e-300)
}

/// The checks of [`validate`] one by one, returning the first failure as a typed error
/// naming the key (the keys and messages are only built here, off the success path).
#[cold]
fn explain(grasp: &Grasp, joints: Option<usize>) -> Result<()> {
    if grasp.fingers.is_empty() {
        return Err(GraspError::NoFingers);
    }
    finite(|| "gravity[0]".into(), grasp.gravity.x)?;
    finite(|| "gravity[1]".into(), grasp.gravity.y)?;
    finite(|| "object.mass".into(), grasp.object.mass)?;
    if grasp.object.mass < 0.0 {
        return Err(GraspError::OutOfRange {
            key: "object.mass".into(),
            reason: format!(
                "the object mass must be >= 0 (got {})",
                Shown(grasp.object.mass)
            ),
        });
    }
    finite(|| "object.com[0]".into(), grasp.object.com.x)?;
    finite(|| "object.com[1]".into(), grasp.object.com.y)?;
    finite_pose(&|| "object.pose".into(), &grasp.object.pose)?;
    if let Some(l) = grasp.length {
        if !length_passes(l) {
            return Err(GraspError::OutOfRange {
                key: "length".into(),
                reason: format!(
                    "the length of the scaled eigenvalues must be a finite number > 0 (m) (got {})",
                    Shown(l)
                ),
            });
        }
    }

    for (k, finger) in grasp.fingers.iter().enumerate() {
        let fk = |s: &str| format!("finger[{}].{}", k + 1, s);
        let n = finger.joints.len();
        if let Some(want) = joints {
            if n != want {
                return Err(GraspError::UnsupportedJointCount {
                    finger: finger.name.clone(),
                    joints: n,
                });
            }
        }
        let freedom = match finger.contact.model {
            ContactModel::Rolling => 1,
            ContactModel::Sliding => 2,
        };
        if n + freedom < 3 {
            return Err(GraspError::TooFewJoints {
                finger: finger.name.clone(),
                joints: n,
                contact_freedom: freedom,
            });
        }
        finite_pose(&|| fk("base"), &finger.base)?;
        for (l, joint) in finger.joints.iter().enumerate() {
            let jk = |s: &str| format!("finger[{}].joint[{}].{}", k + 1, l + 1, s);
            finite_pose(&|| jk("offset"), &joint.offset)?;
            finite(|| jk("position"), joint.position)?;
            finite(|| jk("mass"), joint.mass)?;
            finite(|| jk("com[0]"), joint.com.x)?;
            finite(|| jk("com[1]"), joint.com.y)?;
            if joint.mass < 0.0 {
                return Err(GraspError::OutOfRange {
                    key: jk("mass"),
                    reason: format!("a link mass must be >= 0 (got {})", Shown(joint.mass)),
                });
            }
        }
        let s = &finger.stiffness;
        if s.shape() != (n, n) {
            return Err(GraspError::StiffnessShape {
                finger: finger.name.clone(),
                rows: s.nrows(),
                cols: s.ncols(),
                joints: n,
            });
        }
        // On the column-major slice: no temporary matrices, so validation never
        // allocates for three-joint fingers (the hot path of `Evaluator::evaluate`).
        let entries = s.as_slice();
        let mut scale = 0.0_f64;
        for v in entries {
            finite(|| fk("stiffness"), *v)?;
            scale = scale.max(v.abs());
        }
        if !is_symmetric(entries, n, scale) {
            return Err(GraspError::StiffnessNotSpd {
                finger: finger.name.clone(),
                reason: "the matrix is not symmetric".into(),
            });
        }
        if !is_positive_definite(s) || scale == 0.0 {
            return Err(GraspError::StiffnessNotSpd {
                finger: finger.name.clone(),
                reason: "it has an eigenvalue <= 0".into(),
            });
        }
        match finger.tip {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => {
                finite_pose(&|| fk("tip.offset"), &offset)?;
                finite(|| fk("tip.contact_angle"), contact_angle)?;
                finite(|| fk("tip.radius"), radius)?;
                if radius <= 0.0 {
                    return Err(GraspError::OutOfRange {
                        key: fk("tip.radius"),
                        reason: format!("the fingertip radius must be > 0 (got {}); give `frame` and `curvature` for a flat or concave tip", Shown(radius)),
                    });
                }
            }
            Fingertip::Frame { frame, curvature } => {
                finite_pose(&|| fk("tip.frame"), &frame)?;
                finite(|| fk("tip.curvature"), curvature)?;
            }
        }
        let c = &finger.contact;
        finite(|| fk("contact.object_curvature"), c.object_curvature)?;
        finite(|| fk("contact.force[0]"), c.force.x)?;
        finite(|| fk("contact.force[1]"), c.force.y)?;
        let kf = finger.tip.curvature();
        if !(c.object_curvature + kf > 0.0) {
            return Err(GraspError::CurvatureSum {
                finger: finger.name.clone(),
                object: c.object_curvature,
                finger_curvature: kf,
            });
        }
        if sliding_with_tangential_force(c) {
            return Err(GraspError::SlidingTangentialForce {
                finger: finger.name.clone(),
                tangential: c.force.y,
            });
        }
        if let Some(mu) = c.friction {
            finite(|| fk("contact.friction"), mu)?;
            if mu < 0.0 {
                return Err(GraspError::OutOfRange {
                    key: fk("contact.friction"),
                    reason: format!("a friction coefficient must be >= 0 (got {})", Shown(mu)),
                });
            }
        }
    }
    Ok(())
}

/// The [`GraspError::Overflow`] for a `quantity` computed from `grasp` that is not finite;
/// [`GraspError::NonFinite`] instead when an input is NaN or infinite (a caller that
/// computes before validating, such as [`crate::forces::balance`], gets there with one).
#[cold]
pub(crate) fn overflow_error(grasp: &Grasp, quantity: String) -> GraspError {
    let (largest_key, largest_value) = largest_input(grasp);
    if !largest_value.is_finite() {
        return non_finite(largest_key, largest_value);
    }
    GraspError::Overflow {
        quantity,
        largest_key,
        largest_value,
    }
}

/// The input of largest magnitude and its key, for [`GraspError::Overflow`]: every number
/// a result scales with (lengths, masses, forces, gravity, stiffness, curvatures; not
/// the bounded rotations). The first NaN or infinite one, if there is one.
fn largest_input(grasp: &Grasp) -> (String, f64) {
    let mut best = (String::new(), 0.0_f64);
    let mut see = |key: &dyn Fn() -> String, v: f64| {
        let larger = v.abs() > best.1.abs() || !v.is_finite();
        if best.0.is_empty() || (best.1.is_finite() && larger) {
            best = (key(), v);
        }
    };
    let see_pose = |key: &str, p: &Pose, see: &mut dyn FnMut(&dyn Fn() -> String, f64)| {
        let t = p.translation();
        see(&|| format!("{key}.x"), t.x);
        see(&|| format!("{key}.y"), t.y);
    };
    see(&|| "gravity[0]".into(), grasp.gravity.x);
    see(&|| "gravity[1]".into(), grasp.gravity.y);
    see(&|| "object.mass".into(), grasp.object.mass);
    see(&|| "object.com[0]".into(), grasp.object.com.x);
    see(&|| "object.com[1]".into(), grasp.object.com.y);
    see_pose("object.pose", &grasp.object.pose, &mut see);
    for (k, finger) in grasp.fingers.iter().enumerate() {
        let fk = |s: &str| format!("finger[{}].{s}", k + 1);
        see_pose(&fk("base"), &finger.base, &mut see);
        for (l, joint) in finger.joints.iter().enumerate() {
            let jk = |s: &str| format!("finger[{}].joint[{}].{s}", k + 1, l + 1);
            see_pose(&jk("offset"), &joint.offset, &mut see);
            see(&|| jk("position"), joint.position);
            see(&|| jk("mass"), joint.mass);
            see(&|| jk("com[0]"), joint.com.x);
            see(&|| jk("com[1]"), joint.com.y);
        }
        let n = finger.stiffness.nrows();
        for (i, v) in finger.stiffness.iter().enumerate() {
            see(
                &|| fk(&format!("stiffness[{}][{}]", i % n.max(1), i / n.max(1))),
                *v,
            );
        }
        match finger.tip {
            Fingertip::Round { offset, radius, .. } => {
                see_pose(&fk("tip.offset"), &offset, &mut see);
                see(&|| fk("tip.radius"), radius);
            }
            Fingertip::Frame { frame, curvature } => {
                see_pose(&fk("tip.frame"), &frame, &mut see);
                see(&|| fk("tip.curvature"), curvature);
            }
        }
        let c = &finger.contact;
        see(&|| fk("contact.object_curvature"), c.object_curvature);
        see(&|| fk("contact.force[0]"), c.force.x);
        see(&|| fk("contact.force[1]"), c.force.y);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{Evaluator, Options};
    use crate::examples::yamada_example;

    /// A symmetric stiffness with a negative eigenvalue: only a factorisation finds it.
    fn indefinite(grasp: &mut Grasp, finger: usize) {
        grasp.fingers[finger].stiffness[(0, 0)] = -1.0;
    }

    #[test]
    fn evaluate_reports_what_a_full_validation_reports() {
        let mut ev = Evaluator::new(Options::default());
        let mut g = yamada_example(1, 0.5).unwrap();
        indefinite(&mut g, 0);
        let want = validate(&g, None).unwrap_err();
        assert!(matches!(want, GraspError::StiffnessNotSpd { .. }), "{want}");
        assert_eq!(ev.evaluate(&g).unwrap_err(), want);
        // A later finger's bad input does not hide the first finger's stiffness error.
        g.fingers[1].contact.force.x = f64::NAN;
        let want = validate(&g, None).unwrap_err();
        assert!(matches!(want, GraspError::StiffnessNotSpd { .. }), "{want}");
        assert_eq!(ev.evaluate(&g).unwrap_err(), want);
    }

    #[test]
    fn the_quick_pass_agrees_with_the_detailed_checks() {
        let base = yamada_example(1, 0.5).unwrap();
        type Spoil = fn(&mut Grasp);
        let cases: [(&str, Spoil); 7] = [
            ("valid", |_| {}),
            ("nan position", |g| {
                g.fingers[1].joints[2].position = f64::NAN
            }),
            ("infinite gravity", |g| g.gravity.y = f64::INFINITY),
            ("negative link mass", |g| g.fingers[0].joints[1].mass = -1.0),
            ("asymmetric", |g| g.fingers[1].stiffness[(0, 1)] += 1.0),
            ("indefinite", |g| g.fingers[1].stiffness[(2, 2)] = -5.0),
            ("curvature sum", |g| {
                g.fingers[0].contact.object_curvature = -1e6
            }),
        ];
        for (name, spoil) in cases {
            let mut g = base.clone();
            spoil(&mut g);
            let detailed = explain(&g, None).is_ok();
            assert_eq!(
                inputs_pass(&g, None, StiffnessCheck::Full),
                detailed,
                "{name}"
            );
            assert_eq!(validate(&g, None).is_ok(), detailed, "{name}");
        }
    }

    #[test]
    fn finite_values_whose_sum_overflows_still_validate() {
        let mut g = yamada_example(1, 0.5).unwrap();
        g.fingers[0].joints[0].com.x = f64::MAX;
        g.fingers[0].joints[1].com.x = f64::MAX;
        assert!(!inputs_pass(&g, None, StiffnessCheck::Full)); // the quick sum is ∞ ...
        assert_eq!(validate(&g, None), Ok(())); // ... the detailed checks accept them
    }
}
