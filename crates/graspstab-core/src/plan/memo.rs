//! The placements of a grid plan, solved once per finger and place and shared by every
//! thread.
//!
//! A finger's placement and its outside check depend on its own place alone: the
//! guesses come from the template and the object pose is the template's
//! ([`crate::placement::Placer::place_finger`]). A grid repeats each finger's place across
//! every value of the other parameters (the N² candidates of two fingers on an N × N grid
//! hold 2N placements; a finger whose place is not searched has one), so a grid plan
//! keeps, per finger, a table indexed by the grid indices of that finger's own
//! parameters (none for a finger whose places do not repeat). An entry is filled by the first candidate that needs it (any thread; the
//! others wait for it) and restores exactly what solving again gives: the joint
//! positions, θ_k, κ_o, the placement record and the outside check.

use std::sync::OnceLock;

use super::space::ParamKind;
use super::{Planner, Rejection, SamplingKind};
use crate::model::{Finger, Fingertip};
use crate::placement::grasp::PlacementRecord;

/// What one finger at one place gave.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    /// `Err`: the finger cannot be placed there, and why.
    pub(crate) placed: Result<(), Rejection>,
    /// Placed, and no link or disc enters the object.
    pub(crate) outside: bool,
    joint_positions: Vec<f64>,
    contact_angle: f64,
    object_curvature: f64,
    record: Option<PlacementRecord>,
}

impl Entry {
    /// The state of `finger` as solved (`placed`), with its outside check and record.
    pub(crate) fn of(
        placed: Result<(), Rejection>,
        outside: bool,
        finger: &Finger,
        record: &Option<PlacementRecord>,
    ) -> Entry {
        Entry {
            placed,
            outside,
            joint_positions: finger.joints.iter().map(|j| j.position).collect(),
            contact_angle: match finger.tip {
                Fingertip::Round { contact_angle, .. } => contact_angle,
                Fingertip::Frame { .. } => 0.0,
            },
            object_curvature: finger.contact.object_curvature,
            record: record.clone(),
        }
    }

    /// Writes the solved state into `finger` and `record` (nothing when not placed).
    pub(crate) fn restore(&self, finger: &mut Finger, record: &mut Option<PlacementRecord>) {
        if self.placed.is_err() {
            return;
        }
        for (joint, &q) in finger.joints.iter_mut().zip(&self.joint_positions) {
            joint.position = q;
        }
        if let Fingertip::Round { contact_angle, .. } = &mut finger.tip {
            *contact_angle = self.contact_angle;
        }
        finger.contact.object_curvature = self.object_curvature;
        record.clone_from(&self.record);
    }
}

/// One finger's table: the grid dimensions of its parameters and an entry per
/// combination of their indices.
#[derive(Debug)]
struct Table {
    dims: Vec<usize>,
    entries: Vec<OnceLock<Entry>>,
}

/// The placement tables of a grid plan (see the module).
#[derive(Debug)]
pub(crate) struct GridPlacements {
    per_axis: usize,
    dims: usize,
    fingers: Vec<Option<Table>>,
}

impl GridPlacements {
    /// The tables of `planner`'s placed fingers; `None` unless it samples a grid.
    pub(crate) fn new(planner: &Planner) -> Option<GridPlacements> {
        let SamplingKind::Grid { per_axis } = planner.sampling else {
            return None;
        };
        let fingers = planner
            .places
            .iter()
            .enumerate()
            .map(|(k, place)| {
                place.as_ref()?;
                let dims: Vec<usize> = planner
                    .searched
                    .iter()
                    .enumerate()
                    .filter(|&(_, &p)| match planner.params[p].kind {
                        ParamKind::Angle(f) | ParamKind::S(f) | ParamKind::TipAngle(f) => f == k,
                        ParamKind::Grip => false,
                    })
                    .map(|(j, _)| j)
                    .collect();
                // A table only where places repeat: fewer entries than candidates (a
                // finger holding every searched dimension has a place per candidate).
                let size = (0..dims.len()).try_fold(1usize, |s, _| s.checked_mul(per_axis))?;
                if size >= planner.candidates {
                    return None;
                }
                Some(Table {
                    dims,
                    entries: (0..size).map(|_| OnceLock::new()).collect(),
                })
            })
            .collect();
        Some(GridPlacements {
            per_axis,
            dims: planner.searched.len(),
            fingers,
        })
    }

    /// The grid indices of candidate `index` into `digits` (one per dimension, the last
    /// varying fastest: the order of the grid's candidates).
    pub(crate) fn digits(&self, index: usize, digits: &mut Vec<usize>) {
        digits.clear();
        digits.resize(self.dims, 0);
        let mut rest = index;
        for d in digits.iter_mut().rev() {
            *d = rest % self.per_axis;
            rest /= self.per_axis;
        }
    }

    /// Finger `k`'s entry for the candidate of grid indices `digits` (`None`: the finger
    /// is not placed).
    pub(crate) fn entry(&self, k: usize, digits: &[usize]) -> Option<&OnceLock<Entry>> {
        let table = self.fingers.get(k)?.as_ref()?;
        let index = table
            .dims
            .iter()
            .fold(0, |i, &j| i * self.per_axis + digits[j]);
        table.entries.get(index)
    }
}
