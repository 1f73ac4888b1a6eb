//! The grasp planner: where should the fingers go? Samples the placements of a hand on
//! an object outline, keeps the candidates that are stable grasps, ranks them and refines
//! the best.
//!
//! A [`Planner`] takes a *template* grasp (an object with a [`crate::shape::Shape`], the
//! fingers whose joint positions are the initial guesses of every placement, as in
//! [`crate::placement::grasp`]) and a [`SearchSpace`]: for each placed finger a range (or a
//! fixed value) of its outline position and of its tip angle, and a range of the grip.
//! Every candidate ([`space`] says how they are drawn: a grid or a seeded Kronecker
//! low-discrepancy sequence) goes through, in this order, the first failure being its [`Rejection`]:
//!
//! 1. placement of every placed finger from the template's guesses
//!    ([`crate::placement::Placer::place_grasp`]): `unreachable`, or `joint_limit` when
//!    postures touch but none within the joints' `limits`;
//! 2. links and fingertip discs outside the object
//!    ([`crate::placement::geometry::check_finger_outside`]): `penetration`;
//! 3. no two fingers overlapping ([`collision`]): `finger_collision`;
//! 4. the balance mode's forces with the candidate's grip ([`crate::forces::balance`],
//!    Svinin eqs 12-13), every finger pressing: `no_balancing_forces`;
//! 5. the analysis (G, H, eq 40): `not_analysable` when it cannot be made;
//! 6. every joint's spring torque |τ_s| (eq 41) within its `torque_limit` (checked once
//!    every finger presses): `torque`;
//! 7. the friction cones of rolling contacts, μ = `friction`, else [`PlanOptions::mu`]:
//!    `outside_friction_cone`;
//! 8. the verdict: `unstable`.
//!
//! A stable candidate gets its [`Metrics`]: the stability margin (the smallest eigenvalue
//! of D H D, D = diag(1, 1, 1/L), [`crate::analysis::margin`]), the smallest finger
//! stability-condition margin (eqs 21, 30), the Ferrari-Canny ε and σ_min of the grasp
//! matrix ([`quality`]), all with one length L for the whole plan
//! ([`PlanOptions::length`], else the template's `length`, else R of the shape). The
//! candidates are ranked by [`PlanOptions::rank`] (the margin by default), ties broken by
//! the candidate index, and the best are refined ([`PlanOptions::refine_evaluations`]): a
//! mesh adaptive direct search ([`refine`]: Audet & Dennis, SIAM J. Optim. 17, 2006;
//! OrthoMADS, Abramson et al., SIAM J. Optim. 20, 2009), a bounded derivative-free local
//! search over the searched parameters in the unit cube that polls a new orthonormal
//! basis of directions each iteration, follows an improving direction with doubled
//! steps, halves its step when nothing improves and stops when the step is below 10⁻⁶
//! (*converged*) or at the evaluation budget; rejected points count as −∞. The top list
//! keeps grasps at least [`PlanOptions::distinct`] apart (the largest |Δ|/width over the
//! searched parameters): a refined grasp nearer to a better one is left out and the next
//! best sample refined instead. Each ranked grasp says which searched parameters lie at a
//! bound of their range and which contacts are fragile ([`flags`]).
//!
//! The candidates run in chunks, on rayon's pool with the `parallel` feature (threads from
//! `RAYON_NUM_THREADS`); each candidate's result depends only on its index, so the result
//! is the same whatever the thread count. For the same reason a plan can be split over
//! processes or machines: [`Planner::sample`] evaluates a range of candidate indices and
//! [`Planner::finish`] puts the parts together, ranks and refines, equal to
//! [`Planner::run`]. [`report::PlanReport`] is the plan's JSON (`graspstab plan`).
//!
//! ```
//! use graspstab_core::examples::yamada_example;
//! use graspstab_core::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
//! use graspstab_core::shape::Shape;
//! use std::f64::consts::PI;
//! // Example 1: the stadium, finger-1 at its right end and finger-2 at its left end, the
//! // tip angles θ_1 ∈ [20°, 70°] and θ_2 ∈ [−70°, −20°] searched on a 9 × 9 grid.
//! let mut template = yamada_example(1, 0.0).unwrap();
//! template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
//! let deg = PI / 180.0;
//! let finger = |at: f64, lo: f64, hi: f64| Some(FingerSearch {
//!     at: PositionSpan::Angle(Span::Fixed(at)),
//!     tip_angle: Some(Span::Range { lo: lo * deg, hi: hi * deg }),
//! });
//! let space = SearchSpace {
//!     fingers: vec![finger(0.0, 20.0, 70.0), finger(PI, -70.0, -20.0)],
//!     grip: Span::Fixed(10.0),
//! };
//! let options = PlanOptions { samples: 81, top: 1, refine_evaluations: 0, ..PlanOptions::default() };
//! let planner = Planner::new(&template, &space, options).unwrap();
//! let result = planner.run();
//! assert_eq!(result.candidates, 81);
//! assert_eq!(result.counts.iter().sum::<usize>() + result.accepted(), 81);
//! let best = &result.top[0];
//! assert!(best.metrics.margin > 0.0 && best.analysis.stable());
//! ```

mod candidate;
pub mod collision;
pub mod flags;
mod memo;
use memo::GridPlacements;
pub mod quality;
pub mod refine;
#[cfg(feature = "serde")]
pub mod report;
pub mod space;

use std::sync::atomic::{AtomicUsize, Ordering};

pub use candidate::{Metrics, Rejection, Workspace};
pub use space::{
    FingerSearch, Param, ParamKind, PositionSpan, Sampling, SamplingKind, SearchSpace, Span,
};

use crate::analysis::{margin::resolve_length, GraspAnalysis, Options};
use crate::error::GraspError;
use crate::model::{Fingertip, Grasp};
use crate::placement::geometry::{check_curvature, check_finger_outside, outline_contact};
use crate::placement::grasp::{FingerPlace, PlacementRecord};
use crate::placement::outline::OutlineAt;
use crate::placement::PlaceOptions;
use crate::shape::Shape;

/// Candidates per chunk of work.
const CHUNK: usize = 64;

/// The most candidates of one plan ([`PlanOptions::samples`]): 2³² (`usize::MAX` on
/// 32-bit targets). A finished plan ([`Planner::run`], [`Planner::finish`]) holds every
/// candidate's values and metrics, at least 40 bytes each, in one process.
///
/// ```
/// use graspstab_core::examples::yamada_example;
/// use graspstab_core::plan::{PlanError, PlanOptions, Planner, SearchSpace, Span, MAX_SAMPLES};
/// use graspstab_core::shape::Shape;
/// let mut template = yamada_example(1, 0.0).unwrap();
/// template.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
/// let space = SearchSpace { fingers: vec![None, None], grip: Span::Fixed(10.0) };
/// let options = PlanOptions { samples: MAX_SAMPLES.saturating_add(1), ..PlanOptions::default() };
/// match Planner::new(&template, &space, options) {
///     Err(PlanError::Invalid { key, .. }) => assert_eq!(key, "samples"),
///     other => panic!("{other:?}"),
/// }
/// ```
pub const MAX_SAMPLES: usize = (u32::MAX as usize).saturating_add(1);

/// Which metric ranks the candidates (largest first).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Rank {
    /// The stability margin.
    #[default]
    Margin,
    /// The smallest finger stability-condition margin.
    FingerMargin,
    /// The Ferrari-Canny ε.
    Epsilon,
    /// σ_min of the grasp matrix.
    SigmaMin,
}

impl Rank {
    /// Every choice.
    pub const ALL: [Rank; 4] = [
        Rank::Margin,
        Rank::FingerMargin,
        Rank::Epsilon,
        Rank::SigmaMin,
    ];

    /// `margin`, `finger_margin`, `epsilon` or `sigma_min`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Rank::Margin => "margin",
            Rank::FingerMargin => "finger_margin",
            Rank::Epsilon => "epsilon",
            Rank::SigmaMin => "sigma_min",
        }
    }

    /// The rank of a name of [`Rank::as_str`].
    pub fn from_name(name: &str) -> Option<Rank> {
        Rank::ALL.into_iter().find(|r| r.as_str() == name)
    }

    /// The metric this rank sorts by.
    pub fn value(&self, m: &Metrics) -> f64 {
        match self {
            Rank::Margin => m.margin,
            Rank::FingerMargin => m.finger_margin,
            Rank::Epsilon => m.epsilon,
            Rank::SigmaMin => m.sigma_min,
        }
    }
}

/// How a plan searches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanOptions {
    /// The most candidates to sample (≥ 1): a grid takes the largest nᵈ not above it.
    pub samples: usize,
    /// How many of the best grasps to return.
    pub top: usize,
    /// The seed of the Kronecker sequence's offset.
    pub seed: u64,
    /// Grid, Kronecker or chosen by the dimension.
    pub sampling: Sampling,
    /// The length L (m) of the margins, ε and σ_min; `None`: the template's `length`,
    /// else R of the shape ([`crate::analysis::margin::resolve_length`]).
    pub length: Option<f64>,
    /// μ of rolling contacts without `friction`: a candidate whose balanced force is
    /// outside this cone is rejected (`outside_friction_cone`), and it linearises their
    /// cones in ε (default [`crate::model::DEFAULT_FRICTION`]; sliding contacts are
    /// frictionless, μ = 0).
    pub mu: f64,
    /// The metric that ranks the candidates.
    pub rank: Rank,
    /// The most candidate evaluations of each refinement, which stops earlier once it
    /// has converged ([`refine::MIN_STEP`]; 0: no refinement).
    pub refine_evaluations: usize,
    /// The least distance between two top grasps (≥ 0, ≤ 1): the largest |Δ|/width over
    /// the searched parameters (|Δ| wrapped on a whole loop), a fraction of each range's
    /// width. A refined grasp nearer than this to a better one is left out of the top
    /// (refinements that end within 10⁻⁴ are the same grasp, whatever `distinct`).
    pub distinct: f64,
    /// The placement solver's options (the default is that of a grasp file's placements,
    /// so a candidate is placed as `eval` places the same file).
    pub place: PlaceOptions,
    /// The analysis options (its `length` is replaced by the plan's L).
    pub analysis: Options,
}

impl Default for PlanOptions {
    /// 4096 samples, top 5, seed 0, automatic sampling, μ = 0.5, ranked by the margin,
    /// at most 1000 evaluations per refinement, top grasps 5 % of each range apart,
    /// default placement and analysis options.
    fn default() -> Self {
        PlanOptions {
            samples: 4096,
            top: 5,
            seed: 0,
            sampling: Sampling::Auto,
            length: None,
            mu: crate::model::DEFAULT_FRICTION,
            rank: Rank::Margin,
            refine_evaluations: 1000,
            distinct: 0.05,
            place: PlaceOptions::default(),
            analysis: Options::default(),
        }
    }
}

/// Why a plan cannot be made: each names the key or finger it is about.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A bad search space or option.
    #[error("{key}: {reason}")]
    Invalid {
        /// The key (`finger[2].place.at.angle`, `forces.grip`, `samples`, ...).
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// The template grasp is not valid (a finger that is not placed must touch the
    /// outline, with no link inside the object).
    #[error(transparent)]
    Grasp(#[from] GraspError),
}

fn invalid(key: impl Into<String>, reason: impl Into<String>) -> PlanError {
    PlanError::Invalid {
        key: key.into(),
        reason: reason.into(),
    }
}

/// A validated plan: the template, its shape, the parameters and the sampling.
#[derive(Clone, Debug)]
pub struct Planner {
    template: Grasp,
    shape: Shape,
    params: Vec<Param>,
    searched: Vec<usize>,
    loops: Vec<bool>,
    steps: Vec<(u64, u64)>,
    places: Vec<Option<FingerPlace>>,
    options: PlanOptions,
    length: f64,
    sampling: SamplingKind,
    candidates: usize,
}

/// One of the best grasps of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedGrasp {
    /// The index of the candidate it was refined from.
    pub sample: usize,
    /// Its parameter values, one per [`Planner::params`] (after refinement).
    pub values: Vec<f64>,
    /// Its metrics (after refinement).
    pub metrics: Metrics,
    /// The metrics of the sampled candidate, before refinement.
    pub sampled: Metrics,
    /// The candidate evaluations the refinement made (0 without refinement).
    pub evaluations: usize,
    /// Whether the refinement converged within its budget ([`refine::MIN_STEP`]); `false`
    /// without refinement.
    pub converged: bool,
    /// The searched parameters at a bound of their range ([`flags::BOUND_TOLERANCE`]).
    pub at_bounds: Vec<flags::AtBound>,
    /// The fragile contacts ([`flags::FRAGILE_CURVATURE`]).
    pub fragile: Vec<flags::Fragile>,
    /// The grasp: fingers placed, forces balanced, `length` = the plan's L.
    pub grasp: Grasp,
    /// The placement of each finger (`None` for a finger not placed).
    pub placements: Vec<Option<PlacementRecord>>,
    /// Its analysis.
    pub analysis: GraspAnalysis,
}

/// Candidates `first..first + len` of a plan, evaluated ([`Planner::sample`]): a part of
/// [`PlanResult`]'s landscape, without ranking or refinement.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSamples {
    /// The index of its first candidate.
    pub first: usize,
    /// The searched parameters' values of each candidate, candidates × dims row-major.
    pub values: Vec<f64>,
    /// Each candidate's rejection (`None`: a stable grasp).
    pub rejections: Vec<Option<Rejection>>,
    /// Each candidate's metrics ([`Metrics::NAN`] for a rejected one).
    pub metrics: Vec<Metrics>,
}

/// The outcome of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanResult {
    /// The number of candidates sampled.
    pub candidates: usize,
    /// How they were drawn.
    pub sampling: SamplingKind,
    /// The length L (m) of every margin, ε and σ_min.
    pub length: f64,
    /// The searched parameters, one per column of `values`.
    pub dims: Vec<Param>,
    /// The searched parameters' values of every candidate, candidates × dims row-major.
    pub values: Vec<f64>,
    /// Each candidate's rejection (`None`: a stable grasp).
    pub rejections: Vec<Option<Rejection>>,
    /// Each candidate's metrics ([`Metrics::NAN`] for a rejected one).
    pub metrics: Vec<Metrics>,
    /// The number of candidates rejected for each reason, indexed like [`Rejection::ALL`].
    pub counts: [usize; Rejection::ALL.len()],
    /// The best grasps, best first.
    pub top: Vec<PlannedGrasp>,
}

impl PlanResult {
    /// The number of stable candidates.
    pub fn accepted(&self) -> usize {
        self.rejections.iter().filter(|r| r.is_none()).count()
    }

    /// How many were rejected for `reason`.
    pub fn count(&self, reason: Rejection) -> usize {
        self.counts[reason.index()]
    }
}

impl Planner {
    /// Checks the template, the search space and the options.
    ///
    /// # Errors
    /// [`PlanError::Invalid`] naming the key: no shape, a finger count that differs from
    /// the template's, fewer than two fingers (the balance mode needs two), a range whose
    /// ends are not finite or reversed, an angle range longer than 2π, an s outside
    /// [0, 1] or a range longer than 1, a tip angle for a frame + curvature tip, a grip
    /// that is not > 0, `samples` = 0 or above [`MAX_SAMPLES`], a negative `mu` or a bad
    /// `length`;
    /// [`PlanError::Grasp`] for a finger that is not placed and does not touch the
    /// outline or enters the object.
    pub fn new(
        template: &Grasp,
        space: &SearchSpace,
        options: PlanOptions,
    ) -> Result<Planner, PlanError> {
        let Some(shape) = template.object.shape.clone() else {
            return Err(invalid(
                "object.shape",
                "a plan places fingers on the object's outline, so the object needs a shape",
            ));
        };
        let n = template.fingers.len();
        if space.fingers.len() != n {
            return Err(invalid(
                "finger",
                format!(
                    "the search space has {} fingers and the grasp {n}",
                    space.fingers.len()
                ),
            ));
        }
        if n < 2 {
            return Err(invalid(
                "finger",
                "the balance mode needs at least 2 fingers",
            ));
        }
        if options.samples == 0 {
            return Err(invalid("samples", "at least 1 sample is needed"));
        }
        if options.samples > MAX_SAMPLES {
            return Err(invalid(
                "samples",
                format!(
                    "at most {MAX_SAMPLES} candidates, not {}: a finished plan holds every candidate's values and metrics in memory",
                    options.samples
                ),
            ));
        }
        if !(options.mu >= 0.0 && options.mu.is_finite()) {
            return Err(invalid(
                "mu",
                format!("must be a finite number >= 0, not {}", options.mu),
            ));
        }
        if !(0.0..=1.0).contains(&options.distinct) {
            return Err(invalid(
                "distinct",
                format!(
                    "must be a fraction of each range's width in [0, 1], not {}",
                    options.distinct
                ),
            ));
        }
        if let Some(l) = options.length {
            if !(l > 0.0 && l.is_finite()) {
                return Err(invalid(
                    "length",
                    format!("must be a finite number > 0, not {l}"),
                ));
            }
        }
        let mut params = Vec::new();
        let mut places = vec![None; n];
        for (k, (search, finger)) in space.fingers.iter().zip(&template.fingers).enumerate() {
            let Some(search) = search else {
                // Not placed: it must already touch, and stay outside.
                let q = outline_contact(&shape, &template.object.pose, finger)?;
                check_curvature(
                    &finger.name,
                    finger.contact.object_curvature,
                    &q,
                    shape.size(),
                )?;
                check_finger_outside(&shape, &template.object.pose, finger)?;
                continue;
            };
            let (kind, span) = match search.at {
                PositionSpan::Angle(span) => (ParamKind::Angle(k), span),
                PositionSpan::S(span) => (ParamKind::S(k), span),
            };
            check_span(kind, span)?;
            params.push(Param { kind, span });
            let first = span.bounds().0;
            let at = match kind {
                ParamKind::S(_) => OutlineAt::S(first),
                _ => OutlineAt::Angle(first),
            };
            let mut tip_angle = None;
            if let Some(span) = search.tip_angle {
                let kind = ParamKind::TipAngle(k);
                if matches!(finger.tip, Fingertip::Frame { .. }) {
                    return Err(invalid(
                        kind.key(),
                        format!(
                            "finger '{}' has a frame + curvature tip, which has no tip angle",
                            finger.name
                        ),
                    ));
                }
                check_span(kind, span)?;
                params.push(Param { kind, span });
                tip_angle = Some(span.bounds().0);
            }
            places[k] = Some(FingerPlace { at, tip_angle });
        }
        check_span(ParamKind::Grip, space.grip)?;
        params.push(Param {
            kind: ParamKind::Grip,
            span: space.grip,
        });
        let searched: Vec<usize> = (0..params.len())
            .filter(|&i| params[i].span.is_searched())
            .collect();
        let loops = searched.iter().map(|&i| params[i].is_loop()).collect();
        let length = options
            .length
            .unwrap_or_else(|| resolve_length(template, &Options::default()));
        let (sampling, candidates) = SamplingKind::choose(
            options.sampling,
            searched.len(),
            options.samples,
            options.seed,
        );
        let searched_count = searched.len();
        let mut template = template.clone();
        template.length = Some(length);
        Ok(Planner {
            template,
            shape,
            params,
            searched,
            loops,
            steps: space::kronecker(searched_count, options.seed),
            places,
            options,
            length,
            sampling,
            candidates,
        })
    }

    /// Every parameter (fixed ones included), in order: per placed finger its position
    /// and tip angle, then the grip.
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// The searched parameters (the dimensions), in order.
    pub fn dims(&self) -> impl Iterator<Item = &Param> + '_ {
        self.searched.iter().map(|&i| &self.params[i])
    }

    /// The number of candidates.
    pub fn candidates(&self) -> usize {
        self.candidates
    }

    /// How the candidates are drawn.
    pub fn sampling(&self) -> SamplingKind {
        self.sampling
    }

    /// The plan's length L (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The options.
    pub fn options(&self) -> &PlanOptions {
        &self.options
    }

    /// The template grasp (with `length` set to L).
    pub fn template(&self) -> &Grasp {
        &self.template
    }

    /// A new workspace for [`Workspace::evaluate`].
    pub fn workspace(&self) -> Workspace {
        Workspace::new(self)
    }

    /// The parameter values (one per [`Planner::params`]) of candidate `index` into
    /// `values`.
    pub fn candidate_values(&self, index: usize, values: &mut Vec<f64>) {
        let mut u = vec![0.0; self.searched.len()];
        self.sampling
            .unit_point(index, &self.loops, &self.steps, &mut u);
        self.values_at(&u, values);
    }

    /// The parameter values at unit coordinates `u` (one per dimension).
    fn values_at(&self, u: &[f64], values: &mut Vec<f64>) {
        values.clear();
        values.extend(self.params.iter().map(|p| p.value_at(0.0)));
        for (&i, &x) in self.searched.iter().zip(u) {
            values[i] = self.params[i].value_at(x);
        }
    }

    /// Runs the plan.
    pub fn run(&self) -> PlanResult {
        self.run_with_progress(&|_| {})
    }

    /// Runs the plan, calling `progress(done)` with the number of candidates evaluated so
    /// far after each chunk (from any thread).
    pub fn run_with_progress(&self, progress: &(dyn Fn(usize) + Sync)) -> PlanResult {
        let all = self.sample_with_progress(0..self.candidates, progress);
        self.result_of(all.values, all.rejections, all.metrics)
    }

    /// Evaluates the candidates `range` (indices of `0..`[`Planner::candidates`], clamped
    /// to it) without ranking or refining them: one part of a plan split over processes
    /// or machines. [`Planner::finish`] of parts that tile `0..candidates` is
    /// [`Planner::run`], whatever the split (each candidate depends only on its index).
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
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
    /// let options = PlanOptions { samples: 64, top: 2, refine_evaluations: 20, ..PlanOptions::default() };
    /// let planner = Planner::new(&template, &space, options).unwrap();
    /// let parts = vec![planner.sample(40..64), planner.sample(0..40)];
    /// let (split, whole) = (planner.finish(parts).unwrap(), planner.run());
    /// assert_eq!((&split.values, &split.rejections, split.counts), (&whole.values, &whole.rejections, whole.counts));
    /// // The metrics are NaN where rejected (NaN != NaN): compared as text.
    /// assert_eq!(format!("{:?}", split.metrics), format!("{:?}", whole.metrics));
    /// let best = |r: &graspstab_core::plan::PlanResult| -> Vec<_> {
    ///     r.top.iter().map(|g| (g.sample, g.values.clone(), g.metrics, g.evaluations)).collect()
    /// };
    /// assert_eq!(best(&split), best(&whole));
    /// assert!(planner.finish(vec![planner.sample(0..40)]).is_err()); // candidates left out
    /// ```
    pub fn sample(&self, range: std::ops::Range<usize>) -> PlanSamples {
        self.sample_with_progress(range, &|_| {})
    }

    /// [`Planner::sample`] with `progress` as in [`Planner::run_with_progress`] (the
    /// candidates of this part evaluated so far).
    pub fn sample_with_progress(
        &self,
        range: std::ops::Range<usize>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> PlanSamples {
        let first = range.start.min(self.candidates);
        let n = range.end.clamp(first, self.candidates) - first;
        let d = self.searched.len();
        let mut values = vec![0.0; n * d];
        let mut rejections = vec![None; n];
        let mut metrics = vec![Metrics::NAN; n];
        let done = AtomicUsize::new(0);
        // A grid's fingers repeat their places: each is placed once ([`memo`]).
        let grid = GridPlacements::new(self);
        {
            type Chunk<'a> = (
                usize,
                &'a mut [f64],
                &'a mut [Option<Rejection>],
                &'a mut [Metrics],
            );
            let chunks: Vec<Chunk> = values
                .chunks_mut((CHUNK * d).max(1))
                .chain(std::iter::repeat_with(|| &mut [][..]))
                .zip(rejections.chunks_mut(CHUNK))
                .zip(metrics.chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, ((v, r), m))| (first + c * CHUNK, v, r, m))
                .collect();
            let run = |ws: &mut Workspace, (first, v, r, m): Chunk| {
                let mut u = vec![0.0; d];
                let mut digits = Vec::with_capacity(d);
                let mut all = Vec::with_capacity(self.params.len());
                for i in 0..r.len() {
                    self.sampling
                        .unit_point(first + i, &self.loops, &self.steps, &mut u);
                    self.values_at(&u, &mut all);
                    for (j, &p) in self.searched.iter().enumerate() {
                        v[i * d + j] = all[p];
                    }
                    if let Some(g) = &grid {
                        g.digits(first + i, &mut digits);
                    }
                    let cached = grid.as_ref().map(|g| (g, &digits[..]));
                    match ws.evaluate_on(self, &all, cached) {
                        Ok(x) => m[i] = x,
                        Err(why) => r[i] = Some(why),
                    }
                }
                progress(done.fetch_add(r.len(), Ordering::Relaxed) + r.len());
            };
            #[cfg(feature = "parallel")]
            {
                use rayon::prelude::*;
                chunks
                    .into_par_iter()
                    .for_each_init(|| self.workspace(), run);
            }
            #[cfg(not(feature = "parallel"))]
            {
                let mut ws = self.workspace();
                chunks.into_iter().for_each(|c| run(&mut ws, c));
            }
        }
        PlanSamples {
            first,
            values,
            rejections,
            metrics,
        }
    }

    /// The plan of sampled parts ([`Planner::sample`]) that together cover every
    /// candidate once, in any order: the landscape put together, the best candidates
    /// ranked and refined as by [`Planner::run`] (equal to it).
    ///
    /// ```
    /// use graspstab_core::examples::yamada_example;
    /// use graspstab_core::plan::{FingerSearch, PlanOptions, Planner, PositionSpan, SearchSpace, Span};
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
    /// let options = PlanOptions { samples: 36, top: 1, refine_evaluations: 10, ..PlanOptions::default() };
    /// let planner = Planner::new(&template, &space, options).unwrap();
    /// // Parts evaluated anywhere (other processes, machines), finished in one place.
    /// let parts: Vec<_> = [(0, 12), (24, 36), (12, 24)].iter().map(|&(a, b)| planner.sample(a..b)).collect();
    /// let result = planner.finish(parts).unwrap();
    /// assert_eq!(result.candidates, 36);
    /// assert_eq!(result.top[0].metrics, planner.run().top[0].metrics);
    /// ```
    ///
    /// # Errors
    /// [`PlanError::Invalid`] with key `parts` when the parts leave out or repeat a
    /// candidate, a part's arrays do not have its length (values: length × dimensions),
    /// or a part's values are not those of this plan's candidates (a part of another
    /// plan).
    pub fn finish(&self, mut parts: Vec<PlanSamples>) -> Result<PlanResult, PlanError> {
        let d = self.searched.len();
        parts.sort_by_key(|p| p.first);
        let mut next = 0;
        for p in &parts {
            let n = p.rejections.len();
            if p.metrics.len() != n || p.values.len() != n * d {
                return Err(invalid(
                    "parts",
                    format!(
                        "the part from candidate {} has {n} rejections, {} metrics and {} values ({d} per candidate)",
                        p.first,
                        p.metrics.len(),
                        p.values.len()
                    ),
                ));
            }
            if p.first != next {
                let what = if p.first < next {
                    "repeat"
                } else {
                    "leave out"
                };
                return Err(invalid(
                    "parts",
                    format!(
                        "the parts {what} candidates from {}: they must cover 0..{} once",
                        p.first.min(next),
                        self.candidates
                    ),
                ));
            }
            // The values tell whether the part is one of this plan (the same candidates).
            let mut all = Vec::with_capacity(self.params.len());
            for i in 0..n {
                self.candidate_values(p.first + i, &mut all);
                for (j, &q) in self.searched.iter().enumerate() {
                    let got = p.values[i * d + j];
                    if got != all[q] {
                        return Err(invalid(
                            "parts",
                            format!(
                                "the part from candidate {} is not of this plan: candidate {} has {} = {got}, this plan's has {}",
                                p.first,
                                p.first + i,
                                self.params[q].kind.key(),
                                all[q]
                            ),
                        ));
                    }
                }
            }
            next += n;
        }
        if next != self.candidates {
            return Err(invalid(
                "parts",
                format!(
                    "the parts cover candidates 0..{next}, the plan has {}",
                    self.candidates
                ),
            ));
        }
        let mut values = Vec::with_capacity(self.candidates * d);
        let mut rejections = Vec::with_capacity(self.candidates);
        let mut metrics = Vec::with_capacity(self.candidates);
        for p in parts {
            values.extend(p.values);
            rejections.extend(p.rejections);
            metrics.extend(p.metrics);
        }
        Ok(self.result_of(values, rejections, metrics))
    }

    /// The result of the whole landscape: counts, the refined best.
    fn result_of(
        &self,
        values: Vec<f64>,
        rejections: Vec<Option<Rejection>>,
        metrics: Vec<Metrics>,
    ) -> PlanResult {
        let mut counts = [0; Rejection::ALL.len()];
        for r in rejections.iter().flatten() {
            counts[r.index()] += 1;
        }
        let top = self.best(&rejections, &metrics);
        PlanResult {
            candidates: self.candidates,
            sampling: self.sampling,
            length: self.length,
            dims: self.dims().copied().collect(),
            values,
            rejections,
            metrics,
            counts,
            top,
        }
    }

    /// The top grasps: the best samples refined, best first, each at least
    /// [`PlanOptions::distinct`] from every better one. A sample that lies that near a
    /// refined grasp at least as good is not refined (it climbs the same hill); at most
    /// 4 × `top` samples are refined.
    fn best(&self, rejections: &[Option<Rejection>], metrics: &[Metrics]) -> Vec<PlannedGrasp> {
        let rank = self.options.rank;
        let mut order: Vec<usize> = (0..rejections.len())
            .filter(|&i| rejections[i].is_none())
            .collect();
        order.sort_by(|&a, &b| {
            rank.value(&metrics[b])
                .total_cmp(&rank.value(&metrics[a]))
                .then(a.cmp(&b))
        });
        let apart = self.options.distinct.max(refine::SAME);
        let better = |a: &PlannedGrasp, b: &PlannedGrasp| {
            rank.value(&b.metrics)
                .total_cmp(&rank.value(&a.metrics))
                .then(a.sample.cmp(&b.sample))
        };
        // The top of the refined grasps: greedily, best first, those apart from the kept.
        let select = |refined: &mut Vec<(PlannedGrasp, Vec<f64>)>| -> Vec<usize> {
            refined.sort_by(|a, b| better(&a.0, &b.0));
            let mut kept: Vec<usize> = Vec::new();
            for (i, (_, u)) in refined.iter().enumerate() {
                if kept.len() < self.options.top
                    && kept
                        .iter()
                        .all(|&k| refine::distance(u, &refined[k].1, &self.loops) >= apart)
                {
                    kept.push(i);
                }
            }
            kept
        };
        let mut ws = self.workspace();
        let mut refined: Vec<(PlannedGrasp, Vec<f64>)> = Vec::new();
        let attempts = 4 * self.options.top.max(1);
        let mut u = vec![0.0; self.searched.len()];
        for &index in &order {
            if refined.len() >= attempts || select(&mut refined).len() >= self.options.top {
                break;
            }
            self.sampling
                .unit_point(index, &self.loops, &self.steps, &mut u);
            let sampled = rank.value(&metrics[index]);
            let climbed = refined.iter().any(|(g, v)| {
                rank.value(&g.metrics) >= sampled && refine::distance(&u, v, &self.loops) < apart
            });
            if climbed {
                continue;
            }
            let refinement = refine::refine(self, &mut ws, &mut u, sampled);
            let mut values = Vec::new();
            self.values_at(&u, &mut values);
            let Ok(m) = ws.evaluate(self, &values) else {
                continue; // cannot happen: the refined point was accepted
            };
            let mut grasp = ws.grasp().clone();
            grasp.length = Some(self.length);
            refined.push((
                PlannedGrasp {
                    sample: index,
                    at_bounds: flags::at_bounds(&self.params, &self.searched, &u),
                    fragile: flags::fragile(&grasp, self.length),
                    values,
                    metrics: m,
                    sampled: metrics[index],
                    evaluations: refinement.evaluations,
                    converged: refinement.converged,
                    grasp,
                    placements: ws.placements().to_vec(),
                    analysis: ws.analysis().clone(),
                },
                u.clone(),
            ));
        }
        let kept = select(&mut refined);
        let mut top: Vec<Option<PlannedGrasp>> =
            refined.into_iter().map(|(g, _)| Some(g)).collect();
        kept.into_iter().filter_map(|i| top[i].take()).collect()
    }
}

/// Checks one span of a parameter.
fn check_span(kind: ParamKind, span: Span) -> Result<(), PlanError> {
    let (lo, hi) = span.bounds();
    let key = kind.key();
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(invalid(key, format!("[{lo}, {hi}] must be finite")));
    }
    if hi < lo {
        return Err(invalid(
            key,
            format!("the range [{lo}, {hi}] is reversed: give [low, high]"),
        ));
    }
    match kind {
        ParamKind::Angle(_) | ParamKind::TipAngle(_) => {
            let tau = std::f64::consts::TAU;
            if hi - lo > tau * (1.0 + 1e-12) {
                return Err(invalid(
                    key,
                    format!("the range [{lo}, {hi}] is longer than one turn (2π rad, 360°)"),
                ));
            }
        }
        ParamKind::S(_) => {
            if !(0.0..=1.0).contains(&lo) {
                return Err(invalid(key, format!("s must be in [0, 1), not {lo}")));
            }
            if !span.is_searched() && lo >= 1.0 {
                return Err(invalid(key, format!("s must be in [0, 1), not {lo}")));
            }
            if hi - lo > 1.0 {
                return Err(invalid(
                    key,
                    format!("the range [{lo}, {hi}] is longer than the perimeter (1)"),
                ));
            }
        }
        ParamKind::Grip => {
            if !(lo > 0.0) {
                return Err(invalid(key, format!("the grip must be > 0, not {lo}")));
            }
        }
    }
    Ok(())
}
