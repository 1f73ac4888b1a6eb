//! A small dense conic program — linear equalities, linear inequalities and at most one
//! linear matrix inequality — handed to the interior-point solver clarabel.
//!
//! `minimise cᵀx  s.t.  E x = e,  A x ≤ a,  C₀ + Σ xᵢ Cᵢ ⪰ 0`.
//! clarabel's standard form is `A x + s = b, s ∈ K`: the equalities go to its zero cone,
//! the inequalities to its non-negative cone and the LMI to a PSD cone in its triangle
//! form (upper triangle by columns, off-diagonal entries times √2), with
//! `b = svec(C₀)`, column i of A = −svec(Cᵢ).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

/// The solver's relative tolerances (duality gap, feasibility), clarabel's defaults:
/// tighter ones (1e-9, 1e-10) end in "almost solved" (reduced accuracy) on three-finger
/// grasps whose stiffness entries span five orders of magnitude, without a better margin.
pub const SOLVER_TOLERANCE: f64 = 1e-8;

/// One linear row `aᵀx (≤ or =) b`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Coefficients, one per variable.
    pub a: Vec<f64>,
    /// Right-hand side.
    pub b: f64,
}

/// The LMI `C₀ + Σ xᵢ Cᵢ ⪰ 0` (symmetric matrices; `coefficients[i]` belongs to xᵢ,
/// `None` where xᵢ does not enter).
#[derive(Clone, Debug, PartialEq)]
pub struct Lmi {
    /// C₀.
    pub constant: DMatrix<f64>,
    /// Cᵢ.
    pub coefficients: Vec<Option<DMatrix<f64>>>,
}

impl Lmi {
    /// The matrix at the point `x`: C₀ + Σ xᵢ Cᵢ.
    pub fn at(&self, x: &[f64]) -> DMatrix<f64> {
        let mut m = self.constant.clone();
        for (c, &xi) in self.coefficients.iter().zip(x) {
            if let Some(c) = c {
                m += c * xi;
            }
        }
        m
    }

    /// The same inequality after the constant congruence `M ↦ Tᵀ M T` with
    /// `T = [I 0; K I]`, `K = −C⁻¹ Bᵀ`, where `[A B; Bᵀ C]` is the matrix at `reference`
    /// split after its first `lead` rows (`C` the trailing block). An invertible
    /// congruence keeps `⪰ 0` exactly and keeps the inequality affine in x; a
    /// coefficient that is zero outside the leading block (the margin t's −I) is unchanged.
    ///
    /// Why: in the force program the leading (ε) block of the energy Hessian is up to
    /// 10⁴ times the stiffness H that survives the Schur complement over the finger
    /// coordinates (eq 40). The solver's relative tolerance then applies to the large
    /// entries, and the margin is resolved only to ~10⁻⁴ of itself, so a `--min-grip`
    /// between the least squeeze and the best margin stalls. After the congruence the
    /// leading block is the Schur complement at `reference` and the coupling is the
    /// small change of B with the forces.
    ///
    /// Returns `self` unchanged when `C` at `reference` is not positive definite.
    ///
    /// ```
    /// use graspstab_core::optimize::program::Lmi;
    /// use nalgebra::DMatrix;
    /// // [1e4 + x, 100; 100, 1] ⪰ 0: its Schur complement is x.
    /// let lmi = Lmi {
    ///     constant: DMatrix::from_row_slice(2, 2, &[1e4, 100.0, 100.0, 1.0]),
    ///     coefficients: vec![Some(DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]))],
    /// };
    /// let c = lmi.condensed(&[0.0], 1);
    /// assert!((c.at(&[2.0])[(0, 0)] - 2.0).abs() < 1e-9);
    /// assert!(c.at(&[2.0])[(0, 1)].abs() < 1e-9);
    /// ```
    pub fn condensed(&self, reference: &[f64], lead: usize) -> Lmi {
        let n = self.constant.nrows();
        if lead >= n {
            return self.clone();
        }
        let w = self.at(reference);
        let b = w.view((0, lead), (lead, n - lead));
        let Some(chol) = w
            .view((lead, lead), (n - lead, n - lead))
            .clone_owned()
            .cholesky()
        else {
            return self.clone();
        };
        let k = -chol.solve(&b.transpose());
        if !k.iter().all(|v| v.is_finite()) {
            return self.clone();
        }
        let mut t = DMatrix::identity(n, n);
        t.view_mut((lead, 0), (n - lead, lead)).copy_from(&k);
        let congruence = |m: &DMatrix<f64>| {
            let m = t.transpose() * m * &t;
            // Exactly symmetric, as the solver's triangle form assumes.
            (&m + m.transpose()) * 0.5
        };
        Lmi {
            constant: congruence(&self.constant),
            coefficients: self
                .coefficients
                .iter()
                .map(|c| c.as_ref().map(congruence))
                .collect(),
        }
    }
}

/// The program.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// The objective c (minimised).
    pub objective: Vec<f64>,
    /// Equality rows.
    pub equalities: Vec<Row>,
    /// Inequality rows (`aᵀx ≤ b`).
    pub inequalities: Vec<Row>,
    /// The matrix inequality, if any.
    pub lmi: Option<Lmi>,
}

/// What the solver returned.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Solved, infeasible, ...
    pub status: SolverStatus,
    /// The primal point.
    pub x: Vec<f64>,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl Solution {
    /// True for a solution (full or reduced accuracy).
    pub fn solved(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
    }

    /// True when the solver proved infeasibility.
    pub fn infeasible(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
        )
    }
}

/// The lower-case name of a solver status, as reported.
pub fn status_name(status: SolverStatus) -> &'static str {
    match status {
        SolverStatus::Unsolved => "unsolved",
        SolverStatus::Solved => "solved",
        SolverStatus::PrimalInfeasible => "primal_infeasible",
        SolverStatus::DualInfeasible => "dual_infeasible",
        SolverStatus::AlmostSolved => "almost_solved",
        SolverStatus::AlmostPrimalInfeasible => "almost_primal_infeasible",
        SolverStatus::AlmostDualInfeasible => "almost_dual_infeasible",
        SolverStatus::MaxIterations => "max_iterations",
        SolverStatus::MaxTime => "max_time",
        SolverStatus::NumericalError => "numerical_error",
        SolverStatus::InsufficientProgress => "insufficient_progress",
        SolverStatus::CallbackTerminated => "callback_terminated",
    }
}

impl Program {
    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.objective.len()
    }

    /// Solves the program with clarabel.
    pub fn solve(&self) -> Solution {
        // clarabel's PSD cones call the BLAS/LAPACK routines by their Fortran names: keep
        // graspstab-lapack's definitions (or its link to the system library) in the link.
        graspstab_lapack::link();
        let n = self.variables();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut b = Vec::new();
        let mut cones = Vec::new();
        for (set, cone) in [
            (
                &self.equalities,
                SupportedConeT::ZeroConeT as fn(usize) -> _,
            ),
            (&self.inequalities, SupportedConeT::NonnegativeConeT),
        ] {
            if !set.is_empty() {
                for r in set {
                    rows.push(r.a.clone());
                    b.push(r.b);
                }
                cones.push(cone(set.len()));
            }
        }
        if let Some(lmi) = &self.lmi {
            let d = lmi.constant.nrows();
            let svec = |m: &DMatrix<f64>, out: &mut Vec<f64>| {
                for c in 0..d {
                    for r in 0..=c {
                        let scale = if r == c {
                            1.0
                        } else {
                            std::f64::consts::SQRT_2
                        };
                        out.push(scale * 0.5 * (m[(r, c)] + m[(c, r)]));
                    }
                }
            };
            let start = rows.len();
            svec(&lmi.constant, &mut b);
            let len = b.len() - start;
            rows.extend((0..len).map(|_| vec![0.0; n]));
            let mut column = Vec::with_capacity(len);
            for (i, ci) in lmi.coefficients.iter().enumerate() {
                if let Some(ci) = ci {
                    column.clear();
                    svec(ci, &mut column);
                    for (k, v) in column.iter().enumerate() {
                        rows[start + k][i] = -v;
                    }
                }
            }
            cones.push(SupportedConeT::PSDTriangleConeT(d));
        }
        let a = CscMatrix::from(rows.iter().map(|r| r.iter()));
        let p = CscMatrix::zeros((n, n));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(SOLVER_TOLERANCE)
            .tol_gap_rel(SOLVER_TOLERANCE)
            .tol_feas(SOLVER_TOLERANCE)
            .max_iter(200)
            .build()
            .expect("the settings are valid");
        let mut solver = match DefaultSolver::new(&p, &self.objective, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(_) => {
                return Solution {
                    status: SolverStatus::NumericalError,
                    x: vec![f64::NAN; n],
                    iterations: 0,
                }
            }
        };
        solver.solve();
        Solution {
            status: solver.solution.status,
            x: solver.solution.x.clone(),
            iterations: solver.solution.iterations,
        }
    }
}
