//! Why the margin is what it is: the smallest scaled eigenvalue split into each finger's
//! and each kind of term's contribution.
//!
//! H is the Hessian of the grasp's energy after every finger's internal coordinates have
//! settled (eqs 25, 33 and their Schur-complement generalisation). Along an object
//! displacement ε each finger follows with joint motion q_d(ε) and contact parameters
//! α(ε) = Q_kᵀ ε (eqs 26, 34), and by the envelope property of the stationary reduction
//! εᵀ H_k ε is the second variation of the finger's *unreduced* energy along that motion
//! (eqs 19-20, (A4), (B6)), which is a sum of terms:
//!
//! * `joint_springs`: q_dᵀ S_k q_d (eq 7);
//! * `link_gravity`: q_dᵀ S_gk q_d (A4);
//! * `contact_force`: q_dᵀ S_Lfk q_d (B6): the contact force through the changing finger
//!   kinematics;
//! * `contact_curvature`: [ζ_o, α_o, α_f] S_κk [ζ_o, α_o, α_f]ᵀ (B6): the contact force
//!   through the rolling or sliding of the two curved surfaces and the object's turn,
//!   `(Lfk p_oᵀ f) ζ_o² + f_x (2 ζ_o (α_o + α_f) + κ_o (α_o + α_f)² − (κ_o + κ_f) α_f²)`;
//!
//! and εᵀ H ε = εᵀ H_go ε (`object_gravity`, eq 39) + Σ_k of the finger parts (eq 40).
//! Each part is computed from its own matrix, so their sum equalling εᵀ H ε is a check.
//!
//! [`why`] does this for the displacement of the smallest scaled eigenvalue
//! ([`super::margin`]): ε = D u with u its unit eigenvector in (x, y, L·ζ), so the parts
//! are in N/m and add up to the margin. It is computed on demand, never inside
//! [`super::Evaluator::evaluate`].
//!
//! ```
//! use graspstab_core::analysis::{analyse, why::why, Options};
//! let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! let options = Options::default();
//! let a = analyse(&g, &options).unwrap();
//! let w = why(&g, &a, &options).unwrap();
//! assert!((w.total() - a.margin()).abs() < 1e-9 * a.scaled_eigenvalues.amax());
//! // Example 1 tips over because the contact forces make the rotation soft:
//! let force: f64 = w.parts.fingers.iter().map(|f| f.contact_force + f.contact_curvature).sum();
//! assert!(force < 0.0 && w.parts.fingers.iter().all(|f| f.joint_springs > 0.0));
//! ```

use nalgebra::{DVector, Matrix3, Vector2, Vector3};

use super::finger::contact_matrix;
use super::general::analyse_finger_general;
use super::{FingerAnalysis, GraspAnalysis, Options, Terms};
use crate::error::Result;
use crate::model::{ContactModel, Finger, Grasp};
use crate::se2::Pose;

/// One finger's parts of εᵀ H_k ε (N/m for [`why`]'s displacement).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FingerParts {
    /// q_dᵀ S_k q_d: the joint springs.
    pub joint_springs: f64,
    /// q_dᵀ S_gk q_d: the links' weight (A4).
    pub link_gravity: f64,
    /// q_dᵀ S_Lfk q_d: the contact force through the finger kinematics (B6).
    pub contact_force: f64,
    /// The S_κk term of (B6): the contact force through the curvatures and the rolling or
    /// sliding of the contact.
    pub contact_curvature: f64,
}

impl FingerParts {
    /// The finger's whole contribution εᵀ H_k ε.
    pub fn total(&self) -> f64 {
        self.joint_springs + self.link_gravity + self.contact_force + self.contact_curvature
    }
}

/// The parts of εᵀ H ε along one object displacement ε.
#[derive(Clone, Debug, PartialEq)]
pub struct Breakdown {
    /// ε = (x_o, y_o, ζ_o) (m, m, rad).
    pub displacement: Vector3<f64>,
    /// εᵀ H_go ε: the object's weight (eq 39; nonzero when its centre of mass is off the
    /// object-frame origin).
    pub object_gravity: f64,
    /// Per finger, in the grasp's order.
    pub fingers: Vec<FingerParts>,
}

impl Breakdown {
    /// The sum of every part: εᵀ H ε.
    pub fn total(&self) -> f64 {
        self.object_gravity + self.fingers.iter().map(FingerParts::total).sum::<f64>()
    }
}

/// The breakdown of the stability margin: the smallest scaled eigenvalue, its direction
/// and the parts that add up to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Why {
    /// The smallest scaled eigenvalue (N/m): [`GraspAnalysis::margin`].
    pub margin: f64,
    /// Its unit eigenvector u in (x_o, y_o, L·ζ_o).
    pub direction: Vector3<f64>,
    /// The parts along ε = D u = (u_x, u_y, u_ζ / L).
    pub parts: Breakdown,
}

impl Why {
    /// The sum of the parts (equal to [`Why::margin`] up to round-off).
    pub fn total(&self) -> f64 {
        self.parts.total()
    }
}

/// [`Why`] for `analysis` of `grasp` made with `options` (the same `terms`).
///
/// Errors only where the analysis itself would fail (it re-runs the bordered system of
/// a finger that does not have three joints).
pub fn why(grasp: &Grasp, analysis: &GraspAnalysis, options: &Options) -> Result<Why> {
    let u = analysis.scaled_eigenvectors.column(0).into_owned();
    let displacement = Vector3::new(u.x, u.y, u.z / analysis.length);
    Ok(Why {
        margin: analysis.margin(),
        direction: u,
        parts: breakdown(grasp, analysis, options.terms, &displacement)?,
    })
}

/// The parts of εᵀ H ε along `displacement` ε for `analysis` of `grasp` (made with
/// `terms`).
///
/// ```
/// use graspstab_core::analysis::{analyse, why::breakdown, Options, Terms};
/// let g = graspstab_core::examples::yamada_example(2, 0.5).unwrap();
/// let a = analyse(&g, &Options::default()).unwrap();
/// let e = nalgebra::Vector3::new(0.3, -0.2, 0.9);
/// let b = breakdown(&g, &a, Terms::Full, &e).unwrap();
/// assert!((b.total() - e.dot(&(a.stiffness * e))).abs() < 1e-9 * a.stiffness.amax());
/// ```
pub fn breakdown(
    grasp: &Grasp,
    analysis: &GraspAnalysis,
    terms: Terms,
    displacement: &Vector3<f64>,
) -> Result<Breakdown> {
    let e = displacement;
    let fingers = grasp
        .fingers
        .iter()
        .zip(&analysis.fingers)
        .map(|(finger, fa)| finger_parts(finger, fa, grasp, terms, e))
        .collect::<Result<Vec<_>>>()?;
    Ok(Breakdown {
        displacement: *e,
        object_gravity: e.dot(&(analysis.object_stiffness * e)),
        fingers,
    })
}

/// The joint motion q_d and the contact parameters (α_o, α_f) of one finger following
/// the object displacement `e`.
fn finger_motion(
    finger: &Finger,
    fa: &FingerAnalysis,
    grasp: &Grasp,
    terms: Terms,
    e: &Vector3<f64>,
) -> Result<(DVector<f64>, Vector2<f64>)> {
    let n = finger.joints.len();
    if n == 3 {
        // α = Q_kᵀ ε (eqs 26, 34; the rolling α_f column is −α_o's), and the closure
        // (eq 13): Lfk J q_d = Lfk B_o ε + C α.
        let alpha = fa.dalpha_deps.transpose() * e;
        let c = contact_matrix(fa.object_curvature, fa.finger_curvature);
        let x = fa.object_in_contact * e + c * alpha;
        let q = fa.chain_inverse * x;
        return Ok((DVector::from_column_slice(q.as_slice()), alpha));
    }
    // Any other joint count: the response Y of the bordered system, y = (q_d, α) = Y ε.
    let mut scratch = FingerAnalysis::empty();
    let red = analyse_finger_general(
        finger,
        &grasp.object.pose,
        &grasp.gravity,
        terms,
        &mut scratch,
    )?;
    let y = &red.response * e;
    let q = y.rows(0, n).into_owned();
    let alpha = match finger.contact.model {
        ContactModel::Rolling => Vector2::new(y[n], -y[n]),
        ContactModel::Sliding => Vector2::new(y[n], y[n + 1]),
    };
    Ok((q, alpha))
}

fn finger_parts(
    finger: &Finger,
    fa: &FingerAnalysis,
    grasp: &Grasp,
    terms: Terms,
    e: &Vector3<f64>,
) -> Result<FingerParts> {
    let (q, alpha) = finger_motion(finger, fa, grasp, terms, e)?;
    let quad = |m: &nalgebra::DMatrix<f64>| q.dot(&(m * &q));
    let joint_springs = quad(&finger.stiffness);
    if terms == Terms::Structural {
        return Ok(FingerParts {
            joint_springs,
            ..FingerParts::default()
        });
    }
    Ok(FingerParts {
        joint_springs,
        link_gravity: quad(&fa.gravity_stiffness),
        contact_force: quad(&fa.contact_stiffness),
        contact_curvature: curvature_term(fa, &grasp.object.pose, e.z, &alpha),
    })
}

/// [ζ, α_o, α_f] S_κk [ζ, α_o, α_f]ᵀ with S_κk of (B6):
/// `(Lfk p_oᵀ f) e₁e₁ᵀ + f_x [[0, 1, 1], [1, κ_o, κ_o], [1, κ_o, −κ_f]]`.
fn curvature_term(fa: &FingerAnalysis, object_pose: &Pose, zeta: f64, alpha: &Vector2<f64>) -> f64 {
    let p_o = (fa.contact_frame.inverse() * *object_pose).translation();
    let f = fa.force;
    let s = Matrix3::new(
        p_o.dot(&f),
        f.x,
        f.x,
        f.x,
        f.x * fa.object_curvature,
        f.x * fa.object_curvature,
        f.x,
        f.x * fa.object_curvature,
        -f.x * fa.finger_curvature,
    );
    let v = Vector3::new(zeta, alpha.x, alpha.y);
    v.dot(&(s * v))
}
