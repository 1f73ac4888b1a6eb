//! Joint-chain building blocks: the finger Jacobian (eq 14), the gravity terms τ_g, S_g
//! (A2, A4) and the contact term S_Lf (B6), for three joints on fixed-size matrices
//! ([`Chain3`], the closed forms' hot path) and for any number of joints ([`ChainN`]).
//! Both share one implementation of each formula, generic over the matrix storage.
//!
//! All three second-order terms have the same sparsity pattern `E_l` (A4, B6, E2):
//! entries (m, l) and (l, m) equal ω_m for m < l, entry (l, l) equals ω_l, all others 0
//! (joints numbered from the base). A revolute joint couples with every joint after it;
//! a prismatic joint only through the revolute joints before it.

use nalgebra::{
    DMatrix, DVector, Dim, Matrix, Matrix3, RawStorageMut, Vector, Vector2, Vector3, U1,
};

use crate::model::{Finger, Joint, JointKind};
use crate::se2::{cross, Pose, RotationCache};

/// Kinematics of a three-joint finger at its initial configuration (q_d = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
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
        Self::with_rotations(finger, &mut RotationCache::default())
    }

    /// [`Chain3::new`] taking the rotations of the joints (slots 0-2) and of the round
    /// tip's contact angle (slot 3) from `rotations`, which keeps them for the next call.
    #[inline]
    pub fn with_rotations(finger: &Finger, rotations: &mut RotationCache<4>) -> Self {
        let mut frames = [Pose::identity(); 3];
        let contact = finger.for_each_link_frame_with(
            |slot, angle| rotations.rotation(slot, angle),
            |l, f| frames[l] = *f,
        );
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

    /// The body Jacobian `Lfk J` of eq (14).
    #[inline]
    pub fn jacobian(&self) -> Matrix3<f64> {
        let mut j = Matrix3::zeros();
        jacobian_into(&self.in_contact, &self.kinds, &mut j);
        j
    }

    /// τ_gk (A2) and S_gk (A4) of the link masses under gravity `g` (base frame).
    #[inline]
    pub fn gravity_terms(&self, finger: &Finger, g: &Vector2<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let mut tau = Vector3::zeros();
        let mut s = Matrix3::zeros();
        gravity_terms_into(
            &self.frames,
            &self.kinds,
            &finger.joints,
            g,
            None,
            &mut tau,
            &mut s,
        );
        (tau, s)
    }

    /// S_Lfk of (B6) for the contact force `f` (in Σ_Lfk).
    #[inline]
    pub fn contact_term(&self, f: &Vector2<f64>) -> Matrix3<f64> {
        let mut s = Matrix3::zeros();
        contact_term_into(&self.in_contact, &self.kinds, f, &mut s);
        s
    }

    /// ∂τ_gk/∂m_kl and ∂S_gk/∂m_kl for one link `link` of unit mass (A2, A4 are linear
    /// in the masses).
    pub fn gravity_terms_per_unit_mass(
        &self,
        finger: &Finger,
        g: &Vector2<f64>,
        link: usize,
    ) -> (Vector3<f64>, Matrix3<f64>) {
        let mut tau = Vector3::zeros();
        let mut s = Matrix3::zeros();
        // The joints after `link` have no mass outside them: their terms are zero, left
        // as the zeros of `tau`, `s` (only the sign of a zero differs).
        let inner = ..=link;
        gravity_terms_into(
            &self.frames[inner],
            &self.kinds[inner],
            &finger.joints[inner],
            g,
            Some(link),
            &mut tau,
            &mut s,
        );
        (tau, s)
    }
}

/// Kinematics of a finger with any number of joints at q_d = 0 (heap storage).
#[derive(Clone, Debug)]
pub(crate) struct ChainN {
    /// Σ_kl in the base frame.
    pub frames: Vec<Pose>,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// Σ_kl seen from Σ_Lfk.
    pub in_contact: Vec<Pose>,
    /// Σ_Lfk in the base frame.
    pub contact: Pose,
}

impl ChainN {
    /// Forward kinematics (eq 3).
    pub fn new(finger: &Finger) -> Self {
        let mut frames = Vec::with_capacity(finger.joints.len());
        let contact = finger.for_each_link_frame(|_, f| frames.push(*f));
        let inv = contact.inverse();
        ChainN {
            in_contact: frames.iter().map(|f| inv * *f).collect(),
            kinds: finger.joints.iter().map(|j| j.kind).collect(),
            frames,
            contact,
        }
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// `Lfk J` (3×n), eq (14) for n joints.
    pub fn jacobian(&self) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(3, self.len());
        jacobian_into(&self.in_contact, &self.kinds, &mut j);
        j
    }

    /// τ_gk (A2) and S_gk (A4); with `link = Some(l)` the derivatives for a unit mass of
    /// link l alone.
    pub fn gravity_terms(
        &self,
        finger: &Finger,
        g: &Vector2<f64>,
        link: Option<usize>,
    ) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.len();
        let mut tau = DVector::zeros(n);
        let mut s = DMatrix::zeros(n, n);
        gravity_terms_into(
            &self.frames,
            &self.kinds,
            &finger.joints,
            g,
            link,
            &mut tau,
            &mut s,
        );
        (tau, s)
    }

    /// S_Lfk of (B6) for n joints.
    pub fn contact_term(&self, f: &Vector2<f64>) -> DMatrix<f64> {
        let n = self.len();
        let mut s = DMatrix::zeros(n, n);
        contact_term_into(&self.in_contact, &self.kinds, f, &mut s);
        s
    }
}

/// Column l of eq (14): `Lfk B_kl [v_kl u₁; ω_kl]`, the twist of Σ_Lfk (in Σ_Lfk) per
/// unit displacement of joint l.
#[inline]
fn jacobian_into<R: Dim, C: Dim, S: RawStorageMut<f64, R, C>>(
    in_contact: &[Pose],
    kinds: &[JointKind],
    j: &mut Matrix<f64, R, C, S>,
) {
    for (l, (pose, kind)) in in_contact.iter().zip(kinds).enumerate() {
        // B [v, 0, ω]ᵀ with B's middle column and constant last row left out of the sums.
        let b = pose.b_matrix();
        let (v, w) = (kind.v(), kind.omega());
        j[(0, l)] = b[(0, 0)] * v + b[(0, 2)] * w;
        j[(1, l)] = b[(1, 0)] * v + b[(1, 2)] * w;
        j[(2, l)] = w;
    }
}

/// τ_gk (A2) and S_gk (A4) of the link masses under gravity `g` (base frame), written
/// into zeroed `tau`, `s`. With `unit_link = Some(l)` only link l counts, with unit mass:
/// the derivatives with respect to m_kl.
// Always inlined: each caller then knows its (constant) number of links and unrolls.
#[inline(always)]
fn gravity_terms_into<D: Dim, S1, S2>(
    frames: &[Pose],
    kinds: &[JointKind],
    joints: &[Joint],
    g: &Vector2<f64>,
    unit_link: Option<usize>,
    tau: &mut Vector<f64, D, S1>,
    s: &mut Matrix<f64, D, D, S2>,
) where
    S1: RawStorageMut<f64, D, U1>,
    S2: RawStorageMut<f64, D, D>,
{
    let mass = |i: usize| match unit_link {
        Some(l) if l == i => 1.0,
        Some(_) => 0.0,
        None => joints[i].mass,
    };
    // The sums over the links i ≥ l' in (A2), (A4) only need the mass M and the first
    // moment Σ m_i p_gki of those links: with a = Σ m_i p_gki − M p_kl' (base frame),
    // kl'p_gki · kl'g and kl'p_gki × kl'g are rotation invariant, so
    //   Σ m_i kl'p_gki × kl'g = a × g   and   Σ m_i kl'p_gki · kl'g = a · g.
    // Accumulating from the tip inwards makes the chain O(n) instead of O(n²).
    let mut outer_mass = 0.0;
    let mut outer_moment = Vector2::zeros();
    for lp in (0..frames.len()).rev() {
        let m = mass(lp);
        if m != 0.0 {
            outer_mass += m;
            outer_moment += m * frames[lp].transform_point(&joints[lp].com);
        }
        let frame = &frames[lp];
        let g_l = frame.inverse_transform_vector(g); // kl'g
        let a = outer_moment - outer_mass * frame.translation();
        let (v, w) = (kinds[lp].v(), kinds[lp].omega());
        let t = v * outer_mass * g_l.x + w * cross(&a, g);
        let c = v * outer_mass * g_l.y - w * a.dot(g);
        tau[lp] = -t;
        add_pattern(s, lp, -c, kinds);
    }
}

/// S_Lfk of (B6): the second-order term of the contact force `f` (in Σ_Lfk) through
/// the joint chain, `−Σ_l c_l E_l` with
/// `c_l = v_kl · u₂ᵀ(klR_Lfk f) + ω_kl · (Lfk p_klᵀ f)`; written into a zeroed `s`.
#[inline]
fn contact_term_into<D: Dim, S: RawStorageMut<f64, D, D>>(
    in_contact: &[Pose],
    kinds: &[JointKind],
    f: &Vector2<f64>,
    s: &mut Matrix<f64, D, D, S>,
) {
    for (l, pose) in in_contact.iter().enumerate() {
        let (v, w) = (kinds[l].v(), kinds[l].omega());
        let f_in_joint = pose.inverse_transform_vector(f);
        let c = v * f_in_joint.y + w * pose.translation().dot(f);
        add_pattern(s, l, -c, kinds);
    }
}

/// `s += c · E_l` with the pattern of (A4)/(B6).
#[inline]
fn add_pattern<D: Dim, S: RawStorageMut<f64, D, D>>(
    s: &mut Matrix<f64, D, D, S>,
    l: usize,
    c: f64,
    kinds: &[JointKind],
) {
    for (m, kind) in kinds.iter().enumerate().take(l) {
        let w = kind.omega();
        s[(m, l)] += c * w;
        s[(l, m)] += c * w;
    }
    s[(l, l)] += c * kinds[l].omega();
}
