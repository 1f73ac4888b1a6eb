//! The refinement of a sampled candidate: a bounded compass search in the unit cube of
//! the searched parameters (see the [module documentation](super)).

use super::{Planner, Workspace};

/// The step below which the search stops (unit coordinates).
const MIN_STEP: f64 = 1e-7;
/// Two refined points nearer than this (max norm, unit coordinates) are the same grasp.
const SAME: f64 = 1e-4;

/// Refines the candidate at unit coordinates `u` (metric `start` there) in place; returns
/// the number of evaluations made.
pub(super) fn compass(planner: &Planner, ws: &mut Workspace, u: &mut [f64], start: f64) -> usize {
    let budget = planner.options.refine_evaluations;
    let d = u.len();
    if budget == 0 || d == 0 {
        return 0;
    }
    let rank = planner.options.rank;
    let mut step = planner.sampling.spacing(planner.candidates, d) / 2.0;
    let mut best = start;
    let mut evaluations = 0;
    let mut trial = u.to_vec();
    let mut best_point = u.to_vec();
    let mut values = Vec::with_capacity(planner.params.len());
    while step >= MIN_STEP && evaluations < budget {
        let mut improved = false;
        'poll: for axis in 0..d {
            for sign in [1.0, -1.0] {
                if evaluations >= budget {
                    break 'poll;
                }
                trial.copy_from_slice(u);
                let x = u[axis] + sign * step;
                trial[axis] = if planner.loops[axis] {
                    x.rem_euclid(1.0)
                } else {
                    x.clamp(0.0, 1.0)
                };
                if trial[axis] == u[axis] {
                    continue; // against a bound
                }
                planner.values_at(&trial, &mut values);
                evaluations += 1;
                if let Ok(m) = ws.evaluate(planner, &values) {
                    let f = rank.value(&m);
                    if f > best {
                        best = f;
                        best_point.copy_from_slice(&trial);
                        improved = true;
                    }
                }
            }
        }
        if improved {
            u.copy_from_slice(&best_point);
        } else {
            step /= 2.0;
        }
    }
    evaluations
}

/// Whether two unit points are the same grasp (periodic dimensions wrapped).
pub(super) fn near(a: &[f64], b: &[f64], loops: &[bool]) -> bool {
    a.iter().zip(b).zip(loops).all(|((x, y), &periodic)| {
        let mut delta = (x - y).abs();
        if periodic {
            delta = delta.min(1.0 - delta);
        }
        delta < SAME
    })
}
