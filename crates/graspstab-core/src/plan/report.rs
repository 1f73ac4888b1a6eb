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
//! assert_eq!(json["rejected"].as_object().unwrap().len(), 7);
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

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
}
