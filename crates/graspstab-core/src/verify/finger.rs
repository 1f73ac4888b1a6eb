//! One finger's exact energy, its contact closure (eq 12) and the constrained stationary
//! point that defines the reduced finger energy U_k*(ε) (eqs 21, 23, 29-31).
//!
//! Unknowns are `x = (q_d, α)`: the joint displacements and the free contact parameters
//! (α_o with α_f = −α_o for rolling; α_o, α_f for sliding). They are scaled,
//! `x = scale ⊙ y`, so that every component of `y` is dimensionless and the energy varies
//! on a scale of order one in each (prismatic joints by the finger's length, arc lengths
//! by the shorter of the finger's length and 1/(|κ_o| + |κ_f|)), which keeps the
//! finite-difference steps uniform.
//! The stationary point is found by Newton's method on the Lagrange system
//! `∇_y U − J_cᵀ λ = 0, c(y) = 0`, with all derivatives taken by finite differences of the
//! exact energy and closure (no closed-form derivative of the paper is used).

use nalgebra::{Cholesky, DMatrix, DVector, SymmetricEigen, Vector2, Vector3};

use super::motion::Motion;
use super::richardson::derivative;
use crate::error::{GraspError, Result};
use crate::model::{ContactModel, Finger, JointKind};
use crate::se2::Pose;

/// Step of the 4-point first-derivative stencil inside Newton (scaled units).
const GRADIENT_STEP: f64 = 1e-3;
/// Step of the second-difference Hessian inside Newton (scaled units).
const HESSIAN_STEP: f64 = 1e-4;
/// Largest step of the extrapolated derivatives at the initial point (scaled units).
const EXTRAPOLATION_STEP: f64 = 1e-2;
/// Levels of the extrapolated derivatives at the initial point.
const EXTRAPOLATION_LEVELS: usize = 7;
/// Largest first Newton step (scaled units) of a solve from a neighbouring point.
const MAX_FIRST_STEP: f64 = 0.1;
/// Below this size (scaled units) a Newton step is rounding-level and is not required to
/// contract.
const CONTRACTION_FLOOR: f64 = 1e-9;
/// How often a failed Newton solve is retried along a halved path (continuation).
const MAX_BISECTIONS: usize = 12;

/// The Newton tolerances for one constrained stationary point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tolerances {
    /// Closure residual (translation divided by the finger length, and angle).
    pub closure: f64,
    /// Stationarity residual relative to the joint-torque scale.
    pub stationarity: f64,
    /// Newton iterations per solve.
    pub max_iterations: usize,
}

/// A constrained stationary point of the finger energy at one object displacement ε.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Stationary {
    /// Scaled unknowns y.
    pub y: DVector<f64>,
    /// Lagrange multipliers of the (scaled) closure.
    pub lambda: Vector3<f64>,
    /// U_k(q_d) − U_k(0) at the point.
    pub energy_change: f64,
    /// |c|_∞ of the scaled closure.
    pub closure: f64,
    /// |∇U − J_cᵀ λ|_∞ relative to the joint-torque scale.
    pub stationarity: f64,
}

/// The finger stability condition computed from the exact energy (see
/// [`FingerModel::condition`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ManifoldCondition {
    /// Eigenvalues (ascending) in orthonormal tangent coordinates; empty for a point.
    pub eigenvalues: Vec<f64>,
    /// For three joints: the Hessian over the free contact parameters (1×1 or 2×2).
    pub in_contact_parameters: Option<DMatrix<f64>>,
}

fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    0.5 * (m + m.transpose())
}

/// The exact model of one finger in contact with the object.
#[derive(Clone, Debug)]
pub(crate) struct FingerModel<'a> {
    finger: &'a Finger,
    n: usize,
    free: usize,
    kappa_o: f64,
    kappa_f: f64,
    /// ᵒA_Lok = Σ_bo⁻¹ Σ_Lfk(0) A_r(π): the object contact frame, fixed in the object.
    object_contact: Pose,
    gravity: Vector2<f64>,
    /// The link frames Σ_kl at q_d = 0 in the base frame (eq 3).
    link_frames: Vec<Pose>,
    /// The same frames seen from Σ_Lfk at q_d = 0.
    link_frames_in_contact: Vec<Pose>,
    /// The link centres of mass at q_d = 0 in the base frame (eq 9).
    coms_at_zero: Vec<Vector2<f64>>,
    scale: DVector<f64>,
    length: f64,
    /// The body twists of Σ_Lfk per unit joint displacement, as columns (3×n).
    pub jacobian: DMatrix<f64>,
    /// τ_g = ∂U_g/∂q_d at 0.
    pub gravity_torque: DVector<f64>,
    /// τ_s = Jᵀ w − τ_g: the spring torques at the initial point.
    pub joint_torques: DVector<f64>,
    /// q_c = S⁻¹ τ_s.
    pub spring_preload: DVector<f64>,
    /// U_k at the initial point (absolute: spring energy plus link gravity energy).
    pub energy_at_zero: f64,
    /// The multipliers at ε = 0, where y = 0 is the solution by construction.
    pub lambda_at_zero: Vector3<f64>,
    /// |∇U − J_cᵀ λ|_∞ / |∇U|_∞ at ε = 0: how stationary the initial point is.
    pub stationarity_at_zero: f64,
    gradient_scale: f64,
}

impl<'a> FingerModel<'a> {
    /// Builds the model: forward kinematics at q_d = 0, the preload that makes the finger
    /// exert its contact force there (τ_s from numerically differentiated twists and gravity
    /// energy), and the multipliers at the initial point.
    pub fn new(finger: &'a Finger, object_pose: Pose, gravity: Vector2<f64>) -> Result<Self> {
        let n = finger.joints.len();
        let free = match finger.contact.model {
            ContactModel::Rolling => 1,
            ContactModel::Sliding => 2,
        };
        let mut frame = finger.base;
        let mut origins = vec![frame.translation()];
        let mut link_frames = Vec::with_capacity(n);
        let mut coms_at_zero = Vec::with_capacity(n);
        for joint in &finger.joints {
            frame = frame * joint.transform(0.0);
            origins.push(frame.translation());
            link_frames.push(frame);
            coms_at_zero.push(frame.transform_point(&joint.com));
        }
        let contact = frame * finger.tip.contact_frame();
        let to_contact = contact.inverse();
        let link_frames_in_contact = link_frames.iter().map(|f| to_contact * *f).collect();
        let length = origins
            .iter()
            .map(|p| (p - contact.translation()).norm())
            .fold(1e-3_f64, f64::max);
        // Arc lengths turn the contact frames by κα: on curved surfaces the energy varies
        // on the scale 1/(|κ_o| + |κ_f|), which may be much shorter than the finger.
        let kappa = finger.contact.object_curvature.abs() + finger.tip.curvature().abs();
        let arc_scale = length.min(1.0 / kappa.max(f64::MIN_POSITIVE));
        let mut scale = DVector::from_element(n + free, arc_scale);
        for (l, joint) in finger.joints.iter().enumerate() {
            scale[l] = match joint.kind {
                JointKind::Revolute => 1.0,
                JointKind::Prismatic => length,
            };
        }
        let mut model = FingerModel {
            finger,
            n,
            free,
            kappa_o: finger.contact.object_curvature,
            kappa_f: finger.tip.curvature(),
            object_contact: object_pose.inverse()
                * contact
                * Pose::rotation_of(std::f64::consts::PI),
            gravity,
            link_frames,
            link_frames_in_contact,
            coms_at_zero,
            scale,
            length,
            jacobian: DMatrix::zeros(3, n),
            gravity_torque: DVector::zeros(n),
            joint_torques: DVector::zeros(n),
            spring_preload: DVector::zeros(n),
            energy_at_zero: 0.0,
            lambda_at_zero: Vector3::zeros(),
            stationarity_at_zero: 0.0,
            gradient_scale: 1.0,
        };
        model.preload()?;
        model.initial_multipliers()?;
        Ok(model)
    }

    /// The finger's name, for errors.
    pub fn name(&self) -> &str {
        &self.finger.name
    }

    /// Number of scaled unknowns (joints plus free contact parameters).
    pub fn unknowns(&self) -> usize {
        self.n + self.free
    }

    /// τ_s, q_c, the twist Jacobian and U_k(0), all from definitions.
    fn preload(&mut self) -> Result<()> {
        let n = self.n;
        let f = self.finger.contact.force;
        let w = Vector3::new(f.x, f.y, 0.0);
        for l in 0..n {
            let h0 = EXTRAPOLATION_STEP * self.scale[l];
            let mut q = vec![0.0; n];
            let twist = derivative(
                |h| {
                    q[l] = h;
                    let moved = self.finger_motion(&q).0;
                    vec![moved.translation.x, moved.translation.y, moved.angle]
                },
                h0,
                EXTRAPOLATION_LEVELS,
            );
            let mut q = vec![0.0; n];
            let torque = derivative(
                |h| {
                    q[l] = h;
                    vec![self.finger_motion(&q).1]
                },
                h0,
                EXTRAPOLATION_LEVELS,
            );
            let column: [f64; 3] = twist.entries("the twist Jacobian")?;
            for (r, v) in column.into_iter().enumerate() {
                self.jacobian[(r, l)] = v;
            }
            let [torque] = torque.entries("the gravity torque")?;
            self.gravity_torque[l] = torque;
        }
        self.joint_torques = self.jacobian.transpose() * w - &self.gravity_torque;
        let chol = Cholesky::new(self.finger.stiffness.clone()).ok_or_else(|| {
            GraspError::StiffnessNotSpd {
                finger: self.finger.name.clone(),
                reason: "the Cholesky factorisation failed".into(),
            }
        })?;
        self.spring_preload = chol.solve(&self.joint_torques);
        let gravity0: f64 = self
            .finger
            .joints
            .iter()
            .zip(&self.coms_at_zero)
            .map(|(j, p)| -j.mass * p.dot(&self.gravity))
            .sum();
        self.energy_at_zero = 0.5 * self.spring_preload.dot(&self.joint_torques) + gravity0;
        Ok(())
    }

    /// The motion of Σ_Lfk caused by the joint displacements `q` (unscaled), in Σ_Lfk at
    /// q_d = 0, and the links' gravity energy change U_g(q_d) − U_g(0) (eqs 3, 8, 9).
    ///
    /// With `F_l` the link frames at q_d = 0, the displaced chain (eq 3) is
    /// `Σ_kl(q_d) = G_1 ⋯ G_l F_l` with `G_l = F_l M(q_dl) F_l⁻¹` (M = A_r or A_t(q u₁),
    /// eqs 4, 5); every factor is a small motion, composed without cancellation.
    fn finger_motion(&self, q: &[f64]) -> (Motion, f64) {
        let mut in_base = Motion::IDENTITY;
        let mut in_contact = Motion::IDENTITY;
        let mut gravity_energy = 0.0;
        let frames = self.link_frames.iter().zip(&self.link_frames_in_contact);
        for (l, (joint, (frame, frame_c))) in self.finger.joints.iter().zip(frames).enumerate() {
            let dq = q.get(l).copied().unwrap_or(0.0);
            let (g_base, g_contact) = match joint.kind {
                JointKind::Revolute => (
                    Motion::rotation_about(frame, dq),
                    Motion::rotation_about(frame_c, dq),
                ),
                JointKind::Prismatic => (
                    Motion::translation_along(frame, dq),
                    Motion::translation_along(frame_c, dq),
                ),
            };
            in_base = in_base.then(&g_base);
            in_contact = in_contact.then(&g_contact);
            if joint.mass != 0.0 {
                let moved = in_base.displacement_of(&self.coms_at_zero[l]);
                gravity_energy -= joint.mass * moved.dot(&self.gravity);
            }
        }
        (in_contact, gravity_energy)
    }

    /// The exact energy change U_k(q_d) − U_k(0) and the scaled closure residual `c` at
    /// scaled unknowns `y` and object displacement `eps`.
    ///
    /// Spring energy (eq 7): ½(q_c + q_d)ᵀ S (q_c + q_d) − ½ q_cᵀ S q_c = τ_sᵀ q_d + ½ q_dᵀ S q_d.
    /// Closure (eq 12): Σ_Lfk(q_d) A_C(κ_f, α_f) A_r(π) = Σ_bo A_t(x_o) A_r(ζ_o) ᵒA_Lok A_C(κ_o, α_o).
    /// With `Σ_Lfk(q_d) = Σ_Lfk(0) D_f` and `Σ_bo A_t A_r ᵒA_Lok = Σ_Lfk(0) A_r(π) D_o` the
    /// residual is the small motion `A_C(κ_o, α_o)⁻¹ D_o⁻¹ A_r(−π) D_f A_C(κ_f, α_f) A_r(π)`,
    /// as (x, y) divided by the finger length, and the angle.
    pub fn evaluate(&self, y: &[f64], eps: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let n = self.n;
        let q: Vec<f64> = (0..n)
            .map(|l| self.scale[l] * y.get(l).copied().unwrap_or(0.0))
            .collect();
        let (finger_motion, mut energy) = self.finger_motion(&q);
        let s = &self.finger.stiffness;
        for l in 0..n {
            let mut sq = 0.0;
            for (m, qm) in q.iter().enumerate() {
                sq += s[(l, m)] * qm;
            }
            energy += self.joint_torques[l] * q[l] + 0.5 * q[l] * sq;
        }
        let arc = |i: usize| self.scale[n + i] * y.get(n + i).copied().unwrap_or(0.0);
        let (alpha_o, alpha_f) = if self.free == 1 {
            (arc(0), -arc(0))
        } else {
            (arc(0), arc(1))
        };
        let object_motion = Motion::conjugated_object_motion(
            &self.object_contact,
            Vector2::new(eps.x, eps.y),
            eps.z,
        );
        let finger_side = finger_motion
            .then(&Motion::surface(self.kappa_f, alpha_f))
            .flipped();
        let rel = Motion::surface(self.kappa_o, alpha_o)
            .inverse()
            .then(&object_motion.inverse())
            .then(&finger_side);
        (
            energy,
            Vector3::new(
                rel.translation.x / self.length,
                rel.translation.y / self.length,
                rel.angle,
            ),
        )
    }

    /// L(y) = ΔU(y) − λᵀ c(y), the Lagrangian.
    fn lagrangian(&self, y: &[f64], eps: &Vector3<f64>, lambda: &Vector3<f64>) -> f64 {
        let (u, c) = self.evaluate(y, eps);
        u - lambda.dot(&c)
    }

    /// ∇_y U, J_c = ∂c/∂y (4-point central differences, O(h⁴)), c and ΔU at `y`.
    fn first_order(
        &self,
        y: &DVector<f64>,
        eps: &Vector3<f64>,
    ) -> (DVector<f64>, DMatrix<f64>, Vector3<f64>, f64) {
        let d = y.len();
        let (u0, c0) = self.evaluate(y.as_slice(), eps);
        let mut grad = DVector::zeros(d);
        let mut jac = DMatrix::zeros(3, d);
        let mut z = y.clone();
        let h = GRADIENT_STEP;
        for i in 0..d {
            let mut at = |t: f64| {
                z[i] = y[i] + t;
                self.evaluate(z.as_slice(), eps)
            };
            let (u1, c1) = at(h);
            let (um1, cm1) = at(-h);
            let (u2, c2) = at(2.0 * h);
            let (um2, cm2) = at(-2.0 * h);
            z[i] = y[i];
            grad[i] = (8.0 * (u1 - um1) - (u2 - um2)) / (12.0 * h);
            let col = (8.0 * (c1 - cm1) - (c2 - cm2)) / (12.0 * h);
            jac.set_column(i, &col);
        }
        (grad, jac, c0, u0)
    }

    /// ∇²_y L by central second differences.
    fn lagrangian_hessian(
        &self,
        y: &DVector<f64>,
        eps: &Vector3<f64>,
        lambda: &Vector3<f64>,
        h: f64,
    ) -> DMatrix<f64> {
        let d = y.len();
        let mut z = y.clone();
        let l0 = self.lagrangian(y.as_slice(), eps, lambda);
        let mut hess = DMatrix::zeros(d, d);
        for i in 0..d {
            z[i] = y[i] + h;
            let p = self.lagrangian(z.as_slice(), eps, lambda);
            z[i] = y[i] - h;
            let m = self.lagrangian(z.as_slice(), eps, lambda);
            z[i] = y[i];
            hess[(i, i)] = (p - 2.0 * l0 + m) / (h * h);
            for j in 0..i {
                let mut corner = |si: f64, sj: f64| {
                    z[i] = y[i] + si * h;
                    z[j] = y[j] + sj * h;
                    let v = self.lagrangian(z.as_slice(), eps, lambda);
                    z[i] = y[i];
                    z[j] = y[j];
                    v
                };
                let v = (corner(1.0, 1.0) - corner(1.0, -1.0) - corner(-1.0, 1.0)
                    + corner(-1.0, -1.0))
                    / (4.0 * h * h);
                hess[(i, j)] = v;
                hess[(j, i)] = v;
            }
        }
        hess
    }

    /// The multipliers at the initial point: least squares of `J_cᵀ λ = ∇U` (with
    /// extrapolated derivatives), and how well the initial point is stationary.
    fn initial_multipliers(&mut self) -> Result<()> {
        let zero = Vector3::zeros();
        let (grad, jac) = self.extrapolated_first_order(&zero)?;
        let a = &jac * jac.transpose();
        let chol = Cholesky::new(a.clone()).ok_or_else(|| GraspError::SingularJacobian {
            finger: self.finger.name.clone(),
            rcond: 0.0,
        })?;
        let eig = SymmetricEigen::new(a);
        let (lo, hi) = eig
            .eigenvalues
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let rcond = (lo / hi.max(f64::MIN_POSITIVE)).max(0.0).sqrt();
        if !(rcond > 1e-10) {
            return Err(GraspError::SingularJacobian {
                finger: self.finger.name.clone(),
                rcond,
            });
        }
        let lambda = chol.solve(&(&jac * &grad));
        self.lambda_at_zero = Vector3::new(lambda[0], lambda[1], lambda[2]);
        let residual = &grad - jac.transpose() * self.lambda_at_zero;
        self.gradient_scale = grad.amax().max(f64::MIN_POSITIVE);
        self.stationarity_at_zero = residual.amax() / self.gradient_scale;
        Ok(())
    }

    /// ∇_y U and J_c at y = 0, ε = 0 to near machine precision (extrapolated).
    fn extrapolated_first_order(&self, eps: &Vector3<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let d = self.unknowns();
        let mut grad = DVector::zeros(d);
        let mut jac = DMatrix::zeros(3, d);
        for i in 0..d {
            let mut y = vec![0.0; d];
            let e = derivative(
                |h| {
                    y[i] = h;
                    let (u, c) = self.evaluate(&y, eps);
                    vec![u, c.x, c.y, c.z]
                },
                EXTRAPOLATION_STEP,
                EXTRAPOLATION_LEVELS,
            );
            let [u, c0, c1, c2] = e.entries("the energy gradient and closure Jacobian")?;
            grad[i] = u;
            for (r, c) in [c0, c1, c2].into_iter().enumerate() {
                jac[(r, i)] = c;
            }
        }
        Ok((grad, jac))
    }

    /// The finger stability condition (eqs 21, 30) from the exact energy: the Hessian of
    /// U_k on the closure manifold at the initial point, (a) in orthonormal tangent
    /// coordinates of the unscaled unknowns (q_d, α) (rad, m) for any joint count, and
    /// (b) for three joints, in the free contact parameters themselves (the manifold
    /// parametrised by α as in eq 13: the paper's U^r_αα, 1×1 over α_o, or U_αα, 2×2 over
    /// (α_o, α_f)).
    ///
    /// Both are `Tᵀ ∇²L T` with T a basis of the tangent space of the closure (the
    /// initial point is stationary, so the constraint curvature enters through the
    /// multipliers of L = U − λᵀc).
    pub fn condition(&self) -> Result<ManifoldCondition> {
        let d = self.unknowns();
        if d <= 3 {
            return Ok(ManifoldCondition {
                eigenvalues: Vec::new(),
                in_contact_parameters: None,
            });
        }
        let zero = Vector3::zeros();
        let (_, jac_y) = self.extrapolated_first_order(&zero)?;
        // The Hessian of the Lagrangian, extrapolated over halving steps.
        let y0 = DVector::zeros(d);
        let levels: Vec<Vec<f64>> = (0..5)
            .map(|i| {
                let h = EXTRAPOLATION_STEP / f64::from(1u32 << i);
                self.lagrangian_hessian(&y0, &zero, &self.lambda_at_zero, h)
                    .as_slice()
                    .to_vec()
            })
            .collect();
        let hess_y =
            DMatrix::from_column_slice(d, d, &super::richardson::extrapolate(&levels).value);
        // Back to unscaled x = scale ⊙ y.
        let inv_scale = DMatrix::from_diagonal(&self.scale.map(|s| 1.0 / s));
        let hess_x = &inv_scale * hess_y * &inv_scale;
        let jac_x = jac_y * &inv_scale;

        // (a) Orthonormal tangent basis: the null space of the closure Jacobian.
        let eig = SymmetricEigen::new(jac_x.transpose() * &jac_x);
        let mut order: Vec<usize> = (0..d).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let tangent_dim = d - 3;
        let mut basis = DMatrix::zeros(d, tangent_dim);
        for (c, &k) in order.iter().take(tangent_dim).enumerate() {
            basis.set_column(c, &eig.eigenvectors.column(k));
        }
        let mut eigenvalues: Vec<f64> =
            SymmetricEigen::new(symmetric_part(&(basis.transpose() * &hess_x * &basis)))
                .eigenvalues
                .iter()
                .copied()
                .collect();
        eigenvalues.sort_by(f64::total_cmp);

        // (b) Three joints: T = [−J_q⁻¹ J_α; I], q_d following α through the closure.
        let in_contact_parameters = (self.n == 3)
            .then(|| {
                let j_q = jac_x.columns(0, 3).into_owned();
                let j_a = jac_x.columns(3, self.free).into_owned();
                let dq_da = j_q.lu().solve(&(-j_a))?;
                let mut t = DMatrix::zeros(d, self.free);
                t.view_mut((0, 0), (3, self.free)).copy_from(&dq_da);
                t.view_mut((3, 0), (self.free, self.free))
                    .fill_with_identity();
                Some(symmetric_part(&(t.transpose() * &hess_x * &t)))
            })
            .flatten();
        Ok(ManifoldCondition {
            eigenvalues,
            in_contact_parameters,
        })
    }

    /// Newton on the Lagrange system from `start`.
    fn newton(
        &self,
        eps: &Vector3<f64>,
        start: &Stationary,
        tol: &Tolerances,
    ) -> std::result::Result<Stationary, String> {
        let d = self.unknowns();
        let mut y = start.y.clone();
        let mut lambda = start.lambda;
        let mut last = (f64::INFINITY, f64::INFINITY);
        let mut previous_size = f64::INFINITY;
        for iteration in 0..tol.max_iterations.max(1) {
            let (grad, jac, c, u) = self.first_order(&y, eps);
            let residual = &grad - jac.transpose() * lambda;
            let closure = c.amax();
            let stationarity = residual.amax() / self.gradient_scale;
            if !(closure.is_finite() && stationarity.is_finite()) {
                return Err("the iteration produced a non-finite value".into());
            }
            last = (closure, stationarity);
            if closure <= tol.closure && stationarity <= tol.stationarity {
                // The Lagrangian value U − λᵀc equals U on the manifold and is stationary
                // in (y, λ): a closure residual c changes it only to second order, where
                // U alone would carry the first-order error λᵀc.
                return Ok(Stationary {
                    y,
                    lambda,
                    energy_change: u - lambda.dot(&c),
                    closure,
                    stationarity,
                });
            }
            let hess = self.lagrangian_hessian(&y, eps, &lambda, HESSIAN_STEP);
            let mut kkt = DMatrix::zeros(d + 3, d + 3);
            kkt.view_mut((0, 0), (d, d)).copy_from(&hess);
            kkt.view_mut((0, d), (d, 3)).copy_from(&(-jac.transpose()));
            kkt.view_mut((d, 0), (3, d)).copy_from(&jac);
            let mut rhs = DVector::zeros(d + 3);
            rhs.rows_mut(0, d).copy_from(&(-residual));
            rhs.rows_mut(d, 3).copy_from(&(-c));
            let Some(step) = kkt.lu().solve(&rhs) else {
                return Err("the Lagrange (KKT) matrix is singular".into());
            };
            // Stay on the branch that starts at ε = 0: a first step beyond the trust
            // radius or steps that stop shrinking mean Newton may be heading for another
            // stationary point; the caller then bisects the path instead.
            let size = step.rows(0, d).amax();
            if iteration == 0 && !(size <= MAX_FIRST_STEP) {
                return Err(format!(
                    "the first Newton step {size:.3e} exceeds the trust radius {MAX_FIRST_STEP}"
                ));
            }
            if iteration > 0 && size > CONTRACTION_FLOOR && !(size <= 0.5 * previous_size) {
                return Err(format!(
                    "Newton does not contract (step {size:.3e} after {previous_size:.3e})"
                ));
            }
            previous_size = size;
            y += step.rows(0, d);
            lambda += Vector3::new(step[d], step[d + 1], step[d + 2]);
        }
        Err(format!(
            "no convergence in {} iterations (closure residual {:.3e}, stationarity residual {:.3e})",
            tol.max_iterations, last.0, last.1
        ))
    }

    /// The starting point at ε = 0: y = 0 with the initial multipliers.
    pub fn initial(&self) -> Stationary {
        Stationary {
            y: DVector::zeros(self.unknowns()),
            lambda: self.lambda_at_zero,
            energy_change: 0.0,
            closure: 0.0,
            stationarity: self.stationarity_at_zero,
        }
    }

    /// The constrained stationary point at `eps`, by Newton from ε = 0 and, where that
    /// fails, by continuation along a halved path.
    pub fn stationary(&self, eps: &Vector3<f64>, tol: &Tolerances) -> Result<Stationary> {
        self.solve_along(&Vector3::zeros(), &self.initial(), eps, tol, 0)
    }

    fn solve_along(
        &self,
        from_eps: &Vector3<f64>,
        from: &Stationary,
        to: &Vector3<f64>,
        tol: &Tolerances,
        depth: usize,
    ) -> Result<Stationary> {
        match self.newton(to, from, tol) {
            Ok(s) => Ok(s),
            Err(reason) if depth >= MAX_BISECTIONS => Err(GraspError::NoConvergence {
                finger: self.finger.name.clone(),
                displacement: [to.x, to.y, to.z],
                reason,
            }),
            Err(_) => {
                let mid = 0.5 * (from_eps + to);
                let halfway = self.solve_along(from_eps, from, &mid, tol, depth + 1)?;
                self.solve_along(&mid, &halfway, to, tol, depth + 1)
            }
        }
    }
}
