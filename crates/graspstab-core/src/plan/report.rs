//! The JSON report of a plan: what `graspstab plan` prints and Python's
//! `PlanResult.to_dict()` returns, the same for both. It holds no timings, thread counts
//! or other values of the machine that ran the plan.
//!
//! ```
//! use graspstab_core::plan::report::PlanReport;
//! use graspstab_core::plan::{PlanOptions, Planner};
//! use graspstab_core::examples::yamada_example;
//! use graspstab_core::plan::{FingerSearch, PositionSpan, SearchSpace, Span};
//! use graspstab_core::shape::Shape;
//! // Example 1's stadium, the tip angles θ_1 ∈ [0°, 90°] and θ_2 ∈ [−90°, 0°] searched.
//! let mut template = yamada_example(1, 0.0).unwrap();
//! template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
//! let finger = |at: f64, lo: f64, hi: f64| Some(FingerSearch {
//!     at: PositionSpan::Angle(Span::Fixed(at)),
//!     tip_angle: Some(Span::Range { lo: lo.to_radians(), hi: hi.to_radians() }),
//! });
//! let space = SearchSpace {
//!     fingers: vec![finger(0.0, 0.0, 90.0), finger(std::f64::consts::PI, -90.0, 0.0)],
//!     grip: Span::Fixed(10.0),
//! };
//! let options = PlanOptions { samples: 25, top: 1, refine_evaluations: 0, ..PlanOptions::default() };
//! let planner = Planner::new(&template, &space, options).unwrap();
//! let result = planner.run();
//! let report = PlanReport::new(&template.name, &planner, &result).with_files();
//! let json = serde_json::to_value(&report).unwrap();
//! assert_eq!(json["candidates"], 25);
//! assert_eq!(json["sampling"]["kind"], "grid");
//! assert_eq!(json["top"][0]["file"], "rank-1.toml");
//! assert_eq!(json["rejected"].as_object().unwrap().len(), 9); // every rejection reason
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

use super::flags::FRAGILE_CURVATURE;
use super::{Metrics, PlanResult, Planner, Rejection, SamplingKind};
use crate::report::GraspReport;

/// How the candidates were drawn: `kind` (`single`, `grid`, `kronecker`) with the grid's
/// points per axis or the sequence's seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SamplingReport {
    /// `single`, `grid` or `kronecker` ([`SamplingKind::as_str`]).
    pub kind: &'static str,
    /// A grid's points per dimension.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_axis: Option<usize>,
    /// The Kronecker sequence's seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl From<SamplingKind> for SamplingReport {
    fn from(kind: SamplingKind) -> Self {
        let (per_axis, seed) = match kind {
            SamplingKind::Grid { per_axis } => (Some(per_axis), None),
            SamplingKind::Kronecker { seed } => (None, Some(seed)),
            SamplingKind::Single => (None, None),
        };
        SamplingReport {
            kind: kind.as_str(),
            per_axis,
            seed,
        }
    }
}

/// One searched parameter: its key (in the planner's units: rad, N) and interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterReport {
    /// `finger[1].place.tip_angle`, `forces.grip`, ... ([`super::ParamKind::key`]).
    pub key: String,
    /// The interval's lower end.
    pub low: f64,
    /// The interval's upper end.
    pub high: f64,
}

/// The four metrics of a candidate ([`Metrics`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricsReport {
    /// The stability margin (N/m).
    pub margin: f64,
    /// The smallest finger stability-condition margin.
    pub finger_margin: f64,
    /// The Ferrari-Canny ε (N).
    pub epsilon: f64,
    /// σ_min of the grasp matrix (N).
    pub sigma_min: f64,
}

impl From<&Metrics> for MetricsReport {
    fn from(m: &Metrics) -> Self {
        MetricsReport {
            margin: m.margin,
            finger_margin: m.finger_margin,
            epsilon: m.epsilon,
            sigma_min: m.sigma_min,
        }
    }
}

/// A searched parameter of a ranked grasp at a bound of its range
/// ([`super::flags::BOUND_TOLERANCE`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AtBoundReport {
    /// Its key ([`super::ParamKind::key`]).
    pub key: String,
    /// `low` or `high`.
    pub bound: &'static str,
    /// Its value (rad, N).
    pub value: f64,
}

/// A fragile contact of a ranked grasp ([`super::flags::FRAGILE_CURVATURE`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FragileReport {
    /// The finger's name.
    pub finger: String,
    /// κ_o (1/m), the object's curvature at the contact.
    pub object_curvature: f64,
    /// κ_o·L, L the plan's length.
    pub curvature_length: f64,
}

/// One of the best grasps.
#[derive(Clone, Debug, Serialize)]
pub struct PlannedReport {
    /// 1 for the best.
    pub rank: usize,
    /// Its grasp file (`rank-K.toml`), when written ([`PlanReport::with_files`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The index of the candidate it was refined from.
    pub sample: usize,
    /// Every parameter's value (fixed ones included) by key.
    pub values: BTreeMap<String, f64>,
    /// Its metrics after refinement.
    pub metrics: MetricsReport,
    /// Each finger's stability-condition margin.
    pub finger_margins: Vec<f64>,
    /// The sampled candidate's metrics.
    pub sampled: MetricsReport,
    /// What the refinement gained in the ranking metric.
    pub gain: f64,
    /// The candidate evaluations of the refinement.
    pub evaluations: usize,
    /// Whether the refinement converged (its step below 1e-6 of the ranges' widths within
    /// its budget); `false` without refinement.
    pub converged: bool,
    /// The searched parameters at a bound of their range.
    pub at_bounds: Vec<AtBoundReport>,
    /// The contacts with κ_o·L above [`FRAGILE_CURVATURE`].
    pub fragile_contacts: Vec<FragileReport>,
    /// The report of its analysis, as `graspstab eval` gives it (placements included,
    /// without the why-breakdown).
    pub analysis: Box<GraspReport>,
}

/// The report of a plan.
#[derive(Clone, Debug, Serialize)]
pub struct PlanReport {
    /// The grasp's name.
    pub name: String,
    /// The number of candidates.
    pub candidates: usize,
    /// How many are stable grasps.
    pub accepted: usize,
    /// How they were drawn.
    pub sampling: SamplingReport,
    /// The length L (m) of every margin, ε and σ_min.
    pub length: f64,
    /// The ranking metric ([`super::Rank::as_str`]).
    pub rank: &'static str,
    /// The least distance between two top grasps ([`super::PlanOptions::distinct`]).
    pub distinct: f64,
    /// μ of ε at rolling contacts without `friction`.
    pub mu: f64,
    /// The searched parameters.
    pub parameters: Vec<ParameterReport>,
    /// The candidates rejected for each reason (every [`Rejection::code`]).
    pub rejected: BTreeMap<&'static str, usize>,
    /// The best grasps, best first.
    pub top: Vec<PlannedReport>,
}

/// The name of the grasp file of the grasp of rank `rank` (1 for the best):
/// `rank-1.toml`, `rank-2.toml`, ...
///
/// ```
/// assert_eq!(graspstab_core::plan::report::rank_file_name(2), "rank-2.toml");
/// ```
pub fn rank_file_name(rank: usize) -> String {
    format!("rank-{rank}.toml")
}

impl PlanReport {
    /// The report of `result`, a plan of `planner` of the grasp named `name` (example:
    /// [the module's](self)).
    pub fn new(name: &str, planner: &Planner, result: &PlanResult) -> Self {
        let rank = planner.options().rank;
        let params = planner.params();
        let top = result
            .top
            .iter()
            .enumerate()
            .map(|(i, g)| PlannedReport {
                rank: i + 1,
                file: None,
                sample: g.sample,
                values: params
                    .iter()
                    .zip(&g.values)
                    .map(|(p, v)| (p.kind.key(), *v))
                    .collect(),
                metrics: MetricsReport::from(&g.metrics),
                finger_margins: g
                    .analysis
                    .fingers
                    .iter()
                    .map(|f| f.condition.min_eigenvalue())
                    .collect(),
                sampled: MetricsReport::from(&g.sampled),
                gain: rank.value(&g.metrics) - rank.value(&g.sampled),
                evaluations: g.evaluations,
                converged: g.converged,
                at_bounds: g
                    .at_bounds
                    .iter()
                    .map(|b| AtBoundReport {
                        key: params[b.param].kind.key(),
                        bound: b.bound.as_str(),
                        value: g.values[b.param],
                    })
                    .collect(),
                fragile_contacts: g
                    .fragile
                    .iter()
                    .map(|f| FragileReport {
                        finger: g.grasp.fingers[f.finger].name.clone(),
                        object_curvature: f.object_curvature,
                        curvature_length: f.curvature_length,
                    })
                    .collect(),
                analysis: Box::new(
                    GraspReport::new(&g.grasp, &g.analysis, None).with_placements(&g.placements),
                ),
            })
            .collect();
        PlanReport {
            name: name.to_owned(),
            candidates: result.candidates,
            accepted: result.accepted(),
            sampling: SamplingReport::from(result.sampling),
            length: result.length,
            rank: rank.as_str(),
            distinct: planner.options().distinct,
            mu: planner.options().mu,
            parameters: result
                .dims
                .iter()
                .map(|p| {
                    let (low, high) = p.span.bounds();
                    ParameterReport {
                        key: p.kind.key(),
                        low,
                        high,
                    }
                })
                .collect(),
            rejected: Rejection::ALL
                .iter()
                .map(|r| (r.code(), result.count(*r)))
                .collect(),
            top,
        }
    }

    /// The report with each top grasp's `file`: [`rank_file_name`] of its rank (as
    /// `graspstab plan --out DIR` writes them into DIR).
    ///
    /// ```
    /// use graspstab_core::plan::report::PlanReport;
    /// use graspstab_core::plan::{PlanOptions, Planner};
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::plan::{FingerSearch, PositionSpan, SearchSpace, Span};
    /// use graspstab_core::shape::Shape;
    /// // Example 1's stadium, the tip angles θ_1 ∈ [0°, 90°] and θ_2 ∈ [−90°, 0°] searched.
    /// let mut template = yamada_example(1, 0.0).unwrap();
    /// template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    /// let finger = |at: f64, lo: f64, hi: f64| Some(FingerSearch {
    ///     at: PositionSpan::Angle(Span::Fixed(at)),
    ///     tip_angle: Some(Span::Range { lo: lo.to_radians(), hi: hi.to_radians() }),
    /// });
    /// let space = SearchSpace {
    ///     fingers: vec![finger(0.0, 0.0, 90.0), finger(std::f64::consts::PI, -90.0, 0.0)],
    ///     grip: Span::Fixed(10.0),
    /// };
    /// let options = PlanOptions { samples: 16, top: 2, refine_evaluations: 0, ..PlanOptions::default() };
    /// let planner = Planner::new(&template, &space, options).unwrap();
    /// let report = PlanReport::new("plan", &planner, &planner.run());
    /// assert!(report.top.iter().all(|t| t.file.is_none()));
    /// let files: Vec<_> = report.with_files().top.into_iter().map(|t| t.file.unwrap()).collect();
    /// assert_eq!(files, ["rank-1.toml", "rank-2.toml"]);
    /// ```
    pub fn with_files(mut self) -> Self {
        for t in &mut self.top {
            t.file = Some(rank_file_name(t.rank));
        }
        self
    }

    /// One line per warning of the top grasps, as `graspstab plan` prints them on stderr:
    /// the parameters at a bound of their range (a better grasp may lie outside it), the
    /// fragile contacts, the refinements that did not converge.
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::plan::report::PlanReport;
    /// use graspstab_core::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
    /// use graspstab_core::shape::Shape;
    /// // Example 1's stadium, θ_1 ∈ [0°, 90°] and θ_2 ∈ [−90°, 0°]: the best is the corner ±90°.
    /// let mut template = yamada_example(1, 0.0).unwrap();
    /// template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    /// let finger = |at: f64, lo: f64, hi: f64| Some(FingerSearch {
    ///     at: PositionSpan::Angle(Span::Fixed(at)),
    ///     tip_angle: Some(Span::Range { lo: lo.to_radians(), hi: hi.to_radians() }),
    /// });
    /// let space = SearchSpace {
    ///     fingers: vec![finger(0.0, 0.0, 90.0), finger(std::f64::consts::PI, -90.0, 0.0)],
    ///     grip: Span::Fixed(10.0),
    /// };
    /// let options = PlanOptions { samples: 25, top: 1, refine_evaluations: 0, ..PlanOptions::default() };
    /// let planner = Planner::new(&template, &space, options).unwrap();
    /// let warnings = PlanReport::new("plan", &planner, &planner.run()).warnings();
    /// assert!(warnings[0].starts_with("rank 1: at a bound of its range: finger[1].place.tip_angle = 1.5708 (high)"), "{warnings:?}");
    /// assert!(warnings[1].starts_with("rank 1: not refined"), "{warnings:?}");
    /// ```
    pub fn warnings(&self) -> Vec<String> {
        let mut lines = Vec::new();
        for t in &self.top {
            if !t.at_bounds.is_empty() {
                let keys: Vec<String> = t
                    .at_bounds
                    .iter()
                    .map(|b| format!("{} = {:.4} ({})", b.key, b.value, b.bound))
                    .collect();
                lines.push(format!(
                    "rank {}: at a bound of its range: {}; a better grasp may lie outside the range",
                    t.rank,
                    keys.join(", ")
                ));
            }
            for f in &t.fragile_contacts {
                lines.push(format!(
                    "rank {}: fragile contact of {}: kappa_o L = {:.3} > {FRAGILE_CURVATURE} (kappa_o = {:.4} 1/m): its margin hinges on where exactly the fingertip lands",
                    t.rank, f.finger, f.curvature_length, f.object_curvature
                ));
            }
            if !t.converged {
                lines.push(if t.evaluations == 0 {
                    format!("rank {}: not refined (--refine 0): the sampled candidate", t.rank)
                } else {
                    format!(
                        "rank {}: the refinement did not converge in {} evaluations (raise --refine)",
                        t.rank, t.evaluations
                    )
                });
            }
        }
        lines
    }
}
