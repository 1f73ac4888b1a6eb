//! The stability verdict of a constant-force analysis: the paper's conditions (22), (27),
//! (33), what they are worth for the force set at hand, and the verdict on K itself.

use nalgebra::{DVector, Vector3};

/// What a condition is worth for the force set it was evaluated on.
///
/// ```
/// use graspstab_core::constant_force::{analyse_spatial, Role};
/// use nalgebra::Vector3;
/// // Four contacts not in one plane: (33) decides nothing there.
/// let pts = [Vector3::new(0.03, 0.0, -0.01), Vector3::new(-0.03, 0.0, -0.01), Vector3::new(0.0, 0.03, 0.01), Vector3::new(0.0, -0.03, 0.01)];
/// let f: Vec<_> = pts.iter().map(|p| p * 10.0).collect();
/// let a = analyse_spatial(&pts, &f, 0.0, Vector3::zeros()).unwrap();
/// assert_eq!(a.verdict.internal_quadric.unwrap().role, Role::NotApplicable);
/// assert_eq!(a.verdict.internal_general.unwrap().role, Role::NecessaryAndSufficient);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Role {
    /// Decides the semidefiniteness of its part of K (with the other conditions listed for
    /// that part).
    NecessaryAndSufficient,
    /// Necessary only: failing it proves its part of K indefinite, passing it proves
    /// nothing.
    Necessary,
    /// The paper's precondition does not hold here, so the condition decides nothing
    /// (e.g. (33) for contacts that are not coplanar).
    NotApplicable,
}

/// One stability condition, evaluated.
///
/// ```
/// use graspstab_core::constant_force::{analyse_planar, Role};
/// use nalgebra::Vector2;
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let f = [Vector2::new(10.0, 0.49), Vector2::new(-10.0, 0.49)]; // pulling apart
/// let a = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8)).unwrap();
/// let c = &a.verdict.internal_linear;
/// assert_eq!(c.equation, "(27)");
/// assert!(c.satisfied && c.role == Role::NecessaryAndSufficient);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Condition {
    /// The paper's equation, e.g. "(22)".
    pub equation: &'static str,
    /// The inequality, e.g. "ρ_cᵀ f_c ≥ 0".
    pub statement: &'static str,
    /// The quantity whose sign decides.
    pub value: f64,
    /// Whether it has the required sign (within the analysis' zero band).
    pub satisfied: bool,
    /// What it is worth here.
    pub role: Role,
}

/// The verdict on K, and on its parts K_G and K_I with the paper's conditions.
///
/// ```
/// use graspstab_core::constant_force::analyse_planar;
/// use nalgebra::Vector2;
/// let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
/// let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)];
/// let v = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8)).unwrap().verdict;
/// assert!(!v.stable && v.equilibrium && v.gravity.satisfied && !v.internal_linear.satisfied);
/// assert!(v.reasons.iter().any(|r| r.contains("(27)")));
/// // The satisfied condition (22) is a note, not a reason; the 1×1 K_I = α_12/2 < 0 is
/// // called negative, not indefinite.
/// assert!(v.notes.iter().any(|r| r.contains("(22)")) && !v.reasons.iter().any(|r| r.contains("(22)")));
/// assert!(v.reasons.iter().any(|r| r.contains("K_I is negative")));
/// assert!(!v.reasons.iter().any(|r| r.contains("indefinite")));
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Verdict {
    /// In equilibrium and K positive definite: Π (eq 4) has a strict minimum at θ = 0.
    pub stable: bool,
    /// The static equations (2) hold within tolerance.
    pub equilibrium: bool,
    /// Smallest eigenvalue of the symmetric part of K (N·m/rad).
    pub min_eigenvalue: f64,
    /// K_G ⪰ 0 (from its eigenvalues).
    pub gravity_part_semidefinite: bool,
    /// K_I ⪰ 0 (from its eigenvalues).
    pub internal_part_semidefinite: bool,
    /// (22): ρ_cᵀ f_c ≥ 0 (K_G; necessary and sufficient planar or when ρ_c ∥ f_c,
    /// necessary in space since tr K_G = 2 ρ_cᵀ f_c).
    pub gravity: Condition,
    /// (27): λ₁ = (1/n) Σ α > 0 (K_I; necessary and sufficient planar, necessary in space
    /// since tr K_I = 2 λ₁).
    pub internal_linear: Condition,
    /// (33), spatial only: βᵀ Γ_β β ≥ 0. With (27) it decides K_I ⪰ 0 when the contacts
    /// are coplanar (the paper's tacit precondition); otherwise it decides nothing.
    pub internal_quadric: Option<Condition>,
    /// Spatial only, true for any contacts: det K_I = λ₁ · ½ βᵀ Γ_β β − det M ≥ 0 and
    /// λ₁² + ½ βᵀ Γ_β β ≥ 0 (the value is det K_I). With (27) these are the coefficient
    /// signs of K_I's characteristic polynomial, so they decide K_I ⪰ 0.
    pub internal_general: Option<Condition>,
    /// Why it is not stable, in words: only the failed checks and conditions (empty
    /// when stable).
    pub reasons: Vec<String>,
    /// What else was found, in words: the satisfied conditions and those that decide
    /// nothing here.
    pub notes: Vec<String>,
}

/// The failed and the satisfied findings of a verdict, kept apart.
#[derive(Default)]
struct Findings {
    reasons: Vec<String>,
    notes: Vec<String>,
}

impl Findings {
    /// A failed check goes to `reasons`, anything else to `notes`.
    fn push(&mut self, failed: bool, text: String) {
        if failed {
            self.reasons.push(text);
        } else {
            self.notes.push(text);
        }
    }
}

/// What the eigenvalues of a symmetric part of K say about its sign, with zero band `tol`:
/// `negative definite` (1×1: `negative`), `negative semidefinite`, `indefinite`, or
/// `None` when it is positive semidefinite.
fn sign_failure(eigenvalues: &DVector<f64>, tol: f64) -> Option<&'static str> {
    let min = min_of(eigenvalues);
    if min >= -tol {
        return None;
    }
    let max = eigenvalues
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    Some(if max > tol {
        "indefinite"
    } else if eigenvalues.len() == 1 {
        "negative"
    } else if max < -tol {
        "negative definite"
    } else {
        "negative semidefinite"
    })
}

/// What the verdict is computed from.
pub(crate) struct VerdictInputs<'a> {
    pub dim: usize,
    pub coplanar: bool,
    pub in_equilibrium: bool,
    pub force_residual: f64,
    pub moment_residual: f64,
    pub eigenvalues: &'a DVector<f64>,
    pub k_gravity_eigenvalues: &'a DVector<f64>,
    pub k_internal_eigenvalues: &'a DVector<f64>,
    pub rho_c: Vector3<f64>,
    pub f_c: Vector3<f64>,
    pub lambda1: f64,
    /// βᵀ Γ_β β (spatial).
    pub gamma_form: Option<f64>,
    /// det K_I (spatial).
    pub det_k_internal: Option<f64>,
    /// Zero band for stiffness values (N·m/rad).
    pub tolerance: f64,
}

fn min_of(v: &DVector<f64>) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

impl VerdictInputs<'_> {
    pub(crate) fn verdict(&self) -> Verdict {
        let planar = self.dim == 2;
        let tol = self.tolerance;
        let mut found = Findings::default();
        let min_eigenvalue = min_of(self.eigenvalues);
        let definite = min_eigenvalue > tol;
        if !self.in_equilibrium {
            found.reasons.push(format!(
                "not in equilibrium (eq 2): |Σ f_i + m g| = {:.3e} N, |Σ ρ_i × f_i| = {:.3e} N·m; \
                 θ = 0 is not a rest point, K is asymmetric (K − Kᵀ = Ω(Σ ρ_i × f_i)) and \
                 f − f_G − f_I ≠ 0",
                self.force_residual, self.moment_residual
            ));
        }
        found.push(
            !definite,
            if definite {
                format!(
                    "K is positive definite (smallest eigenvalue {min_eigenvalue:.6e} N·m/rad): \
                 the potential (4) has a strict minimum"
                )
            } else {
                format!(
                "K is not positive definite (smallest eigenvalue {min_eigenvalue:.6e} N·m/rad): \
                 the body can turn away under the constant forces"
            )
            },
        );

        let gravity = self.gravity_condition(planar);
        found.push(
            !gravity.satisfied,
            format!(
                "(22) ρ_cᵀ f_c = {:.6e}: the centre of mass is {} the geometric centre ({})",
                gravity.value,
                if gravity.satisfied {
                    "not above"
                } else {
                    "above"
                },
                match (planar, gravity.role) {
                    (true, _) => "this is K_G itself",
                    (false, Role::NecessaryAndSufficient) => "ρ_c ∥ f_c: it decides K_G ⪰ 0",
                    _ => "tr K_G = 2 ρ_cᵀ f_c; necessary only",
                }
            ),
        );
        let internal_linear = Condition {
            equation: "(27)",
            statement: "λ₁ = (1/n) Σ α_ij > 0",
            value: self.lambda1,
            satisfied: self.lambda1 > tol,
            role: if planar {
                Role::NecessaryAndSufficient
            } else {
                Role::Necessary
            },
        };
        found.push(
            !internal_linear.satisfied,
            format!(
                "(27) (1/n) Σ α_ij = {:.6e}: the virtual springs are in net {} ({})",
                self.lambda1,
                if internal_linear.satisfied {
                    "tension"
                } else {
                    "compression (or none)"
                },
                if planar {
                    "this is K_I itself"
                } else {
                    "½ tr K_I; necessary only"
                }
            ),
        );
        let (internal_quadric, internal_general) = if planar {
            (None, None)
        } else {
            (self.quadric(&mut found), self.general(&mut found))
        };

        let gravity_part_semidefinite = min_of(self.k_gravity_eigenvalues) >= -tol;
        let internal_part_semidefinite = min_of(self.k_internal_eigenvalues) >= -tol;
        let parts = [
            (
                "K_G",
                sign_failure(self.k_gravity_eigenvalues, tol),
                self.k_gravity_eigenvalues,
            ),
            (
                "K_I",
                sign_failure(self.k_internal_eigenvalues, tol),
                self.k_internal_eigenvalues,
            ),
        ];
        let failed: Vec<String> = parts
            .iter()
            .filter_map(|(name, sign, eigenvalues)| {
                sign.map(|sign| {
                    format!(
                        "{name} is {sign} (eigenvalues {:?} N·m/rad)",
                        eigenvalues.as_slice()
                    )
                })
            })
            .collect();
        if failed.is_empty() {
            found
                .notes
                .push("K_G ⪰ 0 and K_I ⪰ 0, so K = K_G + K_I ⪰ 0 (eq 19)".to_string());
        } else {
            let text = failed.join(" and ");
            // The parts' conditions are sufficient for K, not necessary: a failed part
            // of a positive definite K is a note.
            if definite {
                found.notes.push(format!(
                    "{text}, yet K is positive definite: the parts' conditions are sufficient \
                     for K, not necessary"
                ));
            } else {
                found.reasons.push(text);
            }
        }
        Verdict {
            stable: definite && self.in_equilibrium,
            equilibrium: self.in_equilibrium,
            min_eigenvalue,
            gravity_part_semidefinite,
            internal_part_semidefinite,
            gravity,
            internal_linear,
            internal_quadric,
            internal_general,
            reasons: found.reasons,
            notes: found.notes,
        }
    }

    fn gravity_condition(&self, planar: bool) -> Condition {
        let value = self.rho_c.dot(&self.f_c);
        // ρ_c ∥ f_c: K_G has eigenvalues 0, ρ_cᵀ f_c, ρ_cᵀ f_c (Section 4.1).
        let parallel =
            self.rho_c.cross(&self.f_c).norm() <= 1e-12 * self.rho_c.norm() * self.f_c.norm();
        Condition {
            equation: "(22)",
            statement: "ρ_cᵀ f_c ≥ 0",
            value,
            satisfied: value >= -self.tolerance,
            role: if planar || parallel {
                Role::NecessaryAndSufficient
            } else {
                Role::Necessary
            },
        }
    }

    fn quadric(&self, found: &mut Findings) -> Option<Condition> {
        let form = self.gamma_form?;
        let band = self.tolerance * self.tolerance.max(self.lambda1.abs());
        let c = Condition {
            equation: "(33)",
            statement: "βᵀ Γ_β β = αᵀ Γ_α α ≥ 0",
            value: form,
            satisfied: form >= -band,
            role: if self.coplanar {
                Role::NecessaryAndSufficient
            } else {
                Role::NotApplicable
            },
        };
        let decides = self.coplanar && !c.satisfied;
        found.push(
            decides,
            if self.coplanar {
                format!(
                    "(33) βᵀ Γ_β β = {form:.6e} (= 2 det K_I / λ₁, coplanar contacts): {}",
                    if c.satisfied {
                        "with (27) K_I is positive semidefinite"
                    } else {
                        "K_I has a negative eigenvalue"
                    }
                )
            } else {
                format!(
                "(30)-(33) assume coplanar contacts (only then is λ₁ = (1/n) Σ α an eigenvalue \
                 of K_I); these are not, so (33) (βᵀ Γ_β β = {form:.6e}) decides nothing; K_I \
                 has eigenvalues {:?}",
                self.k_internal_eigenvalues.as_slice()
            )
            },
        );
        Some(c)
    }

    fn general(&self, found: &mut Findings) -> Option<Condition> {
        let det = self.det_k_internal?;
        let half_form = 0.5 * self.gamma_form?;
        let scale = self.tolerance.max(self.lambda1.abs());
        let second = self.lambda1 * self.lambda1 + half_form;
        let satisfied = det >= -self.tolerance * scale * scale && second >= -self.tolerance * scale;
        let holds = satisfied && self.lambda1 > self.tolerance;
        found.push(
            !holds,
            format!(
            "det K_I = λ₁ · ½ βᵀ Γ_β β − det M = {det:.6e}, λ₁² + ½ βᵀ Γ_β β = {second:.6e}: {}",
            if holds {
                "with (27), K_I ⪰ 0"
            } else {
                "K_I is not positive semidefinite"
            }
        ),
        );
        Some(Condition {
            equation: "(30), general",
            statement: "det K_I ≥ 0 and λ₁² + ½ βᵀ Γ_β β ≥ 0",
            value: det,
            satisfied,
            role: Role::NecessaryAndSufficient,
        })
    }
}
