//! The analysis of a spatial grasp (the spatial model, §1.6–1.8, grasp-file format 2): G, the
//! 6×6 stiffness H = H_go + Σ H_k on the feasible subspace, the finger conditions,
//! blocked and neutral directions, and the verdict.
//!
//! ```
//! use graspstab_core::spatial::{analyse, model::*};
//! use graspstab_core::{analysis::Options, ContactModel, JointKind};
//! use nalgebra::{Isometry3, Vector3, Translation3, UnitQuaternion};
//!
//! // Two opposed rolling fingers of three prismatic joints pinch a sphere of radius 1 cm.
//! let finger = |name: &str, side: f64| {
//!     let joint = |axis| SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), axis, 0.0);
//!     let joints = vec![joint(Vector3::x_axis()), joint(Vector3::y_axis()), joint(Vector3::z_axis())];
//!     // The base 5 cm out along ∓x, facing the sphere; the tip's centre 3 cm ahead.
//!     let turn = if side > 0.0 { std::f64::consts::PI } else { 0.0 };
//!     let base = Isometry3::from_parts(
//!         Translation3::new(0.05 * side, 0.0, 0.0),
//!         UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn),
//!     );
//!     let tip = SphereTip::new(Vector3::new(0.03, 0.0, 0.0), 0.01, Vector3::x_axis());
//!     let contact = SpatialContact::new(ContactModel::Rolling, [-5.0, 0.0, 0.0]);
//!     let mut f = SpatialFinger::new(name, base, joints, tip, contact);
//!     f.stiffness *= 1e4; // N/m
//!     f
//! };
//! let object = SpatialObject::new(0.0, Isometry3::identity()).with_shape(SolidShape::Sphere { radius: 0.01 });
//! let grasp = SpatialGrasp::new([0.0; 3], object, vec![finger("thumb", -1.0), finger("index", 1.0)]);
//! let a = analyse(&grasp, &Options::default()).unwrap();
//! assert!(a.equilibrium);
//! // Two point contacts cannot resist the spin about the line through them.
//! assert!(!a.stable());
//! assert!(a.reasons.iter().any(|r| r.code() == "neutral_direction"));
//! assert!(a.neutral_directions[0].name.as_deref().unwrap().contains("thumb and index"));
//! ```

use nalgebra::{DMatrix, DVector, Matrix6, Vector2, Vector3, Vector6};

use super::finger::{
    object_gravity, reduce_into, resize_vector, FingerModel, FingerReduction, FingerSystem,
    JointData, ReduceWork,
};
use super::model::{SolidShape, SpatialFinger, SpatialGrasp};
use super::result::{NeutralDirection, SpatialAnalysis, SpatialFingerAnalysis, SpatialReason};
use super::se3::Frame;
use super::surface::{nearest_point, ContactPatch};
use crate::analysis::{Options, Terms};
use crate::error::{GraspError, Result};
use crate::linalg::{norm_of, EigenWork};
use crate::model::ContactModel;

/// The chart of the spatial stiffness, as the JSON report names it.
pub const CHART: &str =
    "translation in the initial object frame, then rotation vector about the object origin";

/// Rank tolerance of the stacked blocked-direction rows (D-scaled, relative to the
/// largest singular value of all the fingers' constraint rows in ε).
const BLOCKED_RANK_TOLERANCE: f64 = 1e-10;

/// A name is given to a neutral direction when the named motion lies in the neutral
/// subspace up to this (unit vectors, D-scaled): `‖P u*‖ ≥ 1 − 1e-6`.
const NAME_TOLERANCE: f64 = 1e-6;

/// Analyses a spatial grasp: G, H (6×6) and the verdict.
///
/// Errors: [`GraspError::NoFingers`], non-finite inputs ([`GraspError::NonFinite`] naming
/// the key), a joint stiffness of the wrong size or not SPD, a relative curvature
/// K_o + I/r that is not positive definite ([`GraspError::RelativeCurvature`]), a
/// finger whose joints cannot move its contact ([`GraspError::FingerCannotMove`]), a
/// sliding contact with a tangential force, and a finger exactly on its stability
/// boundary ([`GraspError::DegenerateContact`]).
pub fn analyse(grasp: &SpatialGrasp, options: &Options) -> Result<SpatialAnalysis> {
    SpatialEvaluator::new(*options).evaluate(grasp).cloned()
}

/// Evaluates spatial grasps again and again, reusing its buffers (the spatial
/// [`crate::analysis::Evaluator`]).
///
/// ```
/// use graspstab_core::spatial::SpatialEvaluator;
/// use graspstab_core::analysis::Options;
/// let ev = SpatialEvaluator::new(Options::default());
/// assert!(ev.last().fingers.is_empty());
/// ```
#[derive(Clone, Debug)]
pub struct SpatialEvaluator {
    /// The options used by [`SpatialEvaluator::evaluate`].
    pub options: Options,
    /// Keep the rolling term sym(Σλ∂A) of W (eq 1.7); `true` by default. Dropping it is
    /// wrong physics, there only to show what the term is worth (without it H_xx of the
    /// embedded Example 1 is 434.5 instead of 365.5 N/m).
    pub rolling_term: bool,
    analysis: SpatialAnalysis,
    models: Vec<FingerModel>,
    reductions: Vec<FingerReduction>,
    work: Work,
}

/// The evaluator's buffers: sized by a first call, reused by the next ones with the same
/// numbers of fingers and joints, so that those allocate nothing.
#[derive(Clone, Debug)]
struct Work {
    systems: Vec<FingerSystem>,
    reduce: ReduceWork,
    rows: Vec<Vector6<f64>>,
    k: DMatrix<f64>,
    kv: DMatrix<f64>,
    sigma: Vec<f64>,
    bu: DMatrix<f64>,
    bu_t: DMatrix<f64>,
    pu: DMatrix<f64>,
    dbu: DMatrix<f64>,
    be: DMatrix<f64>,
    be_t: DMatrix<f64>,
    diag: Vec<f64>,
    left: DMatrix<f64>,
    he: DMatrix<f64>,
    vectors: DMatrix<f64>,
    eigen: EigenWork,
    /// Name strings of the last call, for the names of this one.
    names: Vec<String>,
    used: Vec<bool>,
    free: Vec<usize>,
    done: Vec<Vector6<f64>>,
}

impl Default for Work {
    fn default() -> Self {
        let e = || DMatrix::zeros(0, 0);
        Work {
            systems: Vec::new(),
            reduce: ReduceWork::default(),
            rows: Vec::new(),
            k: e(),
            kv: e(),
            sigma: Vec::new(),
            bu: e(),
            bu_t: e(),
            pu: e(),
            dbu: e(),
            be: e(),
            be_t: e(),
            diag: Vec::new(),
            left: e(),
            he: e(),
            vectors: e(),
            eigen: EigenWork::default(),
            names: Vec::new(),
            used: Vec::new(),
            free: Vec::new(),
            done: Vec::new(),
        }
    }
}

impl SpatialEvaluator {
    /// A new evaluator.
    pub fn new(options: Options) -> Self {
        SpatialEvaluator {
            options,
            rolling_term: true,
            analysis: empty_analysis(),
            models: Vec::new(),
            reductions: Vec::new(),
            work: Work::default(),
        }
    }

    /// Evaluates the grasp; the result stays valid until the next call. After a first
    /// call, a grasp with the same numbers of fingers and joints is evaluated without
    /// touching the heap (tests/alloc_free.rs).
    pub fn evaluate(&mut self, grasp: &SpatialGrasp) -> Result<&SpatialAnalysis> {
        validate(grasp)?;
        let count = grasp.fingers.len();
        self.models.resize_with(count, FingerModel::default);
        self.reductions.resize_with(count, FingerReduction::default);
        self.work.systems.resize_with(count, FingerSystem::default);
        for (finger, model) in grasp.fingers.iter().zip(self.models.iter_mut()) {
            update_model(model, grasp, finger, self.options.terms)?;
        }
        evaluate_models(
            grasp,
            &self.options,
            self.rolling_term,
            &self.models,
            &mut self.reductions,
            &mut self.work,
            &mut self.analysis,
        )
        .map_err(|e| match e {
            // A finger's overflow is found where the grasp is not known: name its input.
            GraspError::Overflow {
                quantity,
                largest_key,
                ..
            } if largest_key.is_empty() => super::overflow::overflow_error(grasp, &quantity),
            other => other,
        })?;
        Ok(&self.analysis)
    }

    /// The analysis of the last successful call.
    pub fn last(&self) -> &SpatialAnalysis {
        &self.analysis
    }

    /// The per-finger models and reductions of the last evaluation (for `why`).
    pub(crate) fn parts(&self) -> (&[FingerModel], &[FingerReduction]) {
        (&self.models, &self.reductions)
    }
}

fn empty_analysis() -> SpatialAnalysis {
    SpatialAnalysis {
        wrench: Vector6::zeros(),
        object_wrench: Vector6::zeros(),
        equilibrium: true,
        stiffness: Matrix6::zeros(),
        object_stiffness: Matrix6::zeros(),
        length: 1.0,
        free_dimension: 6,
        feasible_basis: Vec::new(),
        blocked_directions: Vec::new(),
        eigenvalues: Vec::new(),
        eigenvectors: Vec::new(),
        scaled_eigenvalues: Vec::new(),
        scaled_eigenvectors: Vec::new(),
        neutral_directions: Vec::new(),
        fingers: Vec::new(),
        reasons: Vec::new(),
    }
}

fn finite(key: impl FnOnce() -> String, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GraspError::NonFinite { key: key(), value })
    }
}

fn finite_iso(key: &dyn Fn() -> String, iso: &nalgebra::Isometry3<f64>) -> Result<()> {
    for v in iso
        .translation
        .vector
        .iter()
        .chain(iso.rotation.coords.iter())
    {
        finite(key, *v)?;
    }
    Ok(())
}

fn finite_vec(key: &dyn Fn(usize) -> String, v: &Vector3<f64>) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        finite(|| key(i), *x)?;
    }
    Ok(())
}

fn out_of_range(key: String, reason: String) -> GraspError {
    GraspError::OutOfRange { key, reason }
}

/// Input checks with errors naming the key (keys as in the grasp file, 1-based).
pub fn validate(grasp: &SpatialGrasp) -> Result<()> {
    if grasp.fingers.is_empty() {
        return Err(GraspError::NoFingers);
    }
    finite_vec(&|i| format!("gravity[{i}]"), &grasp.gravity)?;
    let o = &grasp.object;
    finite(|| "object.mass".into(), o.mass)?;
    if o.mass < 0.0 {
        return Err(out_of_range(
            "object.mass".into(),
            format!("the object mass must be >= 0 (got {})", o.mass),
        ));
    }
    finite_vec(&|i| format!("object.com[{i}]"), &o.com)?;
    finite_iso(&|| "object.pose".into(), &o.pose)?;
    if let Some(shape) = &o.shape {
        let sizes: &[f64] = match shape {
            SolidShape::Sphere { radius } | SolidShape::Cylinder { radius, .. } => {
                std::slice::from_ref(radius)
            }
            SolidShape::Ellipsoid { semi_axes } => semi_axes.as_slice(),
        };
        if sizes.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(out_of_range(
                "object.shape".into(),
                format!(
                    "the shape's radius and semi-axes must be finite numbers > 0 (got {sizes:?})"
                ),
            ));
        }
    }
    if let Some(l) = grasp.length {
        if !(l.is_finite() && l > 0.0) {
            return Err(out_of_range(
                "length".into(),
                format!("the length must be a finite number > 0 (m) (got {l})"),
            ));
        }
    }
    for (k, f) in grasp.fingers.iter().enumerate() {
        let fk = |s: &str| format!("finger[{}].{}", k + 1, s);
        let n = f.joints.len();
        if n == 0 {
            return Err(GraspError::TooFewJoints {
                finger: f.name.clone(),
                joints: 0,
                contact_freedom: match f.contact.model {
                    ContactModel::Rolling => 0,
                    ContactModel::Sliding => 2,
                },
            });
        }
        finite_iso(&|| fk("base"), &f.base)?;
        for (l, j) in f.joints.iter().enumerate() {
            let jk = |s: &str| format!("finger[{}].joint[{}].{}", k + 1, l + 1, s);
            finite_iso(&|| jk("offset"), &j.offset)?;
            finite_vec(&|i| jk(&format!("axis[{i}]")), &j.axis)?;
            finite(|| jk("position"), j.position)?;
            finite(|| jk("mass"), j.mass)?;
            finite_vec(&|i| jk(&format!("com[{i}]")), &j.com)?;
            if j.mass < 0.0 {
                return Err(out_of_range(
                    jk("mass"),
                    format!("a link mass must be >= 0 (got {})", j.mass),
                ));
            }
        }
        let s = &f.stiffness;
        if s.shape() != (n, n) {
            return Err(GraspError::StiffnessShape {
                finger: f.name.clone(),
                rows: s.nrows(),
                cols: s.ncols(),
                joints: n,
            });
        }
        for v in s.iter() {
            finite(|| fk("stiffness"), *v)?;
        }
        if !crate::analysis::validate::is_symmetric(s.as_slice(), n, s.amax()) {
            let asym = (s - s.transpose()).amax();
            return Err(GraspError::StiffnessNotSpd {
                finger: f.name.clone(),
                reason: format!("not symmetric (largest asymmetry {asym:e})"),
            });
        }
        if !crate::analysis::validate::is_positive_definite(s) {
            return Err(GraspError::StiffnessNotSpd {
                finger: f.name.clone(),
                reason: "not positive definite".into(),
            });
        }
        finite_vec(&|i| fk(&format!("tip.offset[{i}]")), &f.tip.center)?;
        finite(|| fk("tip.radius"), f.tip.radius)?;
        if f.tip.radius < 0.0 {
            return Err(out_of_range(
                fk("tip.radius"),
                format!("the tip radius must be >= 0 (got {})", f.tip.radius),
            ));
        }
        finite_vec(
            &|i| fk(&format!("tip.contact_direction[{i}]")),
            &f.tip.contact_direction,
        )?;
        finite_vec(&|i| fk(&format!("contact.force[{i}]")), &f.contact.force)?;
        if let Some(mu) = f.contact.friction {
            finite(|| fk("contact.friction"), mu)?;
            if mu < 0.0 {
                return Err(out_of_range(
                    fk("contact.friction"),
                    format!("the friction coefficient must be >= 0 (got {mu})"),
                ));
            }
        }
        match (&o.shape, &f.contact.object_curvature) {
            (None, None) => {
                return Err(out_of_range(
                    fk("contact.object_curvature"),
                    "without an object shape every contact needs its object_curvature".into(),
                ))
            }
            (_, Some(super::model::ObjectCurvature::Umbilic(k))) => {
                finite(|| fk("contact.object_curvature"), *k)?
            }
            (_, Some(super::model::ObjectCurvature::Principal { k1, k2, direction })) => {
                finite(|| fk("contact.object_curvature[0]"), *k1)?;
                finite(|| fk("contact.object_curvature[1]"), *k2)?;
                finite_vec(
                    &|i| fk(&format!("contact.object_curvature_direction[{i}]")),
                    direction,
                )?;
            }
            (Some(_), None) => {}
        }
        if f.contact.model == ContactModel::Sliding {
            let t = f.contact.force.y.hypot(f.contact.force.z);
            if t > 1e-9 * norm_of(f.contact.force.as_slice()).max(1e-300) {
                return Err(GraspError::SlidingTangentialForce {
                    finger: f.name.clone(),
                    tangential: t,
                });
            }
        }
    }
    Ok(())
}

/// The contact patch of finger `k` (object frame): the contact point and normal of the
/// finger (the file layer checks they lie on the shape), the shape's K_o at the nearest
/// surface point, or the given curvature.
fn contact_patch(
    grasp: &SpatialGrasp,
    finger: &SpatialFinger,
    frame: &nalgebra::Isometry3<f64>,
) -> ContactPatch {
    let inv = grasp.object.pose.inverse();
    let point = (inv * nalgebra::Point3::from(frame.translation.vector)).coords;
    let rot = frame.rotation.to_rotation_matrix().into_inner();
    // Σ_Lok = Σ_Lfk · Rot_z(π): normal −x_f, t₁ = −y_f, t₂ = z_f.
    let normal = -(inv.rotation * rot.column(0).into_owned());
    let hint = -(inv.rotation * rot.column(1).into_owned());
    match (&grasp.object.shape, &finger.contact.object_curvature) {
        (_, Some(c)) => ContactPatch::of_curvature(&point, &normal, &hint, c),
        (Some(shape), None) => {
            let near = nearest_point(shape, &point);
            let on = ContactPatch::of_shape(shape, &near.point, &hint);
            // K_o of the surface point, in the tangent basis of the finger's normal.
            let t = super::surface::tangent_basis(&normal, &hint);
            let c = t.transpose() * on.tangent;
            ContactPatch {
                point,
                normal,
                tangent: t,
                curvature: c * on.curvature * c.transpose(),
            }
        }
        (None, None) => ContactPatch {
            point,
            normal,
            tangent: super::surface::tangent_basis(&normal, &hint),
            curvature: nalgebra::Matrix2::zeros(),
        },
    }
}

/// The constants of one finger into `model` (reusing its buffers): kinematics, contact
/// patch, multipliers and spring torques.
fn update_model(
    model: &mut FingerModel,
    grasp: &SpatialGrasp,
    f: &SpatialFinger,
    terms: Terms,
) -> Result<()> {
    let frame = f.contact_frame();
    let patch = contact_patch(grasp, f, &frame);
    let r = f.tip.radius;
    // K_rel = K_o + I/r ≻ 0 (always for r = 0).
    if r > 0.0 {
        let kr = patch.curvature + nalgebra::Matrix2::identity() / r;
        let (a, b, c) = (kr[(0, 0)], kr[(1, 1)], 0.5 * (kr[(0, 1)] + kr[(1, 0)]));
        let lo = 0.5 * (a + b) - (0.25 * (a - b) * (a - b) + c * c).sqrt();
        if !(lo > 1e-12 * (1.0 / r)) {
            return Err(GraspError::RelativeCurvature {
                finger: f.name.clone(),
                eigenvalue: lo,
            });
        }
    }
    let full = terms == Terms::Full;
    let rot = frame.rotation.to_rotation_matrix().into_inner();
    let force_world = rot * f.contact.force;
    let object = Frame::from_isometry(&grasp.object.pose);
    let n_world = object.rotation * patch.normal;
    let rolling = f.contact.model == ContactModel::Rolling;
    model.joints.clear();
    model.joints.extend(f.joints.iter().map(|j| JointData {
        kind: j.kind,
        offset: Frame::from_isometry(&j.offset),
        axis: j.axis.into_inner(),
        position: j.position,
        mass: j.mass,
        com: j.com,
    }));
    model.base = Frame::from_isometry(&f.base);
    model.tip_center = f.tip.center;
    model.radius = r;
    model.patch = patch;
    model.object = object;
    model.gravity = grasp.gravity;
    model.rolling = rolling;
    model.mu = Vector3::zeros();
    model.lambda = Vector2::zeros();
    model.force_world = force_world;
    let n = f.joints.len();
    if model.stiffness.shape() == (n, n) {
        model.stiffness.copy_from(&f.stiffness);
    } else {
        model.stiffness = f.stiffness.clone();
    }
    model.update_chain();
    let mut j = std::mem::replace(&mut model.contact_jacobian, DMatrix::zeros(0, 0));
    let mut tau_g = std::mem::replace(&mut model.tau_g, DVector::zeros(0));
    model.statics_into(&mut j, &mut tau_g);
    model.contact_jacobian = j;
    model.tau_g = tau_g;
    if model.contact_jacobian.amax() == 0.0 {
        return Err(GraspError::FingerCannotMove {
            finger: f.name.clone(),
        });
    }
    let tangent = object.rotation * model.patch.tangent;
    resize_vector(&mut model.force_torques, n);
    for i in 0..n {
        model.force_torques[i] = model.contact_jacobian.column(i).dot(&force_world);
    }
    resize_vector(&mut model.tau_s, n);
    model.tau_s.copy_from(&model.force_torques);
    model.tau_s -= &model.tau_g;
    if full {
        model.mu = -n_world * n_world.dot(&force_world);
        let l = tangent.transpose() * force_world;
        model.lambda = if rolling { -l } else { Vector2::zeros() };
    } else {
        // Structural terms: springs and kinematics only.
        model.gravity = Vector3::zeros();
        for joint in &mut model.joints {
            joint.mass = 0.0;
        }
    }
    Ok(())
}

/// The whole evaluation from the finger models, into `out` (reusing its vectors and the
/// buffers of `work`).
fn evaluate_models(
    grasp: &SpatialGrasp,
    options: &Options,
    rolling_term: bool,
    models: &[FingerModel],
    reductions: &mut [FingerReduction],
    work: &mut Work,
    out: &mut SpatialAnalysis,
) -> Result<()> {
    use crate::linalg::{jacobi_svd_in_place, mul_small, reshape, stable_order, thin_q_in_place};
    let o = &grasp.object;
    let (g_go, h_go) = object_gravity(
        o.mass,
        &o.com,
        &o.pose.rotation.to_rotation_matrix().into_inner(),
        &grasp.gravity,
    );
    let h_go = if options.terms == Terms::Full {
        h_go
    } else {
        Matrix6::zeros()
    };
    let mut g = g_go;
    let mut h = h_go;
    let mut contact_length: f64 = 0.0;
    for (((finger, model), red), sys) in grasp
        .fingers
        .iter()
        .zip(models)
        .zip(reductions.iter_mut())
        .zip(work.systems.iter_mut())
    {
        model.system_into(sys);
        if !rolling_term {
            sys.hessian -= &sys.rolling;
        }
        // The multipliers of the constraint rows; with the structural terms the true
        // contact force still gives G.
        let mut nu = [0.0; 5];
        let force_world = model.force_world;
        let n_world = model.object.rotation * model.patch.normal;
        let mu = -n_world * n_world.dot(&force_world);
        nu[..3].copy_from_slice(mu.as_slice());
        if model.rolling {
            let l = -((model.object.rotation * model.patch.tangent).transpose() * force_world);
            nu[3] = l.x;
            nu[4] = l.y;
        }
        reduce_into(
            sys,
            &nu[..sys.jacobian.nrows()],
            &finger.name,
            &mut work.reduce,
            red,
        )?;
        g += red.wrench;
        h += red.stiffness;
        contact_length = contact_length.max(model.patch.point.norm());
    }
    let length = options
        .length
        .or(grasp.length)
        .or_else(|| o.shape.as_ref().map(|s| s.size()))
        .unwrap_or(if contact_length > 0.0 {
            contact_length
        } else {
            1.0
        });
    let d = Vector6::new(1.0, 1.0, 1.0, 1.0 / length, 1.0 / length, 1.0 / length);

    // The feasible subspace F: the null space of the stacked blocked rows, D-scaled.
    let rows = &mut work.rows;
    rows.clear();
    rows.extend(
        reductions
            .iter()
            .flat_map(|r| r.blocked_rows.iter().map(|row| row.component_mul(&d))),
    );
    let mut scale: f64 = 0.0;
    for r in reductions.iter() {
        for row in &r.blocked_rows {
            scale = scale.max(row.component_mul(&d).norm());
        }
    }
    let feasible = &mut out.feasible_basis;
    let blocked = &mut out.blocked_directions;
    feasible.clear();
    blocked.clear();
    if rows.is_empty() {
        feasible.extend((0..6).map(|i| Vector6::from_fn(|r, _| if r == i { 1.0 } else { 0.0 })));
    } else {
        reshape(&mut work.k, rows.len(), 6);
        for (r, row) in rows.iter().enumerate() {
            for c in 0..6 {
                work.k[(r, c)] = row[c];
            }
        }
        jacobi_svd_in_place(&mut work.k, &mut work.kv, &mut work.sigma);
        let (sigma, v) = (&work.sigma, &work.kv);
        let largest = sigma.iter().copied().fold(0.0, f64::max);
        let cut = BLOCKED_RANK_TOLERANCE * largest.max(scale);
        let mut order = [0usize; 6];
        stable_order(&mut order, |a, b| sigma[b].total_cmp(&sigma[a]));
        for &i in &order {
            let col = Vector6::from_fn(|r, _| v[(r, i)]);
            if sigma[i] > cut {
                blocked.push(col);
            } else {
                feasible.push(col);
            }
        }
    }
    // Canonical signs: largest component positive.
    for u in feasible.iter_mut().chain(blocked.iter_mut()) {
        let i = u.iamax();
        if u[i] < 0.0 {
            *u = -*u;
        }
    }
    let f = feasible.len();
    reshape(&mut work.bu, 6, f);
    for (c, u) in feasible.iter().enumerate() {
        work.bu.set_column(c, u);
    }
    let bu = &work.bu;
    // Projector onto F along its D-orthogonal complement, in ε: Π = D P_u D⁻¹.
    reshape(&mut work.bu_t, f, 6);
    bu.transpose_to(&mut work.bu_t);
    reshape(&mut work.pu, 6, 6);
    mul_small(bu, &work.bu_t, &mut work.pu);
    let pu = &work.pu;
    let dm = Matrix6::from_diagonal(&d);
    let dinv = Matrix6::from_diagonal(&d.map(|v| 1.0 / v));
    let pi = dm * Matrix6::from_fn(|r, c| pu[(r, c)]) * dinv;
    let extend = |m: &Matrix6<f64>| {
        let e = pi.transpose() * m * pi;
        0.5 * (e + e.transpose())
    };

    out.fingers
        .resize_with(grasp.fingers.len(), empty_finger_analysis);
    for (((finger, model), red), fa) in grasp
        .fingers
        .iter()
        .zip(models)
        .zip(reductions.iter())
        .zip(out.fingers.iter_mut())
    {
        let c = &finger.contact;
        let normal = -c.force.x;
        let tangential = c.force.y.hypot(c.force.z);
        let k = red.condition.nrows();
        fa.contact = c.model;
        fa.force = c.force;
        let torques = if options.terms == Terms::Full {
            &model.tau_s
        } else {
            &model.force_torques
        };
        if fa.joint_torques.nrows() == torques.nrows() {
            fa.joint_torques.copy_from(torques);
        } else {
            fa.joint_torques = torques.clone();
        }
        reshape(&mut fa.stability_condition, k, k);
        fa.stability_condition.copy_from(&red.condition);
        fa.condition_eigenvalues.clear();
        fa.condition_eigenvalues
            .extend_from_slice(&red.condition_eigenvalues);
        fa.stable = k == 0 || red.condition_eigenvalues.first().is_some_and(|v| *v > 0.0);
        fa.wrench = red.wrench;
        fa.stiffness = extend(&red.stiffness);
        fa.friction_ratio = if normal > 0.0 {
            tangential / normal
        } else {
            f64::MAX
        };
    }
    let stiffness = extend(&h);

    // Eigen on F: ε-orthonormal basis of F from D B_u, and the D-scaled form B_uᵀ D H D B_u.
    out.eigenvalues.clear();
    out.eigenvectors.clear();
    out.scaled_eigenvalues.clear();
    out.scaled_eigenvectors.clear();
    if f > 0 {
        reshape(&mut work.dbu, 6, f);
        for c in 0..f {
            for r in 0..6 {
                work.dbu[(r, c)] = d[r] * bu[(r, c)];
            }
        }
        thin_q_in_place(&mut work.dbu, f, &mut work.be, &mut work.diag);
        let be = &work.be;
        reshape(&mut work.be_t, f, 6);
        be.transpose_to(&mut work.be_t);
        let mut form = FormWork {
            left: &mut work.left,
            he: &mut work.he,
            vectors: &mut work.vectors,
            eigen: &mut work.eigen,
        };
        form.eigen_on(
            be,
            &work.be_t,
            &h,
            &mut out.eigenvalues,
            &mut out.eigenvectors,
        );
        let dhd = dm * h * dm;
        form.eigen_on(
            bu,
            &work.bu_t,
            &dhd,
            &mut out.scaled_eigenvalues,
            &mut out.scaled_eigenvectors,
        );
    }
    let scaled = &out.scaled_eigenvalues;

    let check = g.sum() + stiffness.sum() + scaled.iter().sum::<f64>();
    if !check.is_finite() {
        return Err(GraspError::Overflow {
            quantity: "the spatial stiffness H".into(),
            largest_key: String::new(),
            largest_value: f64::NAN,
        });
    }

    // Equilibrium: |G_force| ≤ tol·F, |G_moment| ≤ tol·F·L (as format 1).
    let force_scale = grasp
        .fingers
        .iter()
        .fold(o.mass * norm_of(grasp.gravity.as_slice()), |s, f| {
            s + norm_of(f.contact.force.as_slice())
        })
        .max(1e-300);
    let lever = models
        .iter()
        .map(|m| norm_of(m.patch.point.as_slice()))
        .fold(norm_of(o.com.as_slice()), f64::max)
        .max(1e-300);
    let tol = options.equilibrium_tolerance;
    let equilibrium = norm_of(&[g[0], g[1], g[2]]) <= tol * force_scale
        && norm_of(&[g[3], g[4], g[5]]) <= tol * force_scale * lever;

    // Neutral directions and their names; the strings of the last call are reused.
    let names = &mut work.names;
    for n in out.neutral_directions.drain(..) {
        names.extend(n.name);
    }
    for r in out.reasons.drain(..) {
        if let SpatialReason::NeutralDirection { name: Some(s), .. } = r {
            names.push(s);
        }
    }
    let peak = scaled.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let threshold = options.eigen_tolerance * peak;
    out.neutral_directions.extend(
        (0..scaled.len())
            .filter(|&i| scaled[i].abs() <= threshold)
            .map(|i| NeutralDirection {
                direction: out.scaled_eigenvectors[i],
                scaled_eigenvalue: scaled[i],
                name: None,
            }),
    );
    name_neutral(grasp, models, &d, work, &mut out.neutral_directions);

    let names = &mut work.names;
    let reasons = &mut out.reasons;
    if !equilibrium {
        reasons.push(SpatialReason::NotInEquilibrium { residual: g });
    }
    let mut next_neutral = 0;
    for (i, &value) in scaled.iter().enumerate() {
        if value.abs() <= threshold {
            let n = &out.neutral_directions[next_neutral];
            next_neutral += 1;
            let name = n.name.as_deref().map(|text| {
                let mut s = names.pop().unwrap_or_default();
                s.clear();
                s.push_str(text);
                s
            });
            reasons.push(SpatialReason::NeutralDirection {
                index: i,
                value,
                threshold,
                direction: n.direction,
                name,
            });
        } else if value < 0.0 {
            reasons.push(SpatialReason::NonPositiveEigenvalue {
                index: i,
                value,
                direction: out.scaled_eigenvectors[i],
            });
        }
    }
    let normal_threshold = options.normal_force_tolerance * force_scale;
    for (k, (finger, fa)) in grasp.fingers.iter().zip(&out.fingers).enumerate() {
        let fx = finger.contact.force.x;
        if !(-fx > normal_threshold) {
            reasons.push(if fx > normal_threshold {
                SpatialReason::FingerPulls {
                    finger: k,
                    normal_force: fx,
                }
            } else {
                SpatialReason::NoNormalForce {
                    finger: k,
                    normal_force: fx,
                    threshold: normal_threshold,
                }
            });
        }
        if let Some(mu) = finger.contact.friction {
            let t = finger.contact.force.y.hypot(finger.contact.force.z);
            if t > mu * (-fx) + normal_threshold {
                reasons.push(SpatialReason::OutsideFrictionCone {
                    finger: k,
                    ratio: fa.friction_ratio,
                    friction: mu,
                });
            }
        }
        if !fa.stable {
            reasons.push(SpatialReason::FingerConditionFails {
                finger: k,
                min_eigenvalue: fa.condition_eigenvalues[0],
            });
        }
    }

    // Room for this call's name strings in the next call's pool.
    let named = out
        .neutral_directions
        .iter()
        .filter(|n| n.name.is_some())
        .count();
    work.names.reserve(2 * named);
    out.wrench = g;
    out.object_wrench = g_go;
    out.equilibrium = equilibrium;
    out.stiffness = stiffness;
    out.object_stiffness = h_go;
    out.length = length;
    out.free_dimension = f;
    Ok(())
}

/// The buffers of [`FormWork::eigen_on`].
struct FormWork<'a> {
    left: &'a mut DMatrix<f64>,
    he: &'a mut DMatrix<f64>,
    vectors: &'a mut DMatrix<f64>,
    eigen: &'a mut EigenWork,
}

impl FormWork<'_> {
    /// The eigen-decomposition of the form `bᵀ m b` (b 6×f, `b_t` its transpose): its
    /// eigenvalues, ascending, and eigenvectors mapped back by b (6-vectors).
    fn eigen_on(
        &mut self,
        b: &DMatrix<f64>,
        b_t: &DMatrix<f64>,
        m: &Matrix6<f64>,
        values: &mut Vec<f64>,
        vectors: &mut Vec<Vector6<f64>>,
    ) {
        use crate::linalg::{mul_small, reshape, symmetric_eigen_into};
        let f = b.ncols();
        reshape(self.left, f, 6);
        mul_small(b_t, m, self.left);
        reshape(self.he, f, f);
        mul_small(&*self.left, b, self.he);
        symmetric_eigen_into(self.he, self.eigen, values, self.vectors);
        for i in 0..f {
            let v = self.vectors.column(i);
            vectors.push(Vector6::from_fn(|r, _| {
                (0..f).map(|c| b[(r, c)] * v[c]).sum()
            }));
        }
    }
}

fn empty_finger_analysis() -> SpatialFingerAnalysis {
    SpatialFingerAnalysis {
        contact: ContactModel::Rolling,
        force: Vector3::zeros(),
        joint_torques: DVector::zeros(0),
        stability_condition: DMatrix::zeros(0, 0),
        condition_eigenvalues: Vec::new(),
        stable: true,
        wrench: Vector6::zeros(),
        stiffness: Matrix6::zeros(),
        friction_ratio: 0.0,
    }
}

/// A named motion of [`name_neutral`]'s rules.
#[derive(Clone, Copy)]
enum NamedMotion {
    /// The rotation about the line through the contacts of fingers a and b.
    ContactLine(usize, usize),
    /// The rotation about the sphere's centre about the object axis i.
    SphereCentre(usize),
}

impl NamedMotion {
    /// Its unit direction, D-scaled (None when the two contacts coincide).
    fn direction(self, models: &[FingerModel], d: &Vector6<f64>) -> Option<Vector6<f64>> {
        let xi = match self {
            NamedMotion::ContactLine(a, b) => {
                let (p, q) = (models[a].patch.point, models[b].patch.point);
                let axis = q - p;
                if !(axis.norm() > 0.0) {
                    return None;
                }
                let axis = axis.normalize();
                let x = p.cross(&axis);
                Vector6::new(x.x, x.y, x.z, axis.x, axis.y, axis.z)
            }
            NamedMotion::SphereCentre(i) => {
                let mut xi = Vector6::zeros();
                xi[3 + i] = 1.0;
                xi
            }
        };
        Some(xi.component_div(d).normalize())
    }

    /// Writes its name into `s` (which keeps its capacity).
    fn write_name(self, grasp: &SpatialGrasp, s: &mut String) {
        use std::fmt::Write;
        s.clear();
        let _ = match self {
            NamedMotion::ContactLine(a, b) => write!(
                s,
                "rotation about the line through the contacts of {} and {}",
                grasp.fingers[a].name, grasp.fingers[b].name
            ),
            NamedMotion::SphereCentre(i) => write!(
                s,
                "rotation about the sphere's centre (about the object's {} axis)",
                ["x", "y", "z"][i]
            ),
        };
    }
}

/// Names the neutral directions where a rule applies (the neutral subspace, D-scaled,
/// contains the named motion up to [`NAME_TOLERANCE`]); a named motion replaces the
/// neutral eigenvector it is closest to, the others are re-orthonormalised against it:
///
/// * the rotation about the line through two contacts (two point contacts cannot resist
///   it; the spatial model, §5.5);
/// * a rotation about the centre of a spherical object (frictionless contacts on a sphere
///   whose centre of mass is its centre).
///
/// The name strings come from `work.names` (the last call's), so that naming the same
/// directions again allocates nothing.
fn name_neutral(
    grasp: &SpatialGrasp,
    models: &[FingerModel],
    d: &Vector6<f64>,
    work: &mut Work,
    neutral: &mut [NeutralDirection],
) {
    if neutral.is_empty() {
        return;
    }
    let count = models.len();
    let lines =
        (0..count).flat_map(|a| (a + 1..count).map(move |b| NamedMotion::ContactLine(a, b)));
    let sphere = matches!(grasp.object.shape, Some(SolidShape::Sphere { .. }));
    let centres = (0..3)
        .filter(move |_| sphere)
        .map(NamedMotion::SphereCentre);
    let Work {
        names,
        used,
        free,
        done,
        ..
    } = work;
    used.clear();
    used.resize(neutral.len(), false);
    for motion in lines.chain(centres) {
        let Some(u) = motion.direction(models, d) else {
            continue;
        };
        // Component of u in the span of the unused neutral directions.
        free.clear();
        free.extend((0..neutral.len()).filter(|&i| !used[i]));
        if free.is_empty() {
            break;
        }
        let coeff = |i: usize| neutral[i].direction.dot(&u);
        let inside: f64 = free
            .iter()
            .map(|&i| coeff(i) * coeff(i))
            .sum::<f64>()
            .sqrt();
        if inside < 1.0 - NAME_TOLERANCE {
            continue;
        }
        // Replace the closest one by u and re-orthonormalise the rest against it.
        let slot = free
            .iter()
            .map(|&i| (i, coeff(i)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or(free[0], |(i, _)| i);
        neutral[slot].direction = u;
        let mut name = names.pop().unwrap_or_default();
        motion.write_name(grasp, &mut name);
        neutral[slot].name = Some(name);
        used[slot] = true;
        done.clear();
        done.extend(
            (0..neutral.len())
                .filter(|&i| used[i])
                .map(|i| neutral[i].direction),
        );
        for &i in free.iter() {
            if i == slot {
                continue;
            }
            let mut v = neutral[i].direction;
            for w in done.iter() {
                v -= w * w.dot(&v);
            }
            if v.norm() > 0.0 {
                v.normalize_mut();
            }
            neutral[i].direction = v;
            done.push(v);
        }
    }
}
