//! One candidate of a plan: place, check, balance, analyse, measure.

use nalgebra::Vector2;

use super::collision::{first_collision, FingerOutline};
use super::memo::{Entry, GridPlacements};
use super::quality::{ferrari_canny, grasp_singular_values, ContactWrench};
use super::space::ParamKind;
use super::Planner;
use crate::analysis::{Evaluator, GraspAnalysis, Reason};
use crate::forces;
use crate::model::{ContactModel, Finger, Grasp};
use crate::placement::geometry::check_finger_outside;
use crate::placement::grasp::{FingerPlace, PlacementRecord};
use crate::placement::outline::OutlineAt;
use crate::placement::{PlacementError, Placer};

/// Why a candidate is not a stable grasp, in the order the checks run: the first that
/// fails is the candidate's reason.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rejection {
    /// A finger cannot be placed: no posture touches the point, or the position is not a
    /// point where a finger can touch (a ray crossing the outline twice, a sharp corner).
    Unreachable,
    /// A link or fingertip disc enters the object.
    Penetration,
    /// Two fingers overlap ([`super::collision`]).
    FingerCollision,
    /// The balance mode finds no forces with this grip ([`crate::forces::balance`]), or a
    /// finger of the balancing forces does not press (reasons `finger_pulls`,
    /// `no_normal_force`).
    NoBalancingForces,
    /// The analysis cannot be made: a finger at a kinematic singularity, κ_o + κ_f ≤ 0
    /// (a concave stretch under too large a fingertip), a degenerate contact.
    NotAnalysable,
    /// A rolling contact is outside its friction cone: of its `friction`, else of the
    /// plan's μ ([`super::PlanOptions::mu`]).
    OutsideFrictionCone,
    /// Balanced but not stable: a scaled eigenvalue of H or a finger's stability
    /// condition is not positive.
    Unstable,
    /// Postures of a finger touch the point, but none within its joints'
    /// [`crate::model::Joint::limits`] ([`PlacementError::JointLimits`]); checked with the
    /// placement, right after `Unreachable`.
    JointLimit,
    /// A joint's spring torque |τ_s| (eq 41) at the balancing forces exceeds its
    /// [`crate::model::Joint::torque_limit`]; checked once every finger presses, before
    /// the friction cones.
    Torque,
}

impl Rejection {
    /// Every reason: the first seven in check order, then the ones added since
    /// (`joint_limit`, `torque`; see each for where it is checked), appended so that the
    /// indices of the others stay what they were.
    pub const ALL: [Rejection; 9] = [
        Rejection::Unreachable,
        Rejection::Penetration,
        Rejection::FingerCollision,
        Rejection::NoBalancingForces,
        Rejection::NotAnalysable,
        Rejection::OutsideFrictionCone,
        Rejection::Unstable,
        Rejection::JointLimit,
        Rejection::Torque,
    ];

    /// Its machine-readable code: `unreachable`, `penetration`, `finger_collision`,
    /// `no_balancing_forces`, `not_analysable`, `outside_friction_cone`, `unstable`,
    /// `joint_limit`, `torque`.
    pub fn code(&self) -> &'static str {
        match self {
            Rejection::Unreachable => "unreachable",
            Rejection::JointLimit => "joint_limit",
            Rejection::Penetration => "penetration",
            Rejection::FingerCollision => "finger_collision",
            Rejection::NoBalancingForces => "no_balancing_forces",
            Rejection::NotAnalysable => "not_analysable",
            Rejection::Torque => "torque",
            Rejection::OutsideFrictionCone => "outside_friction_cone",
            Rejection::Unstable => "unstable",
        }
    }

    /// Its position in [`Rejection::ALL`] (the `reasons` arrays of the Python API hold it
    /// plus one, 0 meaning accepted).
    pub fn index(&self) -> usize {
        *self as usize
    }
}

/// The metrics of a stable candidate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// The stability margin: the smallest eigenvalue of D H D (N/m, eq 40 scaled by
    /// D = diag(1, 1, 1/L)).
    pub margin: f64,
    /// The smallest of the fingers' stability-condition margins (the smallest eigenvalue
    /// of each finger's condition, eqs 21, 30).
    pub finger_margin: f64,
    /// The Ferrari-Canny ε of the contact wrenches (N, [`super::quality`]).
    pub epsilon: f64,
    /// The smallest singular value of the grasp matrix (N, [`super::quality`]).
    pub sigma_min: f64,
}

impl Metrics {
    /// All NaN: the metrics of a rejected candidate.
    pub const NAN: Metrics = Metrics {
        margin: f64::NAN,
        finger_margin: f64::NAN,
        epsilon: f64::NAN,
        sigma_min: f64::NAN,
    };
}

/// The reusable state of candidate evaluations: a placer, an evaluator, a copy of the
/// template grasp and every buffer. After the first candidate, [`Workspace::judge`]
/// allocates nothing unless it rejects (a rejection's error names a finger), apart from
/// the balance of sliding contacts; [`Workspace::metrics`] allocates the convex hull of ε.
/// ([`Planner::run`] on a grid also shares each finger's placements between candidates.)
#[derive(Clone, Debug)]
pub struct Workspace {
    placer: Placer,
    evaluator: Evaluator,
    grasp: Grasp,
    records: Vec<Option<PlacementRecord>>,
    places: Vec<Option<FingerPlace>>,
    outlines: Vec<FingerOutline>,
    contacts: Vec<ContactWrench>,
    outside: Vec<Option<bool>>,
}

impl Workspace {
    /// A workspace for candidates of `planner`.
    pub fn new(planner: &Planner) -> Self {
        let mut options = planner.options.analysis;
        options.length = Some(planner.length);
        Workspace {
            placer: Placer::new(planner.options.place),
            evaluator: Evaluator::new(options),
            grasp: planner.template.clone(),
            records: Vec::with_capacity(planner.template.fingers.len()),
            places: planner.places.clone(),
            outlines: vec![FingerOutline::default(); planner.template.fingers.len()],
            contacts: Vec::with_capacity(planner.template.fingers.len()),
            outside: Vec::with_capacity(planner.template.fingers.len()),
        }
    }

    /// Places, checks, balances and analyses the candidate with parameter `values` (one
    /// per [`Planner::params`], fixed ones included); `Ok` with its stability margin
    /// when it is a stable grasp. The grasp, its placements and its analysis stay in
    /// the workspace ([`Workspace::grasp`], [`Workspace::placements`],
    /// [`Workspace::analysis`]) until the next call.
    pub fn judge(&mut self, planner: &Planner, values: &[f64]) -> Result<f64, Rejection> {
        self.judge_on(planner, values, None)
    }

    /// [`Workspace::judge`], the placements from a grid plan's tables where given.
    pub(crate) fn judge_on(
        &mut self,
        planner: &Planner,
        values: &[f64],
        grid: Option<(&GridPlacements, &[usize])>,
    ) -> Result<f64, Rejection> {
        let mut grip = 0.0;
        for (param, &v) in planner.params.iter().zip(values) {
            match param.kind {
                ParamKind::Angle(k) => set_at(&mut self.places[k], OutlineAt::Angle(v)),
                ParamKind::S(k) => set_at(&mut self.places[k], OutlineAt::S(v)),
                ParamKind::TipAngle(k) => {
                    if let Some(place) = &mut self.places[k] {
                        place.tip_angle = Some(v);
                    }
                }
                ParamKind::Grip => grip = v,
            }
        }
        self.place_fingers(planner, grid)?;
        for (outline, finger) in self.outlines.iter_mut().zip(&self.grasp.fingers) {
            outline.update(finger);
        }
        if first_collision(&self.outlines, planner.shape.size()).is_some() {
            return Err(Rejection::FingerCollision);
        }
        forces::balance(&mut self.grasp, grip).map_err(|_| Rejection::NoBalancingForces)?;
        let analysis = self
            .evaluator
            .evaluate(&self.grasp)
            .map_err(|_| Rejection::NotAnalysable)?;
        let outside = outside_assumed_cone(&self.grasp, analysis, planner.options.mu);
        verdict(analysis, &self.grasp, outside)?;
        Ok(analysis.margin())
    }

    /// Places every placed finger and checks that no finger enters the object:
    /// [`Placer::place_grasp`], then [`check_finger_outside`] for each finger, with the
    /// same first failure. With `grid` (a grid plan's tables and the candidate's grid
    /// indices), a finger's placement and check come from its table entry, solved by the
    /// first candidate that needs it.
    fn place_fingers(
        &mut self,
        planner: &Planner,
        grid: Option<(&GridPlacements, &[usize])>,
    ) -> Result<(), Rejection> {
        let pose = self.grasp.object.pose;
        let count = self.grasp.fingers.len();
        self.records.resize(count, None);
        self.outside.clear();
        for k in 0..count {
            let Some(place) = self.places[k] else {
                self.records[k] = None;
                self.outside.push(None);
                continue;
            };
            let guess = &planner.template.fingers[k];
            let finger = &mut self.grasp.fingers[k];
            let record = &mut self.records[k];
            let solve = |placer: &mut Placer, finger: &mut Finger, record: &mut _| match placer
                .place_finger(guess, &planner.shape, &pose, &place, finger, record)
            {
                Ok(()) => Ok(()),
                Err(PlacementError::JointLimits { .. }) => Err(Rejection::JointLimit),
                Err(_) => Err(Rejection::Unreachable),
            };
            let (placed, outside) = match grid.and_then(|(g, digits)| g.entry(k, digits)) {
                Some(cell) => {
                    let entry = match cell.get() {
                        Some(entry) => entry,
                        None => cell.get_or_init(|| {
                            let placed = solve(&mut self.placer, finger, record);
                            let outside = placed.is_ok()
                                && check_finger_outside(&planner.shape, &pose, finger).is_ok();
                            Entry::of(placed, outside, finger, record)
                        }),
                    };
                    entry.restore(finger, record);
                    (entry.placed, Some(entry.outside))
                }
                None => (solve(&mut self.placer, finger, record), None),
            };
            placed?;
            self.outside.push(outside);
        }
        for (finger, outside) in self.grasp.fingers.iter().zip(&self.outside) {
            let outside = outside
                .unwrap_or_else(|| check_finger_outside(&planner.shape, &pose, finger).is_ok());
            if !outside {
                return Err(Rejection::Penetration);
            }
        }
        Ok(())
    }

    /// The metrics of the candidate [`Workspace::judge`] last accepted.
    pub fn metrics(&mut self, planner: &Planner) -> Metrics {
        let analysis = self.evaluator.last();
        self.contacts.clear();
        for (finger, fa) in self.grasp.fingers.iter().zip(&analysis.fingers) {
            // Σ_Lok = Σ_Lfk A_r(π) in Σ_bo (eq 12): its x axis is the outward normal.
            let frame = fa.object_contact_frame;
            let outward = frame.transform_vector(&Vector2::x());
            let sliding = finger.contact.model == ContactModel::Sliding;
            let friction = finger
                .contact
                .friction_or(planner.options.mu)
                .unwrap_or(0.0);
            self.contacts.push(ContactWrench {
                point: frame.translation(),
                normal: -outward,
                friction,
                tangential: !sliding,
            });
        }
        let finger_margin = analysis
            .fingers
            .iter()
            .map(|f| f.condition.min_eigenvalue())
            .fold(f64::INFINITY, f64::min);
        Metrics {
            margin: analysis.margin(),
            finger_margin,
            epsilon: ferrari_canny(&self.contacts, planner.length),
            sigma_min: grasp_singular_values(&self.contacts, planner.length)[2],
        }
    }

    /// [`Workspace::judge`], then [`Workspace::metrics`] of an accepted candidate.
    pub fn evaluate(&mut self, planner: &Planner, values: &[f64]) -> Result<Metrics, Rejection> {
        self.evaluate_on(planner, values, None)
    }

    /// [`Workspace::evaluate`], the placements from a grid plan's tables where given.
    pub(crate) fn evaluate_on(
        &mut self,
        planner: &Planner,
        values: &[f64],
        grid: Option<(&GridPlacements, &[usize])>,
    ) -> Result<Metrics, Rejection> {
        self.judge_on(planner, values, grid)?;
        Ok(self.metrics(planner))
    }

    /// The grasp of the last candidate: placed, and balanced once it got that far.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// The placement records of the last candidate (`None` for fingers not placed).
    pub fn placements(&self) -> &[Option<PlacementRecord>] {
        &self.records
    }

    /// The analysis of the last candidate that got that far.
    pub fn analysis(&self) -> &GraspAnalysis {
        self.evaluator.last()
    }
}

fn set_at(place: &mut Option<FingerPlace>, at: OutlineAt) {
    if let Some(place) = place {
        place.at = at;
    }
}

/// True when a rolling contact without `friction` is outside the cone of the plan's μ
/// (`mu`): |f_y| > μ·(−f_x) + τ_f·F, the verdict's test of a given `friction` (τ_f = 1e-9,
/// F = m_o|g| + Σ|f_k|, docs/grasp-files.md "The verdict").
fn outside_assumed_cone(grasp: &Grasp, analysis: &GraspAnalysis, mu: f64) -> bool {
    let scale = grasp.object.mass * grasp.gravity.norm()
        + analysis.fingers.iter().map(|f| f.force.norm()).sum::<f64>();
    grasp
        .fingers
        .iter()
        .zip(&analysis.fingers)
        .any(|(finger, f)| {
            finger.contact.friction.is_none()
                && finger.contact.model == ContactModel::Rolling
                && f.force.y.abs() > mu * -f.force.x + 1e-9 * scale
        })
}

/// The rejection of an analysed grasp, if any: its verdict's, a joint torque past its
/// limit (checked after the fingers press, before the friction cones), or a contact
/// outside the cone of the plan's μ (`outside`, [`outside_assumed_cone`]).
fn verdict(analysis: &GraspAnalysis, grasp: &Grasp, outside: bool) -> Result<(), Rejection> {
    let has = |f: fn(&Reason) -> bool| analysis.reasons.iter().any(f);
    if has(|r| matches!(r, Reason::FingerPulls { .. } | Reason::NoNormalForce { .. })) {
        return Err(Rejection::NoBalancingForces);
    }
    if torque_past_limit(analysis, grasp) {
        return Err(Rejection::Torque);
    }
    if analysis.stable() && !outside {
        Ok(())
    } else if outside || has(|r| matches!(r, Reason::OutsideFrictionCone { .. })) {
        Err(Rejection::OutsideFrictionCone)
    } else {
        Err(Rejection::Unstable)
    }
}

/// Whether some joint's spring torque |τ_s| (eq 41) exceeds its `torque_limit`.
fn torque_past_limit(analysis: &GraspAnalysis, grasp: &Grasp) -> bool {
    grasp
        .fingers
        .iter()
        .zip(&analysis.fingers)
        .any(|(finger, fa)| {
            finger
                .joints
                .iter()
                .zip(fa.joint_torques.iter())
                .any(|(joint, tau)| {
                    joint
                        .torque_limit
                        .is_some_and(|limit| !(tau.abs() <= limit))
                })
        })
}
