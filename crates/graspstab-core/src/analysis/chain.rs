//! Joint-chain building blocks shared by the closed forms: the finger Jacobian (eq 14),
//! the gravity terms τ_g, S_g (A2, A4) and the contact term S_Lf (B6).
//!
//! All three second-order terms have the same sparsity pattern `E_l` (A4, B6, E2):
//! entries (m, l) and (l, m) equal ω_m for m < l, entry (l, l) equals ω_l, all others 0
//! (joints numbered from the base). A revolute joint couples with every joint after it;
//! a prismatic joint only through the revolute joints before it.

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::model::{Finger, JointKind};
use crate::se2::{cross, Pose};

/// Kinematics of a three-joint finger at its initial configuration (q_d = 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Chain3 {
    /// Σ_kl in the base frame.
    pub frames: [Pose; 3],
    /// Joint kinds.
    pub kinds: [JointKind; 3],
    /// Σ_kl seen from Σ_Lfk (`Lfk A_kl`).
    pub in_contact: [Pose; 3],
    /// Σ_Lfk in the base frame.
    pub contact: Pose,
}

impl Chain3 {
    /// Forward kinematics (eq 3) for a finger known to have three joints.
    #[inline]
    pub fn new(finger: &Finger) -> Self {
        let mut frames = [Pose::identity(); 3];
        let contact = finger.for_each_link_frame(|l, f| frames[l] = *f);
        let inv = contact.inverse();
        let kinds = [
            finger.joints[0].kind,
            finger.joints[1].kind,
            finger.joints[2].kind,
        ];
        let in_contact = [inv * frames[0], inv * frames[1], inv * frames[2]];
        Chain3 {
            frames,
            kinds,
            in_contact,
            contact,
        }
    }

    /// The body Jacobian `Lfk J` of eq (14): column l is `Lfk B_kl [v_kl u₁; ω_kl]`,
    /// the twist of Σ_Lfk (in Σ_Lfk) per unit joint displacement.
    #[inline]
    pub fn jacobian(&self) -> Matrix3<f64> {
        let mut j = Matrix3::zeros();
        for l in 0..3 {
            let k = self.kinds[l];
            let col = self.in_contact[l].b_matrix() * Vector3::new(k.v(), 0.0, k.omega());
            j.set_column(l, &col);
        }
        j
    }

    /// τ_gk (A2) and S_gk (A4) of the link masses under gravity `g` (base frame).
    #[inline]
    pub fn gravity_terms(&self, finger: &Finger, g: &Vector2<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let mut tau = Vector3::zeros();
        let mut s = Matrix3::zeros();
        let coms: [Vector2<f64>; 3] =
            std::array::from_fn(|i| self.frames[i].transform_point(&finger.joints[i].com));
        for lp in 0..3 {
            let frame = &self.frames[lp];
            let g_l = frame.inverse_transform_vector(g); // kl'g
            let origin = frame.translation();
            let (v, w) = (self.kinds[lp].v(), self.kinds[lp].omega());
            let (mut t, mut c) = (0.0, 0.0);
            for (i, com) in coms.iter().enumerate().skip(lp) {
                let m = finger.joints[i].mass;
                let p = frame.inverse_transform_vector(&(com - origin)); // kl'p_gki
                t += m * (v * g_l.x + w * cross(&p, &g_l));
                c += m * (v * g_l.y - w * p.dot(&g_l));
            }
            tau[lp] = -t;
            add_pattern(&mut s, lp, -c, &self.kinds);
        }
        (tau, s)
    }

    /// S_Lfk of (B6): the second-order term of the contact force `f` (in Σ_Lfk) through
    /// the joint chain, `−Σ_l c_l E_l` with
    /// `c_l = v_kl · u₂ᵀ(klR_Lfk f) + ω_kl · (Lfk p_klᵀ f)`.
    #[inline]
    pub fn contact_term(&self, f: &Vector2<f64>) -> Matrix3<f64> {
        let mut s = Matrix3::zeros();
        for l in 0..3 {
            let pose = &self.in_contact[l];
            let (v, w) = (self.kinds[l].v(), self.kinds[l].omega());
            let f_in_joint = pose.inverse_transform_vector(f);
            let c = v * f_in_joint.y + w * pose.translation().dot(f);
            add_pattern(&mut s, l, -c, &self.kinds);
        }
        s
    }

    /// ∂S_gk/∂m_kl for one link `link` of unit mass (A4 is linear in the masses).
    pub fn gravity_stiffness_per_unit_mass(
        &self,
        finger: &Finger,
        g: &Vector2<f64>,
        link: usize,
    ) -> (Vector3<f64>, Matrix3<f64>) {
        let mut tau = Vector3::zeros();
        let mut s = Matrix3::zeros();
        let com = self.frames[link].transform_point(&finger.joints[link].com);
        for lp in 0..=link {
            let frame = &self.frames[lp];
            let g_l = frame.inverse_transform_vector(g);
            let p = frame.inverse_transform_vector(&(com - frame.translation()));
            let (v, w) = (self.kinds[lp].v(), self.kinds[lp].omega());
            tau[lp] = -(v * g_l.x + w * cross(&p, &g_l));
            let c = v * g_l.y - w * p.dot(&g_l);
            add_pattern(&mut s, lp, -c, &self.kinds);
        }
        (tau, s)
    }
}

/// `s += c · E_l` with the pattern of (A4)/(B6).
#[inline]
fn add_pattern(s: &mut Matrix3<f64>, l: usize, c: f64, kinds: &[JointKind; 3]) {
    for m in 0..l {
        let w = kinds[m].omega();
        s[(m, l)] += c * w;
        s[(l, m)] += c * w;
    }
    s[(l, l)] += c * kinds[l].omega();
}
