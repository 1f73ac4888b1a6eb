//! An exact-energy verifier of the spatial analysis, independent of its derivative formulas
//! (the spatial model, §1.5–1.8; issue #27).
//!
//! The analysis ([`super::analyse`]) builds the Lagrangian Hessian W (1.7) with dual numbers
//! and reduces it onto the object displacement (1.8). This module never forms W: it moves
//! the object along rays ε(t) = t·d of the chart (1.1), keeps every finger on the object by
//! solving its constraints numerically, evaluates the nonlinear energy (1.2) and
//! differentiates that energy along the ray by finite differences. It shares with the
//! analysis only the model types, the object's rotation `exp([θ]×)` (nalgebra's
//! `Rotation3::new`), plain forward kinematics of the joints ([`SpatialJoint::transform`])
//! and, for contacts given by a curvature tensor, the osculating quadric of
//! [`ContactPatch`]; for objects of a solid shape it uses the exact surface (sphere,
//! ellipsoid, cylinder side) through a radial chart of its own.
//!
//! * **Energy** (1.2), relative to the initial configuration: per finger
//!   `τ_sᵀ q_d + ½ q_dᵀ S q_d − Σ_l m_l gᵀ (p_l(q_d) − p_l(0))`, with the spring torques
//!   `τ_s = J(x_c)ᵀ f_w − τ_g` computed here from the geometric Jacobian at the contact
//!   point (finger statics), plus the object's weight `−m_o gᵀ R_bo (x + (R(θ) − I) c_o)`.
//! * **Sliding fingers**: at each ε the finger's stationary point on the closure (1.4) —
//!   `∇_q U = f_n J(c)ᵀ n_w`, tip centre on the offset surface — is found by Newton's
//!   method over (q_d, s, f_n), by continuation along the ray (the closure multiplier is
//!   the normal force, §1.6). Any n ≥ 1: the n − 1 free motions of a sliding finger are
//!   stationary by construction. The energy used is the Lagrangian value, so closure
//!   residuals enter only squared.
//! * **Rolling fingers**: the no-slip Pfaffian (1.5) and the closure rate form a linear
//!   system `Y ẏ = b(ε, ε̇)` for ẏ = (q̇_d, ṡ) at every point of the ray; it is integrated
//!   by the classical Runge–Kutta method (RK4) with a uniform step, checking the
//!   condition number of Y at every evaluation (near-singular rolling configurations are
//!   an error, §5.9). With n = 3 joints ẏ is unique. With n > 3 the finger's free
//!   motion (ker Y) is a parameter η of the path; the energy's second derivative along
//!   the ray is a quadratic in η, sampled, and its stationary value is kept (the free
//!   motion minimises the energy: the Schur complement of (1.8)). With n < 3 some object
//!   directions cannot be followed (blocked, §5.7), and a planar finger in space blocks
//!   directions whatever its n: the verifier computes the feasible subspace itself and
//!   compares only there. A straight ray in that subspace may still leave it at second
//!   order (Example 1 embedded: the spin about the contact line combined with a finger's
//!   free in-plane rolling moves the contact off the line, where the spin slides it across
//!   the plane). Such a finger's ray is bent within the directions it blocks,
//!   ε(t) = t·d + B z(t) with z(0) = ż(0) = 0 solved together with ẏ, and the energy
//!   samples are corrected by G_k·B z(t), G_k being the finger's wrench from its contact
//!   force: along an admissible path ë(0) = dᵀH_k d + G_k·ε̈(0).
//! * **Derivatives**: along each ray the second central difference of the energy
//!   `(e(h) − 2e(0) + e(−h))/h²` over halving steps h, extrapolated by Richardson (the
//!   planar verifier's tableau), gives dᵀH d; H follows by polarisation from rays along
//!   the basis vectors f_i and f_i + f_j; G from the first differences. Only the path's
//!   initial velocity enters the second derivative of the energy (§1.6, §5.2), up to
//!   G·ε̈(0), so straight (or corrected bent) rays in the chart measure H although rolling
//!   is nonholonomic.
//! * **Comparison** ([`comparison_of`], what `graspstab verify` prints for a format-2
//!   file): the D-scaled stiffness D H D (D = diag(1, 1, 1, 1/L, 1/L, 1/L), the verdict's
//!   matrix, N/m throughout) in the feasible basis, entry by entry relative to its largest
//!   entry; G relative to the largest finger wrench; per finger G_k, H_k and the joint
//!   torques. [`VerifyOptions`] documents the steps and the tolerance.
//!
//! ```
//! use graspstab_core::spatial::{model::*, verify::{verify, VerifyOptions}};
//! use graspstab_core::{ContactModel, JointKind};
//! use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
//!
//! // Two opposed sliding fingers of three prismatic joints squeeze a sphere of radius 1 cm.
//! let finger = |name: &str, side: f64| {
//!     let joint = |axis| SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), axis, 0.0);
//!     let joints = vec![joint(Vector3::x_axis()), joint(Vector3::y_axis()), joint(Vector3::z_axis())];
//!     let turn = if side > 0.0 { std::f64::consts::PI } else { 0.0 };
//!     let base = Isometry3::from_parts(
//!         Translation3::new(0.05 * side, 0.0, 0.0),
//!         UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn),
//!     );
//!     let tip = SphereTip::new(Vector3::new(0.03, 0.0, 0.0), 0.01, Vector3::x_axis());
//!     let contact = SpatialContact::new(ContactModel::Sliding, [-5.0, 0.0, 0.0]);
//!     let mut f = SpatialFinger::new(name, base, joints, tip, contact);
//!     f.stiffness *= 1e3; // N/m
//!     f
//! };
//! let object = SpatialObject::new(0.0, Isometry3::identity()).with_shape(SolidShape::Sphere { radius: 0.01 });
//! let grasp = SpatialGrasp::new([0.0; 3], object, vec![finger("thumb", -1.0), finger("index", 1.0)]);
//! let v = verify(&grasp, &VerifyOptions::default()).unwrap();
//! assert!(v.agrees, "{}", v.comparison);
//! assert!(v.comparison.largest_relative_diff < 1e-6);
//! // The exact energy's H next to the analysis's (N/m, entry by entry in `comparison`).
//! assert!((v.exact.stiffness[(0, 0)] - v.analysis.stiffness[(0, 0)]).abs() < 1e-3);
//! ```
//!
//! [`SpatialJoint::transform`]: crate::spatial::model::SpatialJoint::transform

use nalgebra::{
    DMatrix, DVector, Dyn, Matrix3, Matrix3x2, Matrix6, Point3, Rotation3, Vector2, Vector3,
    Vector6,
};

use super::analysis::SpatialEvaluator;
use super::model::{SpatialFinger, SpatialGrasp};
use super::result::SpatialAnalysis;
use super::se3::left_jacobian;
use super::surface::{quadric_weights, tangent_basis, ContactPatch};
use crate::analysis::Options;
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, JointKind};
use crate::verify::compare::{push, Shape};
use crate::verify::richardson::extrapolate;
use crate::verify::{max_abs, nan_max, Comparison, Worst};

/// Step sizes and tolerances of the spatial verifier.
///
/// # How the defaults were chosen
///
/// * **Steps.** Rays are taken in the scaled displacement σ∘d, σ = (L, L, L, 1, 1, 1), so a
///   step h moves the object by h·L and turns it by h rad: both move the contacts by about
///   h·L. The first step is `step` = 4e-3 (0.1 mm on a 3 cm object, well inside the
///   ~0.5 mm at which the design note's random rolling finger became near-singular,
///   §5.9); `levels` = 4 halvings go down to 5e-4. The second difference has the error
///   series (h²/12) e'''' + O(h⁴); after two Richardson eliminations the truncation is
///   O(h⁶) ≈ 1e-12 relative and the rounding ~1e-16·|e'|·h/h² ≈ 1e-12 relative: the
///   verifier's H is good to ~1e-9 of max|D H D| on the random campaign (its own error
///   estimate is reported).
/// * **Integration.** RK4 with a uniform step `h_min / ode_substeps` (1.25e-4 by
///   default): its global error ~δ⁴ is odd in t at leading order and cancels in the
///   central second difference; what is left is ~δ⁴ ≈ 1e-16 relative.
/// * **Newton** (sliding) stops at a scaled residual of `newton_tolerance` (1e-13:
///   torques relative to the finger's largest generalised force, lengths relative to its
///   reach); a solve that does not get below 1e3 times that is an error.
/// * **Conditioning.** The column-equilibrated constraint Jacobian Y of a rolling finger
///   must keep its condition number below `max_condition` (1e8) along every ray: beyond
///   that the integrated path is not trustworthy and the verifier says so.
/// * **Tolerance.** [`verify`] reports agreement when every compared entry is within
///   `tolerance` (1e-6) of its scale. The measured disagreement of a correct analysis on
///   the seeded campaign (tests/spatial_verify.rs) is below 1e-8; dropping the rolling
///   term sym(Σλ∂A) of (1.7) changes H by ~1e-3 of max|D H D| on the random three-finger
///   ellipsoid grasp, so 1e-6 separates the two by more than two orders of magnitude each.
///
/// ```
/// use graspstab_core::spatial::verify::VerifyOptions;
/// let o = VerifyOptions::default();
/// assert_eq!(o.levels, 4);
/// assert!(o.tolerance <= 1e-4);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerifyOptions {
    /// The first (largest) scaled step h of the ray differences: translation h·L, rotation
    /// h rad. Each Richardson level halves it.
    pub step: f64,
    /// Number of Richardson levels (2-12).
    pub levels: usize,
    /// RK4 steps per smallest difference step along a rolling ray (1-64).
    pub ode_substeps: usize,
    /// Scaled residual at which Newton stops (sliding fingers, the initial closure).
    pub newton_tolerance: f64,
    /// Newton iterations per solve.
    pub max_iterations: usize,
    /// How often everything is restarted with a 4× smaller `step` after a Newton solve
    /// or a ray integration failed (a finger close to a kinematic singularity moves fast
    /// with the object).
    pub step_retries: usize,
    /// Largest condition number of a rolling finger's column-equilibrated constraint
    /// Jacobian along a ray.
    pub max_condition: f64,
    /// Agreement tolerance of [`verify`], relative to each compared block's largest entry.
    pub tolerance: f64,
    /// Richardson's error estimate (relative to max|D H D|) above which the whole
    /// computation is repeated with a 4× smaller `step` (at most `step_retries` times;
    /// the result with the smallest estimate is kept).
    pub target_relative_error: f64,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            step: 4e-3,
            levels: 4,
            ode_substeps: 4,
            newton_tolerance: 1e-13,
            max_iterations: 40,
            step_retries: 3,
            max_condition: 1e8,
            tolerance: 1e-5,
            target_relative_error: 1e-7,
        }
    }
}

/// One finger's values from the exact energy.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactSpatialFinger {
    /// Finger name.
    pub name: String,
    /// G_k (6), chart units; entries outside the feasible subspace are not measured (0).
    pub wrench: Vector6<f64>,
    /// H_k (6×6), chart units, on the feasible subspace (`F Fᵀ`-projected in the scaled
    /// displacement).
    pub stiffness: Matrix6<f64>,
    /// The spring torques τ_s = J(x_c)ᵀ f_w − τ_g (finger statics).
    pub joint_torques: DVector<f64>,
}

/// What the exact energy gives: G, H, per finger, and how accurate they are.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactSpatial {
    /// G (6), chart units (projected on the feasible subspace).
    pub wrench: Vector6<f64>,
    /// H (6×6), chart units, on the feasible subspace.
    pub stiffness: Matrix6<f64>,
    /// The object's weight alone: its G and H.
    pub object_wrench: Vector6<f64>,
    /// See `object_wrench`.
    pub object_stiffness: Matrix6<f64>,
    /// Per finger.
    pub fingers: Vec<ExactSpatialFinger>,
    /// The length L of the scaling (m).
    pub length: f64,
    /// An orthonormal basis (in the D-scaled displacement D⁻¹ε) of the directions every
    /// finger can follow, as columns (6×p); the identity when nothing is blocked.
    pub feasible_basis: DMatrix<f64>,
    /// Richardson's error estimate of D H D on the feasible subspace, relative to its
    /// largest entry.
    pub stiffness_error_estimate: f64,
    /// The largest closure residual along the rays (m).
    pub max_closure_residual: f64,
    /// The largest condition number of a rolling finger's constraint Jacobian seen.
    pub max_condition: f64,
    /// The first scaled step used: [`VerifyOptions::step`], or smaller after retries.
    pub first_step: f64,
}

impl ExactSpatial {
    /// D H D in the feasible basis: `Fᵀ D H D F` (p×p, N/m).
    pub fn scaled_stiffness(&self) -> DMatrix<f64> {
        feasible_block(&self.stiffness, &self.feasible_basis, self.length)
    }
}

/// A spatial analysis next to the exact energy.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialVerification {
    /// The verifier's values.
    pub exact: ExactSpatial,
    /// The analysis (full terms, rolling term included).
    pub analysis: SpatialAnalysis,
    /// The comparison, entry by entry.
    pub comparison: Comparison,
    /// The tolerance used ([`VerifyOptions::tolerance`]).
    pub tolerance: f64,
    /// True when every entry agrees within `tolerance` of its scale.
    pub agrees: bool,
}

/// Analyses the grasp and compares it with the exact energy.
///
/// Errors: those of [`super::analyse`] and of [`exact`].
pub fn verify(grasp: &SpatialGrasp, options: &VerifyOptions) -> Result<SpatialVerification> {
    let analysis = SpatialEvaluator::new(Options::default())
        .evaluate(grasp)?
        .clone();
    let exact = exact_with_length(grasp, options, analysis.length)?;
    let comparison = comparison_of(grasp, &analysis, &exact)?;
    let agrees = comparison.agrees(options.tolerance);
    Ok(SpatialVerification {
        exact,
        analysis,
        comparison,
        tolerance: options.tolerance,
        agrees,
    })
}

/// The exact-energy G and H of a spatial grasp, L as the analysis chooses it (the file's
/// `length`, else the shape's size, else the largest object-origin-to-contact distance).
///
/// Errors: invalid input ([`super::validate`]), a Newton solve that does not converge, a
/// rolling ray that reaches a near-singular configuration or leaves the feasible set
/// ([`GraspError::Invalid`], naming the finger and the ray): never a wrong number.
pub fn exact(grasp: &SpatialGrasp, options: &VerifyOptions) -> Result<ExactSpatial> {
    let length = grasp.length.unwrap_or_else(|| default_length(grasp));
    exact_with_length(grasp, options, length)
}

fn default_length(grasp: &SpatialGrasp) -> f64 {
    if let Some(shape) = &grasp.object.shape {
        return shape.size();
    }
    let inv = grasp.object.pose.inverse();
    grasp
        .fingers
        .iter()
        .map(|f| {
            (inv * Point3::from(f.contact_frame().translation.vector))
                .coords
                .norm()
        })
        .fold(0.0, f64::max)
}

/// `Fᵀ D H D F` for a chart-unit H.
fn feasible_block(h: &Matrix6<f64>, f: &DMatrix<f64>, length: f64) -> DMatrix<f64> {
    let d = DMatrix::from_diagonal(&DVector::from_fn(
        6,
        |i, _| {
            if i < 3 {
                1.0
            } else {
                1.0 / length
            }
        },
    ));
    let h = DMatrix::from_fn(6, 6, |r, c| h[(r, c)]);
    f.transpose() * &d * h * &d * f
}

fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

/// `Fᵀ D G`: a wrench in the feasible basis.
fn feasible_wrench(g: &Vector6<f64>, f: &DMatrix<f64>, length: f64) -> Vec<f64> {
    let dg = DVector::from_fn(6, |i, _| if i < 3 { g[i] } else { g[i] / length });
    (f.transpose() * dg).iter().copied().collect()
}

/// The comparison of an analysis with the exact values: `G` (in the feasible basis, D-scaled,
/// against the largest finger wrench), `H` (`Fᵀ D H D F`, against its largest entry), per
/// finger `finger[k].G`, `finger[k].H` (each against its own largest entry) and
/// `finger[k].joint_torques`, and `free_dimension` when the feasible subspaces differ
/// (scale 1: any difference disagrees).
///
/// Errors when the analysis does not belong to the grasp (finger counts, joint counts).
pub fn comparison_of(
    grasp: &SpatialGrasp,
    analysis: &SpatialAnalysis,
    exact: &ExactSpatial,
) -> Result<Comparison> {
    if analysis.fingers.len() != exact.fingers.len() || grasp.fingers.len() != exact.fingers.len() {
        return Err(GraspError::Invalid(format!(
            "the analysis has {} fingers, the exact values {} and the grasp {}: they do not \
             belong together",
            analysis.fingers.len(),
            exact.fingers.len(),
            grasp.fingers.len()
        )));
    }
    let f = &exact.feasible_basis;
    let l = exact.length;
    let mut entries = Vec::new();
    let p = f.ncols();
    if analysis.free_dimension != p {
        push(
            &mut entries,
            "free_dimension",
            &[analysis.free_dimension as f64],
            &[p as f64],
            Shape::Vector,
            Some(1.0),
        );
    }
    let wrench_scale = max_abs(
        analysis
            .fingers
            .iter()
            .flat_map(|f| feasible_wrench(&f.wrench, &exact.feasible_basis, l))
            .chain(feasible_wrench(&analysis.wrench, f, l)),
    );
    push(
        &mut entries,
        "G",
        &feasible_wrench(&analysis.wrench, f, l),
        &feasible_wrench(&exact.wrench, f, l),
        Shape::Vector,
        Some(wrench_scale),
    );
    push(
        &mut entries,
        "H",
        &rows(&feasible_block(&analysis.stiffness, f, l)),
        &rows(&feasible_block(&exact.stiffness, f, l)),
        Shape::Matrix(p),
        None,
    );
    for (k, (fa, fe)) in analysis.fingers.iter().zip(&exact.fingers).enumerate() {
        let name = |what: &str| format!("finger[{}].{what}", k + 1);
        push(
            &mut entries,
            &name("G"),
            &feasible_wrench(&fa.wrench, f, l),
            &feasible_wrench(&fe.wrench, f, l),
            Shape::Vector,
            None,
        );
        push(
            &mut entries,
            &name("H"),
            &rows(&feasible_block(&fa.stiffness, f, l)),
            &rows(&feasible_block(&fe.stiffness, f, l)),
            Shape::Matrix(p),
            None,
        );
        if fa.joint_torques.len() != fe.joint_torques.len() {
            return Err(GraspError::Invalid(format!(
                "finger[{}]: the analysis has {} joint torques, the grasp {} joints",
                k + 1,
                fa.joint_torques.len(),
                fe.joint_torques.len()
            )));
        }
        push(
            &mut entries,
            &name("joint_torques"),
            fa.joint_torques.as_slice(),
            fe.joint_torques.as_slice(),
            Shape::Vector,
            None,
        );
    }
    let mut worst = Worst::default();
    for e in &entries {
        worst.record(e.relative_diff, || e.name.clone());
    }
    Ok(Comparison {
        entries,
        largest_relative_diff: worst.value,
        largest_relative_diff_entry: worst.name,
        exact_stiffness_error_estimate: exact.stiffness_error_estimate,
        max_closure_residual: exact.max_closure_residual,
        first_rotation_step: exact.first_step,
    })
}

// ---------------------------------------------------------------------------------------
// The object surface at a contact.

/// The exact surface of a solid (its quadric `Σ w_i y_i² = 1`, the cylinder with w_z = 0)
/// or the osculating quadric of a given curvature tensor.
#[derive(Clone, Debug)]
enum SurfaceKind {
    Quadric(Vector3<f64>),
    Patch(ContactPatch),
}

/// A surface with a regular chart s ↦ y(s) centred at the contact.
#[derive(Clone, Debug)]
struct Surface {
    kind: SurfaceKind,
    /// The contact point (object frame), s = 0.
    origin: Vector3<f64>,
    /// The tangent basis at the contact.
    tangent: Matrix3x2<f64>,
}

/// The surface point, its unit normal and their derivatives in s.
struct SurfacePoint {
    y: Vector3<f64>,
    n: Vector3<f64>,
    dy: Matrix3x2<f64>,
    dn: Matrix3x2<f64>,
}

impl Surface {
    fn at(&self, s: &Vector2<f64>) -> SurfacePoint {
        match &self.kind {
            SurfaceKind::Quadric(w) => {
                // Radial projection of the tangent plane: y = p/√F(p), p = y₀ + T s.
                let p = self.origin + self.tangent * s;
                let wp = w.component_mul(&p);
                let f = p.dot(&wp);
                let root = f.sqrt();
                let y = p / root;
                let dy = (Matrix3::identity() - p * wp.transpose() / f) * self.tangent / root;
                let g = w.component_mul(&y);
                let gn = g.norm();
                let n = g / gn;
                let dn =
                    (Matrix3::identity() - n * n.transpose()) * Matrix3::from_diagonal(w) * dy / gn;
                SurfacePoint { y, n, dy, dn }
            }
            SurfaceKind::Patch(patch) => {
                // y = y₀ + T s − ½ sᵀK s n₀, n ∝ n₀ + T K s.
                let k = patch.curvature;
                let ks = k * s;
                let y = self.origin + self.tangent * s - patch.normal * (0.5 * s.dot(&ks));
                let dy = self.tangent - patch.normal * ks.transpose();
                let m = patch.normal + self.tangent * ks;
                let mn = m.norm();
                let n = m / mn;
                let dn = (Matrix3::identity() - n * n.transpose()) * self.tangent * k / mn;
                SurfacePoint { y, n, dy, dn }
            }
        }
    }
}

fn surface_of(grasp: &SpatialGrasp, finger: &SpatialFinger) -> Surface {
    let frame = finger.contact_frame();
    let inv = grasp.object.pose.inverse();
    let point = (inv * Point3::from(frame.translation.vector)).coords;
    let rot = frame.rotation.to_rotation_matrix().into_inner();
    let normal = -(inv.rotation * rot.column(0).into_owned());
    let hint = -(inv.rotation * rot.column(1).into_owned());
    match (&grasp.object.shape, &finger.contact.object_curvature) {
        (Some(shape), None) => {
            let w = quadric_weights(shape);
            let origin = point / point.dot(&w.component_mul(&point)).sqrt();
            let n = w.component_mul(&origin).normalize();
            Surface {
                kind: SurfaceKind::Quadric(w),
                origin,
                tangent: tangent_basis(&n, &hint),
            }
        }
        (_, Some(c)) => {
            let patch = ContactPatch::of_curvature(&point, &normal, &hint, c);
            Surface {
                origin: patch.point,
                tangent: patch.tangent,
                kind: SurfaceKind::Patch(patch),
            }
        }
        (None, None) => {
            let patch = ContactPatch {
                point,
                normal,
                tangent: tangent_basis(&normal, &hint),
                curvature: nalgebra::Matrix2::zeros(),
            };
            Surface {
                origin: point,
                tangent: patch.tangent,
                kind: SurfaceKind::Patch(patch),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Kinematics and energy of one finger.

/// The chain at a joint displacement: joint axes and origins, link COMs, tip centre (world).
struct Kinematics {
    axes: Vec<Vector3<f64>>,
    origins: Vec<Vector3<f64>>,
    coms: Vec<Vector3<f64>>,
    tip: Vector3<f64>,
}

fn kinematics(f: &SpatialFinger, q: &[f64]) -> Kinematics {
    let n = f.joints.len();
    let mut k = Kinematics {
        axes: Vec::with_capacity(n),
        origins: Vec::with_capacity(n),
        coms: Vec::with_capacity(n),
        tip: Vector3::zeros(),
    };
    let mut frame = f.base;
    for (i, j) in f.joints.iter().enumerate() {
        let pre = frame * j.offset;
        k.axes.push(pre.rotation * j.axis.into_inner());
        k.origins.push(pre.translation.vector);
        frame = pre * j.motion(j.position + q[i]);
        k.coms.push((frame * Point3::from(j.com)).coords);
    }
    k.tip = (frame * Point3::from(f.tip.center)).coords;
    k
}

/// The geometric Jacobian (3×n) of the point `p` moving with link `link` (0-based; joints
/// after it do not move it): `a_i × (p − o_i)` (revolute), `a_i` (prismatic).
fn jacobian(f: &SpatialFinger, k: &Kinematics, p: &Vector3<f64>, link: usize) -> DMatrix<f64> {
    let n = f.joints.len();
    let mut j = DMatrix::zeros(3, n);
    for i in 0..=link.min(n.saturating_sub(1)) {
        let col = match f.joints[i].kind {
            JointKind::Revolute => k.axes[i].cross(&(p - k.origins[i])),
            JointKind::Prismatic => k.axes[i],
        };
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&col);
    }
    j
}

/// The object pose of chart (1.1) at ε and its velocity along ε̇.
struct ObjectMotion {
    rotation: Matrix3<f64>,
    origin: Vector3<f64>,
    /// R_bo ẋ.
    velocity: Vector3<f64>,
    /// ω = R_bo J_l(θ) θ̇ (on a ray J_l(t d) d = d).
    omega: Vector3<f64>,
}

impl ObjectMotion {
    fn along(grasp: &SpatialGrasp, eps: &Vector6<f64>, rate: &Vector6<f64>) -> Self {
        let rbo = grasp.object.pose.rotation.to_rotation_matrix().into_inner();
        let obo = grasp.object.pose.translation.vector;
        let theta = Vector3::new(eps[3], eps[4], eps[5]);
        ObjectMotion {
            rotation: rbo * Rotation3::new(theta).into_inner(),
            origin: obo + rbo * Vector3::new(eps[0], eps[1], eps[2]),
            velocity: rbo * Vector3::new(rate[0], rate[1], rate[2]),
            omega: rbo * left_jacobian(&theta) * Vector3::new(rate[3], rate[4], rate[5]),
        }
    }

    fn point(&self, y: &Vector3<f64>) -> Vector3<f64> {
        self.origin + self.rotation * y
    }

    /// The velocity of the object's material point at the world point `p`.
    fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.omega.cross(&(p - self.origin))
    }
}

/// One finger with its constants at the configuration.
struct FingerCase<'a> {
    grasp: &'a SpatialGrasp,
    finger: &'a SpatialFinger,
    surface: Surface,
    radius: f64,
    rolling: bool,
    tau_s: DVector<f64>,
    normal_force: f64,
    coms0: Vec<Vector3<f64>>,
    /// The finger's reach (m): closure residuals are relative to it.
    reach: f64,
    /// The largest generalised force at the configuration.
    torque_scale: f64,
    /// The rank of the rolling constraint Jacobian Y at ε = 0 (5 unless blocked).
    rank: usize,
    /// G_k from the contact force (finger statics, chart units at ε = 0): the energy's
    /// first derivative along any admissible object motion, blocked directions included.
    wrench: Vector6<f64>,
    /// The object directions this rolling finger blocks (chart units, 6×r, r ≤ 5 − rank;
    /// [`FingerCase::blocked_directions`]): the feasible subspace is their complement, and
    /// a ray is bent along them so that the finger can follow it (see [`finger_ray`]).
    blocked: Option<DMatrix<f64>>,
}

impl<'a> FingerCase<'a> {
    fn new(grasp: &'a SpatialGrasp, finger: &'a SpatialFinger) -> Self {
        let n = finger.joints.len();
        let zero = vec![0.0; n];
        let kin = kinematics(finger, &zero);
        let frame = finger.contact_frame();
        let xc = frame.translation.vector;
        let f_w = frame.rotation * finger.contact.force;
        let g = grasp.gravity;
        // τ_s = J(x_c)ᵀ f_w − τ_g, τ_g = −Σ_l m_l J_l(p_l)ᵀ g (finger statics).
        let mut tau_s = jacobian(finger, &kin, &xc, n).transpose() * f_w;
        for (l, j) in finger.joints.iter().enumerate() {
            if j.mass != 0.0 {
                tau_s += jacobian(finger, &kin, &kin.coms[l], l).transpose() * (g * j.mass);
            }
        }
        let reach = kin
            .origins
            .iter()
            .map(|o| (kin.tip - o).norm())
            .fold(finger.tip.radius, f64::max)
            .max(1e-300);
        let torque_scale = tau_s
            .amax()
            .max(finger.contact.force.norm() * reach)
            .max(1e-300);
        // dU_k/dt = ∇U_k·q̇ = f_w·J q̇ = f_w·(v + ω × (x_c − o)), v = R ẋ, ω = R θ̇ at ε = 0.
        let rbo = grasp.object.pose.rotation.to_rotation_matrix().into_inner();
        let arm = xc - grasp.object.pose.translation.vector;
        let force = rbo.transpose() * f_w;
        let moment = rbo.transpose() * arm.cross(&f_w);
        let wrench = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        FingerCase {
            grasp,
            finger,
            surface: surface_of(grasp, finger),
            radius: finger.tip.radius,
            rolling: finger.contact.model == ContactModel::Rolling,
            tau_s,
            normal_force: -finger.contact.force.x,
            coms0: kin.coms,
            reach,
            torque_scale,
            rank: 5,
            wrench,
            blocked: None,
        }
    }

    fn n(&self) -> usize {
        self.finger.joints.len()
    }

    fn name(&self) -> &str {
        &self.finger.name
    }

    /// U_k(q_d) relative to q_d = 0 (1.2).
    fn energy(&self, q: &[f64], kin: &Kinematics) -> f64 {
        let n = self.n();
        let s = &self.finger.stiffness;
        let mut u = 0.0;
        for i in 0..n {
            u += self.tau_s[i] * q[i];
            for k in 0..n {
                u += 0.5 * q[i] * s[(i, k)] * q[k];
            }
        }
        for (l, j) in self.finger.joints.iter().enumerate() {
            u -= j.mass * self.grasp.gravity.dot(&(kin.coms[l] - self.coms0[l]));
        }
        u
    }

    /// ∇_q U_k.
    fn energy_gradient(&self, q: &[f64], kin: &Kinematics) -> DVector<f64> {
        let qv = DVector::from_column_slice(q);
        let mut g = &self.tau_s + &self.finger.stiffness * qv;
        for (l, j) in self.finger.joints.iter().enumerate() {
            if j.mass != 0.0 {
                g -= jacobian(self.finger, kin, &kin.coms[l], l).transpose()
                    * (self.grasp.gravity * j.mass);
            }
        }
        g
    }

    /// The closure c = tip centre − g_o(ε)·w(s) (1.4).
    fn closure(&self, kin: &Kinematics, sp: &SurfacePoint, m: &ObjectMotion) -> Vector3<f64> {
        kin.tip - m.point(&(sp.y + sp.n * self.radius))
    }

    fn err(&self, what: impl std::fmt::Display) -> GraspError {
        GraspError::Invalid(format!(
            "spatial verifier: finger '{}': {what}",
            self.finger.name
        ))
    }

    // --- sliding: Newton on the Lagrange system -----------------------------------------

    /// The scaled residual of `∇_q U − f_n J(c)ᵀ n_w = 0`, `c = 0` at u = (q, s, f_n).
    fn sliding_residual(&self, u: &DVector<f64>, m: &ObjectMotion) -> DVector<f64> {
        let n = self.n();
        let q = &u.as_slice()[..n];
        let s = Vector2::new(u[n], u[n + 1]);
        let kin = kinematics(self.finger, q);
        let sp = self.surface.at(&s);
        let nw = m.rotation * sp.n;
        let stat = self.energy_gradient(q, &kin)
            - jacobian(self.finger, &kin, &kin.tip, n).transpose() * (nw * u[n + 2]);
        let c = self.closure(&kin, &sp, m);
        let mut r = DVector::zeros(n + 3);
        for i in 0..n {
            r[i] = stat[i] / self.torque_scale;
        }
        for i in 0..3 {
            r[n + i] = c[i] / self.reach;
        }
        r
    }

    /// Per-unknown scales of u = (q, s, f_n).
    fn unknown_scales(&self) -> DVector<f64> {
        let n = self.n();
        DVector::from_fn(n + 3, |i, _| {
            if i < n {
                match self.finger.joints[i].kind {
                    JointKind::Revolute => 1.0,
                    JointKind::Prismatic => self.reach,
                }
            } else if i < n + 2 {
                self.reach
            } else {
                self.torque_scale / self.reach
            }
        })
    }

    /// The sliding finger's stationary point at the object motion `m`, from `start`.
    fn sliding_solve(
        &self,
        start: &DVector<f64>,
        m: &ObjectMotion,
        opts: &VerifyOptions,
        at: &Vector6<f64>,
    ) -> Result<DVector<f64>> {
        let scales = self.unknown_scales();
        let mut u = start.clone();
        let mut r = self.sliding_residual(&u, m);
        let dim = u.len();
        for _ in 0..opts.max_iterations {
            if r.amax() < opts.newton_tolerance {
                return Ok(u);
            }
            let mut jac = DMatrix::zeros(dim, dim);
            for c in 0..dim {
                let h = 1e-7 * scales[c];
                let mut up = u.clone();
                up[c] += h;
                let mut um = u.clone();
                um[c] -= h;
                let d = (self.sliding_residual(&up, m) - self.sliding_residual(&um, m)) / (2.0 * h);
                jac.set_column(c, &d);
            }
            let Some(step) = jac.clone().lu().solve(&r) else {
                return Err(self.err(format!(
                    "the Lagrange system of the sliding closure is singular at ε = {:?}",
                    at.as_slice()
                )));
            };
            // Backtracking: a full step that does not lower the residual is halved (up to
            // 30 times), so the solve stays on the branch continued from ε = 0.
            let mut scale = 1.0;
            let mut next = &u - &step;
            let mut rn = self.sliding_residual(&next, m);
            while !(rn.amax() < r.amax()) && scale > 1e-9 {
                scale *= 0.5;
                next = &u - &step * scale;
                rn = self.sliding_residual(&next, m);
            }
            if !(rn.amax() < r.amax()) {
                if r.amax() < 1e3 * opts.newton_tolerance {
                    return Ok(u);
                }
                break;
            }
            u = next;
            r = rn;
        }
        if r.amax() < 1e3 * opts.newton_tolerance {
            return Ok(u);
        }
        Err(self.err(format!(
            "Newton on the sliding closure did not converge at ε = {:?} (scaled residual \
             {:.3e}): the finger's stationary point moves too fast with the object, e.g. \
             near a kinematic singularity (the spatial model §5.9)",
            at.as_slice(),
            r.amax()
        )))
    }

    /// The Lagrangian value U + μ·c, μ = −f_n n_w.
    fn sliding_energy(&self, u: &DVector<f64>, m: &ObjectMotion) -> (f64, f64) {
        let n = self.n();
        let q = &u.as_slice()[..n];
        let kin = kinematics(self.finger, q);
        let sp = self.surface.at(&Vector2::new(u[n], u[n + 1]));
        let c = self.closure(&kin, &sp, m);
        let nw = m.rotation * sp.n;
        (self.energy(q, &kin) - u[n + 2] * nw.dot(&c), c.norm())
    }

    // --- rolling: the ray ODE ------------------------------------------------------------

    /// The constraint system Y ẏ = b at y = (q, s) for the object motion m: closure rate
    /// (3 rows) and no-slip (2 rows, 1.5). Returns (Y, b, closure residual).
    fn rolling_system(
        &self,
        y: &DVector<f64>,
        m: &ObjectMotion,
    ) -> (DMatrix<f64>, DVector<f64>, Vector3<f64>) {
        let n = self.n();
        let q = &y.as_slice()[..n];
        let kin = kinematics(self.finger, q);
        let sp = self.surface.at(&Vector2::new(y[n], y[n + 1]));
        let xc = m.point(&sp.y);
        // T(s): the projection of the contact's t₁ onto the tangent plane at n(s).
        let t0 = self.surface.tangent.column(0).into_owned();
        let t1 = (t0 - sp.n * sp.n.dot(&t0)).normalize();
        let t2 = sp.n.cross(&t1);
        let tw = Matrix3x2::from_columns(&[m.rotation * t1, m.rotation * t2]);
        let dw = (sp.dy + sp.dn * self.radius) * -1.0;
        let mut a = DMatrix::zeros(5, n + 2);
        a.view_mut((0, 0), (3, n))
            .copy_from(&jacobian(self.finger, &kin, &kin.tip, n));
        a.view_mut((0, n), (3, 2)).copy_from(&(m.rotation * dw));
        a.view_mut((3, 0), (2, n))
            .copy_from(&(tw.transpose() * jacobian(self.finger, &kin, &xc, n)));
        let mut b = DVector::zeros(5);
        let cw = m.point(&(sp.y + sp.n * self.radius));
        b.fixed_rows_mut::<3>(0).copy_from(&m.point_velocity(&cw));
        b.fixed_rows_mut::<2>(3)
            .copy_from(&(tw.transpose() * m.point_velocity(&xc)));
        let c = kin.tip - cw;
        (a, b, c)
    }

    /// Pseudo-inverse solve of Y with column equilibration; returns (ẏ, condition number,
    /// relative residual). `free` adds the free motion `(I − Y⁺Y) N₀ η`; `bend` (5×r: the
    /// constraint rates of the finger's blocked object directions, columns of b) adds r
    /// unknowns w, the object's rate along those directions, so that the system reads
    /// `[Y  −bend] (ẏ, w) = b` and ẏ comes back followed by w.
    fn rolling_velocity(
        &self,
        y: &DVector<f64>,
        m: &ObjectMotion,
        free: Option<(&DMatrix<f64>, &DVector<f64>)>,
        bend: Option<&DMatrix<f64>>,
    ) -> (DVector<f64>, f64, f64) {
        let (y_mat, b, _) = self.rolling_system(y, m);
        let (a, extra) = match bend {
            None => (y_mat, 0),
            Some(e) => {
                let mut a = DMatrix::zeros(5, y_mat.ncols() + e.ncols());
                a.columns_mut(0, y_mat.ncols()).copy_from(&y_mat);
                a.columns_mut(y_mat.ncols(), e.ncols()).copy_from(&(-e));
                (a, e.ncols())
            }
        };
        let cols = a.ncols();
        let (scaled, norms) = equilibrated(&a);
        let Some(svd) = svd_of(scaled.clone(), true, true) else {
            return (DVector::zeros(cols), f64::INFINITY, f64::INFINITY);
        };
        let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
        sv.sort_by(|x, y| y.total_cmp(x));
        let smax = sv.first().copied().unwrap_or(0.0);
        // The rank found at ε = 0 (structural: blocked directions keep it), its smallest
        // singular value the conditioning; each bend column adds one.
        let kept = sv
            .get((self.rank + extra).max(1) - 1)
            .copied()
            .unwrap_or(0.0);
        let cond = if kept > 0.0 {
            smax / kept
        } else {
            f64::INFINITY
        };
        let tol = smax * RANK_TOLERANCE;
        let Ok(z) = svd.solve(&b, tol) else {
            return (DVector::zeros(cols), f64::INFINITY, f64::INFINITY);
        };
        // Relative to the speed of the object's points near the finger (b itself is ~0 for
        // a spin about the line through the contacts).
        let speed = b.norm() + m.velocity.norm() + m.omega.norm() * self.reach;
        let residual = (&scaled * &z - &b).norm() / speed.max(1e-300);
        let mut v = z.component_div(&norms);
        if let Some((n0, eta)) = free {
            // N(t) = (I − A⁺A) N₀ in the equilibrated coordinates (N₀ moves the finger only).
            let mut k = DVector::zeros(cols);
            k.rows_mut(0, n0.nrows()).copy_from(&(n0 * eta));
            let Ok(p) = svd.solve(&(&scaled * &k), tol) else {
                return (DVector::zeros(cols), f64::INFINITY, f64::INFINITY);
            };
            v += (k - p).component_div(&norms);
        }
        (v, cond, residual)
    }

    /// The object directions the finger blocks at the initial state y₀ (chart units, 6×r,
    /// orthonormal in the scaled rates Σ⁻¹ε̇): the row space of (I − Y Y⁺) B Σ, the rates
    /// whose constraint rates leave the range of Y (§5.7). None when Y has full row rank
    /// or no object motion leaves its range.
    fn blocked_directions(
        &self,
        y0: &DVector<f64>,
        grasp: &SpatialGrasp,
        sigma: &Vector6<f64>,
    ) -> Result<Option<DMatrix<f64>>> {
        if self.rank >= 5 {
            return Ok(None);
        }
        let not_finite = || self.err("its rolling constraints at ε = 0 are not finite");
        let m0 = ObjectMotion::along(grasp, &Vector6::zeros(), &Vector6::zeros());
        let (a, _, _) = self.rolling_system(y0, &m0);
        let svd = svd_of(equilibrated(&a).0, true, false).ok_or_else(not_finite)?;
        let u = svd.u.as_ref().ok_or_else(not_finite)?;
        let smax = svd.singular_values.max();
        // I − Y Y⁺: the identity less the range's columns of U (U may be thin).
        let mut proj = DMatrix::identity(5, 5);
        for (i, sv) in svd.singular_values.iter().enumerate() {
            if *sv > RANK_TOLERANCE * smax {
                proj -= u.column(i) * u.column(i).transpose();
            }
        }
        let b = rate_matrix(self, y0, grasp, sigma);
        let m = svd_of(&proj * &b, false, true).ok_or_else(not_finite)?;
        let vt = m.v_t.as_ref().ok_or_else(not_finite)?;
        // Relative to the rates themselves: below 1e-8 of B's largest entry is round-off.
        let scale = b.amax().max(1e-300);
        let keep: Vec<usize> = (0..m.singular_values.len())
            .filter(|&i| m.singular_values[i] > 1e-8 * scale)
            .collect();
        if keep.is_empty() {
            return Ok(None);
        }
        Ok(Some(DMatrix::from_fn(6, keep.len(), |r, c| {
            vt[(keep[c], r)] * sigma[r]
        })))
    }

    /// Newton (minimum norm) on the closure at ε = 0: the consistent initial state.
    fn initial_rolling_state(
        &self,
        grasp: &SpatialGrasp,
        opts: &VerifyOptions,
    ) -> Result<DVector<f64>> {
        let n = self.n();
        let m = ObjectMotion::along(grasp, &Vector6::zeros(), &Vector6::zeros());
        let mut y = DVector::zeros(n + 2);
        for _ in 0..opts.max_iterations {
            let (a, _, c) = self.rolling_system(&y, &m);
            if c.amax() / self.reach < opts.newton_tolerance {
                return Ok(y);
            }
            let cy = a.rows(0, 3).into_owned();
            let Some(Ok(step)) = svd_of(cy, true, true).map(|d| d.solve(&c, 1e-14)) else {
                break;
            };
            y -= step;
        }
        Err(self.err("the fingertip centre could not be put on the offset surface at ε = 0"))
    }

    /// ker Y at the initial state in equilibrated coordinates (None when Y has full column
    /// rank), and Y's condition number; errors on a near-singular Y.
    fn free_basis(&self, y0: &DVector<f64>, grasp: &SpatialGrasp) -> Result<Option<DMatrix<f64>>> {
        let cols = self.n() + 2;
        if cols <= self.rank {
            return Ok(None);
        }
        let m = ObjectMotion::along(grasp, &Vector6::zeros(), &Vector6::zeros());
        let (a, _, _) = self.rolling_system(y0, &m);
        let (scaled, _) = equilibrated(&a);
        // ker Y: the eigenvectors of YᵀY of its cols − rank smallest eigenvalues.
        let Some(eig) = symmetric_eigen_of(scaled.transpose() * &scaled) else {
            return Err(self.err("the free motion at ε = 0 could not be computed (YᵀY not finite)"));
        };
        let mut idx: Vec<usize> = (0..cols).collect();
        idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        Ok(Some(DMatrix::from_fn(cols, cols - self.rank, |r, c| {
            eig.eigenvectors[(r, idx[c])]
        })))
    }
}

/// Below this ratio to the largest singular value a singular value of a finger's
/// column-equilibrated constraint Jacobian counts as zero: the rank of Y at ε = 0, the
/// blocked directions (§5.7). Structural zeros (planar fingers in 3-D) are at rounding
/// level, ~1e-16.
const RANK_TOLERANCE: f64 = 1e-9;

/// A matrix with its columns scaled to unit norm, and the norms.
fn equilibrated(a: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let norms = DVector::from_fn(a.ncols(), |c, _| a.column(c).norm().max(1e-300));
    let scaled = DMatrix::from_fn(a.nrows(), a.ncols(), |r, c| a[(r, c)] / norms[c]);
    (scaled, norms)
}

/// The number of singular values above `RANK_TOLERANCE` of the largest; None when the
/// SVD fails ([`svd_of`]).
fn rank_of(a: &DMatrix<f64>) -> Option<usize> {
    let sv = svd_of(a.clone(), false, false)?.singular_values;
    let top = sv.max();
    Some(sv.iter().filter(|&&v| v > RANK_TOLERANCE * top).count())
}

/// Sweeps after which nalgebra's iterative decompositions give up (they converge in
/// tens on these small matrices).
const DECOMPOSITION_ITERATIONS: usize = 10_000;

/// nalgebra's SVD, bounded: None for a matrix holding NaN or infinity, or when it does
/// not converge (its plain `svd` iterates forever on such a matrix, e.g. a grasp at
/// 1e300 m whose products overflow).
fn svd_of(m: DMatrix<f64>, u: bool, v: bool) -> Option<nalgebra::SVD<f64, Dyn, Dyn>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    m.try_svd(u, v, f64::EPSILON, DECOMPOSITION_ITERATIONS)
}

/// nalgebra's symmetric eigen-decomposition, bounded as [`svd_of`].
fn symmetric_eigen_of(m: DMatrix<f64>) -> Option<nalgebra::SymmetricEigen<f64, Dyn>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    m.try_symmetric_eigen(f64::EPSILON, DECOMPOSITION_ITERATIONS)
}

/// The finger's energies along one ray: e(0) and e(±h_i), i = 0 (largest) .. levels.
struct RayEnergies {
    zero: f64,
    plus: Vec<f64>,
    minus: Vec<f64>,
}

/// The running maxima of closure residual and condition number.
#[derive(Default)]
struct Health {
    closure: f64,
    condition: f64,
}

/// Integrates (rolling) or solves (sliding) finger `case` along ε(t) = t·dir + t²·curve,
/// bent within the directions a rolling finger blocks (`FingerCase::blocked`, below) with
/// the energy corrected for the bend: the samples are those of dᵀH_k d either way.
#[allow(clippy::too_many_arguments)]
fn finger_ray(
    case: &FingerCase<'_>,
    start: &DVector<f64>,
    dir: &Vector6<f64>,
    curve: &Vector6<f64>,
    free: Option<(&DMatrix<f64>, &DVector<f64>)>,
    steps: &[f64],
    opts: &VerifyOptions,
    health: &mut Health,
) -> Result<RayEnergies> {
    let grasp = case.grasp;
    let n = case.n();
    let at = |t: f64| (dir * t + curve * (t * t), dir + curve * (2.0 * t));
    let zero_motion = ObjectMotion::along(grasp, &Vector6::zeros(), dir);
    let mut out = RayEnergies {
        zero: 0.0,
        plus: vec![0.0; steps.len()],
        minus: vec![0.0; steps.len()],
    };
    if !case.rolling {
        let (e0, c0) = case.sliding_energy(start, &zero_motion);
        out.zero = e0;
        health.closure = nan_max(health.closure, c0);
        for sign in [1.0, -1.0] {
            let mut u = start.clone();
            for (i, h) in steps.iter().enumerate().rev() {
                let (eps, rate) = at(sign * h);
                let m = ObjectMotion::along(grasp, &eps, &rate);
                u = case.sliding_solve(&u, &m, opts, &eps)?;
                let (e, c) = case.sliding_energy(&u, &m);
                health.closure = nan_max(health.closure, c);
                if sign > 0.0 {
                    out.plus[i] = e;
                } else {
                    out.minus[i] = e;
                }
            }
        }
        return Ok(out);
    }
    let kin0 = kinematics(case.finger, &start.as_slice()[..n]);
    out.zero = case.energy(&start.as_slice()[..n], &kin0);
    // A finger that blocks object directions (a planar finger in space) may not follow the
    // straight ray beyond first order: its free rolling combined with the ray can leave the
    // range of Y at O(t). The ray is then bent within the blocked directions B: ε(t) =
    // t·dir + t²·curve + B z(t), ż = w solved with ẏ, z(0) = ż(0) = 0. Along this admissible
    // path with the same initial velocity ë(0) = dᵀH_k d + G_k·B z̈(0) (§1.6, §5.2), so
    // G_k·B z(t) = ½t² G_k·B z̈(0) + O(t³) is subtracted from the energy samples.
    let bend = case.blocked.as_ref();
    let r = bend.map_or(0, |b| b.ncols());
    let pose = |t: f64, y: &DVector<f64>| -> Vector6<f64> {
        let mut eps = dir * t + curve * (t * t);
        if let Some(b) = bend {
            eps += b * y.rows(n + 2, r);
        }
        eps
    };
    let smallest = steps.last().copied().unwrap_or(opts.step);
    let delta = smallest / opts.ode_substeps as f64;
    let rhs = |t: f64, y: &DVector<f64>, health: &mut Health| -> Result<DVector<f64>> {
        let eps = pose(t, y);
        let rate = dir + curve * (2.0 * t);
        let m = ObjectMotion::along(grasp, &eps, &rate);
        let columns = bend.map(|b| {
            let mut e = DMatrix::zeros(5, r);
            for j in 0..r {
                let mj = ObjectMotion::along(
                    grasp,
                    &eps,
                    &Vector6::from_iterator(b.column(j).iter().copied()),
                );
                e.set_column(j, &case.rolling_system(y, &mj).1);
            }
            e
        });
        let (v, cond, residual) = case.rolling_velocity(y, &m, free, columns.as_ref());
        health.condition = nan_max(health.condition, cond);
        if !(cond <= opts.max_condition) {
            return Err(case.err(format!(
                "the rolling constraints are near-singular at ε = {:?} (condition number \
                 {cond:.3e} > {:.1e}): the ray runs into a kinematic singularity \
                 (the spatial model §5.9); try smaller --steps",
                eps.as_slice(),
                opts.max_condition
            )));
        }
        if !(residual <= 1e-8) {
            return Err(case.err(format!(
                "the finger cannot follow the object along the ray at ε = {:?} (relative \
                 residual {residual:.3e} of its rolling constraints): the direction is not \
                 traversable",
                eps.as_slice()
            )));
        }
        Ok(v)
    };
    let mut initial = DVector::zeros(n + 2 + r);
    initial.rows_mut(0, n + 2).copy_from(&start.rows(0, n + 2));
    for sign in [1.0, -1.0] {
        let mut y = initial.clone();
        let mut t = 0.0;
        let dt = sign * delta;
        for (i, h) in steps.iter().enumerate().rev() {
            let count = (h / delta).round() as usize;
            let done = (t / dt).round() as usize;
            for _ in done..count {
                let k1 = rhs(t, &y, health)?;
                let k2 = rhs(t + 0.5 * dt, &(&y + &k1 * (0.5 * dt)), health)?;
                let k3 = rhs(t + 0.5 * dt, &(&y + &k2 * (0.5 * dt)), health)?;
                let k4 = rhs(t + dt, &(&y + &k3 * dt), health)?;
                y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
                t += dt;
            }
            let q = &y.as_slice()[..n];
            let kin = kinematics(case.finger, q);
            let eps = pose(t, &y);
            let m = ObjectMotion::along(grasp, &eps, &(dir + curve * (2.0 * t)));
            let sp = case.surface.at(&Vector2::new(y[n], y[n + 1]));
            let c = case.closure(&kin, &sp, &m).norm();
            health.closure = nan_max(health.closure, c);
            if !(c <= 1e-9 * case.reach) {
                return Err(case.err(format!(
                    "the integrated path left the closure by {c:.3e} m at ε = {:?}",
                    eps.as_slice()
                )));
            }
            let bent = eps - dir * t - curve * (t * t);
            let e = case.energy(q, &kin) - bend_correction(case, &bent);
            if sign > 0.0 {
                out.plus[i] = e;
            } else {
                out.minus[i] = e;
            }
        }
    }
    Ok(out)
}

/// G_k·(ε(t) − t·dir − t²·curve): the first-order energy of the bend (see [`finger_ray`]).
fn bend_correction(case: &FingerCase<'_>, bent: &Vector6<f64>) -> f64 {
    #[cfg(test)]
    if tests::UNCORRECTED_BENDS.with(|c| c.get()) {
        return 0.0;
    }
    case.wrench.dot(bent)
}

/// The second and first derivatives along a ray by Richardson: ((d²e, err), (de, err)).
fn derivatives(e: &RayEnergies, steps: &[f64]) -> ((f64, f64), (f64, f64)) {
    let second: Vec<Vec<f64>> = steps
        .iter()
        .enumerate()
        .map(|(i, h)| vec![(e.plus[i] - 2.0 * e.zero + e.minus[i]) / (h * h)])
        .collect();
    let first: Vec<Vec<f64>> = steps
        .iter()
        .enumerate()
        .map(|(i, h)| vec![(e.plus[i] - e.minus[i]) / (2.0 * h)])
        .collect();
    let s = extrapolate(&second);
    let f = extrapolate(&first);
    (
        (s.value.first().copied().unwrap_or(f64::NAN), s.error),
        (f.value.first().copied().unwrap_or(f64::NAN), f.error),
    )
}

/// The object's weight along a ray: −m_o gᵀ R_bo (x + (R(θ) − I) c_o).
fn object_energy(grasp: &SpatialGrasp, eps: &Vector6<f64>) -> f64 {
    let o = &grasp.object;
    let rbo = o.pose.rotation.to_rotation_matrix().into_inner();
    let r = Rotation3::new(Vector3::new(eps[3], eps[4], eps[5])).into_inner();
    let moved = Vector3::new(eps[0], eps[1], eps[2]) + (r - Matrix3::identity()) * o.com;
    -o.mass * grasp.gravity.dot(&(rbo * moved))
}

/// B Σ: the constraint rates b of a rolling finger at the state y at ε = 0 per unit scaled
/// object rate (b is linear in the rate), 5×6.
fn rate_matrix(
    case: &FingerCase<'_>,
    y: &DVector<f64>,
    grasp: &SpatialGrasp,
    sigma: &Vector6<f64>,
) -> DMatrix<f64> {
    let mut b = DMatrix::zeros(5, 6);
    for c in 0..6 {
        let mut rate = Vector6::zeros();
        rate[c] = sigma[c];
        let m = ObjectMotion::along(grasp, &Vector6::zeros(), &rate);
        b.set_column(c, &case.rolling_system(y, &m).1);
    }
    b
}

/// The feasible subspace (scaled displacement, orthonormal columns 6×p): the complement
/// of every rolling finger's blocked directions ([`FingerCase::blocked`]).
fn feasible_basis(cases: &[FingerCase<'_>], sigma: &Vector6<f64>) -> Result<DMatrix<f64>> {
    let mut gram = Matrix6::<f64>::zeros();
    for b in cases.iter().filter_map(|c| c.blocked.as_ref()) {
        for col in b.column_iter() {
            let v = Vector6::from_iterator(col.iter().zip(sigma.iter()).map(|(x, s)| x / s));
            gram += v * v.transpose();
        }
    }
    if gram == Matrix6::zeros() {
        return Ok(DMatrix::identity(6, 6));
    }
    let Some(eig) = symmetric_eigen_of(DMatrix::from_column_slice(6, 6, gram.as_slice())) else {
        return Err(GraspError::Invalid(
            "spatial verifier: the blocked directions are not finite".into(),
        ));
    };
    // Unit blocked directions: a direction is feasible when no finger's sees it at more
    // than 1e-6 (singular value) of a unit vector.
    let keep: Vec<usize> = (0..6).filter(|&i| eig.eigenvalues[i] <= 1e-12).collect();
    Ok(DMatrix::from_fn(6, keep.len(), |r, c| {
        eig.eigenvectors[(r, keep[c])]
    }))
}

/// The first and second derivatives at t = 0 of the grasp's energy (1.2) along the path
/// ε(t) = t·d + t²·c of the chart (chart units: m and rad per unit t), every finger kept on
/// its constraints as in [`exact`] (sliding: Newton on the closure; rolling: the no-slip
/// constraint integrated along the path), differenced with the steps of `options`
/// (t = `step`, halved `levels` times) and extrapolated: `(ė(0), ë(0))`.
///
/// Along any admissible path `ë(0) = żᵀ W ż + G·ε̈(0)` with ε̈(0) = 2c: only the initial
/// velocity enters the second-order form (the spatial model, §1.6, §5.2), which a straight
/// and a curved path with the same d show. Only grasps whose rolling fingers have neither
/// free motion nor blocked directions (n = 3 joints, Y of full rank): an error otherwise.
///
/// ```
/// use graspstab_core::spatial::{model::*, verify::{energy_derivatives_along, VerifyOptions}};
/// use graspstab_core::{ContactModel, JointKind};
/// use nalgebra::{Isometry3, Vector3, Vector6};
/// // One sliding finger of three prismatic joints pressing on a sphere with 2 N.
/// let joint = |axis| SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), axis, 0.0);
/// let joints = vec![joint(Vector3::x_axis()), joint(Vector3::y_axis()), joint(Vector3::z_axis())];
/// let tip = SphereTip::new(Vector3::zeros(), 0.005, Vector3::x_axis());
/// let mut f = SpatialFinger::new("f", Isometry3::translation(-0.015, 0.0, 0.0), joints, tip,
///     SpatialContact::new(ContactModel::Sliding, [-2.0, 0.0, 0.0]));
/// f.stiffness *= 2000.0;
/// let object = SpatialObject::new(0.0, Isometry3::identity()).with_shape(SolidShape::Sphere { radius: 0.01 });
/// let grasp = SpatialGrasp::new([0.0; 3], object, vec![f]);
/// let d = Vector6::new(1e-3, 0.0, 0.0, 0.0, 0.0, 0.0);
/// let (first, _) = energy_derivatives_along(&grasp, &d, &Vector6::zeros(), &VerifyOptions::default()).unwrap();
/// // G along d: the finger pushes the object along +x with 2 N, ė = −2 N × 1 mm.
/// assert!((first + 2e-3).abs() < 1e-9);
/// ```
pub fn energy_derivatives_along(
    grasp: &SpatialGrasp,
    d: &Vector6<f64>,
    c: &Vector6<f64>,
    options: &VerifyOptions,
) -> Result<(f64, f64)> {
    super::validate(grasp)?;
    let steps: Vec<f64> = (0..options.levels.clamp(2, 12))
        .map(|i| options.step / f64::from(1u32 << i))
        .collect();
    let length = grasp.length.unwrap_or_else(|| default_length(grasp));
    let sigma = Vector6::new(length, length, length, 1.0, 1.0, 1.0);
    let (cases, starts) = prepare(grasp, options, &sigma)?;
    let mut health = Health::default();
    let mut total = RayEnergies {
        zero: 0.0,
        plus: steps
            .iter()
            .map(|h| object_energy(grasp, &(d * *h + c * (h * h))))
            .collect(),
        minus: steps
            .iter()
            .map(|h| object_energy(grasp, &(d * -*h + c * (h * h))))
            .collect(),
    };
    for (case, start) in cases.iter().zip(&starts) {
        if case.rolling && (case.rank < 5 || case.n() + 2 > 5) {
            return Err(case.err(
                "energy_derivatives_along needs rolling fingers of full rank and no free \
                 motion (3 joints)",
            ));
        }
        let e = finger_ray(case, start, d, c, None, &steps, options, &mut health)?;
        total.zero += e.zero;
        for i in 0..steps.len() {
            total.plus[i] += e.plus[i];
            total.minus[i] += e.minus[i];
        }
    }
    let ((second, _), (first, _)) = derivatives(&total, &steps);
    Ok((first, second))
}

/// The fingers and their consistent states at ε = 0 (the rank of each rolling finger's Y).
fn prepare<'a>(
    grasp: &'a SpatialGrasp,
    opts: &VerifyOptions,
    sigma: &Vector6<f64>,
) -> Result<(Vec<FingerCase<'a>>, Vec<DVector<f64>>)> {
    let mut cases: Vec<FingerCase<'_>> = grasp
        .fingers
        .iter()
        .map(|f| FingerCase::new(grasp, f))
        .collect();
    let mut starts = Vec::with_capacity(cases.len());
    for case in cases.iter_mut() {
        let start = if case.rolling {
            let y0 = case.initial_rolling_state(grasp, opts)?;
            let m = ObjectMotion::along(grasp, &Vector6::zeros(), &Vector6::zeros());
            let Some(rank) = rank_of(&equilibrated(&case.rolling_system(&y0, &m).0).0) else {
                return Err(case.err("its rolling constraints at ε = 0 are not finite"));
            };
            case.rank = rank;
            case.blocked = case.blocked_directions(&y0, grasp, sigma)?;
            y0
        } else {
            let mut u = DVector::zeros(case.n() + 3);
            u[case.n() + 2] = case.normal_force;
            let m = ObjectMotion::along(grasp, &Vector6::zeros(), &Vector6::zeros());
            case.sliding_solve(&u, &m, opts, &Vector6::zeros())?
        };
        starts.push(start);
    }
    Ok((cases, starts))
}

/// Each retry after a failed solve or integration divides the first step by this.
const STEP_RETRY_FACTOR: f64 = 4.0;

fn exact_with_length(
    grasp: &SpatialGrasp,
    opts: &VerifyOptions,
    length: f64,
) -> Result<ExactSpatial> {
    let mut options = *opts;
    let mut best: Option<ExactSpatial> = None;
    let mut failure = None;
    for _ in 0..=opts.step_retries {
        match exact_at_step(grasp, &options, length) {
            Ok(e) => {
                let better = best
                    .as_ref()
                    .is_none_or(|b| e.stiffness_error_estimate < b.stiffness_error_estimate);
                let done = e.stiffness_error_estimate <= opts.target_relative_error;
                if better {
                    best = Some(e);
                }
                if done {
                    break;
                }
            }
            // A smaller step that fails keeps the best result so far; with none, retry.
            Err(e @ GraspError::Invalid(_)) => {
                if best.is_some() {
                    break;
                }
                failure = Some(e);
            }
            Err(e) => return Err(e),
        }
        options.step /= STEP_RETRY_FACTOR;
    }
    match (best, failure) {
        (Some(b), _) => Ok(b),
        (None, Some(e)) => Err(e),
        (None, None) => Err(GraspError::Invalid(
            "spatial verifier: no step was tried".into(),
        )),
    }
}

fn exact_at_step(grasp: &SpatialGrasp, opts: &VerifyOptions, length: f64) -> Result<ExactSpatial> {
    super::validate(grasp)?;
    let valid = opts.step > 0.0
        && opts.step <= 0.1
        && (2..=12).contains(&opts.levels)
        && (1..=64).contains(&opts.ode_substeps)
        && length > 0.0
        && length.is_finite();
    if !valid {
        return Err(GraspError::Invalid(format!(
            "spatial verifier: step must be in (0, 0.1], levels in 2..=12, ode_substeps in \
             1..=64 and the length L > 0 (got {}, {}, {}, L = {length})",
            opts.step, opts.levels, opts.ode_substeps
        )));
    }
    let sigma = Vector6::new(length, length, length, 1.0, 1.0, 1.0);
    let steps: Vec<f64> = (0..opts.levels)
        .map(|i| opts.step / f64::from(1u32 << i))
        .collect();
    let (cases, starts) = prepare(grasp, opts, &sigma)?;
    let basis = feasible_basis(&cases, &sigma)?;
    let p = basis.ncols();
    let free: Vec<Option<DMatrix<f64>>> = cases
        .iter()
        .zip(&starts)
        .map(|(c, y0)| {
            if c.rolling {
                c.free_basis(y0, grasp)
            } else {
                Ok(None)
            }
        })
        .collect::<Result<_>>()?;
    // Rays: the basis columns and their pairwise sums (scaled displacement).
    let mut rays: Vec<(usize, usize)> = (0..p).map(|i| (i, i)).collect();
    for i in 0..p {
        for j in i + 1..p {
            rays.push((i, j));
        }
    }
    let mut health = Health::default();
    let mut error = 0.0;
    let fcount = cases.len();
    // Per finger: Q(ray) = rayᵀ Hs ray, and the first derivatives along the basis.
    let mut q = vec![DMatrix::<f64>::zeros(p, p); fcount + 1];
    let mut g = vec![DVector::<f64>::zeros(p); fcount + 1];
    for &(i, j) in &rays {
        let ds = if i == j {
            basis.column(i).into_owned()
        } else {
            basis.column(i) + basis.column(j)
        };
        let ds = Vector6::from_column_slice(ds.as_slice());
        let dir = ds.component_mul(&sigma);
        // The object's weight.
        let eo = RayEnergies {
            zero: 0.0,
            plus: steps
                .iter()
                .map(|h| object_energy(grasp, &(dir * *h)))
                .collect(),
            minus: steps
                .iter()
                .map(|h| object_energy(grasp, &(dir * -*h)))
                .collect(),
        };
        let ((so, eso), (fo, _)) = derivatives(&eo, &steps);
        q[fcount][(i, j)] = so;
        error += eso;
        if i == j {
            g[fcount][i] = fo;
        }
        for (k, case) in cases.iter().enumerate() {
            let (second, err, first) = match &free[k] {
                None => {
                    let e = finger_ray(
                        case,
                        &starts[k],
                        &dir,
                        &Vector6::zeros(),
                        None,
                        &steps,
                        opts,
                        &mut health,
                    )?;
                    let ((s, es), (f, _)) = derivatives(&e, &steps);
                    (s, es, f)
                }
                Some(n0) => stationary_over_free_motion(
                    case,
                    &starts[k],
                    &dir,
                    n0,
                    &steps,
                    opts,
                    &mut health,
                )?,
            };
            q[k][(i, j)] = second;
            error += err;
            if i == j {
                g[k][i] = first;
            }
        }
    }
    // Polarisation: Q(f_i + f_j) = Q_ii + Q_jj + 2 Q_ij.
    for qk in q.iter_mut() {
        for i in 0..p {
            for j in i + 1..p {
                let v = 0.5 * (qk[(i, j)] - qk[(i, i)] - qk[(j, j)]);
                qk[(i, j)] = v;
                qk[(j, i)] = v;
            }
        }
    }
    // Back to chart units: H = Σ⁻¹ F Q Fᵀ Σ⁻¹, G = Σ⁻¹ F g.
    let inv = Matrix6::from_diagonal(&sigma.map(|s| 1.0 / s));
    let to_h = |qk: &DMatrix<f64>| -> Matrix6<f64> {
        let full = &basis * qk * basis.transpose();
        inv * Matrix6::from_fn(|r, c| full[(r, c)]) * inv
    };
    let to_g = |gk: &DVector<f64>| -> Vector6<f64> {
        let full = &basis * gk;
        inv * Vector6::from_column_slice(full.as_slice())
    };
    let object_stiffness = to_h(&q[fcount]);
    let object_wrench = to_g(&g[fcount]);
    let mut stiffness = object_stiffness;
    let mut wrench = object_wrench;
    let mut fingers = Vec::with_capacity(fcount);
    for (k, case) in cases.iter().enumerate() {
        let hk = to_h(&q[k]);
        let gk = to_g(&g[k]);
        stiffness += hk;
        wrench += gk;
        fingers.push(ExactSpatialFinger {
            name: case.name().to_string(),
            wrench: gk,
            stiffness: hk,
            joint_torques: case.tau_s.clone(),
        });
    }
    let total: DMatrix<f64> = q.iter().fold(DMatrix::zeros(p, p), |a, b| a + b);
    let scale = total.amax();
    let out = ExactSpatial {
        wrench,
        stiffness,
        object_wrench,
        object_stiffness,
        fingers,
        length,
        feasible_basis: basis,
        stiffness_error_estimate: if scale > 0.0 { error / scale } else { error },
        max_closure_residual: health.closure,
        max_condition: health.condition,
        first_step: opts.step,
    };
    if !(out
        .stiffness
        .iter()
        .chain(out.wrench.iter())
        .all(|v| v.is_finite()))
    {
        return Err(GraspError::Invalid(
            "spatial verifier: the differences are not finite".into(),
        ));
    }
    Ok(out)
}

/// A rolling finger with free motion (n > 3): the second derivative along the ray is a
/// quadratic a + 2bᵀη + ηᵀCη in the free velocity η (in the equilibrated ker Y basis N₀);
/// it is sampled at η = 0, ±e_i, e_i + e_j and its stationary value a − bᵀC⁻¹b returned,
/// with the first derivative (independent of η at finger equilibrium).
fn stationary_over_free_motion(
    case: &FingerCase<'_>,
    start: &DVector<f64>,
    dir: &Vector6<f64>,
    n0: &DMatrix<f64>,
    steps: &[f64],
    opts: &VerifyOptions,
    health: &mut Health,
) -> Result<(f64, f64, f64)> {
    let m = n0.ncols();
    let sample = |eta: DVector<f64>, health: &mut Health| -> Result<(f64, f64, f64)> {
        let e = finger_ray(
            case,
            start,
            dir,
            &Vector6::zeros(),
            Some((n0, &eta)),
            steps,
            opts,
            health,
        )?;
        let ((s, es), (f, _)) = derivatives(&e, steps);
        Ok((s, es, f))
    };
    let unit = |i: usize| DVector::from_fn(m, |r, _| if r == i { 1.0 } else { 0.0 });
    let (a, mut err, first) = sample(DVector::zeros(m), health)?;
    let mut b = DVector::zeros(m);
    let mut c = DMatrix::zeros(m, m);
    for i in 0..m {
        let (p, ep, _) = sample(unit(i), health)?;
        let (n, en, _) = sample(-unit(i), health)?;
        err += ep + en;
        c[(i, i)] = 0.5 * (p + n) - a;
        b[i] = 0.25 * (p - n);
    }
    for i in 0..m {
        for j in i + 1..m {
            let (v, ev, _) = sample(unit(i) + unit(j), health)?;
            err += ev;
            let cij = 0.5 * (v - a - 2.0 * b[i] - 2.0 * b[j] - c[(i, i)] - c[(j, j)]);
            c[(i, j)] = cij;
            c[(j, i)] = cij;
        }
    }
    let Some(x) = c.clone().lu().solve(&b) else {
        return Err(case.err(
            "the second-order energy of the finger's free motion is singular (the finger is \
             on its stability boundary)",
        ));
    };
    Ok((a - b.dot(&x), err, first))
}

#[cfg(test)]
mod tests {
    use super::super::model::SolidShape;
    use super::*;

    thread_local! {
        /// Leaves the bent rays' energy samples uncorrected (to show the correction is
        /// needed).
        pub(super) static UNCORRECTED_BENDS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }

    /// Example 1 embedded with gravity [0, −9.8, −3] m/s², balanced with a 10 N grip.
    fn tilted_example_1() -> SpatialGrasp {
        let planar = crate::examples::yamada_example(1, 0.5).unwrap();
        let mut g = super::super::embed::embed(&planar, None).unwrap();
        g.gravity = Vector3::new(0.0, -9.8, -3.0);
        super::super::forces::balance(&mut g, 10.0).unwrap();
        g
    }

    #[test]
    fn bent_rays_need_the_wrench_correction() {
        // Example 1 embedded (planar rolling fingers: z and θ_y blocked), gravity tilted out
        // of the plane so that the contacts carry tangential forces across it: G_k has
        // components along the bends.
        let g = tilted_example_1();
        let analysis = super::super::analyse(&g, &crate::analysis::Options::default()).unwrap();
        let opts = VerifyOptions::default();
        let corrected = comparison_of(&g, &analysis, &exact(&g, &opts).unwrap()).unwrap();
        UNCORRECTED_BENDS.with(|c| c.set(true));
        let uncorrected = exact(&g, &opts);
        UNCORRECTED_BENDS.with(|c| c.set(false));
        let uncorrected = comparison_of(&g, &analysis, &uncorrected.unwrap()).unwrap();
        assert!(
            corrected.largest_relative_diff < 1e-8,
            "{}",
            corrected.largest_relative_diff
        );
        assert!(
            uncorrected.largest_relative_diff > 1e-3,
            "{}",
            uncorrected.largest_relative_diff
        );
    }

    #[test]
    fn the_force_wrench_is_the_measured_first_derivative() {
        // G_k from the contact force (used along bends) against the energy's measured first
        // derivative along the feasible directions.
        let g = tilted_example_1();
        let e = exact(&g, &VerifyOptions::default()).unwrap();
        let f = &e.feasible_basis;
        let sigma = Vector6::new(e.length, e.length, e.length, 1.0, 1.0, 1.0);
        for (finger, measured) in g.fingers.iter().zip(&e.fingers) {
            let case = FingerCase::new(&g, finger);
            // Compare along each feasible (scaled) direction: Gᵀ Σ f.
            for c in 0..f.ncols() {
                let d = Vector6::from_iterator(f.column(c).iter().copied()).component_mul(&sigma);
                let (a, b) = (case.wrench.dot(&d), measured.wrench.dot(&d));
                assert!((a - b).abs() < 1e-8 * case.wrench.norm(), "{a} {b}");
            }
        }
    }

    #[test]
    fn surface_charts_have_their_derivatives() {
        let shapes = [
            SurfaceKind::Quadric(quadric_weights(&SolidShape::Ellipsoid {
                semi_axes: Vector3::new(0.03, 0.02, 0.015),
            })),
            SurfaceKind::Quadric(quadric_weights(&SolidShape::Cylinder {
                radius: 0.02,
                length: None,
            })),
        ];
        for kind in shapes {
            let w = match &kind {
                SurfaceKind::Quadric(w) => *w,
                SurfaceKind::Patch(_) => unreachable!(),
            };
            let p = Vector3::new(0.01, 0.012, 0.004);
            let origin = p / p.dot(&w.component_mul(&p)).sqrt();
            let n = w.component_mul(&origin).normalize();
            let surface = Surface {
                kind,
                origin,
                tangent: tangent_basis(&n, &Vector3::z()),
            };
            let s = Vector2::new(1e-3, -2e-3);
            let at = surface.at(&s);
            assert!((at.y.dot(&w.component_mul(&at.y)) - 1.0).abs() < 1e-14);
            for c in 0..2 {
                let mut ds = Vector2::zeros();
                ds[c] = 1e-6;
                let (p, m) = (surface.at(&(s + ds)), surface.at(&(s - ds)));
                let dy = (p.y - m.y) / 2e-6;
                let dn = (p.n - m.n) / 2e-6;
                assert!((dy - at.dy.column(c)).norm() < 1e-8, "{dy} {}", at.dy);
                assert!((dn - at.dn.column(c)).norm() < 1e-6 * dn.norm().max(1.0));
            }
        }
    }
}
