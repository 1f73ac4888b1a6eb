//! The full constant-force analysis of one force set: K, its eigen-decomposition, the
//! decomposition f = f_G + f_I, K_G, K_I, α, β, γ and the stability conditions (22), (27),
//! (33) of Svinin et al.

use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector2, Vector3};

use crate::constant_force::decomposition::{
    planar_gravity_part, planar_internal_part, spatial_gravity_part, spatial_internal_part,
};
use crate::constant_force::springs::{stack, unstack, VirtualSprings};
use crate::constant_force::stiffness::stiffness_tensor;
use crate::error::{GraspError, Result};

#[cfg(feature = "serde")]
use crate::constant_force::ser;

/// Relative size below which equilibrium residuals count as zero.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;
/// Relative size below which an eigenvalue counts as zero.
const EIGEN_TOLERANCE: f64 = 1e-12;
/// Relative squared out-of-plane spread below which spatial contacts count as coplanar.
const COPLANAR_TOLERANCE: f64 = 1e-18;

/// How far a force set is from the static equations (2).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Residuals {
    /// Σ f_i + m g (zero in equilibrium).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub force: DVector<f64>,
    /// Σ ρ_i × f_i (1 entry planar, 3 spatial; zero in equilibrium; minus the gradient of Π).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub moment: DVector<f64>,
    /// Both residuals below 1e-9 of their natural scale (Σ|f_i| + m|g|, Σ|ρ_i||f_i|).
    pub in_equilibrium: bool,
    /// K − Kᵀ = Ω(Σ ρ_i × f_i) (spatial, only when not in equilibrium).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::opt_rows"))]
    pub asymmetry: Option<DMatrix<f64>>,
}

/// One of the paper's stability conditions, evaluated.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Condition {
    /// The paper's equation, e.g. "(22)".
    pub equation: &'static str,
    /// The quantity whose sign decides.
    pub value: f64,
    /// Whether it has the required sign.
    pub satisfied: bool,
    /// Whether the condition alone decides (semi)definiteness of its part of K
    /// (necessary and sufficient) rather than being only necessary.
    pub sufficient: bool,
}

/// The stability verdict with the paper's conditions and readable reasons.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Verdict {
    /// In equilibrium and K positive definite: the potential (4) has a strict minimum.
    pub stable: bool,
    /// Smallest eigenvalue of the symmetric part of K.
    pub min_eigenvalue: f64,
    /// (22): ρ_cᵀ f_c ≥ 0 for K_G (necessary and sufficient planar, necessary spatial).
    pub gravity: Condition,
    /// (27): (1/n) Σ α_ij > 0 for K_I (necessary and sufficient planar, necessary spatial).
    pub internal_linear: Condition,
    /// (33): βᵀ Γ_β β ≥ 0, spatial coplanar contacts only (the precondition of (30)); with
    /// (27) it decides K_I ⪰ 0. `None` in the plane or for non-coplanar contacts.
    pub internal_quadric: Option<Condition>,
    /// Why, in words.
    pub reasons: Vec<String>,
}

/// Everything the constant-force theory says about one force set.
///
/// Vectors per contact are rows (n × dim); stiffness matrices are 1×1 in the plane (the
/// scalar of eq 6) and 3×3 in space. With the `serde` feature it serialises to JSON with
/// the paper's names (`K`, `f_G`, `f_I`, `alpha`, `K_G`, `K_I`, `gamma`, ...).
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
    /// ρ_i, the contact points from the centre of mass (rows).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
    pub rho: DMatrix<f64>,
    /// f_i, the forces on the body (rows).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
    pub forces: DMatrix<f64>,
    /// Object mass m.
    pub mass: f64,
    /// Gravity g.
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub gravity: DVector<f64>,
    /// K (eqs 5, 6).
    #[cfg_attr(feature = "serde", serde(rename = "K", serialize_with = "ser::rows"))]
    pub stiffness: DMatrix<f64>,
    /// (K + Kᵀ)/2, the Hessian of Π(θ) at θ = 0.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "K_symmetric", serialize_with = "ser::rows")
    )]
    pub stiffness_symmetric: DMatrix<f64>,
    /// Eigenvalues of the symmetric part, ascending.
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub eigenvalues: DVector<f64>,
    /// Unit eigenvectors (columns, matching `eigenvalues`).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::rows"))]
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
    /// f_I = f − f_G (rows); internal (= P_I f, eq 13) when in equilibrium.
    #[cfg_attr(feature = "serde", serde(rename = "f_I", serialize_with = "ser::rows"))]
    pub f_internal: DMatrix<f64>,
    /// The pairs (i, j) of α, 1-based.
    pub pairs: Vec<(usize, usize)>,
    /// α_ij = (r_i − r_j)ᵀ(f_i − f_j) (eq 14). α(f_G) = 0, so α(f) = α(f_I).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub alpha: DVector<f64>,
    /// β = (A_o A_oᵀ)⁺ α (eq 29).
    #[cfg_attr(feature = "serde", serde(serialize_with = "ser::vector"))]
    pub beta: DVector<f64>,
    /// rank A_o.
    #[cfg_attr(feature = "serde", serde(rename = "A_o_rank"))]
    pub a_o_rank: usize,
    /// Whether A_o A_oᵀ is invertible (eq 18 as printed applies).
    #[cfg_attr(feature = "serde", serde(rename = "A_o_AoT_invertible"))]
    pub a_o_gram_invertible: bool,
    /// Whether α parameterises all internal forces (false for coplanar spatial n ≥ 4).
    pub alpha_spans_internal_forces: bool,
    /// K_G = K(f_G) (eqs 20-22).
    #[cfg_attr(feature = "serde", serde(rename = "K_G", serialize_with = "ser::rows"))]
    pub k_gravity: DMatrix<f64>,
    /// K_I = K(f_I) (eqs 27-28).
    #[cfg_attr(feature = "serde", serde(rename = "K_I", serialize_with = "ser::rows"))]
    pub k_internal: DMatrix<f64>,
    /// Eigenvalues of the symmetric part of K_I, ascending.
    #[cfg_attr(
        feature = "serde",
        serde(rename = "K_I_eigenvalues", serialize_with = "ser::vector")
    )]
    pub k_internal_eigenvalues: DVector<f64>,
    /// λ₁ = (1/n) Σ α (eq 27): K_I itself in the plane; ½ tr K_I in space (always), and an
    /// eigenvalue of K_I only for coplanar contacts.
    pub lambda1: f64,
    /// Spatial: γ(α) = det K_I / λ₁ (eq 30), `None` in the plane or when λ₁ = 0.
    pub gamma: Option<f64>,
    /// Spatial: βᵀ Γ_β β = αᵀ Γ_α α (eqs 31-33 as printed). For coplanar contacts it is 2γ,
    /// not γ as the paper states; its sign is that of γ.
    pub gamma_quadratic_form: Option<f64>,
    /// Spatial: all contacts in one plane (the precondition of eq 30). Always true planar.
    pub coplanar: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// A_o and its pseudo-inverse (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub springs: VirtualSprings,
}

impl ConstantForceAnalysis {
    /// P_I = I − B_c⁺ B_c (eq 11), the orthogonal projector onto the internal forces, as a
    /// (dim·n)² matrix acting on the block vector {f_1ᵀ, …, f_nᵀ}ᵀ.
    pub fn internal_projector(&self) -> Result<DMatrix<f64>> {
        internal_projector(&self.rho)
    }

    /// f = f_G + P_Iα α (eq 15) for other spring parameters α on the same body.
    pub fn forces_from_alpha(&self, alpha: &DVector<f64>) -> Result<DMatrix<f64>> {
        forces_from_alpha(&self.rho, alpha, self.mass, &self.gravity)
    }
}

/// Analyses a planar force set: contact points `points` from the centre of mass, forces
/// `forces` on the body, mass `mass` and gravity `gravity`.
///
/// Errors (never panics) on fewer than 2 contacts, coincident contact points, mismatched
/// lengths, non-finite numbers or a negative mass.
pub fn analyse_planar(
    points: &[Vector2<f64>],
    forces: &[Vector2<f64>],
    mass: f64,
    gravity: Vector2<f64>,
) -> Result<ConstantForceAnalysis> {
    let embed = |v: &Vector2<f64>| Vector3::new(v.x, v.y, 0.0);
    let p: Vec<_> = points.iter().map(embed).collect();
    let f: Vec<_> = forces.iter().map(embed).collect();
    analyse_embedded(2, &p, &f, mass, embed(&gravity))
}

/// Analyses a spatial force set (see [`analyse_planar`]).
///
/// Errors on fewer than 3 or collinear contacts (two contacts that cannot hold the weight
/// give [`GraspError::InfeasibleBalance`]), coincident points, mismatched lengths,
/// non-finite numbers or a negative mass.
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
    analyse_embedded(3, points, forces, mass, gravity)
}

/// f = B_o⁺ Φ_o + P_Iα α (eq 15): the forces (rows, n × dim) of a body whose contact points
/// are the rows of `points`, given its mass, gravity and the spring parameters α (one per
/// pair, order (1,2), (1,3), …). Errors if α has the wrong length or is not realisable
/// (planar n ≥ 4, spatial n ≥ 5 have more α than internal forces).
pub fn forces_from_alpha(
    points: &DMatrix<f64>,
    alpha: &DVector<f64>,
    mass: f64,
    gravity: &DVector<f64>,
) -> Result<DMatrix<f64>> {
    let (n, dim) = points.shape();
    check_body(points, mass, gravity)?;
    check_points(&embed_rows(points), dim)?;
    let springs = VirtualSprings::new(points)?;
    if alpha.len() != springs.pairs.len() {
        return Err(GraspError::OutOfRange {
            key: "alpha".into(),
            reason: format!(
                "{} values for {n} contacts; expected n(n−1)/2 = {} (pairs (1,2), (1,3), …)",
                alpha.len(),
                springs.pairs.len()
            ),
        });
    }
    check_finite("alpha", alpha.iter().copied())?;
    let misfit = springs.realisation_error(alpha);
    let scale = alpha.amax();
    if misfit > 1e-9 * scale {
        return Err(GraspError::OutOfRange {
            key: "alpha".into(),
            reason: format!(
                "these α are not realisable by any forces: {} pairs but only {} independent \
                 internal forces, and the closest realisable α differs by {misfit:.3e}",
                springs.pairs.len(),
                springs.rank
            ),
        });
    }
    let pts = embed_rows(points);
    let g = embed_vector(gravity);
    let f_g = gravity_part(dim, &pts, mass, g)?;
    Ok(rows_of(&f_g, dim) + springs.forces(alpha))
}

/// P_I = I − B_c⁺ B_c (eq 11) for contact points given as rows (n × 2 or n × 3), built
/// column by column from eq (13).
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

fn check_dim(dim: usize) -> Result<()> {
    if dim == 2 || dim == 3 {
        Ok(())
    } else {
        Err(GraspError::OutOfRange {
            key: "dim".into(),
            reason: format!("must be 2 or 3, got {dim}"),
        })
    }
}

fn check_finite(key: &str, values: impl IntoIterator<Item = f64>) -> Result<()> {
    match values.into_iter().find(|v| !v.is_finite()) {
        Some(value) => Err(GraspError::NonFinite {
            key: key.into(),
            value,
        }),
        None => Ok(()),
    }
}

fn check_body(points: &DMatrix<f64>, mass: f64, gravity: &DVector<f64>) -> Result<()> {
    let dim = points.ncols();
    check_dim(dim)?;
    for (i, p) in points.row_iter().enumerate() {
        check_finite(&format!("contact[{}].point", i + 1), p.iter().copied())?;
    }
    check_finite("mass", [mass])?;
    if mass < 0.0 {
        return Err(GraspError::OutOfRange {
            key: "mass".into(),
            reason: format!("must be ≥ 0, got {mass}"),
        });
    }
    if gravity.len() != dim {
        return Err(GraspError::OutOfRange {
            key: "gravity".into(),
            reason: format!("has {} components, expected {dim}", gravity.len()),
        });
    }
    check_finite("gravity", gravity.iter().copied())
}

fn embed_vector(v: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(
        v.get(0).copied().unwrap_or(0.0),
        v.get(1).copied().unwrap_or(0.0),
        v.get(2).copied().unwrap_or(0.0),
    )
}

fn embed_rows(m: &DMatrix<f64>) -> Vec<Vector3<f64>> {
    m.row_iter()
        .map(|r| embed_vector(&r.transpose()))
        .collect()
}

/// Vectors (z = 0 in the plane) as rows with `dim` columns.
fn rows_of(v: &[Vector3<f64>], dim: usize) -> DMatrix<f64> {
    DMatrix::from_fn(v.len(), dim, |i, c| v[i][c])
}

fn planar(v: &[Vector3<f64>]) -> Vec<Vector2<f64>> {
    v.iter().map(|p| Vector2::new(p.x, p.y)).collect()
}

fn lift(v: &[Vector2<f64>]) -> Vec<Vector3<f64>> {
    v.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect()
}

/// f_G by the planar or the spatial eq (12).
fn gravity_part(dim: usize, pts: &[Vector3<f64>], mass: f64, g: Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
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
fn internal_part(dim: usize, pts: &[Vector3<f64>], phi: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>> {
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

/// Eigenvalues ascending with unit eigenvectors as columns.
fn eigen_ascending(sym: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let eig = SymmetricEigen::new(sym.clone());
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let values = DVector::from_iterator(order.len(), order.iter().map(|&i| eig.eigenvalues[i]));
    let mut vectors = DMatrix::zeros(sym.nrows(), order.len());
    for (c, &i) in order.iter().enumerate() {
        vectors.set_column(c, &eig.eigenvectors.column(i));
    }
    (values, vectors)
}

fn check_contacts(pts: &[Vector3<f64>], forces: &[Vector3<f64>], dim: usize) -> Result<()> {
    if forces.len() != pts.len() {
        return Err(GraspError::Invalid(format!(
            "{} forces for {} contact points",
            forces.len(),
            pts.len()
        )));
    }
    for (i, f) in forces.iter().enumerate() {
        check_finite(&format!("contact[{}].force", i + 1), f.iter().copied())?;
    }
    check_points(pts, dim)
}

/// Enough contacts, finite, no two at the same point.
fn check_points(pts: &[Vector3<f64>], dim: usize) -> Result<()> {
    let needed = if dim == 2 { 2 } else { 3 };
    if pts.len() < needed {
        return Err(GraspError::Invalid(format!(
            "a {} constant-force analysis needs at least {needed} contacts, got {}",
            if dim == 2 { "planar" } else { "spatial" },
            pts.len()
        )));
    }
    for (i, p) in pts.iter().enumerate() {
        check_finite(&format!("contact[{}].point", i + 1), p.iter().copied())?;
    }
    let size = pts.iter().map(|p| p.norm()).fold(0.0, f64::max);
    for (i, p) in pts.iter().enumerate() {
        for (j, q) in pts.iter().enumerate().skip(i + 1) {
            if !((p - q).norm() > 1e-12 * size) {
                return Err(GraspError::Invalid(format!(
                    "contact[{}] and contact[{}] are at the same point: their virtual spring \
                     (eq 14) has no length",
                    i + 1,
                    j + 1
                )));
            }
        }
    }
    Ok(())
}

fn analyse_embedded(
    dim: usize,
    pts: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
) -> Result<ConstantForceAnalysis> {
    check_finite("mass", [mass])?;
    if mass < 0.0 {
        return Err(GraspError::OutOfRange {
            key: "mass".into(),
            reason: format!("must be ≥ 0, got {mass}"),
        });
    }
    check_finite("gravity", gravity.iter().copied())?;
    check_contacts(pts, forces, dim)?;
    let n = pts.len();
    // The decomposition first: it names collinear or unbalanceable contact sets.
    let f_g = gravity_part(dim, pts, mass, gravity)?;
    let f_i: Vec<Vector3<f64>> = forces.iter().zip(&f_g).map(|(f, g)| f - g).collect();

    let stiffness = stiffness_of(dim, pts, forces);
    let stiffness_symmetric = (&stiffness + stiffness.transpose()) * 0.5;
    let (eigenvalues, eigenvectors) = eigen_ascending(&stiffness_symmetric);

    let residuals = residuals(dim, pts, forces, mass, gravity, &stiffness);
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
    let springs = VirtualSprings::new(&rho)?;
    let alpha = springs.alpha(&force_rows)?;
    let beta = springs.beta(&alpha);
    let k_gravity = stiffness_of(dim, pts, &f_g);
    let k_internal = stiffness_of(dim, pts, &f_i);
    let (k_internal_eigenvalues, _) = eigen_ascending(&((&k_internal + k_internal.transpose()) * 0.5));
    let lambda1 = alpha.sum() / n as f64;

    let coplanar = dim == 2 || is_coplanar(&r3);
    let scale: f64 = pts.iter().zip(forces).map(|(p, f)| p.norm() * f.norm()).sum();
    let (gamma, gamma_quadratic_form) = if dim == 3 {
        let det = k_internal.determinant();
        let gamma = (lambda1.abs() > EIGEN_TOLERANCE * scale).then(|| det / lambda1);
        let form = beta.dot(&(springs.gamma_beta() * &beta));
        (gamma, Some(form))
    } else {
        (None, None)
    };

    let f_c = -mass * gravity;
    let inputs = VerdictInputs {
        dim,
        coplanar,
        eigenvalues: &eigenvalues,
        k_internal_eigenvalues: &k_internal_eigenvalues,
        residuals: &residuals,
        rho_c_dot_f_c: rho_c3.dot(&f_c),
        lambda1,
        gamma_quadratic_form,
        tolerance: EIGEN_TOLERANCE * scale,
        scale,
    };
    let verdict = inputs.verdict();

    Ok(ConstantForceAnalysis {
        dim,
        n,
        mass,
        gravity: DVector::from_iterator(dim, gravity.iter().take(dim).copied()),
        rho_c: DVector::from_iterator(dim, rho_c3.iter().take(dim).copied()),
        r: rows_of(&r3, dim),
        j_c,
        f_gravity: rows_of(&f_g, dim),
        f_internal: rows_of(&f_i, dim),
        pairs: springs.pairs.clone(),
        alpha,
        beta,
        a_o_rank: springs.rank,
        a_o_gram_invertible: springs.gram_invertible,
        alpha_spans_internal_forces: springs.spans_internal_forces(),
        k_gravity,
        k_internal,
        k_internal_eigenvalues,
        lambda1,
        gamma,
        gamma_quadratic_form,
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
    })
}

fn is_coplanar(r: &[Vector3<f64>]) -> bool {
    let spread = r.iter().fold(Matrix3::zeros(), |c, v| c + v * v.transpose());
    let eig = SymmetricEigen::new(spread).eigenvalues;
    let (lo, hi) = eig
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    lo <= COPLANAR_TOLERANCE * hi
}

fn residuals(
    dim: usize,
    pts: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    mass: f64,
    gravity: Vector3<f64>,
    stiffness: &DMatrix<f64>,
) -> Residuals {
    let mg = mass * gravity;
    let total = forces.iter().sum::<Vector3<f64>>() + mg;
    let moment: Vector3<f64> = pts.iter().zip(forces).map(|(p, f)| p.cross(f)).sum();
    let force_scale = forces.iter().map(|f| f.norm()).sum::<f64>() + mg.norm();
    let moment_scale: f64 = pts.iter().zip(forces).map(|(p, f)| p.norm() * f.norm()).sum();
    let moment_size = if dim == 2 { moment.z.abs() } else { moment.norm() };
    let in_equilibrium = total.norm() <= EQUILIBRIUM_TOLERANCE * force_scale
        && moment_size <= EQUILIBRIUM_TOLERANCE * moment_scale;
    Residuals {
        force: DVector::from_iterator(dim, total.iter().take(dim).copied()),
        moment: if dim == 2 {
            DVector::from_element(1, moment.z)
        } else {
            DVector::from_column_slice(moment.as_slice())
        },
        in_equilibrium,
        asymmetry: (dim == 3 && !in_equilibrium).then(|| stiffness - stiffness.transpose()),
    }
}

struct VerdictInputs<'a> {
    dim: usize,
    coplanar: bool,
    eigenvalues: &'a DVector<f64>,
    k_internal_eigenvalues: &'a DVector<f64>,
    residuals: &'a Residuals,
    rho_c_dot_f_c: f64,
    lambda1: f64,
    gamma_quadratic_form: Option<f64>,
    tolerance: f64,
    scale: f64,
}

impl VerdictInputs<'_> {
    fn verdict(&self) -> Verdict {
        let planar = self.dim == 2;
        let mut reasons = Vec::new();
        let min_eigenvalue = self.eigenvalues.iter().copied().fold(f64::INFINITY, f64::min);
        let definite = min_eigenvalue > self.tolerance;
        if !self.residuals.in_equilibrium {
            reasons.push(format!(
                "not in equilibrium (eq 2): |Σ f_i + m g| = {:.3e} N, |Σ ρ_i × f_i| = {:.3e} N·m; \
                 θ = 0 is not a rest point and K is asymmetric (K − Kᵀ = Ω(Σ ρ_i × f_i))",
                self.residuals.force.norm(),
                self.residuals.moment.norm()
            ));
        }
        reasons.push(if definite {
            format!("K is positive definite (smallest eigenvalue {min_eigenvalue:.6e} N·m/rad): the potential (4) has a strict minimum")
        } else {
            format!("K is not positive definite (smallest eigenvalue {min_eigenvalue:.6e} N·m/rad): the body can rotate away")
        });

        let gravity = Condition {
            equation: "(22)",
            value: self.rho_c_dot_f_c,
            satisfied: self.rho_c_dot_f_c >= -self.tolerance,
            sufficient: planar,
        };
        reasons.push(format!(
            "(22) ρ_cᵀ f_c = {:.6e}: {} ({})",
            gravity.value,
            if gravity.satisfied {
                "the centre of mass is not above the geometric centre"
            } else {
                "the centre of mass lies above the geometric centre"
            },
            if planar {
                "necessary and sufficient for K_G ≥ 0"
            } else {
                "tr K_G = 2 ρ_cᵀ f_c; necessary only in space"
            }
        ));

        let internal_linear = Condition {
            equation: "(27)",
            value: self.lambda1,
            satisfied: self.lambda1 > self.tolerance,
            sufficient: planar,
        };
        reasons.push(format!(
            "(27) (1/n) Σ α_ij = {:.6e}: {} ({})",
            self.lambda1,
            if internal_linear.satisfied {
                "the virtual springs are in net tension"
            } else {
                "the virtual springs are in net compression"
            },
            if planar {
                "K_I itself; necessary and sufficient"
            } else {
                "½ tr K_I; necessary only"
            }
        ));

        let internal_quadric = match (self.coplanar && !planar, self.gamma_quadratic_form) {
            (true, Some(form)) => {
                let c = Condition {
                    equation: "(33)",
                    value: form,
                    satisfied: form >= -self.tolerance * self.scale,
                    sufficient: true,
                };
                reasons.push(format!(
                    "(33) βᵀ Γ_β β = {form:.6e} (= 2 det K_I / λ₁ for coplanar contacts): {}",
                    if c.satisfied {
                        "with (27) K_I is positive semidefinite"
                    } else {
                        "K_I has a negative eigenvalue"
                    }
                ));
                Some(c)
            }
            _ => {
                if !planar {
                    reasons.push(format!(
                        "(30)-(33) assume coplanar contacts (then λ₁ = (1/n) Σ α is an eigenvalue of K_I); \
                         these are not coplanar, K_I has eigenvalues {:?}",
                        self.k_internal_eigenvalues.as_slice()
                    ));
                }
                None
            }
        };
        Verdict {
            stable: definite && self.residuals.in_equilibrium,
            min_eigenvalue,
            gravity,
            internal_linear,
            internal_quadric,
            reasons,
        }
    }
}

/// Forces (rows) back to the paper's block vector: re-exported for tests of eq (16).
pub fn block_vector(rows: &DMatrix<f64>) -> DVector<f64> {
    stack(rows)
}

/// The block vector {f_1ᵀ, …, f_nᵀ}ᵀ back to rows (n × dim).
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
