//! The full constant-force analysis of one force set: K, its eigen-decomposition, the
//! decomposition f = f_G + f_I, K_G, K_I, α, β, γ and the stability conditions (22), (27),
//! (33) of Svinin et al.

use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

use crate::constant_force::checks::{
    check_body, check_dim, check_finite, check_forces, check_points, embed_rows, embed_vector,
    lift, planar, rows_of, truncate,
};
use crate::constant_force::decomposition::{
    planar_gravity_part, planar_internal_part, spatial_gravity_part, spatial_internal_part,
};
use crate::constant_force::springs::{stack, unstack, VirtualSprings};
use crate::constant_force::stiffness::stiffness_tensor;
use crate::constant_force::verdict::{Condition, Verdict, VerdictInputs};
use crate::error::{GraspError, Result};
use crate::linalg::symmetric_eigen;

#[cfg(feature = "serde")]
use crate::constant_force::ser;

/// Relative size below which equilibrium residuals count as zero.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;
/// Relative size (of Σ|ρ_i||f_i|) below which a stiffness value counts as zero.
const STIFFNESS_TOLERANCE: f64 = 1e-10;
/// Relative squared out-of-plane spread below which spatial contacts count as coplanar.
const COPLANAR_TOLERANCE: f64 = 1e-14;

/// How far a force set is from the static equations (2).
///
/// ```
/// use graspstab_core::constant_force::analyse_spatial;
/// use nalgebra::Vector3;
/// let pts = [Vector3::new(0.03, 0.0, 0.0), Vector3::new(-0.015, 0.026, 0.0), Vector3::new(-0.015, -0.026, 0.0)];
/// let mut f: Vec<_> = pts.iter().map(|p| p * 100.0).collect();
/// f[0].y += 1.0; // unbalanced: a net force and a net moment
/// let r = analyse_spatial(&pts, &f, 0.0, Vector3::zeros()).unwrap().residuals;
/// assert!(!r.in_equilibrium && (r.moment[2] - 0.03).abs() < 1e-15);
/// assert!(r.asymmetry.is_some()); // K − Kᵀ = Ω(Σ ρ × f)
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Residuals {
    /// Σ f_i + m g (zero in equilibrium).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub force: DVector<f64>,
    /// Σ ρ_i × f_i (1 entry planar, 3 spatial; zero in equilibrium). It is −∇Π(0) (eq 4).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub moment: DVector<f64>,
    /// Both residuals below 1e-9 of their natural scale (Σ|f_i| + m|g|, Σ|ρ_i||f_i|).
    pub in_equilibrium: bool,
    /// K − Kᵀ = Ω(Σ ρ_i × f_i) (spatial, present only when not in equilibrium).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::opt_rows"))]
    pub asymmetry: Option<DMatrix<f64>>,
}

/// Everything the constant-force theory says about one force set.
///
/// Vectors per contact are rows (n × dim); stiffness matrices are 1×1 in the plane (the
/// scalar of eq 6) and 3×3 in space. With the `serde` feature it serialises to JSON with
/// the paper's names (`K`, `f_G`, `f_I`, `alpha`, `K_G`, `K_I`, `gamma`, ...); there,
/// `eigenvectors[i]` (a row) belongs to `eigenvalues[i]`.
///
/// ```
/// use graspstab_core::constant_force::analyse_planar;
/// use nalgebra::Vector2;
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)]; // squeeze + weight
/// let a = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8)).unwrap();
/// assert!((a.stiffness[(0, 0)] + 0.4).abs() < 1e-15);
/// assert!((a.alpha[0] + 0.8).abs() < 1e-15); // α_12 < 0: compression
/// assert!(!a.verdict.stable && !a.verdict.internal_linear.satisfied);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ConstantForceAnalysis {
    /// 2 or 3.
    pub dim: usize,
    /// Number of contacts.
    pub n: usize,
    /// ρ_i, the contact points from the centre of mass (rows, m).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
    pub rho: DMatrix<f64>,
    /// f_i, the forces on the body (rows, N).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
    pub forces: DMatrix<f64>,
    /// Body mass m (kg).
    pub mass: f64,
    /// Gravity g (m/s²).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub gravity: DVector<f64>,
    /// K = Σ (ρ_iᵀ f_i) I − ρ_i f_iᵀ (eq 5; planar the scalar Σ ρ_iᵀ f_i of eq 6), N·m/rad.
    #[cfg_attr(feature = "serde", serde(rename = "K", serialize_with = "ser::rows"))]
    pub stiffness: DMatrix<f64>,
    /// (K + Kᵀ)/2, the Hessian of Π(θ) at θ = 0.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "K_symmetric", serialize_with = "ser::rows")
    )]
    pub stiffness_symmetric: DMatrix<f64>,
    /// Eigenvalues of the symmetric part of K, ascending.
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub eigenvalues: DVector<f64>,
    /// Unit eigenvectors as columns matching `eigenvalues`, each signed so that its
    /// largest-magnitude component is positive (rotation axes; in the plane just \[1\]).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::columns"))]
    pub eigenvectors: DMatrix<f64>,
    /// Equilibrium residuals.
    pub residuals: Residuals,
    /// ρ_c, the geometric centre (eq 8).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub rho_c: DVector<f64>,
    /// r_i = ρ_i − ρ_c (rows).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
    pub r: DMatrix<f64>,
    /// J_c (eq 10; 1×1 = Σ|r_i|² planar).
    #[cfg_attr(feature = "serde", serde(rename = "J_c", serialize_with = "ser::rows"))]
    pub j_c: DMatrix<f64>,
    /// f_G = B_o⁺ Φ_o, the minimum-norm gravity-balancing forces (eq 12; rows).
    #[cfg_attr(feature = "serde", serde(rename = "f_G", serialize_with = "ser::rows"))]
    pub f_gravity: DMatrix<f64>,
    /// f_I = P_I f, the internal forces (eq 13 with φ = f; rows). In equilibrium
    /// f = f_G + f_I.
    #[cfg_attr(feature = "serde", serde(rename = "f_I", serialize_with = "ser::rows"))]
    pub f_internal: DMatrix<f64>,
    /// f − f_G − f_I = B_o⁺ (B_o f − Φ_o), the part of f that violates the static
    /// equations; present only when not in equilibrium.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "f_unbalanced", serialize_with = "ser::opt_rows")
    )]
    pub f_unbalanced: Option<DMatrix<f64>>,
    /// The pairs (i, j) of α, 1-based.
    pub pairs: Vec<(usize, usize)>,
    /// α_ij = (r_i − r_j)ᵀ(f_i − f_j) (eq 14), in the order of `pairs`. α(f_G) = 0, so
    /// α(f) = α(f_I).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub alpha: DVector<f64>,
    /// β = (A_o A_oᵀ)⁺ α (eq 29), so that f_I = A_oᵀ β.
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub beta: DVector<f64>,
    /// rank A_o.
    #[cfg_attr(feature = "serde", serde(rename = "A_o_rank"))]
    pub a_o_rank: usize,
    /// Whether A_o A_oᵀ is invertible, i.e. eq (18) as printed applies (planar n ≤ 3,
    /// spatial n ≤ 4).
    #[cfg_attr(feature = "serde", serde(rename = "A_o_AoT_invertible"))]
    pub a_o_gram_invertible: bool,
    /// Whether α parameterises all internal forces (false for collinear planar or coplanar
    /// spatial contacts with forces across their line/plane, which add nothing to K).
    pub alpha_spans_internal_forces: bool,
    /// K_G = K(f_G) (eqs 20-22).
    #[cfg_attr(feature = "serde", serde(rename = "K_G", serialize_with = "ser::rows"))]
    pub k_gravity: DMatrix<f64>,
    /// Eigenvalues of K_G, ascending.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "K_G_eigenvalues", serialize_with = "ser::vector")
    )]
    pub k_gravity_eigenvalues: DVector<f64>,
    /// K_I = K(f_I) = Σ β_p {(r_pᵀ r_p) I − r_p r_pᵀ} (eqs 27-28).
    #[cfg_attr(feature = "serde", serde(rename = "K_I", serialize_with = "ser::rows"))]
    pub k_internal: DMatrix<f64>,
    /// Eigenvalues of K_I, ascending.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "K_I_eigenvalues", serialize_with = "ser::vector")
    )]
    pub k_internal_eigenvalues: DVector<f64>,
    /// λ₁ = (1/n) Σ α (eq 27): K_I itself in the plane; ½ tr K_I in space (always), and an
    /// eigenvalue of K_I only for coplanar contacts.
    pub lambda1: f64,
    /// Spatial: γ(α) = det K_I / λ₁ (eq 30); `None` in the plane or when λ₁ = 0.
    pub gamma: Option<f64>,
    /// Spatial: βᵀ Γ_β β = αᵀ Γ_α α (eqs 31-33 as printed). Always 2 e₂(M) (M = λ₁ I − K_I);
    /// for coplanar contacts that is 2γ, not γ as the paper states.
    #[cfg_attr(feature = "serde", serde(rename = "beta_Gamma_beta"))]
    pub gamma_form: Option<f64>,
    /// Spatial: det M, M = Σ β_p r_p r_pᵀ, zero for coplanar contacts; in general
    /// det K_I = λ₁ · ½ βᵀ Γ_β β − det M.
    #[cfg_attr(feature = "serde", serde(rename = "det_M"))]
    pub spring_moment_determinant: Option<f64>,
    /// Spatial, coplanar contacts: the eigenvalues of K_I by eq (30),
    /// λ₁ and (λ₁ ± √(λ₁² − 4γ))/2 with γ = ½ αᵀ Γ_α α, ascending.
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::opt_vector"))]
    pub eq30_eigenvalues: Option<DVector<f64>>,
    /// All contacts in one plane (the precondition of eq 30). Always true planar.
    pub coplanar: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// A_o and its pseudo-inverse (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub springs: VirtualSprings,
}

impl ConstantForceAnalysis {
    /// The name (as serialised) of the first result that is not a finite number, if any.
    fn first_non_finite(&self) -> Option<&'static str> {
        fn finite<'a>(xs: impl IntoIterator<Item = &'a f64>) -> bool {
            xs.into_iter().all(|x| x.is_finite())
        }
        let condition = |c: &Option<Condition>| c.as_ref().is_none_or(|c| c.value.is_finite());
        let v = &self.verdict;
        [
            ("K", finite(&self.stiffness)),
            ("K_symmetric", finite(&self.stiffness_symmetric)),
            ("eigenvalues", finite(&self.eigenvalues)),
            ("eigenvectors", finite(&self.eigenvectors)),
            ("residuals.force", finite(&self.residuals.force)),
            ("residuals.moment", finite(&self.residuals.moment)),
            (
                "residuals.asymmetry",
                self.residuals.asymmetry.as_ref().is_none_or(finite),
            ),
            ("rho_c", finite(&self.rho_c)),
            ("r", finite(&self.r)),
            ("J_c", finite(&self.j_c)),
            ("f_G", finite(&self.f_gravity)),
            ("f_I", finite(&self.f_internal)),
            (
                "f_unbalanced",
                self.f_unbalanced.as_ref().is_none_or(finite),
            ),
            ("alpha", finite(&self.alpha)),
            ("beta", finite(&self.beta)),
            ("K_G", finite(&self.k_gravity)),
            ("K_G_eigenvalues", finite(&self.k_gravity_eigenvalues)),
            ("K_I", finite(&self.k_internal)),
            ("K_I_eigenvalues", finite(&self.k_internal_eigenvalues)),
            ("lambda1", self.lambda1.is_finite()),
            ("gamma", self.gamma.is_none_or(f64::is_finite)),
            (
                "beta_Gamma_beta",
                self.gamma_form.is_none_or(f64::is_finite),
            ),
            (
                "det_M",
                self.spring_moment_determinant.is_none_or(f64::is_finite),
            ),
            (
                "eq30_eigenvalues",
                self.eq30_eigenvalues.as_ref().is_none_or(finite),
            ),
            ("verdict.min_eigenvalue", v.min_eigenvalue.is_finite()),
            ("verdict.gravity", v.gravity.value.is_finite()),
            (
                "verdict.internal_linear",
                v.internal_linear.value.is_finite(),
            ),
            ("verdict.internal_quadric", condition(&v.internal_quadric)),
            ("verdict.internal_general", condition(&v.internal_general)),
        ]
        .into_iter()
        .find_map(|(name, ok)| (!ok).then_some(name))
    }

    /// P_I = I − B_c⁺ B_c (eq 11), the orthogonal projector onto the internal forces, as a
    /// (dim·n)² matrix acting on the block vector {f_1ᵀ, …, f_nᵀ}ᵀ.
    ///
    /// ```
    /// use graspstab_core::constant_force::{analyse_planar, block_vector};
    /// use nalgebra::Vector2;
    /// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.01), Vector2::new(0.0, -0.02)];
    /// let f = [Vector2::new(-3.0, 1.0), Vector2::new(2.0, -1.0), Vector2::new(1.0, 0.0)];
    /// let a = analyse_planar(&pts, &f, 0.0, Vector2::zeros()).unwrap();
    /// let p = a.internal_projector().unwrap();
    /// assert!((&p * &p - &p).amax() < 1e-12); // a projector
    /// assert!((&p * block_vector(&a.f_gravity)).amax() < 1e-12);
    /// ```
    pub fn internal_projector(&self) -> Result<DMatrix<f64>> {
        internal_projector(&self.rho)
    }

    /// f = f_G + P_Iα α (eq 15) for other spring parameters α (same pairs) on the same body.
    ///
    /// ```
    /// use graspstab_core::constant_force::analyse_planar;
    /// use nalgebra::{DVector, Vector2};
    /// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
    /// let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)];
    /// let a = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8)).unwrap();
    /// let pulled = a.forces_from_alpha(&DVector::from_vec(vec![0.8])).unwrap();
    /// assert!((pulled[(0, 0)] - 10.0).abs() < 1e-12); // the squeeze turned into a pull
    /// ```
    pub fn forces_from_alpha(&self, alpha: &DVector<f64>) -> Result<DMatrix<f64>> {
        forces_from_alpha_with_pairs(&self.rho, &self.pairs, alpha, self.mass, &self.gravity)
    }
}

/// Analyses a planar force set: contact points `points` from the centre of mass, forces
/// `forces` on the body, mass `mass` and gravity `gravity`.
///
/// Errors (never panics) on fewer than 2 contacts, coincident contact points, mismatched
/// lengths, non-finite numbers or a negative mass. See [`ConstantForceAnalysis`].
pub fn analyse_planar(
    points: &[Vector2<f64>],
    forces: &[Vector2<f64>],
    mass: f64,
    gravity: Vector2<f64>,
) -> Result<ConstantForceAnalysis> {
    analyse_embedded(
        2,
        &lift(points),
        &lift(forces),
        mass,
        Vector3::new(gravity.x, gravity.y, 0.0),
        None,
    )
}

/// Analyses a spatial force set (see [`analyse_planar`]).
///
/// Errors on fewer than 3 or collinear contacts (contacts on one line that cannot hold
/// the weight give [`GraspError::InfeasibleBalance`]), coincident points, mismatched
/// lengths, non-finite numbers or a negative mass.
///
/// ```
/// use graspstab_core::constant_force::analyse_spatial;
/// use nalgebra::Vector3;
/// // Three fingers pulling outwards along their radius vectors (tension, eq 7): stable.
/// let pts = [Vector3::new(0.03, 0.0, 0.0), Vector3::new(-0.015, 0.026, 0.0), Vector3::new(-0.015, -0.026, 0.0)];
/// let f: Vec<_> = pts.iter().map(|p| p * 100.0).collect();
/// let a = analyse_spatial(&pts, &f, 0.0, Vector3::zeros()).unwrap();
/// assert!(a.verdict.stable && a.coplanar);
/// assert!(a.verdict.internal_quadric.unwrap().satisfied);
/// ```
pub fn analyse_spatial(
    points: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<ConstantForceAnalysis> {
    analyse_embedded(3, points, forces, mass, gravity, None)
}

/// The analysis from rows (n × 2 or n × 3 contact points and forces), with α ordered as
/// `pairs` (default (1,2), (1,3), …): the entry used by the TOML input and by bindings.
///
/// ```
/// use graspstab_core::constant_force::analyse_rows;
/// use nalgebra::{DMatrix, DVector};
/// let rho = DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]);
/// let f = DMatrix::from_row_slice(2, 2, &[-10.0, 0.49, 10.0, 0.49]);
/// let g = DVector::from_vec(vec![0.0, -9.8]);
/// let a = analyse_rows(&rho, &f, 0.1, &g, None).unwrap();
/// assert!((a.k_internal[(0, 0)] + 0.4).abs() < 1e-12 && a.k_gravity[(0, 0)].abs() < 1e-15);
/// ```
pub fn analyse_rows(
    points: &DMatrix<f64>,
    forces: &DMatrix<f64>,
    mass: f64,
    gravity: &DVector<f64>,
    pairs: Option<&[(usize, usize)]>,
) -> Result<ConstantForceAnalysis> {
    let dim = points.ncols();
    check_dim(dim)?;
    check_shapes(points, gravity)?;
    if forces.shape() != points.shape() {
        return Err(GraspError::OutOfRange {
            key: "contact.force".into(),
            reason: format!(
                "forces are {}×{} but the contact points are {}×{}",
                forces.nrows(),
                forces.ncols(),
                points.nrows(),
                points.ncols()
            ),
        });
    }
    analyse_embedded(
        dim,
        &embed_rows(points),
        &embed_rows(forces),
        mass,
        embed_vector(gravity),
        pairs,
    )
}

/// f = B_o⁺ Φ_o + P_Iα α (eq 15) with P_Iα = A_o⁺ (eq 18, pseudo-inverse wherever A_o A_oᵀ
/// is singular): the forces (rows, n × dim) of a body whose contact points are the rows of
/// `points`, given its mass, gravity and the spring parameters α, one per pair in the order
/// (1,2), (1,3), …, (2,3), …
///
/// Errors if α has the wrong length or is not realisable (planar n ≥ 4, spatial n ≥ 5 have
/// more α than internal forces, so α must satisfy rank conditions).
///
/// ```
/// use graspstab_core::constant_force::forces_from_alpha;
/// use nalgebra::{DMatrix, DVector};
/// let rho = DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]);
/// let f = forces_from_alpha(&rho, &DVector::from_vec(vec![-0.8]), 0.1, &DVector::from_vec(vec![0.0, -9.8])).unwrap();
/// // α_12 = r_12ᵀ f_12 = 0.04 · (f_1x − f_2x) = −0.8: a 10 N squeeze, plus the weight.
/// assert!((f[(0, 0)] + 10.0).abs() < 1e-12 && (f[(1, 1)] - 0.49).abs() < 1e-12);
/// ```
pub fn forces_from_alpha(
    points: &DMatrix<f64>,
    alpha: &DVector<f64>,
    mass: f64,
    gravity: &DVector<f64>,
) -> Result<DMatrix<f64>> {
    let springs = VirtualSprings::new(points)?;
    forces_from_alpha_with_pairs(points, &springs.pairs, alpha, mass, gravity)
}

/// [`forces_from_alpha`] with α ordered as `pairs` (1-based).
///
/// ```
/// use graspstab_core::constant_force::{forces_from_alpha, forces_from_alpha_with_pairs};
/// use nalgebra::{DMatrix, DVector};
/// let rho = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
/// let g = DVector::from_vec(vec![0.0, -9.8]);
/// // The paper's order (eq 17) {α_23, α_31, α_12} against the default (1,2), (1,3), (2,3).
/// let a = forces_from_alpha_with_pairs(&rho, &[(2, 3), (3, 1), (1, 2)],
///     &DVector::from_vec(vec![-0.3, -0.2, -0.1]), 0.2, &g).unwrap();
/// let b = forces_from_alpha(&rho, &DVector::from_vec(vec![-0.1, -0.2, -0.3]), 0.2, &g).unwrap();
/// assert!((a - b).amax() < 1e-12);
/// ```
pub fn forces_from_alpha_with_pairs(
    points: &DMatrix<f64>,
    pairs: &[(usize, usize)],
    alpha: &DVector<f64>,
    mass: f64,
    gravity: &DVector<f64>,
) -> Result<DMatrix<f64>> {
    let (n, dim) = points.shape();
    check_dim(dim)?;
    check_shapes(points, gravity)?;
    let pts = embed_rows(points);
    let g = embed_vector(gravity);
    check_body(mass, &g)?;
    check_points(&pts, dim, mass * g)?;
    let springs = VirtualSprings::with_pairs(points, pairs)?;
    if alpha.len() != springs.pairs.len() {
        return Err(GraspError::OutOfRange {
            key: "internal.alpha".into(),
            reason: format!(
                "{} values for {} pairs of {n} contacts",
                alpha.len(),
                springs.pairs.len(),
            ),
        });
    }
    check_finite("internal.alpha", alpha.iter().copied())?;
    let misfit = springs.realisation_error(alpha);
    if misfit > 1e-9 * alpha.amax() {
        return Err(GraspError::OutOfRange {
            key: "internal.alpha".into(),
            reason: format!(
                "no forces have these α: {} pairs but only {} independent internal forces, and \
                 the closest realisable α differs by {misfit:.3e} N·m",
                springs.pairs.len(),
                springs.rank
            ),
        });
    }
    let f_g = gravity_part(dim, &pts, mass, g)?;
    Ok(rows_of(&f_g, dim) + springs.forces(alpha))
}

/// P_I = I − B_c⁺ B_c (eq 11) for contact points given as rows (n × 2 or n × 3), built
/// column by column from eq (13).
///
/// ```
/// use graspstab_core::constant_force::internal_projector;
/// use nalgebra::DMatrix;
/// let rho = DMatrix::from_row_slice(3, 2, &[0.02, 0.0, -0.01, 0.02, -0.01, -0.02]);
/// let p = internal_projector(&rho).unwrap();
/// assert!((p.trace() - 3.0).abs() < 1e-12); // rank 2n − 3 = 3
/// ```
pub fn internal_projector(points: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n, dim) = points.shape();
    check_dim(dim)?;
    let pts = embed_rows(points);
    let mut p_i = DMatrix::zeros(dim * n, dim * n);
    let mut unit = vec![Vector3::zeros(); n];
    for c in 0..dim * n {
        unit.iter_mut().for_each(|u| *u = Vector3::zeros());
        if let Some(u) = unit.get_mut(c / dim) {
            u[c % dim] = 1.0;
        }
        let col = internal_part(dim, &pts, &unit)?;
        p_i.set_column(c, &stack(&rows_of(&col, dim)));
    }
    Ok(p_i)
}

/// The forces (rows) as the paper's block vector {f_1ᵀ, …, f_nᵀ}ᵀ.
///
/// ```
/// use graspstab_core::constant_force::block_vector;
/// let f = nalgebra::DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
/// assert_eq!(block_vector(&f).as_slice(), &[1.0, 2.0, 3.0, 4.0]);
/// ```
pub fn block_vector(rows: &DMatrix<f64>) -> DVector<f64> {
    stack(rows)
}

/// The block vector {f_1ᵀ, …, f_nᵀ}ᵀ back to rows (n × dim).
///
/// ```
/// use graspstab_core::constant_force::block_rows;
/// let v = nalgebra::DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
/// assert_eq!(block_rows(&v, 3).unwrap()[(1, 0)], 4.0);
/// assert!(block_rows(&v, 4).is_err());
/// ```
pub fn block_rows(v: &DVector<f64>, dim: usize) -> Result<DMatrix<f64>> {
    check_dim(dim)?;
    if v.len() % dim != 0 {
        return Err(GraspError::Invalid(format!(
            "a block vector of length {} does not split into {dim}-vectors",
            v.len()
        )));
    }
    Ok(unstack(v, dim))
}

fn check_shapes(points: &DMatrix<f64>, gravity: &DVector<f64>) -> Result<()> {
    let dim = points.ncols();
    if gravity.len() != dim {
        return Err(GraspError::OutOfRange {
            key: "gravity".into(),
            reason: format!("has {} components, expected {dim}", gravity.len()),
        });
    }
    Ok(())
}

/// f_G by the planar or the spatial eq (12).
fn gravity_part(
    dim: usize,
    pts: &[Vector3<f64>],
    mass: f64,
    g: Vector3<f64>,
) -> Result<Vec<Vector3<f64>>> {
    if dim == 2 {
        let mut out = vec![Vector2::zeros(); pts.len()];
        planar_gravity_part(&planar(pts), mass, Vector2::new(g.x, g.y), &mut out)?;
        Ok(lift(&out))
    } else {
        let mut out = vec![Vector3::zeros(); pts.len()];
        spatial_gravity_part(pts, mass, g, &mut out)?;
        Ok(out)
    }
}

/// P_I φ by the planar or the spatial eq (13).
fn internal_part(
    dim: usize,
    pts: &[Vector3<f64>],
    phi: &[Vector3<f64>],
) -> Result<Vec<Vector3<f64>>> {
    if dim == 2 {
        let mut out = vec![Vector2::zeros(); pts.len()];
        planar_internal_part(&planar(pts), &planar(phi), &mut out)?;
        Ok(lift(&out))
    } else {
        let mut out = vec![Vector3::zeros(); pts.len()];
        spatial_internal_part(pts, phi, &mut out)?;
        Ok(out)
    }
}

/// K as the paper's object: 1×1 planar (eq 6, the zz entry of eq 5), 3×3 spatial (eq 5).
fn stiffness_of(dim: usize, pts: &[Vector3<f64>], f: &[Vector3<f64>]) -> DMatrix<f64> {
    let k = stiffness_tensor(pts, f);
    if dim == 2 {
        DMatrix::from_element(1, 1, k[(2, 2)])
    } else {
        DMatrix::from_column_slice(3, 3, k.as_slice())
    }
}

/// Eigenvalues ascending with unit eigenvectors as columns, each signed so that its
/// largest-magnitude component is positive.
fn eigen_ascending(sym: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let (values, vectors) = symmetric_eigen(sym);
    (DVector::from_vec(values), vectors)
}

fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

fn is_coplanar(r: &[Vector3<f64>]) -> bool {
    let spread = r
        .iter()
        .fold(Matrix3::zeros(), |c, v| c + v * v.transpose());
    let (values, _) = symmetric_eigen(&DMatrix::from_column_slice(3, 3, spread.as_slice()));
    values[0] <= COPLANAR_TOLERANCE * values[2]
}

/// Eq (30) for coplanar contacts: λ₁ and (λ₁ ± √(λ₁² − 4γ))/2, ascending.
fn eq30_eigenvalues(lambda1: f64, gamma: f64) -> DVector<f64> {
    // Real for a symmetric K_I; clamp the rounding of a double root.
    let root = (lambda1 * lambda1 - 4.0 * gamma).max(0.0).sqrt();
    let mut v = [lambda1, 0.5 * (lambda1 - root), 0.5 * (lambda1 + root)];
    v.sort_by(f64::total_cmp);
    DVector::from_column_slice(&v)
}

fn residuals(
    dim: usize,
    pts: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    mg: Vector3<f64>,
    stiffness: &DMatrix<f64>,
) -> Residuals {
    let total = forces.iter().sum::<Vector3<f64>>() + mg;
    let moment: Vector3<f64> = pts.iter().zip(forces).map(|(p, f)| p.cross(f)).sum();
    let force_scale = forces.iter().map(|f| f.norm()).sum::<f64>() + mg.norm();
    let moment_scale: f64 = pts
        .iter()
        .zip(forces)
        .map(|(p, f)| p.norm() * f.norm())
        .sum();
    let moment_size = if dim == 2 {
        moment.z.abs()
    } else {
        moment.norm()
    };
    let in_equilibrium = total.norm() <= EQUILIBRIUM_TOLERANCE * force_scale
        && moment_size <= EQUILIBRIUM_TOLERANCE * moment_scale;
    Residuals {
        force: truncate(&total, dim),
        moment: if dim == 2 {
            DVector::from_element(1, moment.z)
        } else {
            DVector::from_column_slice(moment.as_slice())
        },
        in_equilibrium,
        asymmetry: (dim == 3 && !in_equilibrium).then(|| stiffness - stiffness.transpose()),
    }
}

/// The spatial invariants of K_I: (γ, βᵀ Γ_β β, det M, eq-30 eigenvalues if coplanar).
type SpatialInvariants = (Option<f64>, Option<f64>, Option<f64>, Option<DVector<f64>>);

fn spatial_invariants(
    springs: &VirtualSprings,
    beta: &DVector<f64>,
    k_internal: &DMatrix<f64>,
    lambda1: f64,
    coplanar: bool,
    tolerance: f64,
) -> SpatialInvariants {
    // βᵀ Γ_β β = αᵀ Γ_α α (eq 32) without forming the N×N matrix Γ_α.
    let form = beta.dot(&(springs.gamma_beta() * beta));
    let det_m = springs.spring_moment(beta).determinant();
    let gamma = (lambda1.abs() > tolerance).then(|| k_internal.determinant() / lambda1);
    let eq30 = coplanar.then(|| eq30_eigenvalues(lambda1, 0.5 * form));
    (gamma, Some(form), Some(det_m), eq30)
}

fn analyse_embedded(
    dim: usize,
    pts: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
    pairs: Option<&[(usize, usize)]>,
) -> Result<ConstantForceAnalysis> {
    check_body(mass, &gravity)?;
    check_forces(pts, forces)?;
    let mg = mass * gravity;
    check_points(pts, dim, mg)?;
    let n = pts.len();
    let f_g = gravity_part(dim, pts, mass, gravity)?;
    let f_i = internal_part(dim, pts, forces)?;
    let f_rest: Vec<Vector3<f64>> = forces
        .iter()
        .zip(&f_g)
        .zip(&f_i)
        .map(|((f, g), i)| f - g - i)
        .collect();

    let stiffness = stiffness_of(dim, pts, forces);
    let stiffness_symmetric = symmetric_part(&stiffness);
    let (eigenvalues, eigenvectors) = eigen_ascending(&stiffness_symmetric);
    let residuals = residuals(dim, pts, forces, mg, &stiffness);

    let rho_c3 = pts.iter().sum::<Vector3<f64>>() / n as f64;
    let r3: Vec<Vector3<f64>> = pts.iter().map(|p| p - rho_c3).collect();
    let j_c3 = r3.iter().fold(Matrix3::zeros(), |j, r| {
        j + Matrix3::identity() * r.norm_squared() - r * r.transpose()
    });
    let j_c = if dim == 2 {
        DMatrix::from_element(1, 1, j_c3[(2, 2)])
    } else {
        DMatrix::from_column_slice(3, 3, j_c3.as_slice())
    };

    let rho = rows_of(pts, dim);
    let force_rows = rows_of(forces, dim);
    let springs = match pairs {
        Some(p) => VirtualSprings::with_pairs(&rho, p)?,
        None => VirtualSprings::new(&rho)?,
    };
    let alpha = springs.alpha(&force_rows)?;
    let beta = springs.beta(&alpha);
    let k_gravity = stiffness_of(dim, pts, &f_g);
    let k_internal = stiffness_of(dim, pts, &f_i);
    let (k_gravity_eigenvalues, _) = eigen_ascending(&symmetric_part(&k_gravity));
    let (k_internal_eigenvalues, _) = eigen_ascending(&symmetric_part(&k_internal));
    let lambda1 = alpha.sum() / n as f64;

    let coplanar = dim == 2 || is_coplanar(&r3);
    let scale: f64 = pts
        .iter()
        .zip(forces)
        .map(|(p, f)| p.norm() * f.norm())
        .sum::<f64>()
        + rho_c3.norm() * mg.norm();
    let tolerance = STIFFNESS_TOLERANCE * scale;
    let (gamma, gamma_form, spring_moment_determinant, eq30) = if dim == 3 {
        spatial_invariants(&springs, &beta, &k_internal, lambda1, coplanar, tolerance)
    } else {
        (None, None, None, None)
    };

    let verdict = VerdictInputs {
        dim,
        coplanar,
        in_equilibrium: residuals.in_equilibrium,
        force_residual: residuals.force.norm(),
        moment_residual: residuals.moment.norm(),
        eigenvalues: &eigenvalues,
        k_gravity_eigenvalues: &k_gravity_eigenvalues,
        k_internal_eigenvalues: &k_internal_eigenvalues,
        rho_c: rho_c3,
        f_c: -mg,
        lambda1,
        gamma_form,
        det_k_internal: (dim == 3).then(|| k_internal.determinant()),
        tolerance,
    }
    .verdict();

    let analysis = ConstantForceAnalysis {
        dim,
        n,
        mass,
        gravity: truncate(&gravity, dim),
        rho_c: truncate(&rho_c3, dim),
        r: rows_of(&r3, dim),
        j_c,
        f_gravity: rows_of(&f_g, dim),
        f_internal: rows_of(&f_i, dim),
        f_unbalanced: (!residuals.in_equilibrium).then(|| rows_of(&f_rest, dim)),
        pairs: springs.pairs.clone(),
        alpha,
        beta,
        a_o_rank: springs.rank,
        a_o_gram_invertible: springs.gram_invertible,
        alpha_spans_internal_forces: springs.spans_internal_forces(),
        k_gravity,
        k_gravity_eigenvalues,
        k_internal,
        k_internal_eigenvalues,
        lambda1,
        gamma,
        gamma_form,
        spring_moment_determinant,
        eq30_eigenvalues: eq30,
        coplanar,
        verdict,
        rho,
        forces: force_rows,
        stiffness,
        stiffness_symmetric,
        eigenvalues,
        eigenvectors,
        residuals,
        springs,
    };
    // Products of four lengths and two forces (βᵀ Γ_β β, det M) overflow long before the
    // inputs do: an error, not an infinity in the results.
    match analysis.first_non_finite() {
        None => Ok(analysis),
        Some(name) => Err(GraspError::OutOfRange {
            key: "contact".into(),
            reason: format!(
                "{name} overflows (not a finite number): the contact points, forces or spring parameters α are too large for double precision; use other units"
            ),
        }),
    }
}
