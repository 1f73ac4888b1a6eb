//! The linear part of the force program: variables, equilibrium rows, bounds, friction
//! cones and torque limits, each inequality tagged with what it is; the polish onto the
//! equilibrium and active rows; and the search for the constraint that binds.

use nalgebra::{DMatrix, DVector, Vector2};

use super::pieces::FingerPieces;
use super::program::{Lmi, Program, Row};
use super::{any_sliding, Active, OptimizeError, OptimizeOptions};
use crate::analysis::object_gravity_terms;
use crate::model::{ContactModel, Grasp};

/// A row counts as active when its slack is below this fraction of its scale.
const ACTIVE: f64 = 1e-6;

/// Where each force component sits in the variable vector (t last).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Layout {
    /// Index of f_x of each finger.
    pub fx: Vec<usize>,
    /// Index of f_y of each rolling finger (`None`: sliding, f_y = 0).
    pub fy: Vec<Option<usize>>,
    /// Index of the margin t.
    pub t: usize,
}

impl Layout {
    pub fn new(grasp: &Grasp) -> Self {
        let (mut fx, mut fy) = (Vec::new(), Vec::new());
        let mut next = 0;
        for f in &grasp.fingers {
            fx.push(next);
            next += 1;
            if f.contact.model == ContactModel::Rolling {
                fy.push(Some(next));
                next += 1;
            } else {
                fy.push(None);
            }
        }
        Layout { fx, fy, t: next }
    }

    pub fn variables(&self) -> usize {
        self.t + 1
    }

    /// The variable vector of the grasp's own contact forces (t = 0).
    pub fn variables_of(&self, grasp: &Grasp) -> Vec<f64> {
        let mut x = vec![0.0; self.variables()];
        for (k, f) in grasp.fingers.iter().enumerate() {
            x[self.fx[k]] = f.contact.force.x;
            if let Some(i) = self.fy[k] {
                x[i] = f.contact.force.y;
            }
        }
        x
    }

    pub fn forces(&self, x: &[f64]) -> Vec<Vector2<f64>> {
        self.fx
            .iter()
            .zip(&self.fy)
            .map(|(&ix, iy)| Vector2::new(x[ix], iy.map_or(0.0, |i| x[i])))
            .collect()
    }
}

/// What family an inequality belongs to, for naming the binding one.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    MinForce,
    MaxForce,
    Friction,
    Torque { finger: usize, joint: usize },
}

#[derive(Clone, Debug, PartialEq)]
struct Tagged {
    row: Row,
    family: Family,
    what: Active,
    /// The slack counted as zero (the row's scale times [`ACTIVE`]).
    tolerance: f64,
    /// The violation still accepted after the polish, in the row's units.
    accepted: f64,
}

/// The linear constraints.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Constraints {
    n: usize,
    forces: usize,
    equalities: Vec<Row>,
    inequalities: Vec<Tagged>,
    f_min: f64,
    f_max: f64,
    /// The friction cones: (finger, μ, whether the contact gives it).
    cones: Vec<(usize, f64, bool)>,
}

impl Constraints {
    pub fn new(
        grasp: &Grasp,
        pieces: &[FingerPieces],
        layout: &Layout,
        options: &OptimizeOptions,
        length: f64,
    ) -> Self {
        let n = layout.variables();
        let row = |entries: &[(usize, f64)], b: f64| {
            let mut a = vec![0.0; n];
            for &(i, v) in entries {
                a[i] += v;
            }
            Row { a, b }
        };
        // Equilibrium: Σ_k (G_x f_x + G_y f_y) = −G_go (moment row divided by L).
        let (g_o, _) = object_gravity_terms(grasp);
        let mut equalities = Vec::new();
        for r in 0..3 {
            let s = if r == 2 { 1.0 / length } else { 1.0 };
            let mut entries = Vec::new();
            for (k, p) in pieces.iter().enumerate() {
                entries.push((layout.fx[k], s * p.wrench[1][r]));
                if let Some(iy) = layout.fy[k] {
                    entries.push((iy, s * p.wrench[2][r]));
                }
            }
            let constant: f64 = pieces.iter().map(|p| p.wrench[0][r]).sum::<f64>() + g_o[r];
            equalities.push(row(&entries, -s * constant));
        }
        let (f_min, f_max) = (options.f_min, options.f_max);
        // 1e-10 N per newton of f_max: far inside the 1e-9 N promised for the bounds.
        let force_accepted = 1e-11 * f_max;
        let mut inequalities = Vec::new();
        let mut cones = Vec::new();
        for (k, (finger, p)) in grasp.fingers.iter().zip(pieces).enumerate() {
            let ix = layout.fx[k];
            let tag = |row, family, what, scale: f64| Tagged {
                row,
                family,
                what,
                tolerance: ACTIVE * scale,
                accepted: force_accepted.max(1e-11 * scale),
            };
            // f_x ≤ −f_min and −f_x ≤ f_max.
            inequalities.push(tag(
                row(&[(ix, 1.0)], -f_min),
                Family::MinForce,
                Active::MinForce { finger: k },
                f_max,
            ));
            inequalities.push(tag(
                row(&[(ix, -1.0)], f_max),
                Family::MaxForce,
                Active::MaxForce { finger: k },
                f_max,
            ));
            let mu = finger.contact.friction_or(options.friction);
            if let (Some(mu), Some(iy)) = (mu.filter(|m| m.is_finite()), layout.fy[k]) {
                cones.push((k, mu, finger.contact.friction.is_some()));
                // ±f_y + μ f_x ≤ 0.
                for side in [1i8, -1] {
                    inequalities.push(tag(
                        row(&[(iy, side as f64), (ix, mu)], 0.0),
                        Family::Friction,
                        Active::FrictionCone { finger: k, side },
                        f_max * (1.0 + mu),
                    ));
                }
            }
            for (j, joint) in finger.joints.iter().enumerate() {
                let Some(limit) = joint.torque_limit else {
                    continue;
                };
                // ±τ(f)/τ_max ≤ 1 with τ(f) = τ₀ + τ_x f_x + τ_y f_y.
                for side in [1i8, -1] {
                    let s = side as f64 / limit;
                    let mut entries = vec![(ix, s * p.torques[1][j])];
                    if let Some(iy) = layout.fy[k] {
                        entries.push((iy, s * p.torques[2][j]));
                    }
                    inequalities.push(Tagged {
                        row: row(&entries, 1.0 - s * p.torques[0][j]),
                        family: Family::Torque {
                            finger: k,
                            joint: j,
                        },
                        what: Active::TorqueLimit {
                            finger: k,
                            joint: j,
                            side,
                        },
                        tolerance: ACTIVE,
                        accepted: 1e-11,
                    });
                }
            }
        }
        Constraints {
            n,
            forces: layout.t,
            equalities,
            inequalities,
            f_min,
            f_max,
            cones,
        }
    }

    /// The program with objective `objective`, the matrix inequality `lmi` and the
    /// `extra` inequalities.
    pub fn program(&self, objective: Vec<f64>, lmi: Option<Lmi>, extra: &[Row]) -> Program {
        self.program_of(objective, lmi, extra, |_| true)
    }

    fn program_of(
        &self,
        objective: Vec<f64>,
        lmi: Option<Lmi>,
        extra: &[Row],
        keep: impl Fn(&Family) -> bool,
    ) -> Program {
        let mut inequalities: Vec<Row> = self
            .inequalities
            .iter()
            .filter(|t| keep(&t.family))
            .map(|t| t.row.clone())
            .collect();
        inequalities.extend_from_slice(extra);
        // Without the matrix inequality t is free: bound it so the program stays bounded.
        if lmi.is_none() {
            let mut a = vec![0.0; self.n];
            a[self.n - 1] = 1.0;
            inequalities.push(Row {
                a: a.clone(),
                b: 0.0,
            });
            a[self.n - 1] = -1.0;
            inequalities.push(Row { a, b: 0.0 });
        }
        Program {
            objective,
            equalities: self.equalities.clone(),
            inequalities,
            lmi,
        }
    }

    /// The solver's point polished: the least change of the forces that satisfies the
    /// equilibrium rows and the rows found active exactly; with the active constraints.
    /// Falls back to the equilibrium rows alone if that would break another row.
    pub fn polish(&self, x: &[f64]) -> (Vec<f64>, Vec<Active>) {
        let slack = |row: &Row, x: &[f64]| row.b - dot(&row.a, x);
        let active: Vec<&Tagged> = self
            .inequalities
            .iter()
            .filter(|t| slack(&t.row, x) <= t.tolerance)
            .collect();
        for rows in [
            self.equalities
                .iter()
                .chain(active.iter().map(|t| &t.row))
                .collect::<Vec<_>>(),
            self.equalities.iter().collect(),
        ] {
            let polished = self.project(x, &rows);
            let holds = self.equalities.iter().all(|r| {
                let scale = r.a.iter().map(|v| v.abs()).sum::<f64>() * self.f_max + r.b.abs();
                slack(r, &polished).abs() <= 1e-13 * scale.max(1e-300)
            }) && self
                .inequalities
                .iter()
                .all(|t| slack(&t.row, &polished) >= -t.accepted);
            if holds {
                return (polished, active.iter().map(|t| t.what).collect());
            }
        }
        let x = x.to_vec();
        let still: Vec<Active> = self
            .inequalities
            .iter()
            .filter(|t| slack(&t.row, &x) <= t.tolerance)
            .map(|t| t.what)
            .collect();
        (x, still)
    }

    /// x + Δ with the least ‖Δ‖ (in the force variables) making `rows` hold with equality.
    fn project(&self, x: &[f64], rows: &[&Row]) -> Vec<f64> {
        let m = self.forces;
        let k = DMatrix::from_fn(rows.len(), m, |r, c| rows[r].a[c]);
        let residual = DVector::from_fn(rows.len(), |r, _| rows[r].b - dot(&rows[r].a, x));
        let (pinv, _) = crate::linalg::pseudo_inverse(&k, 1e-12);
        let delta = pinv * residual;
        let mut out = x.to_vec();
        for i in 0..m {
            out[i] += delta[i];
        }
        out
    }

    /// Adds the constraint families one at a time to the equilibrium rows (least normal
    /// forces, largest, friction cones, each torque limit) and names the first that makes
    /// the linear part infeasible; `None` when the linear part is feasible.
    pub fn name_binding(&self, grasp: &Grasp) -> Option<OptimizeError> {
        let feasible = |keep: &dyn Fn(&Family) -> bool| {
            let p = self.program_of(vec![0.0; self.n], None, &[], keep);
            !p.solve().infeasible()
        };
        if !feasible(&|f| *f == Family::MinForce) {
            return Some(if any_sliding(grasp) {
                OptimizeError::Infeasible {
                    constraint: "sliding_fingers",
                    message: format!(
                        "sliding fingers cannot hold the weight: with the sliding contacts \
                         carrying normal force only, no forces with every -f_x >= f_min = {} N \
                         balance gravity",
                        self.f_min
                    ),
                }
            } else {
                OptimizeError::Infeasible {
                    constraint: "min_force",
                    message: format!(
                        "no forces with every -f_x >= f_min = {} N balance gravity",
                        self.f_min
                    ),
                }
            });
        }
        if !feasible(&|f| matches!(f, Family::MinForce | Family::MaxForce)) {
            return Some(OptimizeError::Infeasible {
                constraint: "max_force",
                message: format!(
                    "normal forces between f_min = {} N and f_max = {} N cannot balance gravity",
                    self.f_min, self.f_max
                ),
            });
        }
        let bounded = |f: &Family| matches!(f, Family::MinForce | Family::MaxForce);
        if !feasible(&|f| bounded(f) || *f == Family::Friction) {
            return Some(OptimizeError::Infeasible {
                constraint: "friction_cone",
                message: self.cone_message(grasp),
            });
        }
        let mut torques: Vec<(usize, usize)> = Vec::new();
        for t in &self.inequalities {
            if let Family::Torque { finger, joint } = t.family {
                if !torques.contains(&(finger, joint)) {
                    torques.push((finger, joint));
                }
            }
        }
        for i in 0..torques.len() {
            let upto = &torques[..=i];
            let keep = |f: &Family| match f {
                Family::Torque { finger, joint } => upto.contains(&(*finger, *joint)),
                other => bounded(other) || *other == Family::Friction,
            };
            if !feasible(&keep) {
                let (finger, joint) = torques[i];
                return Some(OptimizeError::Infeasible {
                    constraint: "torque_limit",
                    message: format!(
                        "torque limit of {} joint {}: no forces that balance gravity within \
                         the bounds and cones keep |tau_s| <= torque_limit there",
                        grasp.fingers[finger].name,
                        joint + 1
                    ),
                });
            }
        }
        None
    }
}

impl Constraints {
    /// Why the friction cones bind: the weight, the μ of each rolling contact (given or
    /// assumed) and the largest normal force the least squeeze inside the cones needs
    /// (the linear program without f_max), against f_max.
    fn cone_message(&self, grasp: &Grasp) -> String {
        let weight = grasp.object.mass * grasp.gravity.norm();
        let mut objective = vec![0.0; self.n];
        let mut fx = Vec::new();
        for t in &self.inequalities {
            if let Active::MinForce { .. } = t.what {
                let i = t.row.a.iter().position(|&v| v != 0.0).unwrap_or(0);
                objective[i] = -1.0;
                fx.push(i);
            }
        }
        let keep = |f: &Family| matches!(f, Family::MinForce | Family::Friction);
        let least = self.program_of(objective, None, &[], keep).solve();
        let needed = if least.solved() {
            let most = fx.iter().map(|&i| -least.x[i]).fold(0.0, f64::max);
            format!(
                "; the least squeeze inside the cones needs a normal force of {most:.4e} N, \
                 above f_max = {} N",
                self.f_max
            )
        } else {
            String::new()
        };
        let cones: Vec<String> = self
            .cones
            .iter()
            .map(|(k, mu, given)| {
                let how = if *given { "given" } else { "assumed" };
                format!("{} mu = {mu} ({how})", grasp.fingers[*k].name)
            })
            .collect();
        format!(
            "no forces inside the friction cones ({}) balance the weight {weight:.4e} N \
             (object.mass = {} kg){needed}: a larger mu or f_max would be needed (is the \
             mass in kg?)",
            cones.join(", "),
            grasp.object.mass
        )
    }
}

fn dot(a: &[f64], x: &[f64]) -> f64 {
    a.iter().zip(x).map(|(a, x)| a * x).sum()
}
