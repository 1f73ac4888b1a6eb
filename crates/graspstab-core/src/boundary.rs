//! Stability boundaries: where a grasp turns from stable to unstable (or invalid) as one
//! parameter of its file varies — the heaviest object it holds, the least grip that holds
//! it, the joint range over which it is stable.
//!
//! [`stability_boundaries`] samples the interval evenly, then locates every change of the
//! verdict between two neighbouring samples by bisection, to a bracket of relative width
//! [`BoundaryOptions::tolerance`]. The verdict is that of [`crate::analysis`]: at a
//! boundary where the grasp stops being stable because of H, its smallest *scaled*
//! eigenvalue (the margin, [`crate::analysis::margin`]) crosses the verdict's threshold
//! ([`Options::eigen_tolerance`] times the largest). The value is bisected, not
//! interpolated (a sweep plot's dashed line is a linear interpolation between its grid
//! points, and says so).
//! Two changes closer together than the sample spacing can be missed: raise
//! [`BoundaryOptions::samples`] to resolve them.

use serde::Serialize;

use crate::analysis::Options;
use crate::file::{FileError, GraspFile};
use crate::report::ReasonReport;

/// The most samples [`stability_boundaries`] takes (each is a full evaluation, kept with
/// its reasons until the search ends).
pub const MAX_SAMPLES: usize = 1_000_000;

/// How [`stability_boundaries`] searches.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryOptions {
    /// Evenly spaced values tried first, both ends included (2 to [`MAX_SAMPLES`]).
    pub samples: usize,
    /// Each boundary is bracketed to this fraction of the interval's width (and never
    /// below a few ulps of the value).
    pub tolerance: f64,
    /// The analysis options of every evaluation.
    pub analysis: Options,
}

impl Default for BoundaryOptions {
    fn default() -> Self {
        BoundaryOptions {
            samples: 65,
            tolerance: 1e-12,
            analysis: Options::default(),
        }
    }
}

/// The verdict at one parameter value (serialised as [`State::as_str`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// The grasp is stable.
    Stable,
    /// The grasp is valid but not stable.
    Unstable,
    /// The grasp cannot be evaluated there (the value is invalid, a finger is singular).
    Invalid,
}

impl State {
    /// `"stable"`, `"unstable"` or `"invalid"`.
    pub fn as_str(self) -> &'static str {
        match self {
            State::Stable => "stable",
            State::Unstable => "unstable",
            State::Invalid => "invalid",
        }
    }
}

impl Serialize for State {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// The grasp at one side of a boundary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Side {
    /// The parameter value (an end of the final bracket).
    pub value: f64,
    /// The verdict there.
    pub state: State,
    /// The eigenvalues of H there, ascending (`None` when invalid).
    pub eigenvalues: Option<[f64; 3]>,
    /// The scaled eigenvalues there (N/m, [`crate::analysis::margin`]; `None` when
    /// invalid): the first is the margin, whose sign change is the boundary when H causes
    /// it.
    pub scaled_eigenvalues: Option<[f64; 3]>,
    /// Why it is not stable: the reasons of an unstable grasp, or for an invalid one its
    /// error with the code `invalid`; empty when stable.
    pub reasons: Vec<ReasonReport>,
}

/// One change of the verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Boundary {
    /// Where the verdict changes: the middle of the final bracket.
    pub value: f64,
    /// The grasp just below `value` (the smaller parameter value).
    pub below: Side,
    /// The grasp just above `value`.
    pub above: Side,
}

/// The result of [`stability_boundaries`]; serialised, the JSON of `graspstab boundary`
/// (without its `file`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Boundaries {
    /// The key varied.
    pub key: String,
    /// The interval searched, `lower < upper`.
    pub lower: f64,
    /// The upper end.
    pub upper: f64,
    /// The verdict at `lower`.
    pub at_lower: State,
    /// The verdict at `upper`.
    pub at_upper: State,
    /// Every change of the verdict found, in increasing parameter value.
    pub boundaries: Vec<Boundary>,
    /// Evaluations made (samples and bisection steps).
    pub evaluations: usize,
}

/// Finds where the verdict of `file` changes as the number(s) at `key` (any key of
/// [`GraspFile::set`], e.g. `object.mass`, `forces.grip`, `finger[*].joint[2].position`)
/// go from `from` to `to`. In balance mode the contact forces are solved again at every
/// value, as in a sweep.
///
/// Errors: a key that does not exist or cannot be set (named as [`GraspFile::set`]
/// names it), and the arguments [`check_arguments`] rejects. A value at which the grasp
/// cannot be evaluated is not an error: it is the [`State::Invalid`] state, and its
/// boundaries are located like the others.
///
/// ```
/// use graspstab_core::boundary::{stability_boundaries, BoundaryOptions, State};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
/// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
/// // Example 1 holds only very light objects (theory notes: up to about 2.2 g).
/// let b = stability_boundaries(&file, "object.mass", 0.0, 0.01, &BoundaryOptions::default()).unwrap();
/// assert_eq!(b.boundaries.len(), 1);
/// let edge = &b.boundaries[0];
/// assert!((edge.value - 0.00216).abs() < 1e-5);
/// assert_eq!((edge.below.state, edge.above.state), (State::Stable, State::Unstable));
/// ```
pub fn stability_boundaries(
    file: &GraspFile,
    key: &str,
    from: f64,
    to: f64,
    options: &BoundaryOptions,
) -> Result<Boundaries, FileError> {
    check_arguments(from, to, options).map_err(|reason| FileError {
        file: file.origin.clone(),
        line: None,
        column: None,
        key: key.to_owned(),
        reason,
    })?;
    // The key itself must exist and take numbers (an invalid value is a state, not this),
    // and be an input (not a placed finger's joint position).
    file.get(key)?;
    file.settable(key)?;
    let (lower, upper) = if from < to { (from, to) } else { (to, from) };
    let mut probe = Probe {
        file: file.clone(),
        key,
        options: &options.analysis,
        evaluations: 0,
    };
    let n = options.samples;
    // Both ends exactly (the last value is `upper` itself, not a rounded sum). The
    // fraction is formed first: the width is finite (checked), but the width times the
    // index need not be, near f64::MAX.
    let grid: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 == n {
                upper
            } else {
                let v = lower + (upper - lower) * (i as f64 / (n - 1) as f64);
                v.clamp(lower, upper)
            }
        })
        .collect();
    let sides: Vec<Side> = grid.iter().map(|&x| probe.side(x)).collect();
    let width = (upper - lower) * options.tolerance;
    // Brackets still to narrow: neighbouring values whose verdicts differ.
    let mut brackets: Vec<(Side, Side)> = sides
        .windows(2)
        .filter(|w| w[0].state != w[1].state)
        .map(|w| (w[0].clone(), w[1].clone()))
        .collect();
    let mut boundaries = Vec::new();
    while let Some((mut below, mut above)) = brackets.pop() {
        loop {
            let mid = midpoint(below.value, above.value);
            let resolution = width.max(4.0 * f64::EPSILON * mid.abs());
            if above.value - below.value <= resolution || mid <= below.value || mid >= above.value {
                break;
            }
            let side = probe.side(mid);
            if side.state == below.state {
                below = side;
            } else if side.state == above.state {
                above = side;
            } else {
                // A third state between two others: two boundaries; the upper one is
                // narrowed later as a bracket of its own.
                brackets.push((side.clone(), above));
                above = side;
            }
        }
        boundaries.push(Boundary {
            value: midpoint(below.value, above.value),
            below,
            above,
        });
    }
    boundaries.sort_by(|a, b| a.value.total_cmp(&b.value));
    Ok(Boundaries {
        key: key.to_owned(),
        lower,
        upper,
        at_lower: sides[0].state,
        at_upper: sides[n - 1].state,
        boundaries,
        evaluations: probe.evaluations,
    })
}

/// The midpoint of `a < b`, finite whenever `b - a` is (the sum `a + b` overflows when
/// both are near ±f64::MAX).
fn midpoint(a: f64, b: f64) -> f64 {
    a + 0.5 * (b - a)
}

/// The checks of [`stability_boundaries`] on its numeric arguments, with the reason of
/// the first that fails (front ends call it to report a usage error before reading a
/// file): two different finite ends whose difference is finite, 2 to [`MAX_SAMPLES`]
/// samples, a tolerance in (0, 1).
///
/// ```
/// use graspstab_core::boundary::{check_arguments, BoundaryOptions};
/// assert!(check_arguments(0.0, 1.0, &BoundaryOptions::default()).is_ok());
/// assert!(check_arguments(1.0, 1.0, &BoundaryOptions::default()).is_err());
/// ```
pub fn check_arguments(from: f64, to: f64, options: &BoundaryOptions) -> Result<(), String> {
    use crate::error::Shown;
    let (from, to) = (Shown(from), Shown(to));
    if !(from.0.is_finite() && to.0.is_finite()) || from.0 == to.0 {
        return Err(format!(
            "the interval [{from}, {to}] must have two different finite ends"
        ));
    }
    if !(to.0 - from.0).is_finite() {
        return Err(format!(
            "the interval [{from}, {to}] is too wide: its width is not a finite number"
        ));
    }
    if !(2..=MAX_SAMPLES).contains(&options.samples) {
        return Err(format!(
            "the samples must be from 2 to {MAX_SAMPLES}, got {}",
            options.samples
        ));
    }
    if !(options.tolerance > 0.0 && options.tolerance < 1.0) {
        return Err(format!(
            "the tolerance must be in (0, 1), got {}",
            Shown(options.tolerance)
        ));
    }
    Ok(())
}

/// Evaluates the verdict of a copy of the file with `key` set to a value.
struct Probe<'a> {
    file: GraspFile,
    key: &'a str,
    options: &'a Options,
    evaluations: usize,
}

impl Probe<'_> {
    fn side(&mut self, value: f64) -> Side {
        self.evaluations += 1;
        let invalid = |e: FileError| Side {
            value,
            state: State::Invalid,
            reasons: vec![ReasonReport {
                code: "invalid",
                message: e.to_string(),
            }],
            eigenvalues: None,
            scaled_eigenvalues: None,
        };
        if let Err(e) = self.file.set(self.key, value) {
            return invalid(e);
        }
        match self.file.analyse(self.options) {
            Err(e) => invalid(e),
            Ok(a) => Side {
                value,
                state: if a.stable() {
                    State::Stable
                } else {
                    State::Unstable
                },
                reasons: ReasonReport::all(&self.file.grasp, &a),
                eigenvalues: Some(a.eigenvalues.into()),
                scaled_eigenvalues: Some(a.scaled_eigenvalues.into()),
            },
        }
    }
}
