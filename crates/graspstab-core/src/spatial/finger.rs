//! One spatial finger as a constrained system (the spatial model, §1.2–1.6): its kinematics,
//! energy (1.2), closure (1.4) and no-slip Pfaffian (1.5), their exact first and second
//! derivatives at the configuration in closed form (screw brackets for the chain, the
//! osculating quadric for the surface, §1.2, §1.7), and the reduction (1.8) of its
//! Lagrangian Hessian onto the object displacement. The same model is also written once
//! generic over the scalar type ([`Real`]); the tests differentiate it by dual numbers
//! and check the closed forms against it (no finite differences in either).
//!
//! Coordinates of finger k: z = (ε (6), q_d (n), s (2)), s the chart of the object's
//! osculating quadric at the contact ([`ContactPatch::chart`]).
//!
//! * closure `c(z) = c_f(q) − g_o(ε)·(y(s) + r n(s))` (3, world frame), multiplier μ: the
//!   normal force, `μ = −n nᵀ f_w` with f_w the object's force on the finger in the world
//!   frame;
//! * Pfaffian (rolling) `A(z) ż = T_wᵀ [v_f(x_c) − v_o(x_c)]` (2 rows, no ṡ column),
//!   multiplier λ: the tangential force, `λ = −T_wᵀ f_w`;
//! * `W = ∇²U + Σ μ_i ∇²c_i + sym(Σ λ_j ∂A_j/∂z)` (1.7), with `(∂A_j/∂z)[a, b] =
//!   ∂A_{j,b}/∂z_a`.
//!
//! With these multipliers the finger is in equilibrium in q and s by construction
//! (τ_s = Jᵀ f_w − τ_g), and G_k = (C_ε)ᵀ μ + (A_ε)ᵀ λ (envelope theorem).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector2, Vector3, Vector6};
#[cfg(test)]
use num_dual::{Derivative, Dual64};

use super::se3::{axis_rotation, Frame, Real};
#[cfg(test)]
use super::se3::{hat, left_jacobian, HyperDual64};
use super::surface::ContactPatch;
use crate::error::{GraspError, Result};
use crate::model::JointKind;

/// Below this ratio of a singular value to the largest one, the column-equilibrated
/// constraint Jacobian Y of a finger (closure and no-slip rows, joint and contact-parameter
/// columns each scaled to unit norm, so the test does not depend on units) counts as
/// rank-deficient: the object directions it cannot follow are blocked (the spatial model, §5.7),
/// and no ill-conditioned inverse is ever formed. The planar `SINGULAR_CLOSURE`.
pub const SPATIAL_RANK_TOLERANCE: f64 = 1e-10;

/// A joint's constants.
#[derive(Clone, Debug)]
pub(crate) struct JointData {
    pub kind: JointKind,
    pub offset: Frame<f64>,
    pub axis: Vector3<f64>,
    pub position: f64,
    pub mass: f64,
    pub com: Vector3<f64>,
}

/// Which part of the Lagrangian a Hessian is taken of (for `why`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    /// Everything.
    All,
    /// The links' weight (qq block).
    LinkGravity,
    /// μ · c_f(q): the contact force through the finger kinematics (qq block).
    FingerContact,
}

/// One finger's constants at the configuration.
#[derive(Clone, Debug)]
pub(crate) struct FingerModel {
    pub base: Frame<f64>,
    pub joints: Vec<JointData>,
    /// Tip centre in the last link frame.
    pub tip_center: Vector3<f64>,
    pub radius: f64,
    pub patch: ContactPatch,
    pub object: Frame<f64>,
    pub gravity: Vector3<f64>,
    pub rolling: bool,
    /// The closure multiplier (world frame).
    pub mu: Vector3<f64>,
    /// The no-slip multiplier (in T_w).
    pub lambda: Vector2<f64>,
    /// Spring torques τ_s.
    pub tau_s: DVector<f64>,
    pub stiffness: DMatrix<f64>,
    /// The chain at the configuration ([`FingerModel::update_chain`]).
    pub chain: Chain,
    /// The force of the object on the finger, world frame.
    pub force_world: Vector3<f64>,
    /// J(x_c) (3×n) at the configuration.
    pub contact_jacobian: DMatrix<f64>,
    /// `J(x_c)ᵀ f_w`.
    pub force_torques: DVector<f64>,
    /// τ_g = ∂U_g/∂q.
    pub tau_g: DVector<f64>,
}

impl Default for FingerModel {
    fn default() -> Self {
        FingerModel {
            base: Frame::from_isometry(&nalgebra::Isometry3::identity()),
            joints: Vec::new(),
            tip_center: Vector3::zeros(),
            radius: 0.0,
            patch: ContactPatch {
                point: Vector3::zeros(),
                normal: Vector3::x(),
                tangent: nalgebra::Matrix3x2::zeros(),
                curvature: nalgebra::Matrix2::zeros(),
            },
            object: Frame::from_isometry(&nalgebra::Isometry3::identity()),
            gravity: Vector3::zeros(),
            rolling: false,
            mu: Vector3::zeros(),
            lambda: Vector2::zeros(),
            tau_s: DVector::zeros(0),
            stiffness: DMatrix::zeros(0, 0),
            chain: Chain::default(),
            force_world: Vector3::zeros(),
            contact_jacobian: DMatrix::zeros(0, 0),
            force_torques: DVector::zeros(0),
            tau_g: DVector::zeros(0),
        }
    }
}

impl FingerModel {
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// Number of coordinates m = 6 + n + 2.
    pub fn m(&self) -> usize {
        8 + self.joints.len()
    }

    #[cfg(test)]
    /// Walks the chain at q = q⁰ + q_d; `visit(i, joint frame before its motion, link
    /// frame)`; returns the last link frame.
    fn walk<T: Real>(&self, q: &[T], visit: impl FnMut(usize, &Frame<T>, &Frame<T>)) -> Frame<T> {
        self.walk_by(|i| q[i], visit)
    }

    /// [`FingerModel::walk`] with q_d given by index (no slice of zeros needed).
    fn walk_by<T: Real>(
        &self,
        q: impl Fn(usize) -> T,
        mut visit: impl FnMut(usize, &Frame<T>, &Frame<T>),
    ) -> Frame<T> {
        let mut frame = Frame {
            rotation: self.base.rotation.map(T::c),
            translation: self.base.translation.map(T::c),
        };
        for (i, j) in self.joints.iter().enumerate() {
            let offset = Frame {
                rotation: j.offset.rotation.map(T::c),
                translation: j.offset.translation.map(T::c),
            };
            let pre = frame.compose(&offset);
            let qi = T::c(j.position) + q(i);
            let motion = match j.kind {
                JointKind::Revolute => Frame {
                    rotation: axis_rotation(&j.axis, qi),
                    translation: Vector3::zeros(),
                },
                JointKind::Prismatic => Frame {
                    rotation: Matrix3::identity(),
                    translation: j.axis.map(T::c) * qi,
                },
            };
            let link = pre.compose(&motion);
            visit(i, &pre, &link);
            frame = link;
        }
        frame
    }

    #[cfg(test)]
    /// The object pose g_o(ε), the surface point y(s) and normal n(s) (object frame).
    fn object_side<T: Real>(&self, z: &[T]) -> (Frame<T>, Vector3<T>, Vector3<T>) {
        let x = Vector3::new(z[0], z[1], z[2]);
        let theta = Vector3::new(z[3], z[4], z[5]);
        let n = self.n();
        let s = Vector2::new(z[6 + n], z[7 + n]);
        let initial = Frame {
            rotation: self.object.rotation.map(T::c),
            translation: self.object.translation.map(T::c),
        };
        let g = super::se3::object_pose(&initial, &x, &theta);
        let (y, normal) = self.patch.chart(&s);
        (g, y, normal)
    }

    #[cfg(test)]
    /// The closure c(z) (1.4).
    pub fn closure<T: Real>(&self, z: &[T]) -> Vector3<T> {
        let n = self.n();
        let last = self.walk(&z[6..6 + n], |_, _, _| {});
        let tip = last.point(&self.tip_center.map(T::c));
        let (g, y, normal) = self.object_side(z);
        tip - g.point(&(y + normal * T::c(self.radius)))
    }

    #[cfg(test)]
    /// The finger's energy part of the Lagrangian in q: `τ_sᵀ q_d + ½ q_dᵀ S q_d`
    /// (the spring energy about the configuration, eq 1.2 without its constant) minus the
    /// links' weight, plus `μ · c_f(q)` — as selected by `part`.
    fn q_lagrangian<T: Real>(&self, q: &[T], part: Part) -> T {
        let mut u = T::zero();
        let g = self.gravity.map(T::c);
        let last = self.walk(q, |i, _, link| {
            let j = &self.joints[i];
            if j.mass != 0.0 && part != Part::FingerContact {
                u -= g.dot(&link.point(&j.com.map(T::c))) * T::c(j.mass);
            }
        });
        if part != Part::LinkGravity {
            let tip = last.point(&self.tip_center.map(T::c));
            u += tip.dot(&self.mu.map(T::c));
        }
        if part == Part::All {
            let n = q.len();
            for i in 0..n {
                u += q[i] * T::c(self.tau_s[i]);
                for k in 0..n {
                    u += q[i] * q[k] * T::c(0.5 * self.stiffness[(i, k)]);
                }
            }
        }
        u
    }

    #[cfg(test)]
    /// `−μ · g_o(ε)·w(s)`: the closure's object side times its multiplier.
    fn object_lagrangian<T: Real>(&self, z: &[T]) -> T {
        let (g, y, normal) = self.object_side(z);
        -g.point(&(y + normal * T::c(self.radius)))
            .dot(&self.mu.map(T::c))
    }

    #[cfg(test)]
    /// `wᵀ A(z)` (1.5) into `out` (m entries).
    fn pfaffian_row<T: Real>(&self, z: &[T], w: &Vector2<f64>, out: &mut [T]) {
        let n = self.n();
        let (g, y, normal) = self.object_side(z);
        let xc = g.point(&y);
        // T(s): the tangent basis at n(s) from the patch's t₁ (any smooth choice gives
        // the same form on the admissible set, the spatial model, §1.5).
        let t1c = self.patch.tangent.column(0).into_owned().map(T::c);
        let t1 = (t1c - normal * normal.dot(&t1c)).normalize();
        let t2 = normal.cross(&t1);
        let tw = (g.rotation * t1) * T::c(w.x) + (g.rotation * t2) * T::c(w.y);
        // Object side: v_o = R_bo ẋ + ω × (x_c − o_o), ω = R_bo J_l(θ) θ̇.
        let rbo = self.object.rotation.map(T::c);
        let theta = Vector3::new(z[3], z[4], z[5]);
        let r = xc - g.translation;
        let ex = -(rbo.transpose() * tw);
        let eth = (hat(&r) * rbo * left_jacobian(&theta)).transpose() * tw;
        for i in 0..3 {
            out[i] = ex[i];
            out[3 + i] = eth[i];
        }
        // Finger side: v_f = Σ J_i(x_c) q̇_i.
        self.walk(&z[6..6 + n], |i, pre, _| {
            let a = pre.rotation * self.joints[i].axis.map(T::c);
            let col = match self.joints[i].kind {
                JointKind::Revolute => a.cross(&(xc - pre.translation)),
                JointKind::Prismatic => a,
            };
            out[6 + i] = tw.dot(&col);
        });
        out[6 + n] = T::zero();
        out[7 + n] = T::zero();
    }

    /// Walks the chain at the configuration into [`FingerModel::chain`] (reusing its
    /// buffers): world axes, joint origins, link centres of mass and the tip centre.
    pub fn update_chain(&mut self) {
        let mut chain = std::mem::take(&mut self.chain);
        chain.axes.clear();
        chain.origins.clear();
        chain.coms.clear();
        let last = self.walk_by(
            |_| 0.0,
            |i, pre, link| {
                chain.axes.push(pre.rotation * self.joints[i].axis);
                chain.origins.push(pre.translation);
                chain.coms.push(link.point(&self.joints[i].com));
            },
        );
        chain.tip = last.point(&self.tip_center);
        self.chain = chain;
    }

    /// The geometric Jacobian column of joint `i` at the world point `p` (§1.2):
    /// `a_i × (p − o_i)` (revolute) or `a_i` (prismatic).
    #[inline]
    fn column(&self, i: usize, p: &Vector3<f64>) -> Vector3<f64> {
        let a = self.chain.axes[i];
        match self.joints[i].kind {
            JointKind::Revolute => a.cross(&(p - self.chain.origins[i])),
            JointKind::Prismatic => a,
        }
    }

    /// `∂²p/∂q_i∂q_j` for i ≤ j of a point p moving with a link at or after joint j (the
    /// screw brackets of §1.2): `a_i × (a_j × (p − o_j))` for two revolute joints,
    /// `a_i × a_j` for a revolute i and a prismatic j, zero for a prismatic i.
    #[inline]
    fn second_derivative(&self, i: usize, j: usize, p: &Vector3<f64>) -> Vector3<f64> {
        let (ai, aj) = (self.chain.axes[i], self.chain.axes[j]);
        match (self.joints[i].kind, self.joints[j].kind) {
            (JointKind::Prismatic, _) => Vector3::zeros(),
            (JointKind::Revolute, JointKind::Revolute) => {
                ai.cross(&aj.cross(&(p - self.chain.origins[j])))
            }
            (JointKind::Revolute, JointKind::Prismatic) => ai.cross(&aj),
        }
    }

    /// The contact point x_c = tip centre − r n_w, the joint Jacobian J(x_c) (3×n, into
    /// `j`) and the gravity torques τ_g = ∂U_g/∂q (into `tau_g`), at the configuration
    /// ([`FingerModel::update_chain`] first).
    pub fn statics_into(&self, j: &mut DMatrix<f64>, tau_g: &mut DVector<f64>) -> Vector3<f64> {
        let n = self.n();
        let direction = -(self.object.rotation * self.patch.normal);
        let xc = self.chain.tip + direction * self.radius;
        resize(j, 3, n);
        resize_vector(tau_g, n);
        for c in 0..n {
            j.set_column(c, &self.column(c, &xc));
        }
        for i in 0..n {
            tau_g[i] = (i..n)
                .map(|l| {
                    -self.joints[l].mass * self.gravity.dot(&self.column(i, &self.chain.coms[l]))
                })
                .sum();
        }
        xc
    }
}

/// `m` resized to rows × cols and zeroed; reallocates only when the shape changes.
pub(crate) fn resize(m: &mut DMatrix<f64>, rows: usize, cols: usize) {
    if m.shape() == (rows, cols) {
        // On the contiguous storage (a memset): nalgebra's `fill` walks it entry by entry.
        m.as_mut_slice().fill(0.0);
    } else {
        *m = DMatrix::zeros(rows, cols);
    }
}

/// `v` resized to `n` and zeroed; reallocates only when the length changes.
pub(crate) fn resize_vector(v: &mut DVector<f64>, n: usize) {
    if v.nrows() == n {
        v.as_mut_slice().fill(0.0);
    } else {
        *v = DVector::zeros(n);
    }
}

/// The chain of a finger at its configuration, world frame (what the closed forms need).
#[derive(Clone, Debug, Default)]
pub(crate) struct Chain {
    /// The joint axes a_i.
    pub axes: Vec<Vector3<f64>>,
    /// The joint origins o_i (the frame before the joint's motion).
    pub origins: Vec<Vector3<f64>>,
    /// The links' centres of mass.
    pub coms: Vec<Vector3<f64>>,
    /// The tip centre.
    pub tip: Vector3<f64>,
}

/// The differentiated constraint system of one finger at z = 0.
#[derive(Clone, Debug)]
pub(crate) struct FingerSystem {
    /// Constraint Jacobian (r × m): closure rows, then no-slip rows.
    pub jacobian: DMatrix<f64>,
    /// The Lagrangian Hessian W (m × m) (1.7).
    pub hessian: DMatrix<f64>,
    /// sym(Σ λ_j ∂A_j/∂z): the rolling term of W (m × m, zero for sliding).
    pub rolling: DMatrix<f64>,
    /// The columns of λᵀA at 0 (the buffer of [`FingerModel::system_into`]).
    columns: Vec<Vector3<f64>>,
}

impl Default for FingerSystem {
    fn default() -> Self {
        FingerSystem {
            jacobian: DMatrix::zeros(0, 0),
            hessian: DMatrix::zeros(0, 0),
            rolling: DMatrix::zeros(0, 0),
            columns: Vec::new(),
        }
    }
}

/// `f(z)` with coordinate `a` seeded by a dual unit.
#[cfg(test)]
fn dual_point(m: usize, a: usize) -> Vec<Dual64> {
    (0..m)
        .map(|i| Dual64::new(0.0, if i == a { 1.0 } else { 0.0 }))
        .collect()
}

/// `f(z)` with coordinates `a` (ε₁) and `b` (ε₂) seeded.
#[cfg(test)]
fn hyper_point(m: usize, a: usize, b: usize) -> Vec<HyperDual64> {
    (0..m)
        .map(|i| {
            let seed = [
                if i == a { 1.0 } else { 0.0 },
                if i == b { 1.0 } else { 0.0 },
            ];
            HyperDual64::new(
                0.0,
                Derivative::some(nalgebra::RowVector2::from(seed)),
                Derivative::none(),
            )
        })
        .collect()
}

/// The closed forms of the constraint Jacobian and of W (the spatial model, §1.2, §1.7),
/// at z = 0 from [`FingerModel::chain`]; the tests check them against dual numbers
/// applied to the generic model (the finger's energy, closure and Pfaffian written once).
impl FingerModel {
    /// Adds the Hessian of the q-part of the Lagrangian (n × n) to `out` at (6, 6):
    /// `S` (springs), `Σ_l m_l (−g)ᵀ ∂²p_l` (the links' weight) and `μᵀ ∂²c_f` (the
    /// contact force through the finger kinematics), as `part` selects.
    fn add_q_hessian(&self, part: Part, out: &mut DMatrix<f64>, at: usize) {
        let n = self.n();
        for a in 0..n {
            for b in a..n {
                let mut v = 0.0;
                if part == Part::All {
                    v += 0.5 * (self.stiffness[(a, b)] + self.stiffness[(b, a)]);
                }
                if part != Part::FingerContact {
                    for l in b..n {
                        let m = self.joints[l].mass;
                        if m != 0.0 {
                            v -= m * self.gravity.dot(&self.second_derivative(
                                a,
                                b,
                                &self.chain.coms[l],
                            ));
                        }
                    }
                }
                if part != Part::LinkGravity {
                    v += self.mu.dot(&self.second_derivative(a, b, &self.chain.tip));
                }
                out[(at + a, at + b)] += v;
                if a != b {
                    out[(at + b, at + a)] += v;
                }
            }
        }
    }

    /// The Hessian of the q-part of the Lagrangian (n × n), closed form.
    pub fn q_hessian(&self, part: Part) -> DMatrix<f64> {
        let n = self.n();
        let mut h = DMatrix::zeros(n, n);
        self.add_q_hessian(part, &mut h, 0);
        h
    }

    /// `∂w/∂s_b = T (I + r K) e_b` (object frame), w(s) = y(s) + r n(s) the offset surface.
    fn offset_tangent(&self, b: usize) -> Vector3<f64> {
        let t = &self.patch.tangent;
        let k = &self.patch.curvature;
        t.column(b) + (t * k.column(b)) * self.radius
    }

    /// Adds the Hessian of `−μ · g_o(ε)·w(s)` in (ε, s) to `out`, rows/columns ε at 0..6
    /// and s at `s_at`: with μ' = R_boᵀ μ and w₀ = y₀ + r n₀, θθ = (μ'·w₀) I −
    /// ½(μ'w₀ᵀ + w₀μ'ᵀ), θs_b = μ' × ∂w/∂s_b, ss = (μ'·n₀)(½(K + Kᵀ) + r KᵀK) (the
    /// spatial model, §1.7); x enters linearly.
    fn add_object_hessian(&self, out: &mut DMatrix<f64>, s_at: usize) {
        let mu = self.object.rotation.transpose() * self.mu;
        let p = &self.patch;
        let w0 = p.point + p.normal * self.radius;
        let tt = mu.dot(&w0);
        for a in 0..3 {
            for b in 0..3 {
                let d = if a == b { tt } else { 0.0 };
                out[(3 + a, 3 + b)] += d - 0.5 * (mu[a] * w0[b] + w0[a] * mu[b]);
            }
        }
        for b in 0..2 {
            let ts = mu.cross(&self.offset_tangent(b));
            for a in 0..3 {
                out[(3 + a, s_at + b)] += ts[a];
                out[(s_at + b, 3 + a)] += ts[a];
            }
        }
        let k = &p.curvature;
        let ss = (k + k.transpose()) * 0.5 + k.transpose() * k * self.radius;
        let fn_ = mu.dot(&p.normal);
        for a in 0..2 {
            for b in 0..2 {
                out[(s_at + a, s_at + b)] += fn_ * ss[(a, b)];
            }
        }
    }

    /// The Hessian of `−μ · g_o(ε)·w(s)` in (ε, s) (8 × 8, rows/columns ε then s).
    pub fn object_hessian(&self) -> DMatrix<f64> {
        let mut h = DMatrix::zeros(8, 8);
        self.add_object_hessian(&mut h, 6);
        h
    }

    /// The constraint Jacobian, the Lagrangian Hessian W and its rolling term, exact
    /// (closed forms), into `sys` (reusing its matrices). The q–(ε, s) block of
    /// ∇²U + μ∇²c is zero by structure (U depends on q only, the closure is c_f(q) minus
    /// a function of (ε, s)).
    pub fn system_into(&self, sys: &mut FingerSystem) {
        let n = self.n();
        let m = self.m();
        let sa = 6 + n;
        let rows = if self.rolling { 5 } else { 3 };
        resize(&mut sys.jacobian, rows, m);
        resize(&mut sys.rolling, m, m);
        resize(&mut sys.hessian, m, m);
        let rot = &self.object.rotation;
        let e = |a: usize| rot.column(a).into_owned();
        // Closure c = c_f(q) − g_o(ε)·w(s) (1.4).
        let p = &self.patch;
        let ww = rot * (p.point + p.normal * self.radius);
        let jac = &mut sys.jacobian;
        for b in 0..3 {
            let col = ww.cross(&e(b));
            for r in 0..3 {
                jac[(r, b)] = -rot[(r, b)];
                jac[(r, 3 + b)] = col[r];
            }
        }
        for i in 0..n {
            let col = self.column(i, &self.chain.tip);
            for r in 0..3 {
                jac[(r, 6 + i)] = col[r];
            }
        }
        for b in 0..2 {
            let col = -(rot * self.offset_tangent(b));
            for r in 0..3 {
                jac[(r, sa + b)] = col[r];
            }
        }
        if self.rolling {
            self.rolling_rows(sys);
        }
        sys.hessian.copy_from(&sys.rolling);
        self.add_q_hessian(Part::All, &mut sys.hessian, 6);
        self.add_object_hessian(&mut sys.hessian, sa);
    }

    /// The no-slip rows A (1.5) into `sys.jacobian` rows 3, 4 and the rolling term
    /// sym(λᵀ∂A/∂z) into `sys.rolling`. With t_j = R_bo T e_j, r = R_bo y₀, x_c = o_bo + r,
    /// E_a = R_bo e_a: `λᵀA ż = λ_w · [v_f(x_c) − v_o(x_c)]`, λ_w = R_bo T λ, whose
    /// columns are −E_b (x_b), r × E_b (θ_b), J_b(x_c) (q_b) and 0 (s_b). Row a of
    /// ∂(λᵀA)/∂z is `∂λ_w/∂z_a · col_b + λ_w · ∂col_b/∂z_a`, with ∂λ_w/∂θ_a = E_a × λ_w,
    /// ∂λ_w/∂s_a = −n_w (Kᵀλ)_a (the tangent basis of [`FingerModel::pfaffian_row`]),
    /// ∂r/∂θ_a = E_a × r, ∂r/∂s_a = t_a, ∂J_l/∂θ_a = ½[e_a]× at 0, and the joint
    /// axes and origins moving with the joints before them.
    fn rolling_rows(&self, sys: &mut FingerSystem) {
        let n = self.n();
        let sa = 6 + n;
        let rot = &self.object.rotation;
        let e = |a: usize| rot.column(a).into_owned();
        let p = &self.patch;
        let tw = rot * p.tangent;
        let t = |a: usize| tw.column(a).into_owned();
        let r = rot * p.point;
        let xc = self.object.translation + r;
        let nw = rot * p.normal;
        // The rows of A.
        for j in 0..2 {
            let tj = t(j);
            for b in 0..3 {
                sys.jacobian[(3 + j, b)] = -e(b).dot(&tj);
                sys.jacobian[(3 + j, 3 + b)] = tj.dot(&r.cross(&e(b)));
            }
            for i in 0..n {
                sys.jacobian[(3 + j, 6 + i)] = tj.dot(&self.column(i, &xc));
            }
        }
        // The columns of λᵀA at 0, and λ_w.
        let lw = tw * self.lambda;
        let col = |b: usize| -> Vector3<f64> {
            if b < 3 {
                -e(b)
            } else if b < 6 {
                r.cross(&e(b - 3))
            } else if b < sa {
                self.column(b - 6, &xc)
            } else {
                Vector3::zeros()
            }
        };
        let kl = p.curvature.transpose() * self.lambda;
        let m = self.m();
        // Once per column instead of once per entry (the same values).
        let columns = &mut sys.columns;
        columns.clear();
        columns.extend((0..sa).map(col));
        let raw = &mut sys.rolling;
        for a in 0..m {
            // ∂λ_w/∂z_a.
            let dl = if (3..6).contains(&a) {
                e(a - 3).cross(&lw)
            } else if a >= sa {
                -nw * kl[a - sa]
            } else {
                Vector3::zeros()
            };
            // ∂x_c/∂z_a (= ∂r/∂z_a except for x).
            let dx = if a < 3 {
                e(a)
            } else if a < 6 {
                e(a - 3).cross(&r)
            } else if a >= sa {
                t(a - sa)
            } else {
                Vector3::zeros()
            };
            for b in 0..sa {
                let mut v = dl.dot(&columns[b]);
                let dcol = if b < 3 {
                    Vector3::zeros()
                } else if b < 6 {
                    let eb = e(b - 3);
                    if (3..6).contains(&a) {
                        let ea = e(a - 3);
                        dx.cross(&eb) + r.cross(&ea.cross(&eb)) * 0.5
                    } else if a >= sa {
                        dx.cross(&eb)
                    } else {
                        Vector3::zeros()
                    }
                } else {
                    let jb = b - 6;
                    let ab = self.chain.axes[jb];
                    if a < 6 || a >= sa {
                        match self.joints[jb].kind {
                            JointKind::Revolute => ab.cross(&dx),
                            JointKind::Prismatic => Vector3::zeros(),
                        }
                    } else if a - 6 < jb {
                        let ja = a - 6;
                        let aa = self.chain.axes[ja];
                        let (da, dob) = match self.joints[ja].kind {
                            JointKind::Revolute => (
                                aa.cross(&ab),
                                aa.cross(&(self.chain.origins[jb] - self.chain.origins[ja])),
                            ),
                            JointKind::Prismatic => (Vector3::zeros(), aa),
                        };
                        match self.joints[jb].kind {
                            JointKind::Revolute => {
                                da.cross(&(xc - self.chain.origins[jb])) - ab.cross(&dob)
                            }
                            JointKind::Prismatic => da,
                        }
                    } else {
                        Vector3::zeros()
                    }
                };
                v += lw.dot(&dcol);
                raw[(a, b)] = v;
            }
        }
        // sym(·) in place.
        for a in 0..m {
            for b in a + 1..m {
                let v = 0.5 * (raw[(a, b)] + raw[(b, a)]);
                raw[(a, b)] = v;
                raw[(b, a)] = v;
            }
        }
    }

    /// [`FingerModel::system_into`] into a new system.
    pub fn system(&self) -> FingerSystem {
        let mut sys = FingerSystem::default();
        self.system_into(&mut sys);
        sys
    }
}

/// The dual-number path: the same quantities from the generic model, the oracle of the
/// closed forms.
#[cfg(test)]
impl FingerModel {
    /// The Hessian of the q-part of the Lagrangian (n × n) by hyper-dual numbers.
    pub fn q_hessian_dual(&self, part: Part) -> DMatrix<f64> {
        let n = self.n();
        let mut h = DMatrix::zeros(n, n);
        for a in 0..n {
            for b in a..n {
                let q = hyper_point(n, a, b);
                let v = self
                    .q_lagrangian(&q, part)
                    .v2
                    .unwrap_generic(nalgebra::U2, nalgebra::U2)[(0, 1)];
                h[(a, b)] = v;
                h[(b, a)] = v;
            }
        }
        h
    }

    /// The Hessian of `−μ · g_o(ε)·w(s)` in (ε, s) by hyper-dual numbers.
    pub fn object_hessian_dual(&self) -> DMatrix<f64> {
        let n = self.n();
        let m = self.m();
        let index = |i: usize| if i < 6 { i } else { i + n };
        let mut h = DMatrix::zeros(8, 8);
        for a in 0..8 {
            for b in a..8 {
                let z = hyper_point(m, index(a), index(b));
                let v = self
                    .object_lagrangian(&z)
                    .v2
                    .unwrap_generic(nalgebra::U2, nalgebra::U2)[(0, 1)];
                h[(a, b)] = v;
                h[(b, a)] = v;
            }
        }
        h
    }

    /// The constraint Jacobian, W and its rolling term by dual numbers.
    pub fn system_dual(&self) -> FingerSystem {
        let n = self.n();
        let m = self.m();
        let rows = if self.rolling { 5 } else { 3 };
        let mut jacobian = DMatrix::zeros(rows, m);
        let mut rolling = DMatrix::zeros(m, m);
        let mut row = vec![Dual64::from(0.0); m];
        for a in 0..m {
            let z = dual_point(m, a);
            let c = self.closure(&z);
            for r in 0..3 {
                jacobian[(r, a)] = c[r].eps;
            }
            if self.rolling {
                // Row a of Σ λ_j ∂A_j/∂z: ∂(λᵀA)_b/∂z_a.
                self.pfaffian_row(&z, &self.lambda, &mut row);
                for b in 0..m {
                    rolling[(a, b)] = row[b].eps;
                }
            }
        }
        if self.rolling {
            let zero = vec![0.0; m];
            let mut a_row = vec![0.0; m];
            for j in 0..2 {
                let w = if j == 0 { Vector2::x() } else { Vector2::y() };
                self.pfaffian_row(&zero, &w, &mut a_row);
                for b in 0..m {
                    jacobian[(3 + j, b)] = a_row[b];
                }
            }
            rolling = (&rolling + rolling.transpose()) * 0.5;
        }
        let mut hessian = rolling.clone();
        let hq = self.q_hessian_dual(Part::All);
        for a in 0..n {
            for b in 0..n {
                hessian[(6 + a, 6 + b)] += hq[(a, b)];
            }
        }
        let ho = self.object_hessian_dual();
        let index = |i: usize| if i < 6 { i } else { i + n };
        for a in 0..8 {
            for b in 0..8 {
                hessian[(index(a), index(b))] += ho[(a, b)];
            }
        }
        FingerSystem {
            jacobian,
            hessian,
            rolling,
            columns: Vec::new(),
        }
    }
}

/// The reduction (1.8) of one finger onto the object displacement.
#[derive(Clone, Debug)]
pub(crate) struct FingerReduction {
    /// H_k on every ξ (6×6, symmetric); meaningful on the feasible subspace only.
    pub stiffness: Matrix6<f64>,
    /// G_k = Eᵀ (μ, λ).
    pub wrench: Vector6<f64>,
    /// Rows `U_⊥ᵀ E`: object directions the finger cannot follow are those not in their
    /// null space.
    pub blocked_rows: Vec<Vector6<f64>>,
    /// The finger condition `Nᵀ W_yy N` in an orthonormal basis N of ker Y.
    pub condition: DMatrix<f64>,
    /// Its eigenvalues, ascending.
    pub condition_eigenvalues: Vec<f64>,
    /// The stationary internal motion ẏ = R ξ ((n+2) × 6): `−Y⁺E + N η*`.
    pub response: DMatrix<f64>,
}

impl Default for FingerReduction {
    fn default() -> Self {
        FingerReduction {
            stiffness: Matrix6::zeros(),
            wrench: Vector6::zeros(),
            blocked_rows: Vec::new(),
            condition: DMatrix::zeros(0, 0),
            condition_eigenvalues: Vec::new(),
            response: DMatrix::zeros(0, 0),
        }
    }
}

/// The buffers of [`reduce_into`]: sized by the first call, reused (no allocation) by the
/// next ones of the same sizes.
#[derive(Clone, Debug)]
pub(crate) struct ReduceWork {
    scale: Vec<f64>,
    ye: DMatrix<f64>,
    u: DMatrix<f64>,
    v: DMatrix<f64>,
    sigma: Vec<f64>,
    pinv: DMatrix<f64>,
    null: Vec<usize>,
    ut: DMatrix<f64>,
    vt: DMatrix<f64>,
    sigma_t: Vec<f64>,
    p: DMatrix<f64>,
    pt: DMatrix<f64>,
    raw: DMatrix<f64>,
    diag: Vec<f64>,
    basis: DMatrix<f64>,
    basis_t: DMatrix<f64>,
    wp: DMatrix<f64>,
    ky: DMatrix<f64>,
    ey: DMatrix<f64>,
    b: DMatrix<f64>,
    b_inv: DMatrix<f64>,
    bt: DMatrix<f64>,
    vd: DMatrix<f64>,
    vectors: DMatrix<f64>,
    vectors_t: DMatrix<f64>,
    inv: DMatrix<f64>,
    eta: DMatrix<f64>,
    be: DMatrix<f64>,
    eigen: crate::linalg::EigenWork,
}

impl Default for ReduceWork {
    fn default() -> Self {
        let e = || DMatrix::zeros(0, 0);
        ReduceWork {
            scale: Vec::new(),
            ye: e(),
            u: e(),
            v: e(),
            sigma: Vec::new(),
            pinv: e(),
            null: Vec::new(),
            ut: e(),
            vt: e(),
            sigma_t: Vec::new(),
            p: e(),
            pt: e(),
            raw: e(),
            diag: Vec::new(),
            basis: e(),
            basis_t: e(),
            wp: e(),
            ky: e(),
            ey: e(),
            b: e(),
            b_inv: e(),
            bt: e(),
            vd: e(),
            vectors: e(),
            vectors_t: e(),
            inv: e(),
            eta: e(),
            be: e(),
            eigen: Default::default(),
        }
    }
}

/// `m` ← the transpose of `a` (resized).
fn transpose_into(a: &DMatrix<f64>, m: &mut DMatrix<f64>) {
    crate::linalg::reshape(m, a.ncols(), a.nrows());
    a.transpose_to(m);
}

/// Reduces one finger's system into `out`: the bordered Schur complement (1.8) with Y's
/// rank found by a column-equilibrated Jacobi SVD ([`SPATIAL_RANK_TOLERANCE`]), with the
/// buffers of `work` (no allocation once sized).
pub(crate) fn reduce_into(
    sys: &FingerSystem,
    multipliers: &[f64],
    name: &str,
    work: &mut ReduceWork,
    out: &mut FingerReduction,
) -> Result<()> {
    use crate::linalg::{
        jacobi_svd_in_place, mul_small, reshape, symmetric_eigen_into, thin_q_in_place,
    };
    let m = sys.hessian.nrows();
    let my = m - 6;
    let rows = sys.jacobian.nrows();
    let e = sys.jacobian.columns(0, 6);
    let y = sys.jacobian.columns(6, my);
    // Column equilibration: Ỹ = Y D_c.
    let scale = &mut work.scale;
    scale.clear();
    scale.extend((0..my).map(|c| {
        let norm = y.column(c).norm();
        if norm > 0.0 {
            1.0 / norm
        } else {
            1.0
        }
    }));
    reshape(&mut work.ye, rows, my);
    for c in 0..my {
        for r in 0..rows {
            work.ye[(r, c)] = y[(r, c)] * scale[c];
        }
    }
    if !work.ye.iter().all(|v| v.is_finite()) || !sys.hessian.iter().all(|v| v.is_finite()) {
        return Err(GraspError::Overflow {
            quantity: format!("finger '{name}': the constraint Jacobian (spatial eq 1.4-1.5)"),
            largest_key: String::new(),
            largest_value: f64::NAN,
        });
    }
    reshape(&mut work.u, rows, my);
    work.u.copy_from(&work.ye);
    jacobi_svd_in_place(&mut work.u, &mut work.v, &mut work.sigma);
    let (sigma, us, v) = (&work.sigma, &work.u, &work.v);
    let largest = sigma.iter().copied().fold(0.0, f64::max);
    let cut = SPATIAL_RANK_TOLERANCE * largest;
    // Ỹ⁺ = Σ_{σ>cut} v_k (σ_k u_k)ᵀ / σ_k²; null space columns of V.
    reshape(&mut work.pinv, my, rows);
    work.pinv.fill(0.0);
    work.null.clear();
    let mut rank = 0;
    for (k, &s) in sigma.iter().enumerate() {
        if s > cut && s > 0.0 {
            rank += 1;
            // On the column slices (no index checks, paired divisions): the same
            // operations in the same order, so the same bits.
            // (Column-major storage: column c of Y⁺ and column k of V, `my` long each.)
            let vk = &v.as_slice()[k * my..(k + 1) * my];
            for c in 0..rows {
                let uc = us[(c, k)];
                let column = &mut work.pinv.as_mut_slice()[c * my..(c + 1) * my];
                for (p, vr) in column.iter_mut().zip(vk) {
                    *p += vr * uc / (s * s);
                }
            }
        } else {
            work.null.push(k);
        }
    }
    // Left null space of Y: the null space of Ỹᵀ.
    out.blocked_rows.clear();
    if rank < rows {
        transpose_into(&work.ye, &mut work.ut);
        jacobi_svd_in_place(&mut work.ut, &mut work.vt, &mut work.sigma_t);
        let mut order = [0usize; 5];
        let order = &mut order[..rows];
        let keys = &work.sigma_t;
        crate::linalg::stable_order(order, |a, b| keys[a].total_cmp(&keys[b]));
        for &k in order.iter().take(rows - rank) {
            let u = work.vt.column(k);
            out.blocked_rows.push(Vector6::from_fn(|i, _| {
                (0..rows).map(|r| e[(r, i)] * u[r]).sum()
            }));
        }
    }
    // Particular solution ẏ_p = −D_c Ỹ⁺ E ξ and an orthonormal basis of ker Y.
    let p = &mut work.p;
    reshape(p, my, 6);
    mul_small(&work.pinv, &e, p);
    for r in 0..my {
        for c in 0..6 {
            p[(r, c)] = -p[(r, c)] * scale[r];
        }
    }
    let k = work.null.len();
    if k > 0 {
        reshape(&mut work.raw, my, k);
        for (c, &j) in work.null.iter().enumerate() {
            for r in 0..my {
                work.raw[(r, c)] = v[(r, j)] * scale[r];
            }
        }
        thin_q_in_place(&mut work.raw, k, &mut work.basis, &mut work.diag);
    } else {
        reshape(&mut work.basis, my, 0);
    }
    let basis = &work.basis;
    let w = &sys.hessian;
    let w_ee = w.view((0, 0), (6, 6));
    let w_ey = w.view((0, 6), (6, my));
    let w_yy = w.view((6, 6), (my, my));
    // Z₀ᵀ W Z₀ with Z₀ = [I; P].
    reshape(&mut work.wp, my, 6);
    mul_small(&w_yy, &*p, &mut work.wp);
    let mut t = Matrix6::zeros();
    mul_small(&w_ey, &*p, &mut t);
    transpose_into(p, &mut work.pt);
    let mut ptwp = Matrix6::zeros();
    mul_small(&work.pt, &work.wp, &mut ptwp);
    let mut h = Matrix6::from_fn(|r, c| w_ee[(r, c)]) + t + t.transpose() + ptwp;
    // The condition Nᵀ W_yy N.
    transpose_into(basis, &mut work.basis_t);
    reshape(&mut work.ky, k, my);
    mul_small(&work.basis_t, &w_yy, &mut work.ky);
    let condition = &mut out.condition;
    reshape(condition, k, k);
    mul_small(&work.ky, basis, condition);
    for r in 0..k {
        for c in r + 1..k {
            let v = (condition[(r, c)] + condition[(c, r)]) * 0.5;
            condition[(r, c)] = v;
            condition[(c, r)] = v;
        }
    }
    symmetric_eigen_into(
        condition,
        &mut work.eigen,
        &mut out.condition_eigenvalues,
        &mut work.vectors,
    );
    let values = &out.condition_eigenvalues;
    let response = &mut out.response;
    reshape(response, my, 6);
    response.copy_from(p);
    if k > 0 {
        // Z₀ᵀ W Z_N = (W_εy + Pᵀ W_yy) N.
        reshape(&mut work.ey, 6, my);
        mul_small(&work.pt, &w_yy, &mut work.ey);
        work.ey += w_ey;
        reshape(&mut work.b, 6, k);
        mul_small(&work.ey, basis, &mut work.b);
        let peak = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        if values.iter().any(|v| !(v.abs() > 1e-12 * peak)) {
            return Err(GraspError::DegenerateContact {
                finger: name.to_string(),
                value: values.iter().fold(f64::INFINITY, |a, v| a.min(v.abs())),
            });
        }
        // C⁻¹ = V diag(1/λ) Vᵀ.
        reshape(&mut work.vd, k, k);
        for (c, value) in values.iter().enumerate() {
            for r in 0..k {
                work.vd[(r, c)] = work.vectors[(r, c)] * (1.0 / value);
            }
        }
        transpose_into(&work.vectors, &mut work.vectors_t);
        reshape(&mut work.inv, k, k);
        mul_small(&work.vd, &work.vectors_t, &mut work.inv);
        // η* = −C⁻¹ Bᵀ ξ.
        transpose_into(&work.b, &mut work.bt);
        reshape(&mut work.eta, k, 6);
        mul_small(&work.inv, &work.bt, &mut work.eta);
        work.eta.neg_mut();
        reshape(&mut work.be, my, 6);
        mul_small(basis, &work.eta, &mut work.be);
        *response += &work.be;
        reshape(&mut work.b_inv, 6, k);
        mul_small(&work.b, &work.inv, &mut work.b_inv);
        let mut bib = Matrix6::zeros();
        mul_small(&work.b_inv, &work.bt, &mut bib);
        h -= bib;
    }
    out.stiffness = Matrix6::from_fn(|r, c| 0.5 * (h[(r, c)] + h[(c, r)]));
    out.wrench =
        Vector6::from_fn(|i, _| (0..rows).fold(0.0, |acc, r| acc + e[(r, i)] * multipliers[r]));
    Ok(())
}

/// The object's weight in chart (1.1): G_go = (−m g′, −m c_o × g′) and
/// H_go,θθ = m [(g′·c_o) I − ½(g′c_oᵀ + c_o g′ᵀ)], g′ = R_boᵀ g (the spatial model, §1.3).
pub fn object_gravity(
    mass: f64,
    com: &Vector3<f64>,
    rotation: &Matrix3<f64>,
    gravity: &Vector3<f64>,
) -> (Vector6<f64>, Matrix6<f64>) {
    let g = rotation.transpose() * gravity;
    let force = -mass * g;
    let moment = -mass * com.cross(&g);
    let hth = mass
        * (Matrix3::identity() * g.dot(com) - 0.5 * (g * com.transpose() + com * g.transpose()));
    let mut h = Matrix6::zeros();
    h.fixed_view_mut::<3, 3>(3, 3).copy_from(&hth);
    (
        Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z),
        h,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3x2, UnitQuaternion};

    /// A skewed three-joint finger (one prismatic) with masses, on a patch with a full
    /// curvature tensor; multipliers arbitrary (the derivatives do not need equilibrium).
    fn model() -> FingerModel {
        let iso = |t: [f64; 3], r: [f64; 3]| {
            Frame::from_isometry(&nalgebra::Isometry3::from_parts(
                nalgebra::Translation3::from(Vector3::from(t)),
                UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
            ))
        };
        let joint = |kind, t, r, a: [f64; 3], q| JointData {
            kind,
            offset: iso(t, r),
            axis: Vector3::from(a).normalize(),
            position: q,
            mass: 0.03,
            com: Vector3::new(0.01, -0.003, 0.002),
        };
        let n = Vector3::new(0.3, -0.5, 0.8).normalize();
        let t1 = (Vector3::x() - n * n.x).normalize();
        let mut m = FingerModel {
            base: iso([0.05, 0.02, -0.01], [0.2, -0.1, 0.4]),
            joints: vec![
                joint(
                    JointKind::Revolute,
                    [0.0; 3],
                    [0.0; 3],
                    [0.1, 0.3, 1.0],
                    0.3,
                ),
                joint(
                    JointKind::Prismatic,
                    [0.03, 0.0, 0.01],
                    [0.1, 0.2, -0.3],
                    [1.0, 0.2, 0.1],
                    0.01,
                ),
                joint(
                    JointKind::Revolute,
                    [0.02, 0.01, 0.0],
                    [-0.2, 0.1, 0.3],
                    [0.3, 1.0, -0.2],
                    -0.4,
                ),
            ],
            tip_center: Vector3::new(0.02, 0.003, -0.004),
            radius: 0.007,
            patch: ContactPatch {
                point: Vector3::new(0.01, -0.02, 0.015),
                normal: n,
                tangent: Matrix3x2::from_columns(&[t1, n.cross(&t1)]),
                curvature: Matrix2::new(40.0, 7.0, 7.0, 15.0),
            },
            object: iso([0.01, 0.0, 0.02], [0.3, 0.2, -0.1]),
            gravity: Vector3::new(0.5, -1.0, -9.7),
            rolling: true,
            mu: Vector3::new(1.3, -0.4, 2.1),
            lambda: Vector2::new(0.7, -0.35),
            tau_s: DVector::from_vec(vec![0.1, -0.2, 0.05]),
            stiffness: DMatrix::from_row_slice(
                3,
                3,
                &[2.0, 0.2, 0.1, 0.2, 50.0, 0.0, 0.1, 0.0, 1.0],
            ),
            chain: Chain::default(),
            ..FingerModel::default()
        };
        m.update_chain();
        m
    }

    fn lagrangian<T: Real>(m: &FingerModel, z: &[T]) -> T {
        m.q_lagrangian(&z[6..9], Part::All) + m.object_lagrangian(z)
    }

    /// The gradient of the Lagrangian by dual numbers (exact first derivatives).
    fn gradient(m: &FingerModel, z: &[f64]) -> DVector<f64> {
        DVector::from_fn(z.len(), |a, _| {
            let zd: Vec<Dual64> = z
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual64::new(v, if i == a { 1.0 } else { 0.0 }))
                .collect();
            lagrangian(m, &zd).eps
        })
    }

    #[test]
    fn dual_derivatives_match_central_differences() {
        let m = model();
        let sys = m.system();
        let dim = m.m();
        let h = 1e-6;
        let at = |a: usize, t: f64| {
            let mut z = vec![0.0; dim];
            z[a] = t;
            z
        };
        // Closure Jacobian.
        for a in 0..dim {
            let d = (m.closure(&at(a, h)) - m.closure(&at(a, -h))) / (2.0 * h);
            for r in 0..3 {
                let e = (d[r] - sys.jacobian[(r, a)]).abs();
                assert!(
                    e < 1e-7 * (1.0 + d[r].abs()),
                    "C[{r},{a}]: {} vs {}",
                    sys.jacobian[(r, a)],
                    d[r]
                );
            }
        }
        // Lagrangian Hessian without the rolling term: differences of the exact gradient.
        let w = &sys.hessian - &sys.rolling;
        let scale = w.amax();
        for a in 0..dim {
            let d = (gradient(&m, &at(a, h)) - gradient(&m, &at(a, -h))) / (2.0 * h);
            for b in 0..dim {
                let e = (d[b] - w[(a, b)]).abs();
                assert!(e < 1e-6 * scale, "W[{a},{b}]: {} vs {}", w[(a, b)], d[b]);
            }
        }
        // The rolling term: differences of λᵀA(z).
        let mut plus = vec![0.0; dim];
        let mut minus = vec![0.0; dim];
        let mut raw = DMatrix::zeros(dim, dim);
        for a in 0..dim {
            m.pfaffian_row(&at(a, h), &m.lambda, &mut plus);
            m.pfaffian_row(&at(a, -h), &m.lambda, &mut minus);
            for b in 0..dim {
                raw[(a, b)] = (plus[b] - minus[b]) / (2.0 * h);
            }
        }
        let sym = (&raw + raw.transpose()) * 0.5;
        assert!(
            (&sym - &sys.rolling).amax() < 1e-6 * sym.amax(),
            "{sym} {}",
            sys.rolling
        );
        // A itself: the material velocities of the finger and object points at x_c.
        let zero = vec![0.0; dim];
        let (g0, y0, _) = m.object_side(&zero);
        let xc = g0.point(&y0);
        let last = m.walk(&[0.0; 3], |_, _, _| {});
        let local = last.rotation.transpose() * (xc - last.translation);
        let tw = m.object.rotation * m.patch.tangent;
        for a in 0..dim {
            let za = at(a, h);
            let zb = at(a, -h);
            let finger = |z: &[f64]| m.walk(&z[6..9], |_, _, _| {}).point(&local);
            let object = |z: &[f64]| m.object_side(z).0.point(&y0);
            let v = (finger(&za) - finger(&zb) - object(&za) + object(&zb)) / (2.0 * h);
            let want = tw.transpose() * v;
            for j in 0..2 {
                let e = (want[j] - sys.jacobian[(3 + j, a)]).abs();
                assert!(
                    e < 1e-7 * (1.0 + want[j].abs()),
                    "A[{j},{a}]: {} vs {}",
                    sys.jacobian[(3 + j, a)],
                    want[j]
                );
            }
        }
    }

    /// The closed forms (Jacobian, W, the rolling term, the parts of the q Hessian, the
    /// object Hessian) against the dual-number derivatives of the generic model, for both
    /// contact laws and the joint kinds in every order (a prismatic joint before and after
    /// a revolute one), a non-symmetric K included (the chart uses K as given).
    #[test]
    fn closed_forms_match_the_dual_numbers() {
        let kinds = [
            [
                JointKind::Revolute,
                JointKind::Prismatic,
                JointKind::Revolute,
            ],
            [
                JointKind::Prismatic,
                JointKind::Revolute,
                JointKind::Prismatic,
            ],
            [
                JointKind::Revolute,
                JointKind::Revolute,
                JointKind::Revolute,
            ],
        ];
        for (case, kind) in kinds.iter().enumerate() {
            for rolling in [true, false] {
                let mut m = model();
                for (j, k) in m.joints.iter_mut().zip(kind) {
                    j.kind = *k;
                }
                m.rolling = rolling;
                if case == 2 {
                    m.patch.curvature[(0, 1)] += 3.0;
                    m.joints.push(JointData {
                        kind: JointKind::Revolute,
                        offset: m.joints[1].offset,
                        axis: Vector3::new(0.6, -0.2, 0.3).normalize(),
                        position: 0.2,
                        mass: 0.01,
                        com: Vector3::new(0.004, 0.001, 0.002),
                    });
                    m.tau_s = DVector::from_vec(vec![0.1, -0.2, 0.05, 0.02]);
                    m.stiffness = DMatrix::identity(4, 4) * 3.0;
                }
                m.update_chain();
                let closed = m.system();
                let dual = m.system_dual();
                let close = |a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str| {
                    assert_eq!(a.shape(), b.shape(), "{what}");
                    let e = (a - b).amax();
                    assert!(
                        e <= 1e-13 * b.amax().max(1e-300),
                        "case {case}, rolling {rolling}: {what}: error {e:e}\n{a}{b}"
                    );
                };
                close(&closed.jacobian, &dual.jacobian, "jacobian");
                close(&closed.hessian, &dual.hessian, "W");
                if rolling {
                    close(&closed.rolling, &dual.rolling, "rolling term");
                } else {
                    assert_eq!(closed.rolling.amax(), 0.0);
                }
                for part in [Part::All, Part::LinkGravity, Part::FingerContact] {
                    close(&m.q_hessian(part), &m.q_hessian_dual(part), "q Hessian");
                }
                close(
                    &m.object_hessian(),
                    &m.object_hessian_dual(),
                    "object Hessian",
                );
            }
        }
    }

    #[test]
    fn the_curvature_block_is_minus_fn_k_times_i_plus_r_k() {
        // μ = −f_n n_w: the ss block of −μ·∂²(g_o w) is −f_n K (I + r K) (the spatial model, §1.7).
        let mut m = model();
        let fn_ = 3.0;
        m.mu = -(m.object.rotation * m.patch.normal) * fn_;
        let ho = m.object_hessian();
        let k = m.patch.curvature;
        let want = -(k * (Matrix2::identity() + k * m.radius)) * fn_;
        for r in 0..2 {
            for c in 0..2 {
                assert!((ho[(6 + r, 6 + c)] - want[(r, c)]).abs() < 1e-12 * want.amax());
            }
        }
    }
}
