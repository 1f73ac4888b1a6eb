//! The contact forces that make a grasp most stable: a small semidefinite program.
//!
//! The configuration is fixed; only the contact forces `Lfk f = [f_x, f_y]` vary. At a
//! fixed configuration every force-dependent quantity of a finger is affine in its force
//! ([`pieces`]): the energy Hessian M_k in (ε_o, ξ_k), the wrench G_k (eqs 24, 32) and the
//! joint torques τ_sk (eq 41). The grasp stiffness is H = H_go + Σ_k (Schur complement of
//! M_k over ξ_k) (eq 40), so with D = diag(1, 1, 1/L) the condition
//!
//! ```text
//! [ D (H_go + Σ M_k,εε) D − t I   D M_1,εξ   ...  D M_n,εξ ]
//! [ M_1,ξε D                      M_1,ξξ                   ]  ⪰ 0
//! [ ...                                      ...            ]
//! [ M_n,ξε D                                      M_n,ξξ   ]
//! ```
//!
//! is one linear matrix inequality in (f, t): by the Schur complement over the
//! block-diagonal ξ part it says D H D ⪰ t I with every finger condition M_k,ξξ ⪰ 0.
//! Maximising t maximises the unit-free stability margin λ_min(D H D) (`length` L as in
//! the analysis' scaled eigenvalues) subject to
//!
//! * object equilibrium under gravity, Σ G_k(f_k) + G_go = 0 (eqs 39-40), linear;
//! * sliding contacts carry no tangential force (f_y = 0: not a variable);
//! * every finger presses with `f_min ≤ −f_x ≤ f_max`;
//! * friction cones `|f_y| ≤ μ (−f_x)` at rolling contacts, two linear rows each, with
//!   μ = `contact.friction`, else [`OptimizeOptions::friction`] (default
//!   [`DEFAULT_FRICTION`]; infinite: no cone), so the margin cannot be bought with
//!   tangential forces no real contact carries;
//! * joint torque limits `|τ_s| ≤ τ_max` where `torque_limit` is given.
//!
//! The margin cannot be unbounded: the forces are bounded by f_max, and H is affine in
//! them. Mode [`Objective::MinGrip`] instead minimises the total normal force
//! Σ (−f_x) subject to a margin ≥ a given value; when the least squeeze (the linear
//! program without the matrix inequality) already reaches it, that is the answer and the
//! result says so ([`ForceOptimum::least_squeeze`]).
//!
//! The solver is clarabel, an interior-point conic solver with PSD cones, at relative
//! tolerance [`program::SOLVER_TOLERANCE`]. Its forces are then polished: projected (least
//! change) onto the equilibrium rows and the linear constraints found active, so that the
//! analysis reports equilibrium by its own test and active bounds hold exactly. The
//! reported margin is the analysis' at the polished forces.
//!
//! ```
//! use graspstab_core::optimize::{optimize, OptimizeOptions};
//! let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! let best = optimize(&grasp, &OptimizeOptions::default()).unwrap();
//! assert!(best.analysis.equilibrium);
//! assert_eq!(best.forces.len(), 2);
//! // Example 1 is most stable at the least squeeze that carries the weight inside the
//! // cones of the default μ = 0.5: both fingers on their cone edges.
//! assert!(best.active.iter().all(|a| a.code() == "friction_cone"));
//! assert!(best.bounds_decide(&grasp).is_some());
//! ```

mod constraints;
pub mod pieces;
pub mod program;

use nalgebra::{DMatrix, Vector2};

use crate::analysis::margin::resolve_length;
use crate::analysis::{analyse, object_gravity_terms, GraspAnalysis, Options};
use crate::error::GraspError;
pub use crate::model::DEFAULT_FRICTION;
use crate::model::{ContactModel, Grasp};
use constraints::{Constraints, Layout};
use pieces::FingerPieces;
use program::{Lmi, Row};

/// Default least normal force f_min (N): every finger presses at least this hard.
pub const DEFAULT_F_MIN: f64 = 1.0;
/// Default largest normal force f_max (N).
pub const DEFAULT_F_MAX: f64 = 100.0;

/// What is optimised.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Objective {
    /// Maximise the stability margin t = λ_min(D H D).
    #[default]
    MaxMargin,
    /// Minimise the total normal force Σ (−f_x) subject to a margin ≥ `margin` (N/m).
    MinGrip {
        /// The least margin required (N/m).
        margin: f64,
    },
}

/// Options of [`optimize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptimizeOptions {
    /// Least normal force of every finger (N), > 0. Default [`DEFAULT_F_MIN`].
    pub f_min: f64,
    /// Largest normal force of every finger (N), > f_min. Default [`DEFAULT_F_MAX`].
    pub f_max: f64,
    /// The length L of the margin (m); `None`: the grasp's own `length`, else its contact
    /// length (as the analysis resolves it, [`crate::analysis::margin::resolve_length`]).
    pub length: Option<f64>,
    /// Maximise the margin or minimise the squeeze.
    pub objective: Objective,
    /// μ ≥ 0 of the friction cones of rolling contacts whose `friction` is not given
    /// (a contact's own `friction` wins); `f64::INFINITY`: no cone there (the paper's
    /// rolling contact that never slips). Default [`DEFAULT_FRICTION`].
    pub friction: f64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            f_min: DEFAULT_F_MIN,
            f_max: DEFAULT_F_MAX,
            length: None,
            objective: Objective::MaxMargin,
            friction: DEFAULT_FRICTION,
        }
    }
}

/// A constraint active at the optimum (holding with equality, within 1e-6 of its scale;
/// active bounds are then made to hold exactly by the polish).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Active {
    /// −f_x = f_min at finger `finger` (index in the grasp).
    MinForce {
        /// Finger index.
        finger: usize,
    },
    /// −f_x = f_max.
    MaxForce {
        /// Finger index.
        finger: usize,
    },
    /// f_y = ±μ (−f_x): the force on the edge of the friction cone.
    FrictionCone {
        /// Finger index.
        finger: usize,
        /// +1: f_y = μ(−f_x), −1: f_y = −μ(−f_x).
        side: i8,
    },
    /// τ_s = ±τ_max at joint `joint` (index from the base) of finger `finger`.
    TorqueLimit {
        /// Finger index.
        finger: usize,
        /// Joint index.
        joint: usize,
        /// +1: τ_s = τ_max, −1: τ_s = −τ_max.
        side: i8,
    },
    /// The required margin of [`Objective::MinGrip`].
    Margin,
}

impl Active {
    /// A short machine-readable code.
    pub fn code(&self) -> &'static str {
        match self {
            Active::MinForce { .. } => "min_force",
            Active::MaxForce { .. } => "max_force",
            Active::FrictionCone { .. } => "friction_cone",
            Active::TorqueLimit { .. } => "torque_limit",
            Active::Margin => "margin",
        }
    }

    /// The finger the constraint is about, if any.
    pub fn finger(&self) -> Option<usize> {
        match *self {
            Active::MinForce { finger }
            | Active::MaxForce { finger }
            | Active::FrictionCone { finger, .. }
            | Active::TorqueLimit { finger, .. } => Some(finger),
            Active::Margin => None,
        }
    }

    /// The joint (1-based from the base) of a torque limit.
    pub fn joint_number(&self) -> Option<usize> {
        match *self {
            Active::TorqueLimit { joint, .. } => Some(joint + 1),
            _ => None,
        }
    }

    /// The side (±1) of a friction cone or a torque limit.
    pub fn side(&self) -> Option<i8> {
        match *self {
            Active::TorqueLimit { side, .. } | Active::FrictionCone { side, .. } => Some(side),
            _ => None,
        }
    }

    /// In words, with the fingers' names.
    pub fn describe(&self, grasp: &Grasp) -> String {
        let name = |k: usize| grasp.fingers[k].name.as_str();
        let sign = |s: i8| if s > 0 { "+" } else { "-" };
        match *self {
            Active::MinForce { finger } => format!("{}: normal force at f_min", name(finger)),
            Active::MaxForce { finger } => format!("{}: normal force at f_max", name(finger)),
            Active::FrictionCone { finger, side } => format!(
                "{}: on the friction cone (f_y = {}mu*(-f_x))",
                name(finger),
                sign(side)
            ),
            Active::TorqueLimit {
                finger,
                joint,
                side,
            } => format!(
                "{} joint {}: torque at {}torque_limit",
                name(finger),
                joint + 1,
                sign(side)
            ),
            Active::Margin => "the margin is the one required".into(),
        }
    }
}

/// Why no optimum was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// The grasp itself cannot be analysed.
    #[error(transparent)]
    Grasp(#[from] GraspError),
    /// An option out of range.
    #[error("{option} = {value}: {reason}")]
    InvalidOption {
        /// `f_min`, `f_max`, `length`, `min_grip` or `friction`.
        option: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// A joint's torque limit is not a finite value > 0.
    #[error("{finger} joint {joint}: torque_limit = {value}: must be a finite value > 0 (N m revolute, N prismatic)")]
    InvalidTorqueLimit {
        /// Finger name.
        finger: String,
        /// Joint number from the base (1-based).
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// No forces satisfy the constraints; `constraint` is the code of the one that binds
    /// (`sliding_fingers`, `min_force`, `max_force`, `friction_cone`, `torque_limit`,
    /// `finger_condition`, `margin`).
    #[error("no feasible contact forces: {message}")]
    Infeasible {
        /// The binding constraint's code.
        constraint: &'static str,
        /// In words, naming the finger and joint.
        message: String,
    },
    /// The solver stopped without an answer.
    #[error("the conic solver stopped without a solution (status {status})")]
    Solver {
        /// clarabel's status.
        status: &'static str,
    },
}

/// The solver's report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SolverReport {
    /// `solved` or `almost_solved` (reduced accuracy).
    pub status: &'static str,
    /// Interior-point iterations (of the last program solved).
    pub iterations: u32,
}

/// The optimal contact forces and what they give.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceOptimum {
    /// `Lfk f = [f_x, f_y]` per finger, in the grasp's order (polished).
    pub forces: Vec<Vector2<f64>>,
    /// The stability margin λ_min(D H D) (N/m) at these forces, from the analysis.
    pub margin: f64,
    /// The solver's t (N/m): equal to `margin` to solver tolerance (maximising), the
    /// required margin or more (min-grip); NaN for the least squeeze.
    pub solver_margin: f64,
    /// The length L of D = diag(1, 1, 1/L) (m).
    pub length: f64,
    /// The total normal force Σ (−f_x) (N).
    pub total_normal_force: f64,
    /// The constraints active at the optimum.
    pub active: Vec<Active>,
    /// [`Objective::MinGrip`] only: true when the least squeeze (a linear program)
    /// already reaches the required margin, so the margin constraint does not bind.
    pub least_squeeze: bool,
    /// The solver's status and iterations.
    pub solver: SolverReport,
    /// The grasp with the optimal forces, as explicit forces.
    pub grasp: Grasp,
    /// The analysis of `grasp`.
    pub analysis: GraspAnalysis,
}

impl ForceOptimum {
    /// The force bound each finger sits on at the optimum (`None`: its force is inside
    /// every bound): at f_min, at f_max, or on its friction cone, in that order of
    /// precedence (a finger at f_min on its cone edge counts as at f_min).
    pub fn finger_bounds(&self) -> Vec<Option<Active>> {
        (0..self.forces.len())
            .map(|k| {
                let on = |want: fn(&Active) -> bool| {
                    self.active
                        .iter()
                        .find(|a| a.finger() == Some(k) && want(a))
                        .copied()
                };
                on(|a| matches!(a, Active::MinForce { .. }))
                    .or_else(|| on(|a| matches!(a, Active::MaxForce { .. })))
                    .or_else(|| on(|a| matches!(a, Active::FrictionCone { .. })))
            })
            .collect()
    }

    /// A sentence when every finger's force sits on a bound ([`ForceOptimum::finger_bounds`]),
    /// so that the bounds, not the trade-off inside them, decide the answer: e.g. every
    /// finger at f_min means the margin rises as the squeeze falls and f_min decides.
    /// `None` when some finger's force is inside its bounds. `grasp` gives the names.
    ///
    /// ```
    /// use graspstab_core::optimize::{optimize, OptimizeOptions};
    /// let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
    /// // Without friction cones Example 1 sits at the least squeeze allowed.
    /// let o = OptimizeOptions { friction: f64::INFINITY, ..Default::default() };
    /// let best = optimize(&grasp, &o).unwrap();
    /// assert!(best.bounds_decide(&grasp).unwrap().contains("f_min decides"));
    /// ```
    pub fn bounds_decide(&self, grasp: &Grasp) -> Option<String> {
        let bounds: Option<Vec<Active>> = self.finger_bounds().into_iter().collect();
        let bounds = bounds.filter(|b| !b.is_empty())?;
        let all = |want: fn(&Active) -> bool| bounds.iter().all(want);
        let least = self.solver_margin.is_nan() || self.active.contains(&Active::Margin);
        let said = if least {
            "every finger sits on a bound, so the bounds set the least squeeze"
        } else if all(|a| matches!(a, Active::MinForce { .. })) {
            "every finger sits at f_min: the margin rises as the squeeze falls, so your \
             f_min decides (a smaller f_min gives a larger margin)"
        } else if all(|a| matches!(a, Active::MaxForce { .. })) {
            "every finger sits at f_max: the margin rises with the squeeze, so your f_max \
             decides (a larger f_max gives a larger margin)"
        } else if all(|a| matches!(a, Active::FrictionCone { .. })) {
            "every finger sits on the edge of its friction cone: the margin rises as the \
             squeeze falls, so the least squeeze that carries the weight inside the cones \
             decides, and with it mu (a larger mu allows a smaller squeeze)"
        } else {
            "every finger sits on a bound: the bounds, not the trade-off inside them, \
             decide the answer"
        };
        let names: Vec<String> = bounds
            .iter()
            .map(|a| {
                let at = match a {
                    Active::MinForce { .. } => "at f_min",
                    Active::MaxForce { .. } => "at f_max",
                    _ => "on its friction cone",
                };
                let k = a.finger().unwrap_or(0);
                format!("{} {at}", grasp.fingers[k].name)
            })
            .collect();
        Some(format!("{said} ({})", names.join(", ")))
    }
}

/// The margin of `grasp` at its own forces, with length `length`.
pub fn margin_at_own_forces(grasp: &Grasp, length: f64) -> Result<f64, OptimizeError> {
    Ok(analyse(grasp, &analysis_options(length))?.margin())
}

/// The analysis' options with the length of the margin fixed.
fn analysis_options(length: f64) -> Options {
    Options {
        length: Some(length),
        ..Options::default()
    }
}

/// The contact forces of `grasp` (its configuration fixed) that maximise the stability
/// margin, or that minimise the squeeze at a required margin (module doc).
///
/// A planner may call it per candidate grasp; the file's own forces are ignored.
///
/// ```
/// use graspstab_core::optimize::{optimize, Objective, OptimizeOptions};
/// let grasp = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// let opts = OptimizeOptions { objective: Objective::MinGrip { margin: 1.0 }, ..Default::default() };
/// let least = optimize(&grasp, &opts).unwrap();
/// assert!(least.margin >= 1.0 - 1e-6);
/// ```
pub fn optimize(grasp: &Grasp, options: &OptimizeOptions) -> Result<ForceOptimum, OptimizeError> {
    check_options(options)?;
    crate::analysis::validate(grasp, None)?;
    for f in &grasp.fingers {
        for (j, joint) in f.joints.iter().enumerate() {
            if let Some(l) = joint.torque_limit {
                if !(l > 0.0 && l.is_finite()) {
                    return Err(OptimizeError::InvalidTorqueLimit {
                        finger: f.name.clone(),
                        joint: j + 1,
                        value: l,
                    });
                }
            }
        }
    }
    let length = resolve_length(
        grasp,
        &Options {
            length: options.length,
            ..Options::default()
        },
    );
    let pieces = grasp
        .fingers
        .iter()
        .map(|f| FingerPieces::new(grasp, f))
        .collect::<Result<Vec<_>, _>>()?;
    let layout = Layout::new(grasp);
    let cons = Constraints::new(grasp, &pieces, &layout, options, length);
    let lmi = margin_lmi(grasp, &pieces, &layout, length);

    match options.objective {
        Objective::MaxMargin => {
            let mut objective = vec![0.0; layout.variables()];
            objective[layout.t] = -1.0;
            let lmi = lmi.condensed(&layout.variables_of(grasp), 3);
            let program = cons.program(objective, Some(lmi.clone()), &[]);
            let sol = program.solve();
            if !sol.solved() {
                return Err(failure(&cons, &layout, grasp, &sol, None, &lmi));
            }
            finish(grasp, &cons, &layout, &sol, length, sol.x[layout.t], false)
        }
        Objective::MinGrip { margin } => {
            let mut objective = vec![0.0; layout.variables()];
            for k in 0..grasp.fingers.len() {
                objective[layout.fx[k]] = -1.0;
            }
            // The least squeeze first: a linear program.
            let lp = cons.program(objective.clone(), None, &[]).solve();
            if !lp.solved() {
                return Err(failure(&cons, &layout, grasp, &lp, None, &lmi));
            }
            let least = finish(grasp, &cons, &layout, &lp, length, f64::NAN, true)?;
            if least.margin >= margin && least.analysis.fingers.iter().all(|f| f.condition.holds())
            {
                return Ok(least);
            }
            let mut floor = vec![0.0; layout.variables()];
            floor[layout.t] = -1.0;
            let extra = [Row {
                a: floor,
                b: -margin,
            }];
            let lmi = lmi.condensed(&lp.x, 3);
            let sol = cons.program(objective, Some(lmi.clone()), &extra).solve();
            if !sol.solved() {
                return Err(failure(&cons, &layout, grasp, &sol, Some(margin), &lmi));
            }
            // The least squeeze misses the margin, so (convexity) the margin binds here.
            let mut best = finish(grasp, &cons, &layout, &sol, length, sol.x[layout.t], false)?;
            best.active.push(Active::Margin);
            Ok(best)
        }
    }
}

fn check_options(o: &OptimizeOptions) -> Result<(), OptimizeError> {
    let bad = |option, value, reason| {
        Err(OptimizeError::InvalidOption {
            option,
            value,
            reason,
        })
    };
    if !(o.f_min > 0.0 && o.f_min.is_finite()) {
        return bad("f_min", o.f_min, "must be a finite force > 0 (N)");
    }
    if !(o.f_max > o.f_min && o.f_max.is_finite()) {
        return bad("f_max", o.f_max, "must be finite and > f_min (N)");
    }
    if !(o.friction >= 0.0) {
        return bad(
            "friction",
            o.friction,
            "must be a friction coefficient >= 0 (inf: no cone)",
        );
    }
    if let Some(l) = o.length {
        if !(l > 0.0 && l.is_finite()) {
            return bad("length", l, "must be a finite length > 0 (m)");
        }
    }
    if let Objective::MinGrip { margin } = o.objective {
        if !margin.is_finite() {
            return bad("min_grip", margin, "must be a finite margin (N/m)");
        }
    }
    Ok(())
}

/// The matrix inequality of the module doc, in the variables of `layout`. Each finger's
/// ξ coordinates are scaled to unit diagonal (a congruence: the same inequality, better
/// conditioned for the solver).
fn margin_lmi(grasp: &Grasp, pieces: &[FingerPieces], layout: &Layout, length: f64) -> Lmi {
    let dim = 3 + pieces.iter().map(|p| p.internal).sum::<usize>();
    let mut constant = DMatrix::zeros(dim, dim);
    let mut coefficients: Vec<Option<DMatrix<f64>>> = vec![None; layout.variables()];
    let (_, h_o) = object_gravity_terms(grasp);
    let d = [1.0, 1.0, 1.0 / length];
    for r in 0..3 {
        for c in 0..3 {
            constant[(r, c)] += d[r] * h_o[(r, c)] * d[c];
        }
    }
    let mut start = 3;
    for (k, p) in pieces.iter().enumerate() {
        let m = 3 + p.internal;
        // Row/column scales of this finger's (ε, ξ) block.
        let mut scale: Vec<f64> = d.to_vec();
        for i in 3..m {
            let size: f64 = p.hessian.iter().map(|h| h[(i, i)].abs()).sum();
            scale.push(if size > 0.0 { 1.0 / size.sqrt() } else { 1.0 });
        }
        let place = |i: usize| if i < 3 { i } else { start + i - 3 };
        let embed = |h: &DMatrix<f64>, target: &mut DMatrix<f64>| {
            for r in 0..m {
                for c in 0..m {
                    target[(place(r), place(c))] += scale[r] * h[(r, c)] * scale[c];
                }
            }
        };
        embed(&p.hessian[0], &mut constant);
        let mut cx = DMatrix::zeros(dim, dim);
        embed(&p.hessian[1], &mut cx);
        coefficients[layout.fx[k]] = Some(cx);
        if let Some(iy) = layout.fy[k] {
            let mut cy = DMatrix::zeros(dim, dim);
            embed(&p.hessian[2], &mut cy);
            coefficients[iy] = Some(cy);
        }
        start += p.internal;
    }
    let mut ct = DMatrix::zeros(dim, dim);
    for i in 0..3 {
        ct[(i, i)] = -1.0;
    }
    coefficients[layout.t] = Some(ct);
    Lmi {
        constant,
        coefficients,
    }
}

/// The polished result of a solved program.
fn finish(
    grasp: &Grasp,
    cons: &Constraints,
    layout: &Layout,
    sol: &program::Solution,
    length: f64,
    solver_margin: f64,
    least_squeeze: bool,
) -> Result<ForceOptimum, OptimizeError> {
    let (x, active) = cons.polish(&sol.x);
    let forces = layout.forces(&x);
    let mut optimal = grasp.clone();
    for (f, force) in optimal.fingers.iter_mut().zip(&forces) {
        f.contact.force = *force;
    }
    let analysis = analyse(&optimal, &analysis_options(length))?;
    Ok(ForceOptimum {
        margin: analysis.margin(),
        solver_margin,
        length,
        total_normal_force: forces.iter().map(|f| -f.x).sum(),
        forces,
        active,
        least_squeeze,
        solver: SolverReport {
            status: program::status_name(sol.status),
            iterations: sol.iterations,
        },
        grasp: optimal,
        analysis,
    })
}

/// The error for a program that was not solved: for an infeasible one, the constraint
/// that binds (found by adding the constraint families one at a time).
fn failure(
    cons: &Constraints,
    layout: &Layout,
    grasp: &Grasp,
    sol: &program::Solution,
    required_margin: Option<f64>,
    lmi: &Lmi,
) -> OptimizeError {
    if !sol.infeasible() {
        return OptimizeError::Solver {
            status: program::status_name(sol.status),
        };
    }
    if let Some(e) = cons.name_binding(grasp) {
        return e;
    }
    match required_margin {
        None => OptimizeError::Infeasible {
            constraint: "finger_condition",
            message: "no contact forces within the bounds make every finger's stability \
                      condition positive semidefinite"
                .into(),
        },
        Some(margin) => {
            let mut objective = vec![0.0; layout.variables()];
            objective[layout.t] = -1.0;
            let best = cons.program(objective, Some(lmi.clone()), &[]).solve();
            let best = if best.solved() {
                format!("{:.6e}", best.x[layout.t])
            } else {
                "not defined".into()
            };
            OptimizeError::Infeasible {
                constraint: "margin",
                message: format!(
                    "the margin {margin:e} N/m cannot be reached: the largest margin within \
                     the force bounds is {best} N/m"
                ),
            }
        }
    }
}

/// True when any finger of the grasp slides.
fn any_sliding(grasp: &Grasp) -> bool {
    grasp
        .fingers
        .iter()
        .any(|f| f.contact.model == ContactModel::Sliding)
}
