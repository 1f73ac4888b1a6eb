//! Why the spatial margin is what it is: the smallest scaled eigenvalue on the feasible
//! subspace split into object gravity and, per finger, the six parts of the spatial model
//! §1.7's table.
//!
//! Along the margin's direction u (D-scaled, in F), ξ = D u, each finger follows with its
//! stationary internal motion v = (ξ, ẏ), ẏ = −Y⁺Eξ + Nη* (eq 1.8), and
//! `vᵀ W v = ξᵀ H_k ξ` exactly. W (eq 1.7) is a sum of matrices, so `vᵀ W v` splits into:
//!
//! * `joint_springs`: q̇ᵀ S q̇;
//! * `link_gravity`: q̇ᵀ S_g q̇, S_g the Hessian of the links' weight;
//! * `contact_force_finger`: q̇ᵀ (μ·∂²c_f/∂q²) q̇: the contact force through the finger
//!   kinematics;
//! * `contact_force_object`: the εε and εs blocks of −μ·∂²(g_o w): the contact force
//!   through the object's motion;
//! * `contact_curvature`: the ss block, −f_n K_o(I + rK_o) in orthonormal surface
//!   coordinates;
//! * `rolling`: vᵀ sym(Σλ∂A) v, the no-slip (tangential force) term;
//!
//! and the margin is `ξᵀ H_go ξ` (`object_gravity`) plus the fingers' totals. Each part
//! is computed from its own matrix, so their sum equalling the margin is a check.
//!
//! ```
//! use graspstab_core::spatial::{analyse, why::why};
//! use graspstab_core::analysis::Options;
//! # use graspstab_core::spatial::model::*;
//! # use graspstab_core::{ContactModel, JointKind};
//! # use nalgebra::{Isometry3, Vector3, Unit};
//! // A pointed finger of three prismatic joints pressing down on a sphere, under gravity.
//! let joint = |a: Vector3<f64>| SpatialJoint::new(JointKind::Prismatic, Isometry3::identity(), Unit::new_normalize(a), 0.0);
//! let tip = SphereTip::new(Vector3::zeros(), 0.0, -Vector3::z_axis());
//! let contact = SpatialContact::new(ContactModel::Rolling, [-1.0, 0.0, 0.0]);
//! let finger = SpatialFinger::new("f", Isometry3::translation(0.0, 0.0, 0.01),
//!     vec![joint(Vector3::x()), joint(Vector3::y()), joint(Vector3::z())], tip, contact);
//! let object = SpatialObject::new(0.0, Isometry3::identity()).with_shape(SolidShape::Sphere { radius: 0.01 });
//! let grasp = SpatialGrasp::new([0.0; 3], object, vec![finger]);
//! let options = Options::default();
//! let w = why(&grasp, &options).unwrap();
//! assert!((w.total() - w.margin).abs() <= 1e-9 * w.margin.abs().max(1.0));
//! ```

use nalgebra::{DVector, Vector6};

use super::analysis::SpatialEvaluator;
use super::finger::Part;
use super::model::SpatialGrasp;
use crate::analysis::{Options, Terms};
use crate::error::{GraspError, Result};

/// One finger's parts of ξᵀ H_k ξ (N/m along the margin's direction).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialFingerParts {
    /// q̇ᵀ S q̇: the joint springs.
    pub joint_springs: f64,
    /// The links' weight.
    pub link_gravity: f64,
    /// The contact force through the finger kinematics.
    pub contact_force_finger: f64,
    /// The contact force through the object motion.
    pub contact_force_object: f64,
    /// The contact curvature (the surface coordinates' block).
    pub contact_curvature: f64,
    /// The rolling (no-slip) term sym(Σλ∂A).
    pub rolling: f64,
}

impl SpatialFingerParts {
    /// The finger's whole contribution ξᵀ H_k ξ.
    pub fn total(&self) -> f64 {
        self.joint_springs
            + self.link_gravity
            + self.contact_force_finger
            + self.contact_force_object
            + self.contact_curvature
            + self.rolling
    }
}

/// The breakdown of the spatial margin.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialWhy {
    /// The smallest scaled eigenvalue on F (N/m).
    pub margin: f64,
    /// Its unit direction u, D-scaled.
    pub direction: Vector6<f64>,
    /// ξ = D u (m, rad).
    pub displacement: Vector6<f64>,
    /// ξᵀ H_go ξ: the object's weight.
    pub object_gravity: f64,
    /// Per finger, in the grasp's order.
    pub fingers: Vec<SpatialFingerParts>,
}

impl SpatialWhy {
    /// The sum of the parts (equal to the margin up to round-off).
    pub fn total(&self) -> f64 {
        self.object_gravity + self.fingers.iter().map(|f| f.total()).sum::<f64>()
    }
}

/// [`SpatialWhy`] of `grasp` analysed with `options`. An error where the analysis fails,
/// or when the object is held rigidly (no feasible direction, no margin to explain).
pub fn why(grasp: &SpatialGrasp, options: &Options) -> Result<SpatialWhy> {
    let mut ev = SpatialEvaluator::new(*options);
    let a = ev.evaluate(grasp)?.clone();
    let u = *a.scaled_eigenvectors.first().ok_or_else(|| {
        GraspError::Invalid("the object is held rigidly: no feasible direction, no margin".into())
    })?;
    let l = a.length;
    let xi = Vector6::new(u[0], u[1], u[2], u[3] / l, u[4] / l, u[5] / l);
    let object_gravity = (xi.transpose() * a.object_stiffness * xi)[(0, 0)];
    let (models, reductions) = ev.parts();
    let full = options.terms == Terms::Full;
    let mut fingers = Vec::with_capacity(models.len());
    for (model, red) in models.iter().zip(reductions) {
        let n = model.n();
        let ydot = &red.response * DVector::from_column_slice(xi.as_slice());
        let qd = ydot.rows(0, n).into_owned();
        let sd = ydot.rows(n, 2).into_owned();
        let quad = |m: &nalgebra::DMatrix<f64>, v: &DVector<f64>| (v.transpose() * m * v)[(0, 0)];
        let mut parts = SpatialFingerParts {
            joint_springs: quad(&model.stiffness, &qd),
            ..SpatialFingerParts::default()
        };
        if full {
            parts.link_gravity = quad(&model.q_hessian(Part::LinkGravity), &qd);
            parts.contact_force_finger = quad(&model.q_hessian(Part::FingerContact), &qd);
            let ho = model.object_hessian();
            let mut es = DVector::zeros(8);
            es.rows_mut(0, 6)
                .copy_from(&DVector::from_column_slice(xi.as_slice()));
            let mut only_s = DVector::zeros(8);
            only_s.rows_mut(6, 2).copy_from(&sd);
            es.rows_mut(6, 2).copy_from(&sd);
            let curvature = quad(&ho, &only_s);
            parts.contact_curvature = curvature;
            parts.contact_force_object = quad(&ho, &es) - curvature;
            if model.rolling {
                let mut v = DVector::zeros(model.m());
                v.rows_mut(0, 6)
                    .copy_from(&DVector::from_column_slice(xi.as_slice()));
                v.rows_mut(6, n + 2).copy_from(&ydot);
                parts.rolling = quad(&model.system().rolling, &v);
            }
        }
        fingers.push(parts);
    }
    Ok(SpatialWhy {
        margin: a.margin(),
        direction: u,
        displacement: xi,
        object_gravity,
        fingers,
    })
}
