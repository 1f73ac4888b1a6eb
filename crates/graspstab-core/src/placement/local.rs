//! The local solvers of a placement, from one start in the scaled unknowns z:
//!
//! - [`Local::reach`]: Levenberg-Marquardt on |c(z)|² (the closure of the module
//!   [`super::kinematics`]), in the 3×3 dual form `Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ c`, which for
//!   μ → 0 is the minimum-norm Newton step: it reaches the closure near the start, and on
//!   an unreachable target stops at the least-squares posture;
//! - [`Local::descend`]: from a posture on the closure, the nearest posture to the guesses
//!   (minimum of |z|² subject to c(z) = 0): Newton steps on the KKT system
//!   `[[I + Σ λ_r ∇²c_r, Jᵀ], [J, 0]] [Δ; λ⁺] = [−z; −c]` (steepest descent along the
//!   closure where that step does not descend), each step pulled back onto the closure
//!   by minimum-norm Newton steps ([`Local::restore`]) and accepted only when |z|² falls.

use nalgebra::{Matrix3, Vector3};

use super::dense::solve_in_place;
use super::kinematics::{residual, Kinematics, Problem};

/// When a local solve stops.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tolerances {
    /// Residual (m) below which an iteration stops: a few ulps of the kinematics' lengths.
    pub stop: f64,
    /// Residual (m) up to which a posture touches the target.
    pub accept: f64,
    /// Iteration cap of each loop.
    pub iterations: usize,
}

/// Buffers of the local solvers (sized once per unknown count).
#[derive(Clone, Debug, Default)]
pub(super) struct Local {
    pub kinematics: Kinematics,
    trial: Vec<f64>,
    step: Vec<f64>,
    gradient: Vec<f64>,
    kkt: Vec<f64>,
    rhs: Vec<f64>,
}

impl Local {
    /// Sizes the buffers for `m` unknowns (allocates only when `m` grows).
    pub fn resize(&mut self, m: usize) {
        self.kinematics.resize(m);
        self.trial.resize(m, 0.0);
        self.step.resize(m, 0.0);
        self.gradient.resize(m, 0.0);
        self.kkt.resize((m + 3) * (m + 3), 0.0);
        self.rhs.resize(m + 3, 0.0);
    }

    /// `J Jᵀ` at the last evaluation.
    fn jjt(&self, m: usize) -> Matrix3<f64> {
        self.kinematics.jacobian[..m]
            .iter()
            .fold(Matrix3::zeros(), |a, col| a + col * col.transpose())
    }

    /// Levenberg-Marquardt from `z` (updated in place); returns the residual at `z`.
    pub fn reach(&mut self, problem: &Problem, z: &mut [f64], tol: &Tolerances) -> f64 {
        let m = problem.unknowns();
        let mut c = self.kinematics.evaluate(problem, z);
        let mut cost = c.norm_squared();
        let mut damping = 1e-3;
        for _ in 0..tol.iterations {
            if !(residual(&c) > tol.stop) {
                break;
            }
            let a = self.jjt(m);
            let scale = a.trace() / 3.0;
            if !(scale > 0.0) || !scale.is_finite() {
                break;
            }
            let shifted = a + Matrix3::identity() * (damping * scale);
            let Some(y) = shifted.lu().solve(&c) else {
                break;
            };
            for (i, t) in self.trial[..m].iter_mut().enumerate() {
                *t = z[i] - self.kinematics.jacobian[i].dot(&y);
            }
            let trial_c = self.kinematics.evaluate(problem, &self.trial[..m]);
            if trial_c.norm_squared() < cost {
                z[..m].copy_from_slice(&self.trial[..m]);
                c = trial_c;
                cost = c.norm_squared();
                damping = (damping * 0.1).max(1e-12);
            } else {
                if !(residual(&c) > tol.accept) {
                    // On the target to round-off: a Newton step no longer helps.
                    break;
                }
                damping *= 10.0;
                if damping > 1e12 {
                    break;
                }
                c = self.kinematics.evaluate(problem, z);
            }
        }
        residual(&c)
    }

    /// Minimum-norm Newton steps `Δ = −Jᵀ (J Jᵀ)⁻¹ c` from a `z` near the closure while the
    /// residual falls; returns the residual at `z`, the kinematics evaluated there.
    pub fn restore(&mut self, problem: &Problem, z: &mut [f64], tol: &Tolerances) -> f64 {
        let m = problem.unknowns();
        let mut c = self.kinematics.evaluate(problem, z);
        let mut r = residual(&c);
        for _ in 0..8 {
            if !(r > tol.stop) {
                break;
            }
            let Some(y) = self.jjt(m).lu().solve(&c) else {
                break;
            };
            for (i, zi) in z[..m].iter_mut().enumerate() {
                *zi -= self.kinematics.jacobian[i].dot(&y);
            }
            let next = self.kinematics.evaluate(problem, z);
            let next_r = residual(&next);
            if !(next_r < r) {
                // Round-off (or divergence): undo the step so `z` keeps the best residual.
                for (i, zi) in z[..m].iter_mut().enumerate() {
                    *zi += self.kinematics.jacobian[i].dot(&y);
                }
                c = self.kinematics.evaluate(problem, z);
                r = residual(&c);
                break;
            }
            c = next;
            r = next_r;
        }
        r
    }

    /// From `z` on the closure, descends |z|² along the closure to a local minimum
    /// (`z` updated in place, still on the closure).
    pub fn descend(&mut self, problem: &Problem, z: &mut [f64], tol: &Tolerances) {
        let m = problem.unknowns();
        let mut c = self.kinematics.evaluate(problem, z);
        let mut f = norm_squared(&z[..m]);
        for _ in 0..tol.iterations {
            // λ = −(J Jᵀ)⁻¹ J z and the gradient along the closure g = z + Jᵀ λ.
            let jz = (0..m).fold(Vector3::zeros(), |s, i| {
                s + self.kinematics.jacobian[i] * z[i]
            });
            let Some(lambda) = self.jjt(m).lu().solve(&(-jz)) else {
                return;
            };
            let columns = self.kinematics.jacobian.iter();
            for ((g, zi), col) in self.gradient[..m].iter_mut().zip(&z[..m]).zip(columns) {
                *g = zi + col.dot(&lambda);
            }
            if !(norm_squared(&self.gradient[..m]).sqrt() > 1e-13 * (1.0 + f.sqrt())) {
                return;
            }
            self.newton_step(problem, z, &c, &lambda);
            let slope: f64 = (0..m).map(|i| self.gradient[i] * self.step[i]).sum();
            if !(slope < 0.0) {
                for i in 0..m {
                    self.step[i] = -self.gradient[i];
                }
            }
            let mut trial = std::mem::take(&mut self.trial);
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                for i in 0..m {
                    trial[i] = z[i] + alpha * self.step[i];
                }
                let r = self.restore(problem, &mut trial[..m], tol);
                if !(r > tol.accept) && norm_squared(&trial[..m]) < f {
                    z[..m].copy_from_slice(&trial[..m]);
                    f = norm_squared(&z[..m]);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            self.trial = trial;
            if !accepted {
                return;
            }
            c = self.kinematics.evaluate(problem, z);
        }
    }

    /// The Newton step of the KKT system at `z` into `step` (zero when it is singular).
    #[allow(clippy::needless_range_loop)] // a matrix assembled by its indices
    fn newton_step(
        &mut self,
        problem: &Problem,
        z: &[f64],
        c: &Vector3<f64>,
        lambda: &Vector3<f64>,
    ) {
        let m = problem.unknowns();
        let n = m + 3;
        let kin = &self.kinematics;
        for i in 0..m {
            for j in 0..m {
                let h = kin.second_derivative(problem, i, j);
                let identity = if i == j { 1.0 } else { 0.0 };
                self.kkt[i * n + j] = identity + lambda.x * h.x + lambda.y * h.y;
            }
            for r in 0..3 {
                self.kkt[i * n + m + r] = kin.jacobian[i][r];
                self.kkt[(m + r) * n + i] = kin.jacobian[i][r];
            }
            self.rhs[i] = -z[i];
        }
        for r in 0..3 {
            for s in 0..3 {
                self.kkt[(m + r) * n + m + s] = 0.0;
            }
            self.rhs[m + r] = -c[r];
        }
        if solve_in_place(&mut self.kkt[..n * n], &mut self.rhs[..n], n) {
            self.step[..m].copy_from_slice(&self.rhs[..m]);
        } else {
            self.step[..m].fill(0.0);
        }
    }
}

/// Σ v_i².
#[inline]
pub(super) fn norm_squared(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}
