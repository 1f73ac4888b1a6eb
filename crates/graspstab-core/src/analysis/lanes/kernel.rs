//! One batch sample per lane: the forward kinematics (eq 3), the balancing forces
//! (Svinin eqs 12, 13, as [`crate::forces::balance`]), the closed forms of three-joint
//! rolling fingers (eqs 14, 19, 20, 32-34, 41, A2, A4, B6), G and H (eqs 38-40), the
//! eigen-decompositions of H and of the scaled D H D ([`crate::analysis::margin`]) and
//! the verdict as lane masks, written once over [`Real`].
//!
//! These are the formulas of `analysis::{chain, finger, grasp}` and `forces` for the
//! template structure the batch meets most (every finger three joints and rolling, at
//! most [`MAX_FINGERS`] fingers); [`Template::new`] declines any other grasp and the batch
//! then takes the scalar path. A lane sets its `fallback` mask wherever the scalar path
//! would return an error (the lane's numbers are then meaningless) or where its verdict
//! could differ from the scalar path's by round-off; the batch evaluates such a sample
//! with [`crate::analysis::Evaluator`]. `tests` compare every output with the scalar
//! path's on random batches.

use super::eigen::{sorted_eigen3, M3};
use super::{arr3, Real};
use crate::analysis::{Options, ReasonCodes, Terms};
use crate::model::{ContactModel, Grasp, JointKind};
use crate::se2::{Pose, OMEGA};

/// Fingers the lanes handle; a template with more takes the scalar path.
pub(crate) const MAX_FINGERS: usize = 4;

/// Relative distance to a verdict threshold within which a lane defers to the scalar path
/// (the lanes' numbers differ from the scalar path's by round-off, ~1e-15 relative).
const NEAR: f64 = 1e-12;

/// Revolute joint positions (rad) beyond which a lane defers to the scalar path: the
/// range over which the lanes' sin/cos is tested against the scalar path's.
const MAX_ANGLE: f64 = 1e5;

/// Joint torques beyond which a lane defers to the scalar path, whose spring preload
/// S_k⁻¹ τ_s (not a batch output) could overflow.
const MAX_TORQUE: f64 = 1e250;

/// A constant pose (cos, sin, x, y) of the template.
#[derive(Clone, Copy, Debug)]
struct PoseC([f64; 4]);

impl PoseC {
    fn of(p: &Pose) -> Self {
        let r = p.unit_complex();
        let t = p.translation();
        PoseC([r.re, r.im, t.x, t.y])
    }
}

/// A pose per lane: rotation (c, s), translation (x, y).
#[derive(Clone, Copy)]
struct P<T> {
    c: T,
    s: T,
    x: T,
    y: T,
}

impl<T: Real> P<T> {
    #[inline(always)]
    fn splat(p: &PoseC) -> Self {
        P {
            c: T::splat(p.0[0]),
            s: T::splat(p.0[1]),
            x: T::splat(p.0[2]),
            y: T::splat(p.0[3]),
        }
    }

    /// `self · o` (the homogeneous product, as `Pose`'s `Mul`).
    #[inline(always)]
    fn mul(&self, o: &P<T>) -> P<T> {
        P {
            c: self.c * o.c - self.s * o.s,
            s: self.c * o.s + self.s * o.c,
            x: self.c * o.x - self.s * o.y + self.x,
            y: self.s * o.x + self.c * o.y + self.y,
        }
    }

    #[inline(always)]
    fn inverse(&self) -> P<T> {
        let (x, y) = self.rot_t(self.x, self.y);
        P {
            c: self.c,
            s: -self.s,
            x: -x,
            y: -y,
        }
    }

    /// `Rᵀ v`.
    #[inline(always)]
    fn rot_t(&self, x: T, y: T) -> (T, T) {
        (self.c * x + self.s * y, self.c * y - self.s * x)
    }

    /// `R v`.
    #[inline(always)]
    fn rot(&self, x: T, y: T) -> (T, T) {
        (self.c * x - self.s * y, self.s * x + self.c * y)
    }

    /// The twist columns of `B` (eq 1) without its constant last row:
    /// `[[c, −s, y], [s, c, −x]]`.
    #[inline(always)]
    fn b(&self) -> [[T; 3]; 2] {
        [[self.c, -self.s, self.y], [self.s, self.c, -self.x]]
    }
}

/// The per-finger constants of a template.
#[derive(Clone, Debug)]
struct FingerC {
    base: PoseC,
    offsets: [PoseC; 3],
    revolute: [bool; 3],
    coms: [[f64; 2]; 3],
    tip: PoseC,
    stiffness: [[f64; 3]; 3],
    /// ‖S_k⁻¹‖_∞: with ‖τ_s‖_∞ it bounds the scalar path's spring preload S_k⁻¹ τ_s, so a
    /// lane defers where the preload could overflow (a tiny stiffness, a moderate torque).
    compliance: f64,
    kappa_o: f64,
    kappa_f: f64,
    friction: Option<f64>,
    force: [f64; 2],
}

/// What every sample of a batch shares, when the lanes can evaluate it.
#[derive(Clone, Debug)]
pub(crate) struct Template {
    fingers: Vec<FingerC>,
    object_pose: PoseC,
    object_pose_inverse: PoseC,
    com_base: [f64; 2],
    com_norm: f64,
    gravity: [f64; 2],
    gravity_norm: f64,
    /// G_go per kg (eq 39): −g_o and the moment term, and H_go(2,2) per kg.
    object_force_per_kg: [f64; 3],
    object_h22_per_kg: f64,
    length: Option<f64>,
    full: bool,
    balanced: bool,
    options: Options,
}

impl Template {
    /// The lanes' constants of `grasp`, or `None` when the lanes do not cover it: a
    /// finger without exactly three joints or with a sliding contact, more than
    /// [`MAX_FINGERS`] fingers (or fewer than 2 to balance), a template that does not
    /// pass validation or whose stiffness is not positive definite, a length that is not
    /// positive and finite.
    pub(crate) fn new(grasp: &Grasp, options: &Options, balanced: bool) -> Option<Self> {
        let n = grasp.fingers.len();
        if n == 0 || n > MAX_FINGERS || (balanced && n < 2) {
            return None;
        }
        if crate::analysis::validate(grasp, None).is_err() {
            return None;
        }
        let mut fingers = Vec::with_capacity(n);
        for f in &grasp.fingers {
            if f.joints.len() != 3 || f.contact.model != ContactModel::Rolling {
                return None;
            }
            let s = nalgebra::Matrix3::from_column_slice(f.stiffness.as_slice());
            let inverse = nalgebra::Cholesky::new(s)?.inverse();
            let compliance = (0..3)
                .map(|r| inverse.row(r).iter().map(|x| x.abs()).sum::<f64>())
                .fold(0.0, f64::max);
            if !compliance.is_finite() {
                return None;
            }
            let j = &f.joints;
            fingers.push(FingerC {
                base: PoseC::of(&f.base),
                offsets: [0, 1, 2].map(|l| PoseC::of(&j[l].offset)),
                revolute: [0, 1, 2].map(|l| j[l].kind == JointKind::Revolute),
                coms: [0, 1, 2].map(|l| [j[l].com.x, j[l].com.y]),
                tip: PoseC::of(&f.tip.contact_frame()),
                stiffness: [0, 1, 2].map(|r| [0, 1, 2].map(|c| s[(r, c)])),
                compliance,
                kappa_o: f.contact.object_curvature,
                kappa_f: f.tip.curvature(),
                friction: f.contact.friction,
                force: [f.contact.force.x, f.contact.force.y],
            });
        }
        let length = options
            .length
            .or(grasp.length)
            .or_else(|| grasp.object.shape.as_ref().map(|s| s.size()));
        if let Some(l) = length {
            if !(l > 0.0 && l.is_finite()) {
                return None;
            }
        }
        let o = &grasp.object;
        let g_o = o.pose.inverse_transform_vector(&grasp.gravity);
        let com = o.pose.transform_point(&o.com);
        Some(Template {
            fingers,
            object_pose: PoseC::of(&o.pose),
            object_pose_inverse: PoseC::of(&o.pose.inverse()),
            com_base: [com.x, com.y],
            com_norm: o.com.norm(),
            gravity: [grasp.gravity.x, grasp.gravity.y],
            gravity_norm: grasp.gravity.norm(),
            object_force_per_kg: [-g_o.x, -g_o.y, -g_o.dot(&(OMEGA * o.com))],
            object_h22_per_kg: g_o.dot(&o.com),
            length,
            full: options.terms == Terms::Full,
            balanced,
            options: *options,
        })
    }

    /// Fingers of the template.
    pub(crate) fn fingers(&self) -> usize {
        self.fingers.len()
    }
}

/// The values one lane's sample sets: joint positions and link masses (3 per finger,
/// finger-major), the object mass and the grip (used when the template balances).
pub(crate) struct Sample<'a, T> {
    pub positions: &'a [T],
    pub link_masses: &'a [T],
    pub object_mass: T,
    pub grip: T,
}

/// The batch row of each lane.
pub(crate) struct Row<T: Real> {
    /// H (eq 40), row-major.
    pub stiffness: M3<T>,
    /// G (eq 40).
    pub wrench: [T; 3],
    /// Eigenvalues of H, ascending.
    pub eigenvalues: [T; 3],
    /// Eigenvectors of H as columns, signed as the scalar path signs them.
    pub eigenvectors: M3<T>,
    /// τ_sk (eq 41) per finger.
    pub joint_torques: [[T; 3]; MAX_FINGERS],
    /// Lfk f per finger.
    pub forces: [[T; 2]; MAX_FINGERS],
    /// The rolling stability condition (eq 30, D2) per finger.
    pub condition: [T; MAX_FINGERS],
    /// G = 0 within the tolerance.
    pub equilibrium: T::Mask,
    /// One mask per bit of [`ReasonCodes`].
    pub reasons: [T::Mask; 7],
    /// Lanes the scalar path must evaluate instead.
    pub fallback: T::Mask,
}

impl<T: Real> Row<T> {
    /// The reason flags of lane `i`.
    pub(crate) fn reason_codes(&self, i: usize) -> ReasonCodes {
        let mut bits = 0u8;
        for (b, m) in self.reasons.iter().enumerate() {
            if T::mask_lane(*m, i) {
                bits |= 1 << b;
            }
        }
        ReasonCodes::from_bits_truncate(bits)
    }
}

#[inline(always)]
fn zeros<T: Real>() -> M3<T> {
    [[T::splat(0.0); 3]; 3]
}

/// `a · b`.
#[inline(always)]
fn mul3<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let mut m = zeros();
    for r in 0..3 {
        for c in 0..3 {
            m[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
        }
    }
    m
}

/// `aᵀ · b`.
#[inline(always)]
fn mul3_tn<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let mut m = zeros();
    for r in 0..3 {
        for c in 0..3 {
            m[r][c] = a[0][r] * b[0][c] + a[1][r] * b[1][c] + a[2][r] * b[2][c];
        }
    }
    m
}

/// `m += c · E_l` with the pattern of (A4)/(B6): entries (m, l), (l, m) get c·ω_m for
/// m < l, (l, l) gets c·ω_l.
#[inline(always)]
fn add_pattern<T: Real>(s: &mut M3<T>, l: usize, c: T, revolute: &[bool; 3]) {
    for m in 0..l {
        if revolute[m] {
            s[m][l] += c;
            s[l][m] += c;
        }
    }
    if revolute[l] {
        s[l][l] += c;
    }
}

/// The 3×3 inverse by cofactors (nalgebra's formulas) and the determinant.
#[inline(always)]
fn inverse3<T: Real>(m: &M3<T>) -> (M3<T>, T) {
    let [[m11, m12, m13], [m21, m22, m23], [m31, m32, m33]] = *m;
    let minor_m12_m23 = m22 * m33 - m32 * m23;
    let minor_m11_m23 = m21 * m33 - m31 * m23;
    let minor_m11_m22 = m21 * m32 - m31 * m22;
    let det = m11 * minor_m12_m23 - m12 * minor_m11_m23 + m13 * minor_m11_m22;
    let inv = [
        [
            minor_m12_m23 / det,
            (m13 * m32 - m33 * m12) / det,
            (m12 * m23 - m22 * m13) / det,
        ],
        [
            -minor_m11_m23 / det,
            (m11 * m33 - m31 * m13) / det,
            (m13 * m21 - m23 * m11) / det,
        ],
        [
            minor_m11_m22 / det,
            (m12 * m31 - m32 * m11) / det,
            (m11 * m22 - m21 * m12) / det,
        ],
    ];
    (inv, det)
}

/// Forward kinematics of finger `f` (eq 3): the link frames Σ_kl into `frames` and the
/// contact frame into `contact` (out-parameters: returned by value, the compiler copies
/// them through memory).
#[inline(always)]
fn kinematics<T: Real>(f: &FingerC, q: &[T], frames: &mut [P<T>; 3], contact: &mut P<T>) {
    let mut frame = P::splat(&f.base);
    for l in 0..3 {
        let offset = P::<T>::splat(&f.offsets[l]);
        // offset · M(q): A_r(q) of a revolute joint, A_t(q u₁) of a prismatic one.
        let joint = if f.revolute[l] {
            let (s, c) = q[l].sin_cos();
            P {
                c: offset.c * c - offset.s * s,
                s: offset.c * s + offset.s * c,
                x: offset.x,
                y: offset.y,
            }
        } else {
            P {
                c: offset.c,
                s: offset.s,
                x: offset.c * q[l] + offset.x,
                y: offset.s * q[l] + offset.y,
            }
        };
        frame = frame.mul(&joint);
        frames[l] = frame;
    }
    *contact = frame.mul(&P::splat(&f.tip));
}

/// The balancing forces of [`crate::forces::balance`] for rolling contacts: the
/// gravity part per kg (eq 12) and the internal part per newton of grip (eq 13, its mean
/// normal component scaled to 1), as `Lfk f`. Returns the lanes where the scalar
/// balance fails.
#[inline(always)]
fn balance<T: Real>(
    t: &Template,
    contacts: &[P<T>; MAX_FINGERS],
    mass: T,
    grip: T,
    forces: &mut [[T; 2]; MAX_FINGERS],
) -> T::Mask {
    let n = t.fingers.len();
    let nf = T::splat(n as f64);
    let zero = T::splat(0.0);
    let (cx, cy) = (T::splat(t.com_base[0]), T::splat(t.com_base[1]));
    let mut pts = [[zero; 2]; MAX_FINGERS];
    let mut normals = [[zero; 2]; MAX_FINGERS];
    for k in 0..n {
        pts[k] = [contacts[k].x - cx, contacts[k].y - cy];
        normals[k] = [contacts[k].c, contacts[k].s];
    }
    // ρ_c and J_c (eqs 8, 10) of the contact points about the centre of mass.
    let (mut sx, mut sy) = (zero, zero);
    for p in &pts[..n] {
        sx += p[0];
        sy += p[1];
    }
    let (rcx, rcy) = (sx / nf, sy / nf);
    let (mut j_c, mut scale) = (zero, zero);
    let mut r = [[zero; 2]; MAX_FINGERS];
    for k in 0..n {
        r[k] = [pts[k][0] - rcx, pts[k][1] - rcy];
        j_c += r[k][0] * r[k][0] + r[k][1] * r[k][1];
        scale += pts[k][0] * pts[k][0] + pts[k][1] * pts[k][1];
    }
    let scale = scale.max(T::splat(1e-300));
    let mut fails = !j_c.is_finite() | !(T::splat(1e-24) * scale).lt(j_c);
    // Gravity part per kg (eq 12): f_Gi = −g/n + r_i^⊥ (ρ_c × g) / J_c.
    let (gx, gy) = (T::splat(t.gravity[0]), T::splat(t.gravity[1]));
    let moment = (rcx * gy - rcy * gx) / j_c;
    // Internal part of unit inward pushes (eq 13): φ_i − mean φ − r_i^⊥ (Σ r × φ) / J_c.
    let (mut px, mut py, mut pm) = (zero, zero, zero);
    for k in 0..n {
        px += normals[k][0];
        py += normals[k][1];
        pm += r[k][0] * normals[k][1] - r[k][1] * normals[k][0];
    }
    let (mx, my, pm) = (px / nf, py / nf, pm / j_c);
    let mut gravity_part = [[zero; 2]; MAX_FINGERS];
    let mut grip_part = [[zero; 2]; MAX_FINGERS];
    let mut mean_normal = zero;
    for k in 0..n {
        gravity_part[k] = [-gx / nf - r[k][1] * moment, -gy / nf + r[k][0] * moment];
        grip_part[k] = [
            normals[k][0] - mx + r[k][1] * pm,
            normals[k][1] - my - r[k][0] * pm,
        ];
        mean_normal += grip_part[k][0] * normals[k][0] + grip_part[k][1] * normals[k][1];
    }
    let mean_normal = mean_normal / nf;
    fails = fails | !T::splat(1e-9).lt(mean_normal);
    for k in 0..n {
        // Back to Lfk f, the force of the object on the finger in Σ_Lfk.
        let (ax, ay) = contacts[k].rot_t(gravity_part[k][0], gravity_part[k][1]);
        let (bx, by) =
            contacts[k].rot_t(grip_part[k][0] / mean_normal, grip_part[k][1] / mean_normal);
        let f = [mass * -ax + grip * -bx, mass * -ay + grip * -by];
        fails = fails | !(ax + ay + bx + by).is_finite() | !(f[0] + f[1]).is_finite();
        forces[k] = f;
    }
    fails | !grip.is_finite()
}

/// Evaluates one sample per lane of `t`.
#[inline(always)]
pub(crate) fn evaluate<T: Real>(t: &Template, sample: &Sample<T>) -> Row<T> {
    let n = t.fingers.len();
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let half = T::splat(0.5);
    let near = T::splat(NEAR);

    // The sample's own values, checked as the batch's `sample_values_pass` does.
    let m_o = sample.object_mass;
    let mut fallback = !m_o.is_finite() | m_o.lt(zero);
    for l in 0..3 * n {
        let (q, m) = (sample.positions[l], sample.link_masses[l]);
        fallback = fallback | !(q + m).is_finite() | m.lt(zero);
        if t.fingers[l / 3].revolute[l % 3] {
            // The lanes' sin/cos is tested to |q| ≤ 1e5 (`lanes::tests`).
            fallback = fallback | !q.abs().le(T::splat(MAX_ANGLE));
        }
    }

    let mut frames = [[P {
        c: zero,
        s: zero,
        x: zero,
        y: zero,
    }; 3]; MAX_FINGERS];
    let mut contacts = [P {
        c: one,
        s: zero,
        x: zero,
        y: zero,
    }; MAX_FINGERS];
    for (k, f) in t.fingers.iter().enumerate() {
        let q = &sample.positions[3 * k..3 * k + 3];
        kinematics(f, q, &mut frames[k], &mut contacts[k]);
    }
    let mut forces = [[zero; 2]; MAX_FINGERS];
    if t.balanced {
        fallback = fallback | balance(t, &contacts, m_o, sample.grip, &mut forces);
    } else {
        for (k, f) in t.fingers.iter().enumerate() {
            forces[k] = [T::splat(f.force[0]), T::splat(f.force[1])];
        }
    }

    // G_go, H_go (eq 39).
    let mut g = [
        m_o * T::splat(t.object_force_per_kg[0]),
        m_o * T::splat(t.object_force_per_kg[1]),
        m_o * T::splat(t.object_force_per_kg[2]),
    ];
    let mut h = zeros::<T>();
    if t.full {
        h[2][2] = m_o * T::splat(t.object_h22_per_kg);
    }
    let (gx, gy) = (T::splat(t.gravity[0]), T::splat(t.gravity[1]));
    let object = P::<T>::splat(&t.object_pose);
    let object_inv = P::<T>::splat(&t.object_pose_inverse);
    let mut joint_torques = [[zero; 3]; MAX_FINGERS];
    let mut condition = [zero; MAX_FINGERS];
    let mut contact_distance = [zero; MAX_FINGERS];
    let mut check = zero;
    for (k, f) in t.fingers.iter().enumerate() {
        let frames = &frames[k];
        let contact = contacts[k];
        let [fx, fy] = forces[k];
        let inv = contact.inverse();
        let in_contact = arr3(|l| inv.mul(&frames[l]));
        // Eq (14): column l is [y, −x, 1] (revolute) or [c, s, 0] (prismatic) of Σ_kl in Σ_Lfk.
        let mut j = zeros::<T>();
        for l in 0..3 {
            let p = &in_contact[l];
            let col = if f.revolute[l] {
                [p.y, -p.x, one]
            } else {
                [p.c, p.s, zero]
            };
            for (r, v) in col.into_iter().enumerate() {
                j[r][l] = v;
            }
        }
        let (j_inv, _) = inverse3(&j);
        // The reciprocal condition number of `finger::jacobian_rcond`.
        let mut length = zero;
        for p in &in_contact {
            length = length.max((p.x * p.x + p.y * p.y).sqrt());
        }
        let length = length.max(T::splat(1e-9));
        let row_scale = [one / length, one / length, one];
        let col_scale = [length, length, one];
        let (mut norm_a, mut norm_ai) = (zero, zero);
        for c in 0..3 {
            let (mut col_a, mut col_ai) = (zero, zero);
            for r in 0..3 {
                col_a += (row_scale[r] * j[r][c]).abs();
                col_ai += (j_inv[r][c] * col_scale[c]).abs();
            }
            norm_a = norm_a.max(col_a);
            norm_ai = norm_ai.max(col_ai);
        }
        let rcond = one / (norm_a * norm_ai).max(T::splat(f64::MIN_POSITIVE));
        // Singular (the scalar path's error) or too near the bound to decide alike.
        fallback = fallback | !T::splat(crate::analysis::SINGULAR_RCOND * (1.0 + 1e-9)).lt(rcond);

        // τ_gk, S_gk (A2, A4): the outer links' mass and first moment, tip inwards.
        let mut tau_g = [zero; 3];
        let mut s_g = zeros::<T>();
        let (mut outer_mass, mut mx, mut my) = (zero, zero, zero);
        for lp in (0..3).rev() {
            let m = sample.link_masses[3 * k + lp];
            let fr = &frames[lp];
            let (px, py) = fr.rot(T::splat(f.coms[lp][0]), T::splat(f.coms[lp][1]));
            outer_mass += m;
            mx += m * (px + fr.x);
            my += m * (py + fr.y);
            let (ax, ay) = (mx - outer_mass * fr.x, my - outer_mass * fr.y);
            let (tq, c) = if f.revolute[lp] {
                (ax * gy - ay * gx, -(ax * gx + ay * gy))
            } else {
                let (glx, gly) = fr.rot_t(gx, gy);
                (outer_mass * glx, outer_mass * gly)
            };
            tau_g[lp] = -tq;
            add_pattern(&mut s_g, lp, -c, &f.revolute);
        }
        // τ_sk = Jᵀ w − τ_gk (eq 41), w = [f_x, f_y, 0].
        let tau_s = arr3(|l| j[0][l] * fx + j[1][l] * fy - tau_g[l]);
        // S_Lfk (B6).
        let mut s_lf = zeros::<T>();
        for (l, p) in in_contact.iter().enumerate() {
            let c = if f.revolute[l] {
                p.x * fx + p.y * fy
            } else {
                p.rot_t(fx, fy).1
            };
            add_pattern(&mut s_lf, l, -c, &f.revolute);
        }
        // Eq (19): Lfk S = J⁻ᵀ (S_k + S_g + S_Lf) J⁻¹.
        let mut joint_space = arr3(|r| arr3(|c| T::splat(f.stiffness[r][c])));
        if t.full {
            for r in 0..3 {
                for c in 0..3 {
                    joint_space[r][c] += s_g[r][c] + s_lf[r][c];
                }
            }
        }
        let lf_s = mul3(&mul3_tn(&j_inv, &joint_space), &j_inv);

        // Lfk B_o and Lfk p_o; eq (20) with the contact matrix C of eq (13).
        let object_in_lf = inv.mul(&object);
        let b = object_in_lf.b();
        let (fx_t, p_f) = if t.full {
            (fx, object_in_lf.x * fx + object_in_lf.y * fy)
        } else {
            (zero, zero)
        };
        let (ko, kf) = (T::splat(f.kappa_o), T::splat(f.kappa_f));
        // Bᵀ x for the B of eq (1) (last row [0, 0, 1]).
        let bt = |x: [T; 3], r: usize| {
            let head = b[0][r] * x[0] + b[1][r] * x[1];
            if r == 2 {
                head + x[2]
            } else {
                head
            }
        };
        // sb = Lfk S · B_o, sc = Lfk S · C.
        let col = |m: &M3<T>, c: usize| [m[0][c], m[1][c], m[2][c]];
        let (m0, m1, m2) = (col(&lf_s, 0), col(&lf_s, 1), col(&lf_s, 2));
        let sb: [[T; 3]; 3] = arr3(|c| {
            arr3(|r| {
                let v = m0[r] * b[0][c] + m1[r] * b[1][c];
                if c == 2 {
                    v + m2[r]
                } else {
                    v
                }
            })
        }); // columns
        let sc: [[T; 3]; 2] = [arr3(|r| -m1[r] + m2[r] * ko), arr3(|r| -m1[r] - m2[r] * kf)]; // columns
        let mut u_ee = zeros::<T>();
        for r in 0..3 {
            for c in 0..3 {
                u_ee[r][c] = bt(sb[c], r);
            }
        }
        u_ee[2][2] += p_f;
        let mut u_ea = [[zero; 2]; 3];
        for r in 0..3 {
            for c in 0..2 {
                u_ea[r][c] = bt(sc[c], r);
            }
            // Not a loop over c: the scalar path adds f_x to (2, 0) and (2, 1).
        }
        u_ea[2][0] += fx_t;
        u_ea[2][1] += fx_t;
        let u_aa = [
            [
                -sc[0][1] + sc[0][2] * ko + fx_t * ko,
                -sc[1][1] + sc[1][2] * ko + fx_t * ko,
            ],
            [
                -sc[0][1] - sc[0][2] * kf + fx_t * ko,
                -sc[1][1] - sc[1][2] * kf - fx_t * kf,
            ],
        ];
        // Rolling (eqs 32-34, D2): u = U_εα z, s = zᵀ U_αα z, Q = −u/s, H_k = U_εε + Q uᵀ.
        let u = arr3(|r| u_ea[r][0] - u_ea[r][1]);
        let s = (u_aa[0][0] - u_aa[0][1]) - (u_aa[1][0] - u_aa[1][1]);
        let s_scale = u_aa[0][0].abs() + u_aa[0][1].abs() + u_aa[1][0].abs() + u_aa[1][1].abs();
        // Not finite or zero (the scalar path's errors), or too near 0 to sign alike.
        fallback =
            fallback | !s.is_finite() | s.abs().le(near * s_scale) | !T::splat(1e-300).lt(s.abs());
        let q = arr3(|r| -u[r] / s);
        for r in 0..3 {
            for c in 0..3 {
                let hk_rc = u_ee[r][c] + q[r] * u[c];
                let hk_cr = u_ee[c][r] + q[c] * u[r];
                h[r][c] += half * (hk_rc + hk_cr);
            }
        }
        // G_k = B_oᵀ w (eq 32).
        for (r, gr) in g.iter_mut().enumerate() {
            *gr += bt([fx, fy, zero], r);
        }
        joint_torques[k] = tau_s;
        condition[k] = s;
        // |Σ_bo p_Lok|: the contact's distance from the object origin.
        let (ox, oy) = object_inv.rot(contact.x, contact.y);
        let (ox, oy) = (ox + object_inv.x, oy + object_inv.y);
        contact_distance[k] = (ox * ox + oy * oy).sqrt();
        let tau_abs = tau_s[0].abs() + tau_s[1].abs() + tau_s[2].abs();
        fallback = fallback
            | !tau_abs.le(T::splat(MAX_TORQUE))
            | !(tau_abs * T::splat(f.compliance.max(1.0))).le(T::splat(MAX_TORQUE));
        check += s;
    }

    let eigen = sorted_eigen3(&h, true);
    let length = match t.length {
        Some(l) => T::splat(l),
        None => {
            let mut l = zero;
            for d in &contact_distance[..n] {
                l = l.max(*d);
            }
            T::select(zero.lt(l) & l.is_finite(), l, one)
        }
    };
    // D H D with D = diag(1, 1, 1/L) (`margin::scaled_stiffness`).
    let mut scaled_h = h;
    for i in 0..3 {
        scaled_h[i][2] = scaled_h[i][2] / length;
        scaled_h[2][i] = scaled_h[2][i] / length;
    }
    let scaled = sorted_eigen3(&scaled_h, false).values;
    for i in 0..3 {
        check += g[i] + h[i][0] + h[i][1] + h[i][2] + eigen.values[i] + scaled[i];
    }
    fallback = fallback | !check.is_finite() | eigen.ill_conditioned;

    // Force scale F = m_o |g| + Σ |f_k| and the equilibrium test.
    let mut force_scale = m_o * T::splat(t.gravity_norm);
    let mut reach = T::splat(t.com_norm);
    for k in 0..n {
        let [fx, fy] = forces[k];
        force_scale += (fx * fx + fy * fy).sqrt();
        reach = reach.max(contact_distance[k]);
    }
    let tol = T::splat(t.options.equilibrium_tolerance);
    let f_eq = force_scale.max(T::splat(1e-300));
    let l_eq = reach.max(T::splat(1e-300));
    let residual = (g[0] * g[0] + g[1] * g[1]).sqrt();
    let (bound_f, bound_m) = (tol * f_eq, tol * f_eq * l_eq);
    let equilibrium = residual.le(bound_f) & g[2].abs().le(bound_m);
    fallback = fallback
        | (residual - bound_f).abs().le(near * f_eq)
        | (g[2].abs() - bound_m).abs().le(near * f_eq * l_eq);

    // The verdict (`grasp::judge`) as masks.
    let mut reasons = [T::mask_splat(false); 7];
    reasons[0] = !equilibrium;
    let amax = scaled[0].abs().max(scaled[1].abs()).max(scaled[2].abs());
    let threshold = T::splat(t.options.eigen_tolerance) * amax;
    for v in scaled {
        let fails = !threshold.lt(v);
        let positive = zero.lt(v);
        reasons[1] = reasons[1] | (fails & !positive);
        reasons[4] = reasons[4] | (fails & positive);
        fallback = fallback | (v - threshold).abs().le(near * amax) | v.abs().le(near * amax);
    }
    let normal_threshold = T::splat(t.options.normal_force_tolerance) * force_scale;
    let band = near * force_scale;
    for (k, f) in t.fingers.iter().enumerate() {
        let [fx, fy] = forces[k];
        let presses = normal_threshold.lt(-fx);
        let pulls = normal_threshold.lt(fx);
        reasons[3] = reasons[3] | (!presses & pulls);
        reasons[5] = reasons[5] | (!presses & !pulls);
        fallback = fallback
            | (-fx - normal_threshold).abs().le(band)
            | (fx - normal_threshold).abs().le(band);
        if let Some(mu) = f.friction {
            let limit = T::splat(mu) * -fx + normal_threshold;
            reasons[6] = reasons[6] | limit.lt(fy.abs());
            fallback = fallback | (fy.abs() - limit).abs().le(band);
        }
        reasons[2] = reasons[2] | !zero.lt(condition[k]);
    }

    Row {
        stiffness: h,
        wrench: g,
        eigenvalues: eigen.values,
        eigenvectors: eigen.vectors,
        joint_torques,
        forces,
        condition,
        equilibrium,
        reasons,
        fallback,
    }
}
