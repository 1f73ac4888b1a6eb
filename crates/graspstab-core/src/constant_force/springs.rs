//! The virtual-spring parameterisation of internal forces (Svinin et al., eqs 14-18, 28-32).
//!
//! Every pair of contacts (i, j), i < j, carries α_ij = (r_i − r_j)ᵀ(f_i − f_j) (eq 14): the
//! work of the relative force on the relative position, < 0 for compression, > 0 for
//! tension. Stacked in the order (1,2), (1,3), …, (1,n), (2,3), … they give α = A_o f
//! (eq 16) and, back, f_I = P_Iα α with P_Iα = A_o⁺ (eqs 15, 18).
//!
//! **Where the paper's (18) does not hold as printed.** A_o has n(n−1)/2 rows but rank at
//! most 2n − 3 (planar) or 3n − 6 (spatial), so A_o A_oᵀ is singular for planar n ≥ 4 and
//! spatial n ≥ 5 (the paper claims n ≤ 7). Everything here uses the SVD pseudo-inverse
//! A_o⁺, which equals A_oᵀ(A_o A_oᵀ)⁻¹ whenever that inverse exists, and
//! (A_o A_oᵀ)⁺ = (A_o⁺)ᵀ A_o⁺ in place of (A_o A_oᵀ)⁻¹ in (29) and (32).

use nalgebra::{DMatrix, DVector, Vector3};

use crate::constant_force::decomposition::contacts_error;
use crate::error::{GraspError, Result};
use crate::linalg::pseudo_inverse;

/// Relative tolerance on singular values of A_o below which they count as zero.
const RANK_TOLERANCE: f64 = 1e-10;

/// A_o, its pseudo-inverse and the pair geometry of a set of contact points.
///
/// ```
/// use graspstab_core::constant_force::VirtualSprings;
/// use nalgebra::DMatrix;
/// // Three planar contacts (rows), α ordered (1,2), (1,3), (2,3).
/// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
/// let springs = VirtualSprings::new(&pts).unwrap();
/// assert_eq!(springs.pairs, vec![(1, 2), (1, 3), (2, 3)]);
/// assert!(springs.gram_invertible && springs.spans_internal_forces());
/// // A squeeze between contacts 1 and 2 only: α = (−1, 0, 0) gives forces with α(f) = α.
/// let alpha = nalgebra::DVector::from_vec(vec![-1.0, 0.0, 0.0]);
/// let f = springs.forces(&alpha);
/// assert!((springs.alpha(&f).unwrap() - &alpha).norm() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct VirtualSprings {
    /// 2 (planar) or 3 (spatial).
    pub dim: usize,
    /// Number of contacts n.
    pub contacts: usize,
    /// The pairs (i, j), i < j, 1-based as in the paper's α_ij, in the order of α.
    pub pairs: Vec<(usize, usize)>,
    /// r_ij = r_i − r_j = ρ_i − ρ_j per pair (rows, n(n−1)/2 × dim).
    pub differences: DMatrix<f64>,
    /// A_o (eq 16): row p has r_ijᵀ in block i and −r_ijᵀ in block j (n(n−1)/2 × dim·n).
    pub a_o: DMatrix<f64>,
    /// P_Iα = A_o⁺ (eq 18) by a Jacobi SVD (dim·n × n(n−1)/2).
    pub a_o_pinv: DMatrix<f64>,
    /// rank A_o.
    pub rank: usize,
    /// Dimension of the internal forces, 2n − 3 (planar) or 3n − 6 (spatial; 1 for two
    /// spatial contacts, the squeeze along their line).
    pub internal_dimension: usize,
    /// Whether A_o A_oᵀ is invertible, i.e. the paper's explicit form (18) applies.
    pub gram_invertible: bool,
}

impl VirtualSprings {
    /// Builds A_o (eqs 16-17) and A_o⁺ for contact points given as the rows of `points`
    /// (n × 2 or n × 3; any common origin, only differences matter), with α in the order
    /// (1,2), (1,3), …, (1,n), (2,3), … (see [`VirtualSprings::with_pairs`] for others).
    pub fn new(points: &DMatrix<f64>) -> Result<Self> {
        let n = points.nrows();
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i + 1, j + 1)))
            .collect();
        Self::with_pairs(points, &pairs)
    }

    /// Like [`VirtualSprings::new`] with α ordered as `pairs` (1-based (i, j), i ≠ j, each
    /// unordered pair at most once; α_ij = α_ji). The paper's eq (17) is the n = 3 case
    /// with `pairs = [(2, 3), (3, 1), (1, 2)]`.
    ///
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::DMatrix;
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::with_pairs(&pts, &[(2, 3), (3, 1), (1, 2)]).unwrap();
    /// // Row 2 of eq (17): [−r_31ᵀ, 0, r_31ᵀ] with r_31 = r_3 − r_1.
    /// let r31 = pts.row(2) - pts.row(0);
    /// assert_eq!(s.a_o[(1, 0)], -r31[0]);
    /// assert_eq!(s.a_o[(1, 4)], r31[0]);
    /// assert_eq!(s.a_o[(1, 2)], 0.0);
    /// ```
    pub fn with_pairs(points: &DMatrix<f64>, pairs: &[(usize, usize)]) -> Result<Self> {
        let (n, dim) = points.shape();
        if dim != 2 && dim != 3 {
            return Err(GraspError::OutOfRange {
                key: "dim".into(),
                reason: format!("contact points must have 2 or 3 coordinates, got {dim}"),
            });
        }
        if n < 2 {
            return Err(contacts_error(format!(
                "virtual springs (eq 14) need at least 2 contacts, got {n}"
            )));
        }
        check_pairs(pairs, n)?;
        let mut differences = DMatrix::zeros(pairs.len(), dim);
        let mut a_o = DMatrix::zeros(pairs.len(), dim * n);
        for (p, &(i, j)) in pairs.iter().enumerate() {
            let d = points.row(i - 1) - points.row(j - 1);
            differences.row_mut(p).copy_from(&d);
            for c in 0..dim {
                a_o[(p, dim * (i - 1) + c)] = d[c];
                a_o[(p, dim * (j - 1) + c)] = -d[c];
            }
        }
        let largest = a_o.amax();
        if !largest.is_finite() {
            return Err(contacts_error(
                "the contact points are not finite numbers".into(),
            ));
        }
        if !(largest > 0.0) {
            return Err(contacts_error(
                "all contact points coincide: A_o (eq 16) is zero".into(),
            ));
        }
        let (a_o_pinv, rank) = pseudo_inverse(&a_o, RANK_TOLERANCE);
        let internal_dimension = if dim == 2 {
            2 * n - 3
        } else if n == 2 {
            // Two contacts: only the squeeze along their line is internal (3n − 5).
            1
        } else {
            (3 * n).saturating_sub(6)
        };
        Ok(VirtualSprings {
            dim,
            contacts: n,
            gram_invertible: rank == pairs.len(),
            pairs: pairs.to_vec(),
            differences,
            a_o,
            a_o_pinv,
            rank,
            internal_dimension,
        })
    }

    /// Whether α describes every internal force (rank A_o = 2n − 3 or 3n − 6). Fails for
    /// coplanar spatial contacts with n ≥ 4: forces normal to their plane are internal but
    /// invisible to α (they add nothing to K either).
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// assert!(s.spans_internal_forces()); // 3 pairs, 2n − 3 = 3 internal forces
    /// ```
    pub fn spans_internal_forces(&self) -> bool {
        self.rank >= self.internal_dimension
    }

    /// α = A_o f (eqs 14, 16) for forces given as rows (n × dim).
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let f = DMatrix::from_row_slice(3, 2, &[-1.0, 0.0, 0.5, 0.0, 0.5, 0.0]);
    /// let alpha = s.alpha(&f).unwrap();
    /// assert!((alpha[0] - 0.03 * -1.5).abs() < 1e-15); // (r_1 − r_2)ᵀ(f_1 − f_2)
    /// ```
    pub fn alpha(&self, forces: &DMatrix<f64>) -> Result<DVector<f64>> {
        if forces.shape() != (self.contacts, self.dim) {
            return Err(GraspError::Invalid(format!(
                "alpha: forces are {}×{}, expected {}×{}",
                forces.nrows(),
                forces.ncols(),
                self.contacts,
                self.dim
            )));
        }
        Ok(&self.a_o * stack(forces))
    }

    /// Internal forces f_I = P_Iα α = A_o⁺ α (eqs 15, 18) as rows (n × dim). For α outside
    /// the range of A_o (possible when n(n−1)/2 > rank) this is the least-squares fit; see
    /// [`VirtualSprings::realisation_error`].
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let f = s.forces(&DVector::from_vec(vec![-0.1, -0.1, 0.2]));
    /// let total: f64 = f.column(0).sum() + f.column(1).sum();
    /// assert!(total.abs() < 1e-12); // internal: no net force
    /// ```
    pub fn forces(&self, alpha: &DVector<f64>) -> DMatrix<f64> {
        unstack(&(&self.a_o_pinv * alpha), self.dim)
    }

    /// max |α − A_o A_o⁺ α|: zero iff the given α are realisable by some forces.
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// assert!(s.realisation_error(&DVector::from_vec(vec![1.0, 2.0, 3.0])) < 1e-12); // n = 3: any α
    /// ```
    pub fn realisation_error(&self, alpha: &DVector<f64>) -> f64 {
        (alpha - &self.a_o * (&self.a_o_pinv * alpha)).amax()
    }

    /// β = (A_o A_oᵀ)⁻¹ α (eq 29), with (A_o A_oᵀ)⁺ = (A_o⁺)ᵀ A_o⁺ where the inverse does
    /// not exist. β are the spring "masses" of eq (28): f_I = A_oᵀ β.
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let alpha = DVector::from_vec(vec![-0.1, 0.2, 0.05]);
    /// let f = s.forces(&alpha);
    /// let from_beta = s.a_o.transpose() * s.beta(&alpha); // f_I = A_oᵀ β
    /// assert!((from_beta - graspstab_core::constant_force::block_vector(&f)).amax() < 1e-12);
    /// ```
    pub fn beta(&self, alpha: &DVector<f64>) -> DVector<f64> {
        self.a_o_pinv.transpose() * (&self.a_o_pinv * alpha)
    }

    /// K_I = Σ β_p {(r_pᵀ r_p) I − r_p r_pᵀ} (eq 28) (1×1 planar: Σ β_p |r_p|²).
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let alpha = DVector::from_vec(vec![-0.1, 0.2, 0.05]);
    /// let k = s.stiffness(&s.beta(&alpha));
    /// assert!((k[(0, 0)] - alpha.sum() / 3.0).abs() < 1e-12); // planar: (27)
    /// ```
    pub fn stiffness(&self, beta: &DVector<f64>) -> DMatrix<f64> {
        let size = if self.dim == 2 { 1 } else { 3 };
        let mut k = DMatrix::zeros(size, size);
        for (p, b) in beta.iter().enumerate() {
            let r = self.differences.row(p).transpose();
            if self.dim == 2 {
                k[(0, 0)] += b * r.norm_squared();
            } else {
                k += (DMatrix::identity(3, 3) * r.norm_squared() - &r * r.transpose()) * *b;
            }
        }
        k
    }

    /// Γ_β (eq 31): zero diagonal, {Γ_β}_pq = |r_p × r_q|² (planar: (r_p × r_q)²).
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let g = s.gamma_beta();
    /// assert_eq!(g[(0, 0)], 0.0);
    /// assert!(g[(0, 1)] > 0.0 && (g[(0, 1)] - g[(1, 0)]).abs() < 1e-18);
    /// ```
    pub fn gamma_beta(&self) -> DMatrix<f64> {
        let m = self.pairs.len();
        DMatrix::from_fn(m, m, |p, q| {
            if p == q {
                0.0
            } else {
                self.pair_cross(p, q).norm_squared()
            }
        })
    }

    /// Γ_α = (A_o A_oᵀ)⁻¹ Γ_β (A_o A_oᵀ)⁻¹ (eq 32), pseudo-inverse where singular, so that
    /// αᵀ Γ_α α = βᵀ Γ_β β.
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let alpha = DVector::from_vec(vec![-0.1, 0.2, 0.05]);
    /// let beta = s.beta(&alpha);
    /// let by_alpha = alpha.dot(&(s.gamma_alpha() * &alpha));
    /// assert!((by_alpha - beta.dot(&(s.gamma_beta() * &beta))).abs() < 1e-12 * by_alpha.abs());
    /// ```
    pub fn gamma_alpha(&self) -> DMatrix<f64> {
        let gram_pinv = self.a_o_pinv.transpose() * &self.a_o_pinv;
        &gram_pinv * self.gamma_beta() * &gram_pinv
    }

    /// The matrix of eq (33), A_o⁺ Γ_β (A_o⁺)ᵀ (dim·n square): f_Iᵀ (it) f_I = βᵀ Γ_β β,
    /// since β = (A_o⁺)ᵀ f_I.
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let alpha = DVector::from_vec(vec![-0.1, 0.2, 0.05]);
    /// let f = graspstab_core::constant_force::block_vector(&s.forces(&alpha));
    /// let beta = s.beta(&alpha);
    /// let by_f = f.dot(&(s.gamma_forces() * &f));
    /// assert!((by_f - beta.dot(&(s.gamma_beta() * &beta))).abs() < 1e-9 * by_f.abs());
    /// ```
    pub fn gamma_forces(&self) -> DMatrix<f64> {
        &self.a_o_pinv * self.gamma_beta() * self.a_o_pinv.transpose()
    }

    /// M = Σ β_p r_p r_pᵀ (3×3, spatial; 2×2 planar), so that K_I = (tr M) I − M (eq 28)
    /// with tr M = λ₁ = (1/n) Σ α. Its eigenvalues μ give those of K_I as λ₁ − μ; by the
    /// Lagrange identity ½ βᵀ Γ_β β is the sum of its principal 2×2 minors.
    /// ```
    /// use graspstab_core::constant_force::VirtualSprings;
    /// use nalgebra::{DMatrix, DVector};
    /// let pts = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
    /// let s = VirtualSprings::new(&pts).unwrap();
    /// let beta = s.beta(&DVector::from_vec(vec![-0.1, 0.2, 0.05]));
    /// let m = s.spring_moment(&beta);
    /// assert!((m.trace() - s.stiffness(&beta)[(0, 0)]).abs() < 1e-12); // tr M = λ₁
    /// ```
    pub fn spring_moment(&self, beta: &DVector<f64>) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.dim, self.dim);
        for (p, b) in beta.iter().enumerate() {
            let r = self.differences.row(p).transpose();
            m += &r * r.transpose() * *b;
        }
        m
    }

    fn pair_cross(&self, p: usize, q: usize) -> Vector3<f64> {
        let v = |p: usize| {
            let r = self.differences.row(p);
            Vector3::new(r[0], r[1], if self.dim == 3 { r[2] } else { 0.0 })
        };
        v(p).cross(&v(q))
    }
}

/// Rows (n × d) to the block vector {f_1ᵀ, …, f_nᵀ}ᵀ.
pub(crate) fn stack(rows: &DMatrix<f64>) -> DVector<f64> {
    DVector::from_column_slice(rows.transpose().as_slice())
}

/// The block vector back to rows (n × d).
pub(crate) fn unstack(v: &DVector<f64>, dim: usize) -> DMatrix<f64> {
    DMatrix::from_row_slice(v.len() / dim, dim, v.as_slice())
}

/// Pairs must be 1-based, within 1..=n, of distinct contacts, each unordered pair once.
fn check_pairs(pairs: &[(usize, usize)], n: usize) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    for (p, &(i, j)) in pairs.iter().enumerate() {
        let key = format!("internal.pairs[{p}]");
        if i == 0 || j == 0 || i > n || j > n {
            return Err(GraspError::OutOfRange {
                key,
                reason: format!("({i}, {j}) names a contact outside 1..={n}"),
            });
        }
        if i == j {
            return Err(GraspError::OutOfRange {
                key,
                reason: format!("({i}, {j}) joins a contact to itself"),
            });
        }
        if !seen.insert((i.min(j), i.max(j))) {
            return Err(GraspError::OutOfRange {
                key,
                reason: format!("the pair ({i}, {j}) is listed twice"),
            });
        }
    }
    Ok(())
}
