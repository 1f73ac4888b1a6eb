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

use crate::error::{GraspError, Result};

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
    /// P_Iα = A_o⁺ (eq 18) by SVD (dim·n × n(n−1)/2).
    pub a_o_pinv: DMatrix<f64>,
    /// rank A_o.
    pub rank: usize,
    /// Dimension of the internal forces, 2n − 3 (planar) or 3n − 6 (spatial).
    pub internal_dimension: usize,
    /// Whether A_o A_oᵀ is invertible, i.e. the paper's explicit form (18) applies.
    pub gram_invertible: bool,
}

impl VirtualSprings {
    /// Builds A_o (eqs 16-17, general ordering) and A_o⁺ for contact points given as the
    /// rows of `points` (n × 2 or n × 3; any common origin, only differences matter).
    pub fn new(points: &DMatrix<f64>) -> Result<Self> {
        let (n, dim) = points.shape();
        if dim != 2 && dim != 3 {
            return Err(GraspError::Invalid(format!(
                "contact points must have 2 or 3 coordinates, got {dim}"
            )));
        }
        if n < 2 {
            return Err(GraspError::Invalid(format!(
                "virtual springs need at least 2 contacts, got {n}"
            )));
        }
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i + 1, j + 1)))
            .collect();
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
        let svd = a_o.clone().svd(true, true);
        let sigma_max = svd.singular_values.max();
        if !sigma_max.is_finite() || !(sigma_max > 0.0) {
            return Err(GraspError::Invalid(
                "the contact points coincide or are not finite: A_o (eq 16) is zero".into(),
            ));
        }
        let cut = RANK_TOLERANCE * sigma_max;
        let rank = svd.singular_values.iter().filter(|&&s| s > cut).count();
        let a_o_pinv = svd
            .pseudo_inverse(cut)
            .map_err(|e| GraspError::Invalid(format!("pseudo-inverse of A_o: {e}")))?;
        let internal_dimension = if dim == 2 { 2 * n - 3 } else { (3 * n).saturating_sub(6) };
        Ok(VirtualSprings {
            dim,
            contacts: n,
            gram_invertible: rank == pairs.len(),
            pairs,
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
    pub fn spans_internal_forces(&self) -> bool {
        self.rank >= self.internal_dimension
    }

    /// α = A_o f (eqs 14, 16) for forces given as rows (n × dim).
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
    pub fn forces(&self, alpha: &DVector<f64>) -> DMatrix<f64> {
        unstack(&(&self.a_o_pinv * alpha), self.dim)
    }

    /// max |α − A_o A_o⁺ α|: zero iff the given α are realisable by some forces.
    pub fn realisation_error(&self, alpha: &DVector<f64>) -> f64 {
        (alpha - &self.a_o * (&self.a_o_pinv * alpha)).amax()
    }

    /// β = (A_o A_oᵀ)⁻¹ α (eq 29), with (A_o A_oᵀ)⁺ = (A_o⁺)ᵀ A_o⁺ where the inverse does
    /// not exist. β are the spring "masses" of eq (28): f_I = A_oᵀ β.
    pub fn beta(&self, alpha: &DVector<f64>) -> DVector<f64> {
        self.a_o_pinv.transpose() * (&self.a_o_pinv * alpha)
    }

    /// K_I = Σ β_p {(r_pᵀ r_p) I − r_p r_pᵀ} (eq 28) (1×1 planar: Σ β_p |r_p|²).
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
    pub fn gamma_alpha(&self) -> DMatrix<f64> {
        let gram_pinv = self.a_o_pinv.transpose() * &self.a_o_pinv;
        &gram_pinv * self.gamma_beta() * &gram_pinv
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
