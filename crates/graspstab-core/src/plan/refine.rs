//! The refinement of a sampled candidate: a mesh adaptive direct search in the unit cube
//! of the searched parameters (see the [module documentation](super)).
//!
//! Each iteration polls the current point along the 2d directions ±b_j of one
//! orthonormal basis at the step Δ (the largest coordinate change of a poll, in unit
//! coordinates), the direction that last improved first: the coordinate axes in the
//! first iteration, then the Householder basis I − 2 v vᵀ of a new quasi-random unit
//! vector v each iteration (OrthoMADS: Abramson, Audet, Dennis & Le Digabel, *OrthoMADS:
//! a deterministic MADS instance with orthogonal directions*, SIAM J. Optim. 20, 2009; the
//! vectors from the Kronecker sequence of [`crate::placement`]'s starts). A poll moves to
//! the first point that improves the ranking metric (opportunistic polling), then keeps
//! going along the same direction with doubled steps while it improves (a speculative
//! search, Audet & Dennis, *Mesh adaptive direct search algorithms for constrained
//! optimization*, SIAM J. Optim. 17, 2006, §4), and Δ doubles (at most back to its first
//! value); a poll that improves nothing halves Δ. A rejected candidate is never a move
//! (the extreme barrier of Audet & Dennis §5: a rejection is −∞). A compass search,
//! which polls the coordinate axes only, stalls where the best grasps lie on a ridge
//! between rejections (a finger's elbow straight, another finger on its friction cone):
//! no axis points along the ridge, and halving the step does not help; the new basis of
//! each iteration finds the direction along it.
//!
//! The refinement has **converged** when Δ falls below [`MIN_STEP`]: no direction of
//! the last polls improves by a step of 1e-6 of the ranges' widths (a local optimum to
//! that precision); it stops earlier, not converged, when it has made
//! [`super::PlanOptions::refine_evaluations`] evaluations.

use super::{Planner, Workspace};

/// The step (unit coordinates) below which a refinement has converged.
pub const MIN_STEP: f64 = 1e-6;
/// Two refined points nearer than this ([`distance`]) are the same grasp.
pub(super) const SAME: f64 = 1e-4;

/// What one refinement did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Refinement {
    /// The candidate evaluations made.
    pub(super) evaluations: usize,
    /// Whether the step fell below [`MIN_STEP`] within the budget.
    pub(super) converged: bool,
}

/// The state of one search: the point, its metric, the evaluations.
struct Search<'a> {
    planner: &'a Planner,
    ws: &'a mut Workspace,
    budget: usize,
    evaluations: usize,
    best: f64,
    trial: Vec<f64>,
    values: Vec<f64>,
}

impl Search<'_> {
    /// Evaluates `u + step·direction` (a periodic coordinate wrapped, the others clamped
    /// to [0, 1]); moves `u` there and returns `true` when it improves the best metric. A
    /// trial that the bounds leave at `u` is not evaluated.
    fn try_move(&mut self, u: &mut [f64], direction: &[f64], step: f64) -> bool {
        if self.evaluations >= self.budget {
            return false;
        }
        let loops = &self.planner.loops;
        let mut moved = false;
        for (j, t) in self.trial.iter_mut().enumerate() {
            let x = u[j] + step * direction[j];
            *t = if loops[j] {
                x.rem_euclid(1.0)
            } else {
                x.clamp(0.0, 1.0)
            };
            moved |= *t != u[j];
        }
        if !moved {
            return false; // against the bounds
        }
        self.planner.values_at(&self.trial, &mut self.values);
        self.evaluations += 1;
        let rank = self.planner.options.rank;
        match self.ws.evaluate(self.planner, &self.values) {
            Ok(m) if rank.value(&m) > self.best => {
                self.best = rank.value(&m);
                u.copy_from_slice(&self.trial);
                true
            }
            _ => false,
        }
    }
}

/// The poll basis of iteration `k` into `basis` (d × d, column j = direction j, each
/// scaled to a largest component of 1): the coordinate axes for k = 0, else the
/// Householder basis I − 2 v vᵀ of the unit vector v along 2 frac(½ + k α) − 1 (α the
/// Kronecker steps of dimension d).
fn poll_basis(k: usize, alpha: &[f64], v: &mut [f64], basis: &mut [f64]) {
    let d = alpha.len();
    basis.fill(0.0);
    for j in 0..d {
        basis[j * d + j] = 1.0;
    }
    if k == 0 {
        return;
    }
    for (x, a) in v.iter_mut().zip(alpha) {
        *x = 2.0 * (0.5 + k as f64 * a).fract() - 1.0;
    }
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm > 1e-12) {
        return;
    }
    for j in 0..d {
        let column = &mut basis[j * d..(j + 1) * d];
        for (i, c) in column.iter_mut().enumerate() {
            *c -= 2.0 * v[i] * v[j] / (norm * norm);
        }
        let largest = column.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        column.iter_mut().for_each(|c| *c /= largest);
    }
}

/// Refines the candidate at unit coordinates `u` (ranking metric `start` there) in place.
pub(super) fn refine(
    planner: &Planner,
    ws: &mut Workspace,
    u: &mut [f64],
    start: f64,
) -> Refinement {
    let budget = planner.options.refine_evaluations;
    let d = u.len();
    if budget == 0 || d == 0 {
        // Nothing searched: the only candidate is its own optimum.
        return Refinement {
            evaluations: 0,
            converged: budget > 0,
        };
    }
    let first = planner.sampling.spacing(planner.candidates, d) / 2.0;
    let mut search = Search {
        planner,
        ws,
        budget,
        evaluations: 0,
        best: start,
        trial: vec![0.0; d],
        values: Vec::with_capacity(planner.params.len()),
    };
    let mut alpha = vec![0.0; d];
    crate::placement::kronecker_steps(&mut alpha);
    let (mut v, mut basis) = (vec![0.0; d], vec![0.0; d * d]);
    let mut last: Option<Vec<f64>> = None;
    let mut direction = vec![0.0; d];
    let mut step = first;
    let mut k = 0;
    while step >= MIN_STEP {
        if search.evaluations >= budget {
            return Refinement {
                evaluations: search.evaluations,
                converged: false,
            };
        }
        poll_basis(k, &alpha, &mut v, &mut basis);
        k += 1;
        let mut improved = last
            .as_ref()
            .is_some_and(|l| search.try_move(u, l, step))
            .then(|| last.clone().unwrap_or_default());
        if improved.is_none() {
            'poll: for j in 0..d {
                for sign in [1.0, -1.0] {
                    for (x, b) in direction.iter_mut().zip(&basis[j * d..(j + 1) * d]) {
                        *x = sign * b;
                    }
                    if search.try_move(u, &direction, step) {
                        improved = Some(direction.clone());
                        break 'poll;
                    }
                }
            }
        }
        match improved {
            Some(dir) => {
                let mut further = 2.0 * step;
                while search.try_move(u, &dir, further) {
                    further *= 2.0;
                }
                step = (2.0 * step).min(first);
                last = Some(dir);
            }
            None => step /= 2.0,
        }
    }
    Refinement {
        evaluations: search.evaluations,
        converged: true,
    }
}

/// The distance of two unit points: the largest coordinate difference, periodic
/// dimensions wrapped (|Δ|/width of each range, the measure of
/// [`super::PlanOptions::distinct`]).
pub(super) fn distance(a: &[f64], b: &[f64], loops: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(loops)
        .map(|((x, y), &periodic)| {
            let delta = (x - y).abs();
            if periodic {
                delta.min(1.0 - delta)
            } else {
                delta
            }
        })
        .fold(0.0, f64::max)
}
