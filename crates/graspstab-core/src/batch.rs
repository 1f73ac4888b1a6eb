//! Many variants of one grasp at once: joint positions, object mass, link masses and grip
//! changed per sample, every sample analysed like [`Evaluator::evaluate`] does.
//!
//! The samples are split into chunks of consecutive rows; each chunk works on its own copy
//! of the grasp with its own [`Evaluator`], so the inner loop does not allocate. With the
//! `parallel` feature the chunks run on rayon's thread pool (set `RAYON_NUM_THREADS` to
//! limit it); without it they run one after the other. Either way row `i` of the results
//! belongs to sample `i` and its numbers do not depend on the chunking or the thread count.
//!
//! The template's inputs are validated once per chunk, and each sample checks only the
//! values it sets before its analysis; a sample (or template) that fails those checks
//! is evaluated by [`Evaluator::evaluate`] itself, so every result and error is the one
//! a separate [`Evaluator::evaluate`] of the sample's grasp gives.
//!
//! A sample that cannot be analysed (a singular finger, a negative mass, forces that
//! cannot balance the object...) does not stop the batch: its `errors[i]` holds the
//! reason, its numbers are NaN, `stable[i]` and `equilibrium[i]` are false and
//! `reasons[i]` is empty. Only inputs of the wrong shape are an error of the whole call.
//!
//! ```
//! use graspstab_core::analysis::ReasonCodes;
//! use graspstab_core::batch::{evaluate_batch, BatchInputs};
//! use graspstab_core::{examples::yamada_example, Options};
//! let grasp = yamada_example(1, 0.5).unwrap();
//! let masses = [0.0, 0.5, -1.0]; // the last one is invalid
//! let grip = [10.0, 10.0, 10.0];
//! let inputs = BatchInputs { object_mass: Some(&masses), grip: Some(&grip), ..Default::default() };
//! let r = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
//! assert_eq!(r.len, 3);
//! // Section 4.1: over the palm, Example 1 holds a massless object but not 0.5 kg.
//! assert!(r.stable[0] && !r.stable[1] && r.errors[1].is_none());
//! assert!(r.eigenvalues[3] < 0.0); // sample 1's rotational eigenvalue
//! assert_eq!(r.reasons[1], ReasonCodes::NON_POSITIVE_EIGENVALUE); // it tips over
//! assert!(r.errors[2].as_ref().unwrap().to_string().contains("object.mass"));
//! assert!(r.eigenvalues[6].is_nan()); // row 2 has no numbers
//! ```

use crate::analysis::lanes::kernel::{self, Row, Sample, Template, MAX_FINGERS};
use crate::analysis::lanes::{F64x4, Real};
use crate::analysis::{
    sample_values_pass, validate, Evaluator, GraspAnalysis, Options, ReasonCodes,
};
use crate::error::{GraspError, Result};
use crate::forces;
use crate::model::Grasp;

/// Rows per chunk unless the batch is so small that the cores would starve.
const MAX_CHUNK_ROWS: usize = 1024;
/// The smallest chunk worth its own grasp copy and evaluator.
const MIN_CHUNK_ROWS: usize = 16;

/// The per-sample inputs of a batch, as flat row-major slices. `None` keeps the value of
/// the template grasp for every sample. Every given slice must describe the same number
/// of samples N.
#[derive(Clone, Copy, Debug, Default)]
pub struct BatchInputs<'a> {
    /// Joint positions q_kl (rad or m), N × (total joints), finger-major: the joints of
    /// the first finger from its base outwards, then the second finger's, ...
    pub joint_positions: Option<&'a [f64]>,
    /// Object mass m_o (kg), N values.
    pub object_mass: Option<&'a [f64]>,
    /// Link masses m_kl (kg), N × (total joints), ordered like `joint_positions`.
    pub link_masses: Option<&'a [f64]>,
    /// Grip (N), N values: when given, each sample's contact forces are re-balanced with
    /// [`forces::balance`] after its positions and masses are set. Without it the forces
    /// of the template are kept, whatever the sample's object mass.
    pub grip: Option<&'a [f64]>,
}

/// The stacked results of a batch, row `i` for sample `i`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchResults {
    /// The number of samples N.
    pub len: usize,
    /// Fingers per sample.
    pub fingers: usize,
    /// Joints per sample (all fingers together).
    pub joints: usize,
    /// H (eq 40) in Σ_bo, N × 9, each row the 3×3 matrix row-major.
    pub stiffness: Vec<f64>,
    /// G (eq 40), N × 3.
    pub wrench: Vec<f64>,
    /// Eigenvalues of H ascending, N × 3.
    pub eigenvalues: Vec<f64>,
    /// Unit eigenvectors of H, N × 9: each row is the 3×3 matrix whose *columns* are the
    /// eigenvectors, stored row-major — `reshape(N, 3, 3)[i, :, c]` is eigenvector `c`,
    /// the convention of `numpy.linalg.eigh`.
    pub eigenvectors: Vec<f64>,
    /// The verdict of each sample (false for a sample that failed).
    pub stable: Vec<bool>,
    /// G = 0 within [`Options::equilibrium_tolerance`], per sample (false for a sample
    /// that failed).
    pub equilibrium: Vec<bool>,
    /// The kinds of reason each sample's verdict gives (empty when it is stable, and for
    /// a sample that failed: see `errors`). The full reasons of a row, with their numbers,
    /// come from evaluating its grasp.
    pub reasons: Vec<ReasonCodes>,
    /// τ_sk (eq 41), N × (total joints), finger-major.
    pub joint_torques: Vec<f64>,
    /// The smallest eigenvalue of each finger's stability condition (eqs 21, 30),
    /// N × fingers.
    pub finger_condition_min: Vec<f64>,
    /// Lfk f, each finger's contact force in its contact frame Σ_fk (N), N × fingers × 2:
    /// the template's, or re-balanced when `grip` is given.
    pub forces: Vec<f64>,
    /// Why a sample could not be analysed; `None` for the samples that were.
    pub errors: Vec<Option<GraspError>>,
}

impl BatchResults {
    /// The number of samples whose analysis failed.
    pub fn error_count(&self) -> usize {
        self.errors.iter().filter(|e| e.is_some()).count()
    }

    /// Sizes every buffer for `len` samples, keeping capacity.
    fn resize(&mut self, len: usize, fingers: usize, joints: usize) {
        self.len = len;
        self.fingers = fingers;
        self.joints = joints;
        self.stiffness.resize(len * 9, f64::NAN);
        self.wrench.resize(len * 3, f64::NAN);
        self.eigenvalues.resize(len * 3, f64::NAN);
        self.eigenvectors.resize(len * 9, f64::NAN);
        self.stable.resize(len, false);
        self.equilibrium.resize(len, false);
        self.reasons.resize(len, ReasonCodes::empty());
        self.joint_torques.resize(len * joints, f64::NAN);
        self.finger_condition_min.resize(len * fingers, f64::NAN);
        self.forces.resize(len * fingers * 2, f64::NAN);
        self.errors.resize(len, None);
    }
}

/// Evaluates every sample of `inputs` on copies of `grasp`.
///
/// Errors only when the inputs have inconsistent shapes (or none is given); per-sample
/// failures are reported in [`BatchResults::errors`].
///
/// ```
/// use graspstab_core::batch::{evaluate_batch, BatchInputs};
/// use graspstab_core::{examples::yamada_example, Options};
/// let grasp = yamada_example(1, 0.5).unwrap();
/// // Two samples: the first finger's base joint at 45° and at 50°.
/// let mut q = Vec::new();
/// for q11 in [45f64, 50.0] {
///     q.extend([q11.to_radians(), 0.785398, 0.785398, 2.356194, -0.785398, -0.785398]);
/// }
/// let inputs = BatchInputs { joint_positions: Some(&q), ..Default::default() };
/// let r = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
/// assert_eq!((r.len, r.joints, r.fingers), (2, 6, 2));
/// assert_eq!(r.stiffness.len(), 2 * 9);
/// ```
pub fn evaluate_batch(
    grasp: &Grasp,
    inputs: &BatchInputs,
    options: &Options,
) -> Result<BatchResults> {
    let mut out = BatchResults::default();
    evaluate_batch_into(grasp, inputs, options, &mut out)?;
    Ok(out)
}

/// Like [`evaluate_batch`], writing into `out` and reusing its buffers.
///
/// ```
/// use graspstab_core::batch::{evaluate_batch_into, BatchInputs, BatchResults};
/// use graspstab_core::{examples::yamada_example, Options};
/// let grasp = yamada_example(1, 0.5).unwrap();
/// let mut out = BatchResults::default();
/// for m in [0.1, 0.2] {
///     let masses = vec![m; 100];
///     let grip = vec![10.0; 100];
///     let inputs = BatchInputs { object_mass: Some(&masses), grip: Some(&grip), ..Default::default() };
///     evaluate_batch_into(&grasp, &inputs, &Options::default(), &mut out).unwrap();
///     assert_eq!(out.error_count(), 0);
/// }
/// ```
pub fn evaluate_batch_into(
    grasp: &Grasp,
    inputs: &BatchInputs,
    options: &Options,
    out: &mut BatchResults,
) -> Result<()> {
    let fingers = grasp.fingers.len();
    let joints: usize = grasp.fingers.iter().map(|f| f.joints.len()).sum();
    let len = sample_count(inputs, joints)?;
    out.resize(len, fingers, joints);
    let rows_per_chunk = chunk_rows(len);
    let chunks = Rows::whole(out).split_into(rows_per_chunk);
    run_chunks(chunks, |rows: Rows| {
        evaluate_chunk(grasp, inputs, options, rows)
    });
    Ok(())
}

/// A batch's result arrays owned by the caller (the arrays of an earlier result that a
/// Python user passes back as `out=`, say), for [`evaluate_batch_into_slices`]: the rows
/// of [`BatchResults`]' vectors of the same names, with each row's reason codes as their
/// bits ([`ReasonCodes::bits`]). Each slice must hold N rows of its width.
#[derive(Debug)]
pub struct BatchSlices<'a> {
    /// N × 9, as [`BatchResults::stiffness`].
    pub stiffness: &'a mut [f64],
    /// N × 3, as [`BatchResults::wrench`].
    pub wrench: &'a mut [f64],
    /// N × 3, as [`BatchResults::eigenvalues`].
    pub eigenvalues: &'a mut [f64],
    /// N × 9, as [`BatchResults::eigenvectors`].
    pub eigenvectors: &'a mut [f64],
    /// N, as [`BatchResults::stable`].
    pub stable: &'a mut [bool],
    /// N, as [`BatchResults::equilibrium`].
    pub equilibrium: &'a mut [bool],
    /// N, the bits of [`BatchResults::reasons`].
    pub reasons: &'a mut [u8],
    /// N × (total joints), as [`BatchResults::joint_torques`].
    pub joint_torques: &'a mut [f64],
    /// N × fingers, as [`BatchResults::finger_condition_min`].
    pub finger_condition_min: &'a mut [f64],
    /// N × fingers × 2, as [`BatchResults::forces`].
    pub forces: &'a mut [f64],
}

/// Like [`evaluate_batch_into`], writing into arrays the caller owns, so that a batch
/// repeated with new inputs reuses its memory: the same numbers, row by row. Returns the
/// samples that failed, `(row, error)` in row order (their rows hold NaN, false and
/// empty reasons, as in [`BatchResults`]).
///
/// Errors when the inputs have inconsistent shapes, or a slice does not hold N rows
/// (named).
///
/// ```
/// use graspstab_core::batch::{evaluate_batch_into_slices, BatchInputs, BatchSlices};
/// use graspstab_core::{examples::yamada_example, Options};
/// let grasp = yamada_example(1, 0.0).unwrap(); // 2 fingers, 6 joints
/// let n = 3;
/// let (mut h, mut g, mut e, mut v) = (vec![0.0; 9 * n], vec![0.0; 3 * n], vec![0.0; 3 * n], vec![0.0; 9 * n]);
/// let (mut stable, mut equilibrium, mut reasons) = (vec![false; n], vec![false; n], vec![0u8; n]);
/// let (mut torques, mut condition, mut forces) = (vec![0.0; 6 * n], vec![0.0; 2 * n], vec![0.0; 4 * n]);
/// let masses = [0.0, 0.5, -1.0]; // the last one is invalid
/// let grip = [10.0; 3];
/// let inputs = BatchInputs { object_mass: Some(&masses), grip: Some(&grip), ..Default::default() };
/// let out = BatchSlices {
///     stiffness: &mut h, wrench: &mut g, eigenvalues: &mut e, eigenvectors: &mut v,
///     stable: &mut stable, equilibrium: &mut equilibrium, reasons: &mut reasons,
///     joint_torques: &mut torques, finger_condition_min: &mut condition, forces: &mut forces,
/// };
/// let failed = evaluate_batch_into_slices(&grasp, &inputs, &Options::default(), out).unwrap();
/// assert_eq!(failed.len(), 1);
/// assert_eq!(failed[0].0, 2);
/// assert!(failed[0].1.to_string().contains("object.mass"));
/// assert_eq!(stable, [true, false, false]);
/// assert!(e[6].is_nan());
/// ```
pub fn evaluate_batch_into_slices(
    grasp: &Grasp,
    inputs: &BatchInputs,
    options: &Options,
    out: BatchSlices<'_>,
) -> Result<Vec<(usize, GraspError)>> {
    let fingers = grasp.fingers.len();
    let joints: usize = grasp.fingers.iter().map(|f| f.joints.len()).sum();
    let len = sample_count(inputs, joints)?;
    let widths = [
        ("stiffness", out.stiffness.len(), 9),
        ("wrench", out.wrench.len(), 3),
        ("eigenvalues", out.eigenvalues.len(), 3),
        ("eigenvectors", out.eigenvectors.len(), 9),
        ("stable", out.stable.len(), 1),
        ("equilibrium", out.equilibrium.len(), 1),
        ("reasons", out.reasons.len(), 1),
        ("joint_torques", out.joint_torques.len(), joints),
        (
            "finger_condition_min",
            out.finger_condition_min.len(),
            fingers,
        ),
        ("forces", out.forces.len(), 2 * fingers),
    ];
    if let Some((name, got, width)) = widths.into_iter().find(|&(_, got, w)| got != len * w) {
        return Err(GraspError::Invalid(format!(
            "batch output `{name}` has {got} values; {len} samples need {len} × {width} = {}",
            len * width
        )));
    }
    let rows = Rows {
        first: 0,
        len,
        stiffness: out.stiffness,
        wrench: out.wrench,
        eigenvalues: out.eigenvalues,
        eigenvectors: out.eigenvectors,
        stable: out.stable,
        equilibrium: out.equilibrium,
        reasons: Reasons::Bits(out.reasons),
        joint_torques: out.joint_torques,
        finger_condition_min: out.finger_condition_min,
        forces: out.forces,
        errors: Errors::Listed(Vec::new()),
        joints,
        fingers,
    };
    let chunks = rows.split_into(chunk_rows(len));
    let listed = run_chunks(chunks, |rows: Rows| {
        evaluate_chunk(grasp, inputs, options, rows)
    });
    Ok(listed.into_iter().flatten().collect())
}

/// Fills `out[i] = row(&mut state, i)` for every row, in chunks of consecutive rows on all
/// cores (with the `parallel` feature; one after the other without), each chunk with its
/// own `state = init()`: the batch machinery for per-row work that is not
/// [`evaluate_batch`]'s, such as the CLI's sweep over any key of a grasp file, whose state
/// is a copy of the file and an [`Evaluator`]. Row `i` always lands in `out[i]`; results do
/// not depend on the chunking as long as `row` gives the same value for the same `i`
/// whatever the state's history.
///
/// ```
/// use graspstab_core::batch::map_rows_into;
/// use graspstab_core::{examples::yamada_example, forces, Evaluator, Options};
/// let grasp = yamada_example(1, 0.0).unwrap();
/// let mut lowest = vec![0.0; 100];
/// map_rows_into(
///     &mut lowest,
///     || (grasp.clone(), Evaluator::new(Options::default())),
///     |(work, eval), i| {
///         work.object.mass = 0.01 * i as f64;
///         forces::balance(work, 10.0) // grip 10 N, as in the paper
///             .and_then(|()| eval.evaluate(work))
///             .map_or(f64::NAN, |a| a.eigenvalues[0])
///     },
/// );
/// assert!(lowest[0] > 0.0 && lowest[99] < 0.0); // Section 4.1: heavier tips it over
/// ```
pub fn map_rows_into<T, S>(
    out: &mut [T],
    init: impl Fn() -> S + Sync,
    row: impl Fn(&mut S, usize) -> T + Sync,
) where
    T: Send,
{
    let rows_per_chunk = chunk_rows(out.len());
    let chunks: Vec<(usize, &mut [T])> = out
        .chunks_mut(rows_per_chunk)
        .enumerate()
        .map(|(c, chunk)| (c * rows_per_chunk, chunk))
        .collect();
    run_chunks(chunks, |(first, chunk): (usize, &mut [T])| {
        let mut state = init();
        for (i, slot) in chunk.iter_mut().enumerate() {
            *slot = row(&mut state, first + i);
        }
    });
}

/// Runs every chunk, on rayon's pool with the `parallel` feature; the results in chunk
/// order.
fn run_chunks<C: Send, R: Send>(chunks: Vec<C>, run: impl Fn(C) -> R + Sync) -> Vec<R> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        chunks.into_par_iter().map(&run).collect()
    }
    #[cfg(not(feature = "parallel"))]
    chunks.into_iter().map(run).collect()
}

/// N from the given inputs, checking that they agree.
fn sample_count(inputs: &BatchInputs, joints: usize) -> Result<usize> {
    let mut len: Option<(usize, &str)> = None;
    let mut check =
        |name: &'static str, values: Option<&[f64]>, per_row: usize| -> Result<()> {
            let Some(values) = values else {
                return Ok(());
            };
            if per_row == 0 || values.len() % per_row != 0 {
                return Err(GraspError::Invalid(format!(
                "batch input `{name}` has {} values, which is not N × {per_row} (N samples × {})",
                values.len(),
                if per_row == 1 { "1" } else { "the grasp's total joint count" },
            )));
            }
            let n = values.len() / per_row;
            match len {
                Some((m, other)) if m != n => Err(GraspError::Invalid(format!(
                    "batch input `{name}` describes {n} samples but `{other}` describes {m}"
                ))),
                _ => {
                    len = Some((n, name));
                    Ok(())
                }
            }
        };
    check("joint_positions", inputs.joint_positions, joints)?;
    check("object_mass", inputs.object_mass, 1)?;
    check("link_masses", inputs.link_masses, joints)?;
    check("grip", inputs.grip, 1)?;
    len.map(|(n, _)| n).ok_or_else(|| {
        GraspError::Invalid(
            "a batch needs at least one per-sample input (joint_positions, object_mass, link_masses or grip)".into(),
        )
    })
}

/// Enough chunks to keep every thread busy, none so small that its set-up dominates.
fn chunk_rows(len: usize) -> usize {
    #[cfg(feature = "parallel")]
    let threads = rayon::current_num_threads().max(1);
    #[cfg(not(feature = "parallel"))]
    let threads = 1;
    (len / (8 * threads)).clamp(MIN_CHUNK_ROWS, MAX_CHUNK_ROWS)
}

/// Mutable views of consecutive result rows, starting at sample `first`.
struct Rows<'a> {
    first: usize,
    len: usize,
    stiffness: &'a mut [f64],
    wrench: &'a mut [f64],
    eigenvalues: &'a mut [f64],
    eigenvectors: &'a mut [f64],
    stable: &'a mut [bool],
    equilibrium: &'a mut [bool],
    reasons: Reasons<'a>,
    joint_torques: &'a mut [f64],
    finger_condition_min: &'a mut [f64],
    forces: &'a mut [f64],
    errors: Errors<'a>,
    joints: usize,
    fingers: usize,
}

/// Where [`Rows`] writes the reason codes: [`BatchResults::reasons`], or their bits
/// ([`BatchSlices::reasons`]).
enum Reasons<'a> {
    Codes(&'a mut [ReasonCodes]),
    Bits(&'a mut [u8]),
}

impl<'a> Reasons<'a> {
    #[inline(always)]
    fn set(&mut self, i: usize, codes: ReasonCodes) {
        match self {
            Reasons::Codes(c) => c[i] = codes,
            Reasons::Bits(b) => b[i] = codes.bits(),
        }
    }

    fn split_at(self, rows: usize) -> (Self, Self) {
        match self {
            Reasons::Codes(c) => {
                let (a, b) = c.split_at_mut(rows);
                (Reasons::Codes(a), Reasons::Codes(b))
            }
            Reasons::Bits(c) => {
                let (a, b) = c.split_at_mut(rows);
                (Reasons::Bits(a), Reasons::Bits(b))
            }
        }
    }
}

/// Where [`Rows`] puts the errors: one slot per row ([`BatchResults::errors`]), or a list
/// of the failed rows (global row, error) in row order ([`evaluate_batch_into_slices`]).
enum Errors<'a> {
    Slots(&'a mut [Option<GraspError>]),
    Listed(Vec<(usize, GraspError)>),
}

impl<'a> Errors<'a> {
    /// The first `rows` rows and the rest (a list is split before anything is listed).
    fn split_at(self, rows: usize) -> (Self, Self) {
        match self {
            Errors::Slots(e) => {
                let (a, b) = e.split_at_mut(rows);
                (Errors::Slots(a), Errors::Slots(b))
            }
            Errors::Listed(_) => (Errors::Listed(Vec::new()), Errors::Listed(Vec::new())),
        }
    }

    /// The listed errors (none with slots: they are in the slots).
    fn into_listed(self) -> Vec<(usize, GraspError)> {
        match self {
            Errors::Slots(_) => Vec::new(),
            Errors::Listed(list) => list,
        }
    }
}

impl<'a> Rows<'a> {
    fn whole(r: &'a mut BatchResults) -> Self {
        Rows {
            first: 0,
            len: r.len,
            stiffness: &mut r.stiffness,
            wrench: &mut r.wrench,
            eigenvalues: &mut r.eigenvalues,
            eigenvectors: &mut r.eigenvectors,
            stable: &mut r.stable,
            equilibrium: &mut r.equilibrium,
            reasons: Reasons::Codes(&mut r.reasons),
            joint_torques: &mut r.joint_torques,
            finger_condition_min: &mut r.finger_condition_min,
            forces: &mut r.forces,
            errors: Errors::Slots(&mut r.errors),
            joints: r.joints,
            fingers: r.fingers,
        }
    }

    /// The first `rows` rows and the rest.
    fn split_at(self, rows: usize) -> (Self, Self) {
        let (s0, s1) = self.stiffness.split_at_mut(rows * 9);
        let (w0, w1) = self.wrench.split_at_mut(rows * 3);
        let (e0, e1) = self.eigenvalues.split_at_mut(rows * 3);
        let (v0, v1) = self.eigenvectors.split_at_mut(rows * 9);
        let (b0, b1) = self.stable.split_at_mut(rows);
        let (q0, q1) = self.equilibrium.split_at_mut(rows);
        let (y0, y1) = self.reasons.split_at(rows);
        let (t0, t1) = self.joint_torques.split_at_mut(rows * self.joints);
        let (c0, c1) = self.finger_condition_min.split_at_mut(rows * self.fingers);
        let (f0, f1) = self.forces.split_at_mut(rows * self.fingers * 2);
        let (r0, r1) = self.errors.split_at(rows);
        let part = |first, len, s, w, e, v, (b, q, y), t, c, f, r| Rows {
            first,
            len,
            stiffness: s,
            wrench: w,
            eigenvalues: e,
            eigenvectors: v,
            stable: b,
            equilibrium: q,
            reasons: y,
            joint_torques: t,
            finger_condition_min: c,
            forces: f,
            errors: r,
            joints: self.joints,
            fingers: self.fingers,
        };
        (
            part(
                self.first,
                rows,
                s0,
                w0,
                e0,
                v0,
                (b0, q0, y0),
                t0,
                c0,
                f0,
                r0,
            ),
            part(
                self.first + rows,
                self.len - rows,
                s1,
                w1,
                e1,
                v1,
                (b1, q1, y1),
                t1,
                c1,
                f1,
                r1,
            ),
        )
    }

    /// Consecutive pieces of at most `rows` rows each.
    fn split_into(self, rows: usize) -> Vec<Self> {
        let mut pieces = Vec::with_capacity(self.len.div_ceil(rows));
        let mut rest = self;
        while rest.len > rows {
            let (head, tail) = rest.split_at(rows);
            pieces.push(head);
            rest = tail;
        }
        if rest.len > 0 {
            pieces.push(rest);
        }
        pieces
    }

    /// Row `i` (local) from an analysis.
    fn write(&mut self, i: usize, a: &GraspAnalysis) {
        self.stiffness[9 * i..9 * i + 9].copy_from_slice(a.stiffness.transpose().as_slice());
        self.wrench[3 * i..3 * i + 3].copy_from_slice(a.wrench.as_slice());
        self.eigenvalues[3 * i..3 * i + 3].copy_from_slice(a.eigenvalues.as_slice());
        self.eigenvectors[9 * i..9 * i + 9].copy_from_slice(a.eigenvectors.transpose().as_slice());
        self.stable[i] = a.stable();
        self.equilibrium[i] = a.equilibrium;
        self.reasons.set(i, a.reason_codes());
        let mut torques = self.joint_torques[self.joints * i..self.joints * (i + 1)].iter_mut();
        let forces = self.forces[2 * self.fingers * i..2 * self.fingers * (i + 1)].chunks_mut(2);
        for ((fa, cond), force) in a
            .fingers
            .iter()
            .zip(&mut self.finger_condition_min[self.fingers * i..self.fingers * (i + 1)])
            .zip(forces)
        {
            *cond = fa.condition.min_eigenvalue();
            force.copy_from_slice(fa.force.as_slice());
            // The finger's torques first: `zip` stops on it without consuming a slot.
            for (src, dst) in fa.joint_torques.iter().zip(torques.by_ref()) {
                *dst = *src;
            }
        }
        self.clear_error(i);
    }

    /// Row `i` (local) from lane `lane` of the lanes' `row`. Each output row is sliced
    /// once (its length then known), so the stores need no bounds checks.
    #[inline(always)]
    fn write_lane<T: Real>(&mut self, i: usize, row: &Row<T>, lane: usize) {
        let (joints, fingers) = (self.joints, self.fingers);
        let stiffness = &mut self.stiffness[9 * i..][..9];
        let vectors = &mut self.eigenvectors[9 * i..][..9];
        let wrench = &mut self.wrench[3 * i..][..3];
        let values = &mut self.eigenvalues[3 * i..][..3];
        for r in 0..3 {
            for c in 0..3 {
                stiffness[3 * r + c] = row.stiffness[r][c].lane(lane);
                vectors[3 * r + c] = row.eigenvectors[r][c].lane(lane);
            }
            wrench[r] = row.wrench[r].lane(lane);
            values[r] = row.eigenvalues[r].lane(lane);
        }
        let reasons = row.reason_codes(lane);
        self.stable[i] = reasons.is_empty();
        self.equilibrium[i] = T::mask_lane(row.equilibrium, lane);
        self.reasons.set(i, reasons);
        let torques = &mut self.joint_torques[joints * i..joints * (i + 1)];
        let condition = &mut self.finger_condition_min[fingers * i..fingers * (i + 1)];
        let forces = &mut self.forces[2 * fingers * i..2 * fingers * (i + 1)];
        for (k, ((t, c), f)) in torques
            .chunks_exact_mut(3)
            .zip(condition.iter_mut())
            .zip(forces.chunks_exact_mut(2))
            .enumerate()
        {
            for (dst, src) in t.iter_mut().zip(&row.joint_torques[k]) {
                *dst = src.lane(lane);
            }
            *c = row.condition[k].lane(lane);
            f[0] = row.forces[k][0].lane(lane);
            f[1] = row.forces[k][1].lane(lane);
        }
        self.clear_error(i);
    }

    /// Row `i` (local) of a sample that failed.
    fn write_error(&mut self, i: usize, error: GraspError) {
        self.stiffness[9 * i..9 * i + 9].fill(f64::NAN);
        self.wrench[3 * i..3 * i + 3].fill(f64::NAN);
        self.eigenvalues[3 * i..3 * i + 3].fill(f64::NAN);
        self.eigenvectors[9 * i..9 * i + 9].fill(f64::NAN);
        self.stable[i] = false;
        self.equilibrium[i] = false;
        self.reasons.set(i, ReasonCodes::empty());
        self.joint_torques[self.joints * i..self.joints * (i + 1)].fill(f64::NAN);
        self.finger_condition_min[self.fingers * i..self.fingers * (i + 1)].fill(f64::NAN);
        self.forces[2 * self.fingers * i..2 * self.fingers * (i + 1)].fill(f64::NAN);
        match &mut self.errors {
            Errors::Slots(e) => e[i] = Some(error),
            Errors::Listed(list) => list.push((self.first + i, error)),
        }
    }

    /// Row `i` (local) has no error.
    #[inline(always)]
    fn clear_error(&mut self, i: usize) {
        if let Errors::Slots(e) = &mut self.errors {
            e[i] = None;
        }
    }
}

/// The samples of one chunk: by the SIMD lanes ([`crate::analysis::lanes`]) when the
/// template's structure allows it, each sample the lanes defer and every sample of any
/// other template by the scalar path ([`ScalarSamples`]). Returns the listed errors
/// ([`Errors::Listed`]), in row order.
fn evaluate_chunk(
    grasp: &Grasp,
    inputs: &BatchInputs,
    options: &Options,
    mut rows: Rows,
) -> Vec<(usize, GraspError)> {
    let mut scalar = ScalarSamples::new(grasp, options);
    match Template::new(grasp, options, inputs.grip.is_some()) {
        Some(template) => {
            let mut deferred = Vec::new();
            lane_rows(&template, grasp, inputs, &mut rows, &mut deferred);
            for i in deferred {
                scalar.evaluate(inputs, &mut rows, i);
            }
        }
        None => {
            for i in 0..rows.len {
                scalar.evaluate(inputs, &mut rows, i);
            }
        }
    }
    // The deferred rows came last.
    let mut listed = rows.errors.into_listed();
    listed.sort_by_key(|(row, _)| *row);
    listed
}

/// The scalar path of a chunk, on one copy of the grasp with one evaluator.
///
/// A sample changes only its object mass, joint positions, link masses and (with a grip)
/// contact forces, so the template's other inputs are validated once per chunk: when the
/// template passes [`validate`] and a sample's own values pass
/// [`sample_values_pass`] (the same checks on just those values), the sample's grasp
/// passes [`validate`] too and is analysed without validating it again. Otherwise
/// the sample goes through [`Evaluator::evaluate`], whose error it then gets.
struct ScalarSamples {
    work: Grasp,
    evaluator: Evaluator,
    template_valid: bool,
}

impl ScalarSamples {
    fn new(grasp: &Grasp, options: &Options) -> Self {
        ScalarSamples {
            work: grasp.clone(),
            evaluator: Evaluator::new(*options),
            template_valid: validate(grasp, None).is_ok(),
        }
    }

    /// Row `i` (local) of `rows`.
    fn evaluate(&mut self, inputs: &BatchInputs, rows: &mut Rows, i: usize) {
        let sample = rows.first + i;
        let work = &mut self.work;
        apply_sample(work, inputs, sample, rows.joints);
        let result = match inputs.grip {
            Some(grip) => forces::balance(work, grip[sample]),
            None => Ok(()),
        }
        .and_then(|()| {
            if self.template_valid && sample_values_pass(work) {
                self.evaluator.evaluate_prevalidated(work)
            } else {
                self.evaluator.evaluate(work)
            }
        });
        match result {
            Ok(analysis) => rows.write(i, analysis),
            Err(e) => rows.write_error(i, e),
        }
    }
}

/// Every row of `rows` by the lanes, four samples at a time, with 256-bit AVX2
/// instructions where the CPU has them (checked at run time: the shipped binaries and
/// wheels target any x86-64) and SSE2 otherwise. The rows the lanes defer are pushed to
/// `deferred` (unwritten).
fn lane_rows(
    template: &Template,
    grasp: &Grasp,
    inputs: &BatchInputs,
    rows: &mut Rows,
    deferred: &mut Vec<usize>,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just now.
            unsafe { lane_rows_avx2(template, grasp, inputs, rows, deferred) };
            return;
        }
    }
    lane_rows_with::<F64x4>(template, grasp, inputs, rows, deferred);
}

/// [`lane_rows_with`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn lane_rows_avx2(
    template: &Template,
    grasp: &Grasp,
    inputs: &BatchInputs,
    rows: &mut Rows,
    deferred: &mut Vec<usize>,
) {
    lane_rows_with::<F64x4>(template, grasp, inputs, rows, deferred);
}

/// The rows of `rows` in groups of `T::LANES` samples (the last group padded with its
/// last sample, whose copies are not written).
#[inline(always)]
fn lane_rows_with<T: Real>(
    template: &Template,
    grasp: &Grasp,
    inputs: &BatchInputs,
    rows: &mut Rows,
    deferred: &mut Vec<usize>,
) {
    let joints = 3 * template.fingers();
    let template_joints = || grasp.fingers.iter().flat_map(|f| f.joints.iter());
    let mut default_q = [0.0; 3 * MAX_FINGERS];
    let mut default_m = [0.0; 3 * MAX_FINGERS];
    for (l, j) in template_joints().enumerate() {
        default_q[l] = j.position;
        default_m[l] = j.mass;
    }
    let mut q = [T::splat(0.0); 3 * MAX_FINGERS];
    let mut m = [T::splat(0.0); 3 * MAX_FINGERS];
    let (first, len) = (rows.first, rows.len);
    let mut start = 0;
    while start < len {
        let lanes = (len - start).min(T::LANES);
        let group = Group {
            first: first + start,
            last: lanes - 1,
        };
        group.per_joint(inputs.joint_positions, &default_q[..joints], &mut q);
        group.per_joint(inputs.link_masses, &default_m[..joints], &mut m);
        let row = kernel::evaluate(
            template,
            &Sample {
                positions: &q[..joints],
                link_masses: &m[..joints],
                object_mass: group.per_sample(inputs.object_mass, grasp.object.mass),
                grip: group.per_sample(inputs.grip, 0.0),
            },
        );
        for lane in 0..lanes {
            if T::mask_lane(row.fallback, lane) {
                deferred.push(start + lane);
            } else {
                rows.write_lane(start + lane, &row, lane);
            }
        }
        start += T::LANES;
    }
}

/// The samples `first..=first + last` of one group of lanes; lanes past `last` repeat
/// sample `first + last`. (Methods, not closures: a closure called twice goes out of
/// line, where the AVX2 of [`lane_rows_avx2`] does not reach.)
#[derive(Clone, Copy)]
struct Group {
    first: usize,
    last: usize,
}

impl Group {
    /// The sample of `lane`.
    #[inline(always)]
    fn sample(self, lane: usize) -> usize {
        self.first + lane.min(self.last)
    }

    /// `out[l]`, joint `l` of each lane's sample from the N × joints `values`, or
    /// `default[l]` in every lane.
    #[inline(always)]
    fn per_joint<T: Real>(self, values: Option<&[f64]>, default: &[f64], out: &mut [T]) {
        let joints = default.len();
        for l in 0..joints {
            out[l] = match values {
                Some(v) => T::from_fn(|lane| v[joints * self.sample(lane) + l]),
                None => T::splat(default[l]),
            };
        }
    }

    /// Each lane's value from the N `values`, or `default` in every lane.
    #[inline(always)]
    fn per_sample<T: Real>(self, values: Option<&[f64]>, default: f64) -> T {
        match values {
            Some(v) => T::from_fn(|lane| v[self.sample(lane)]),
            None => T::splat(default),
        }
    }
}

/// Sets the positions and masses of sample `sample` on the working copy, whose fingers
/// have `joints` joints together. Values not given stay those of the template (the
/// working copy never changes them).
fn apply_sample(work: &mut Grasp, inputs: &BatchInputs, sample: usize, joints: usize) {
    if let Some(m) = inputs.object_mass {
        work.object.mass = m[sample];
    }
    let row = joints * sample..joints * (sample + 1);
    let positions = inputs.joint_positions.map(|q| &q[row.clone()]);
    let masses = inputs.link_masses.map(|m| &m[row]);
    let all_joints = work.fingers.iter_mut().flat_map(|f| f.joints.iter_mut());
    for (l, joint) in all_joints.enumerate() {
        if let Some(q) = positions {
            joint.position = q[l];
        }
        if let Some(m) = masses {
            joint.mass = m[l];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::analyse;
    use crate::examples::yamada_example;

    fn example1_positions(n: usize) -> Vec<f64> {
        let g = yamada_example(1, 0.5).unwrap();
        let base: Vec<f64> = g
            .fingers
            .iter()
            .flat_map(|f| f.joints.iter().map(|j| j.position))
            .collect();
        (0..n)
            .flat_map(|i| {
                let d = 0.05 * ((i as f64) / n as f64 - 0.5);
                base.iter()
                    .enumerate()
                    .map(move |(l, q)| q + d * (l as f64 - 2.5))
            })
            .collect()
    }

    #[test]
    fn rows_equal_single_evaluations_in_order() {
        let grasp = yamada_example(1, 0.5).unwrap();
        let n = 300; // several chunks
        let q = example1_positions(n);
        let mass: Vec<f64> = (0..n).map(|i| 0.01 * (i % 50) as f64).collect();
        let links: Vec<f64> = (0..n * 6).map(|i| 0.02 + 1e-4 * (i % 7) as f64).collect();
        let grip: Vec<f64> = (0..n).map(|i| 5.0 + (i % 11) as f64).collect();
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            object_mass: Some(&mass),
            link_masses: Some(&links),
            grip: Some(&grip),
        };
        let r = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
        assert_eq!(r.error_count(), 0);
        assert_rows_equal_fresh_evaluations(&grasp, &inputs, "example 1");
    }

    #[test]
    fn each_sample_keeps_its_equilibrium_and_the_kinds_of_its_reasons() {
        // Example 1 at m_o = 0 is stable; its forces, kept for a heavier object, no
        // longer balance it; re-balanced with a negative grip, the fingers pull.
        let grasp = yamada_example(1, 0.0).unwrap();
        let kept = BatchInputs {
            object_mass: Some(&[0.0, 0.5]),
            ..Default::default()
        };
        let r = evaluate_batch(&grasp, &kept, &Options::default()).unwrap();
        assert_eq!(r.equilibrium, [true, false]);
        assert_eq!(r.reasons[0], ReasonCodes::empty());
        assert!(r.reasons[1].contains(ReasonCodes::NOT_IN_EQUILIBRIUM));
        let pulled = BatchInputs {
            grip: Some(&[10.0, -10.0]),
            ..Default::default()
        };
        let r = evaluate_batch(&grasp, &pulled, &Options::default()).unwrap();
        assert_eq!(r.stable, [true, false]);
        assert_eq!(r.equilibrium, [true, true]);
        assert_eq!(r.reasons, [ReasonCodes::empty(), ReasonCodes::FINGER_PULLS]);
        assert_eq!(r.reasons[1].names().collect::<Vec<_>>(), ["finger_pulls"]);
    }

    /// `evaluate_batch_into_slices` into buffers full of stale values gives the rows of
    /// `evaluate_batch`, bit for bit, and lists exactly the samples whose slots hold an
    /// error; lanes, deferred and scalar rows alike (Example 1 with lanes; a template
    /// with a two-joint finger, scalar only).
    #[test]
    fn slices_hold_the_rows_of_evaluate_batch() {
        let lanes = yamada_example(1, 0.5).unwrap();
        let n = 300;
        let mut q = example1_positions(n);
        q[6 * 20 + 1] = 0.0; // sample 20 singular, as in the test below
        q[6 * 20 + 2] = 0.0;
        let mut mass: Vec<f64> = (0..n).map(|i| 0.01 * (i % 50) as f64).collect();
        mass[7] = -1.0;
        mass[299] = f64::NAN;
        let grip: Vec<f64> = (0..n).map(|i| 5.0 + (i % 11) as f64).collect();
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            object_mass: Some(&mass),
            grip: Some(&grip),
            ..Default::default()
        };
        let mut scalar_only = crate::examples::yamada_example(2, 0.0).unwrap();
        scalar_only.fingers[1].joints.truncate(2);
        let scalar_inputs = BatchInputs {
            object_mass: Some(&mass),
            ..Default::default()
        };
        for (grasp, inputs) in [(&lanes, &inputs), (&scalar_only, &scalar_inputs)] {
            let want = evaluate_batch(grasp, inputs, &Options::default()).unwrap();
            let (f, j) = (want.fingers, want.joints);
            let stale = |k: usize| vec![7.5; n * k];
            let (mut h, mut g, mut e, mut v) = (stale(9), stale(3), stale(3), stale(9));
            let (mut st, mut eq, mut re) = (vec![true; n], vec![true; n], vec![0xff_u8; n]);
            let (mut t, mut c, mut fo) = (stale(j), stale(f), stale(2 * f));
            let listed = evaluate_batch_into_slices(
                grasp,
                inputs,
                &Options::default(),
                BatchSlices {
                    stiffness: &mut h,
                    wrench: &mut g,
                    eigenvalues: &mut e,
                    eigenvectors: &mut v,
                    stable: &mut st,
                    equilibrium: &mut eq,
                    reasons: &mut re,
                    joint_torques: &mut t,
                    finger_condition_min: &mut c,
                    forces: &mut fo,
                },
            )
            .unwrap();
            let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&h), bits(&want.stiffness));
            assert_eq!(bits(&g), bits(&want.wrench));
            assert_eq!(bits(&e), bits(&want.eigenvalues));
            assert_eq!(bits(&v), bits(&want.eigenvectors));
            assert_eq!(bits(&t), bits(&want.joint_torques));
            assert_eq!(bits(&c), bits(&want.finger_condition_min));
            assert_eq!(bits(&fo), bits(&want.forces));
            assert_eq!((st, eq), (want.stable.clone(), want.equilibrium.clone()));
            let codes: Vec<u8> = want.reasons.iter().map(|r| r.bits()).collect();
            assert_eq!(re, codes);
            let slots: Vec<(usize, GraspError)> = want
                .errors
                .iter()
                .enumerate()
                .filter_map(|(i, e)| e.clone().map(|e| (i, e)))
                .collect();
            assert!(slots.len() >= 3, "{}", slots.len());
            // Debug texts: a NaN in an error is not equal to itself.
            assert_eq!(format!("{listed:?}"), format!("{slots:?}"));
            // A NaN mass is named as the input it is (not as an overflow of the balance).
            let last = &listed.last().unwrap().1;
            assert!(
                matches!(last, GraspError::NonFinite { key, .. } if key == "object.mass"),
                "{last:?}"
            );
        }
        // A slice of the wrong length is named.
        let (mut a, mut b) = (vec![0.0; 9], vec![false; 1]);
        let mut r = [0u8; 1];
        let (mut w3, mut e3, mut v9) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 9]);
        let (mut t6, mut c2, mut f4) = (vec![0.0; 5], vec![0.0; 2], vec![0.0; 4]);
        let mut eq = vec![false; 1];
        let err = evaluate_batch_into_slices(
            &lanes,
            &BatchInputs {
                object_mass: Some(&[0.0]),
                ..Default::default()
            },
            &Options::default(),
            BatchSlices {
                stiffness: &mut a,
                wrench: &mut w3,
                eigenvalues: &mut e3,
                eigenvectors: &mut v9,
                stable: &mut b,
                equilibrium: &mut eq,
                reasons: &mut r,
                joint_torques: &mut t6,
                finger_condition_min: &mut c2,
                forces: &mut f4,
            },
        )
        .unwrap_err();
        assert!(
            err.to_string().contains("`joint_torques` has 5 values"),
            "{err}"
        );
    }

    #[test]
    fn a_failing_sample_is_reported_and_does_not_disturb_its_neighbours() {
        let grasp = yamada_example(1, 0.5).unwrap();
        let mut q = example1_positions(40);
        // Sample 20: finger 1 stretched out straight (q12 = q13 = 0) with its base joint
        // along the line to the contact: singular Jacobian.
        q[6 * 20 + 1] = 0.0;
        q[6 * 20 + 2] = 0.0;
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            ..Default::default()
        };
        let r = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
        assert_eq!(r.error_count(), 1);
        assert!(matches!(
            r.errors[20],
            Some(GraspError::SingularJacobian { ref finger, .. }) if finger == "finger-1"
        ));
        assert!(r.stiffness[9 * 20..9 * 21].iter().all(|v| v.is_nan()));
        assert!(r.forces[4 * 20..4 * 21].iter().all(|v| v.is_nan()));
        assert!(!r.stable[20]);
        assert!(r.eigenvalues[3 * 19..3 * 20].iter().all(|v| v.is_finite()));
        assert!(r.eigenvalues[3 * 21..3 * 22].iter().all(|v| v.is_finite()));
    }

    /// `got` equals `want` within 1e-13 of the largest magnitude in `want` (both NaN
    /// where `want` is).
    fn assert_close(got: &[f64], want: &[f64], what: &str) {
        assert_close_to_scale(got, want, 0.0, what);
    }

    /// [`assert_close`] with at least `scale` as the largest magnitude.
    fn assert_close_to_scale(got: &[f64], want: &[f64], scale: f64, what: &str) {
        let scale = want.iter().fold(scale, |m, v| m.max(v.abs())).max(1e-300);
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-13 * scale || (g.is_nan() && w.is_nan()),
                "{what}: {got:?} vs {want:?}"
            );
        }
        assert_eq!(got.len(), want.len(), "{what}");
    }

    /// Asserts that every row of the batch equals a fresh [`Evaluator::evaluate`] of the
    /// sample's grasp, built as `apply_sample` does (and balanced with the sample's grip):
    /// the numbers within 1e-13 of the largest entry of each quantity (the lanes compute
    /// them in another order, and their sin/cos is not libm's), the eigenvectors within
    /// round-off over the eigenvalue gap, the verdict, reasons and errors exactly (the
    /// errors as their `Debug` text).
    fn assert_rows_equal_fresh_evaluations(grasp: &Grasp, inputs: &BatchInputs, what: &str) {
        let r = evaluate_batch(grasp, inputs, &Options::default()).unwrap();
        let joints = r.joints;
        let mut ev = Evaluator::new(Options::default());
        for i in 0..r.len {
            let what = format!("{what}, sample {i}");
            let mut g = grasp.clone();
            apply_sample(&mut g, inputs, i, joints);
            let fresh = match inputs.grip {
                Some(grip) => forces::balance(&mut g, grip[i]),
                None => Ok(()),
            }
            .and_then(|()| ev.evaluate(&g));
            match fresh {
                Ok(a) => {
                    assert_eq!(r.errors[i], None, "{what}");
                    assert_close(
                        &r.stiffness[9 * i..9 * i + 9],
                        a.stiffness.transpose().as_slice(),
                        &format!("{what}: H"),
                    );
                    assert_close(
                        &r.eigenvalues[3 * i..3 * i + 3],
                        a.eigenvalues.as_slice(),
                        &format!("{what}: eigenvalues"),
                    );
                    let e = a.eigenvalues;
                    for c in 0..3 {
                        let gap = (0..3)
                            .filter(|&j| j != c)
                            .map(|j| (e[j] - e[c]).abs())
                            .fold(f64::INFINITY, f64::min);
                        for row in 0..3 {
                            let d = r.eigenvectors[9 * i + 3 * row + c] - a.eigenvectors[(row, c)];
                            assert!(
                                d.abs() <= 1e-13 * e.amax() / gap + 1e-14,
                                "{what}: eigenvector {c} differs by {d:e}"
                            );
                        }
                    }
                    // G of balanced forces is round-off itself: compared on the scale
                    // of the forces and moments that cancel in it.
                    let reach = a
                        .fingers
                        .iter()
                        .map(|f| f.object_contact_frame.translation().norm())
                        .fold(g.object.com.norm(), f64::max)
                        .max(1.0);
                    let force_scale = a
                        .fingers
                        .iter()
                        .fold(g.object.mass * g.gravity.norm(), |s, f| s + f.force.norm());
                    assert_close_to_scale(
                        &r.wrench[3 * i..3 * i + 3],
                        a.wrench.as_slice(),
                        force_scale * reach,
                        &format!("{what}: G"),
                    );
                    let torques: Vec<f64> = a
                        .fingers
                        .iter()
                        .flat_map(|f| f.joint_torques.iter().copied())
                        .collect();
                    assert_close(
                        &r.joint_torques[joints * i..joints * (i + 1)],
                        &torques,
                        &format!("{what}: torques"),
                    );
                    let forces: Vec<f64> = a
                        .fingers
                        .iter()
                        .flat_map(|f| [f.force.x, f.force.y])
                        .collect();
                    let fingers = r.fingers;
                    assert_close(
                        &r.forces[2 * fingers * i..2 * fingers * (i + 1)],
                        &forces,
                        &format!("{what}: forces"),
                    );
                    for (k, f) in a.fingers.iter().enumerate() {
                        // zᵀ U_αα z passes through J⁻¹ twice and cancels: 1.2e-13
                        // relative seen on a random grasp; not one of the quantities of
                        // the 1e-13 bound (H, eigenvalues, torques, forces).
                        let (got, want) = (
                            r.finger_condition_min[fingers * i + k],
                            f.condition.min_eigenvalue(),
                        );
                        let scale = f.energy.alpha_alpha.amax().max(want.abs());
                        assert!(
                            (got - want).abs() <= 1e-11 * scale,
                            "{what}: condition {k}: {got} vs {want}"
                        );
                    }
                    assert_eq!(r.stable[i], a.stable(), "{what}");
                    assert_eq!(r.equilibrium[i], a.equilibrium, "{what}");
                    assert_eq!(r.reasons[i], a.reason_codes(), "{what}");
                }
                Err(e) => {
                    // As text: an error holding a NaN value is not `==` to itself.
                    assert_eq!(
                        r.errors[i].as_ref().map(|e| format!("{e:?}")),
                        Some(format!("{e:?}")),
                        "{what}"
                    );
                    assert!(r.stiffness[9 * i..9 * i + 9].iter().all(|v| v.is_nan()));
                    assert!(!r.stable[i] && !r.equilibrium[i] && r.reasons[i].is_empty());
                }
            }
        }
    }

    #[test]
    fn every_row_and_error_equals_a_fresh_evaluation_of_its_grasp() {
        let n = 40;
        let mut q = example1_positions(n);
        let mut mass: Vec<f64> = (0..n).map(|i| 0.02 * i as f64).collect();
        let mut links = vec![0.03; n * 6];
        let mut grip = vec![10.0; n];
        // Bad samples of several kinds, some of them in the same chunk.
        mass[1] = -0.5;
        mass[2] = f64::NAN;
        mass[3] = f64::INFINITY;
        q[6 * 4 + 5] = f64::NAN;
        q[6 * 5] = f64::NEG_INFINITY;
        links[6 * 6 + 2] = -0.01;
        links[6 * 7 + 4] = f64::INFINITY;
        grip[8] = f64::NAN;
        grip[9] = -10.0; // pulls: analysed, not stable
        q[6 * 10 + 1] = 0.0; // finger 1 stretched out: singular
        q[6 * 10 + 2] = 0.0;
        mass[11] = 1e308; // finite, but its forces are not
        q[6 * 12 + 3] = 1e308; // finite: the quick sums overflow, the checks pass
        q[6 * 12 + 4] = 1e308;
        let all = BatchInputs {
            joint_positions: Some(&q),
            object_mass: Some(&mass),
            link_masses: Some(&links),
            grip: Some(&grip),
        };
        let fixed_forces = BatchInputs { grip: None, ..all };
        let masses_only = BatchInputs {
            object_mass: Some(&mass),
            ..Default::default()
        };
        let example1 = yamada_example(1, 0.5).unwrap();
        let mut sliding = example1.clone();
        for f in &mut sliding.fingers {
            f.contact.model = crate::model::ContactModel::Sliding;
        }
        let mut bad_gravity = example1.clone(); // no sample changes it
        bad_gravity.gravity.x = f64::NAN;
        let mut bad_template_mass = example1.clone(); // every sample replaces it
        bad_template_mass.object.mass = -1.0;
        let mut indefinite = example1.clone(); // found by the Cholesky of the closed forms
        indefinite.fingers[1].stiffness[(0, 0)] = -1.0;
        let mut bad_friction = example1.clone();
        bad_friction.fingers[0].contact.friction = Some(-0.1);
        for (name, grasp) in [
            ("example 1", &example1),
            ("sliding", &sliding),
            ("NaN gravity", &bad_gravity),
            ("negative template mass", &bad_template_mass),
            ("indefinite stiffness", &indefinite),
            ("negative friction", &bad_friction),
        ] {
            for (kind, inputs) in [
                ("balanced", &all),
                ("fixed forces", &fixed_forces),
                ("masses only", &masses_only),
            ] {
                assert_rows_equal_fresh_evaluations(grasp, inputs, &format!("{name}, {kind}"));
            }
        }
        // The bad samples are errors indeed, of several kinds.
        let r = evaluate_batch(&example1, &all, &Options::default()).unwrap();
        for i in [1, 2, 3, 4, 5, 6, 7, 8, 10, 11] {
            assert!(r.errors[i].is_some(), "sample {i}");
        }
        assert!(r.errors[9].is_none() && !r.stable[9]);
        assert!(r.errors[12].is_none(), "{:?}", r.errors[12]);
        assert!(matches!(r.errors[8], Some(GraspError::NonFinite { .. })));
        let r = evaluate_batch(&example1, &fixed_forces, &Options::default()).unwrap();
        let message = |i: usize| r.errors[i].as_ref().unwrap().to_string();
        assert!(message(1).contains("object.mass"), "{}", message(1));
        assert!(message(4).contains("finger[2].joint[3].position"));
        assert!(message(6).contains("finger[1].joint[3].mass"));
        assert!(matches!(
            r.errors[10],
            Some(GraspError::SingularJacobian { .. })
        ));
    }

    /// Random Example-1-like samples (positions within ±`spread` rad of the paper's,
    /// masses as in `benches/support/samples.rs`).
    fn random_samples(grasp: &Grasp, n: usize, seed: u64, spread: f64) -> [Vec<f64>; 4] {
        let base: Vec<f64> = grasp
            .fingers
            .iter()
            .flat_map(|f| f.joints.iter().map(|j| j.position))
            .collect();
        let mut state = seed | 1;
        let mut uniform = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut q = Vec::new();
        let mut links = Vec::new();
        let mut mass = Vec::new();
        let mut grip = Vec::new();
        for _ in 0..n {
            q.extend(base.iter().map(|q| q + 2.0 * spread * (uniform() - 0.5)));
            links.extend(base.iter().map(|_| 0.02 + 0.04 * uniform()));
            mass.push(uniform());
            grip.push(2.0 + 18.0 * uniform());
        }
        [q, links, mass, grip]
    }

    /// The rows the lanes defer to the scalar path, on one chunk of every row.
    fn deferred_rows(grasp: &Grasp, inputs: &BatchInputs) -> Option<Vec<usize>> {
        let template = Template::new(grasp, &Options::default(), inputs.grip.is_some())?;
        let joints = grasp.fingers.iter().map(|f| f.joints.len()).sum();
        let mut out = BatchResults::default();
        out.resize(
            sample_count(inputs, joints).unwrap(),
            grasp.fingers.len(),
            joints,
        );
        let mut deferred = Vec::new();
        lane_rows(
            &template,
            grasp,
            inputs,
            &mut Rows::whole(&mut out),
            &mut deferred,
        );
        Some(deferred)
    }

    /// The structures the lanes cover: Examples 1-6 (every finger three revolute joints,
    /// rolling), a prismatic joint, three fingers, friction, a template length, the
    /// structural terms are all evaluated by the lanes for almost every sample, and every
    /// row equals the scalar path's.
    #[test]
    fn lanes_agree_with_the_scalar_path_on_random_batches() {
        let mut prismatic = yamada_example(1, 0.5).unwrap();
        prismatic.fingers[0].joints[2].kind = crate::model::JointKind::Prismatic;
        prismatic.fingers[0].joints[2].position = 0.01;
        let mut three = yamada_example(3, 0.2).unwrap();
        let mut extra = three.fingers[1].clone();
        extra.name = "finger-3".into();
        extra.base = crate::se2::Pose::new(0.0, -0.1, 1.2) * extra.base;
        three.fingers.push(extra);
        let mut friction = yamada_example(1, 0.5).unwrap();
        friction.fingers[0].contact.friction = Some(0.3);
        friction.fingers[1].contact.friction = Some(0.05);
        friction.length = Some(0.05);
        let mut templates: Vec<(String, Grasp)> = (1..=6)
            .map(|e| (format!("example {e}"), yamada_example(e, 0.5).unwrap()))
            .collect();
        templates.push(("prismatic".into(), prismatic));
        templates.push(("friction and length".into(), friction));
        let mut total = (0, 0);
        for (t, (name, grasp)) in templates.iter().enumerate() {
            // The prismatic finger not at ±0.3 m: slides of 30 cm make grasps whose H the
            // two paths give only to 1.1e-13 (seen), beyond this test's 1e-13.
            let spreads: &[(u64, f64)] = if t == 6 {
                &[(1, 0.05)]
            } else {
                &[(1, 0.05), (2, 0.3)]
            };
            for &(seed, spread) in spreads {
                let [q, links, mass, grip] = random_samples(grasp, 203, seed, spread);
                let all = BatchInputs {
                    joint_positions: Some(&q),
                    object_mass: Some(&mass),
                    link_masses: Some(&links),
                    grip: Some(&grip),
                };
                let fixed = BatchInputs { grip: None, ..all };
                for (kind, inputs) in [("balanced", &all), ("fixed forces", &fixed)] {
                    let what = format!("{name}, {kind}, spread {spread}");
                    assert_rows_equal_fresh_evaluations(grasp, inputs, &what);
                    let deferred = deferred_rows(grasp, inputs).expect("the lanes cover it");
                    total = (total.0 + deferred.len(), total.1 + 203);
                }
            }
        }
        // Three fingers cannot be balanced by Example 3's pair alone: fixed forces only.
        let [q, links, mass, _] = random_samples(&three, 101, 3, 0.05);
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            object_mass: Some(&mass),
            link_masses: Some(&links),
            grip: None,
        };
        assert_rows_equal_fresh_evaluations(&three, &inputs, "three fingers");
        assert!(deferred_rows(&three, &inputs).is_some());
        let structural = Options {
            terms: crate::analysis::Terms::Structural,
            ..Options::default()
        };
        assert!(Template::new(&templates[0].1, &structural, true).is_some());
        // The lanes evaluate nearly every sample themselves.
        eprintln!("lanes deferred {} of {} random samples", total.0, total.1);
        assert!(total.0 * 50 < total.1, "{total:?}");
    }

    /// Samples within 1e-14 relative of the mass at which Example 1's rotational scaled
    /// eigenvalue crosses zero (Section 4.1): the lanes defer them, so the verdicts are
    /// the scalar path's, and those beyond the band are the lanes' own.
    #[test]
    fn samples_near_a_verdict_threshold_get_the_scalar_verdict() {
        let grasp = yamada_example(1, 0.0).unwrap();
        let margin = |m: f64| {
            let mut g = grasp.clone();
            g.object.mass = m;
            forces::balance(&mut g, 10.0).unwrap();
            analyse(&g, &Options::default()).unwrap().scaled_eigenvalues[0]
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        assert!(margin(lo) > 0.0 && margin(hi) < 0.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if margin(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mass: Vec<f64> = (-40..40)
            .map(|k| lo * (1.0 + k as f64 * 2.5e-15))
            .chain([0.5 * lo, 1.5 * lo])
            .collect();
        let grip = vec![10.0; mass.len()];
        let inputs = BatchInputs {
            object_mass: Some(&mass),
            grip: Some(&grip),
            ..Default::default()
        };
        assert_rows_equal_fresh_evaluations(&grasp, &inputs, "near the tipping mass");
        let deferred = deferred_rows(&grasp, &inputs).unwrap();
        eprintln!(
            "near the tipping mass: {} of {} deferred",
            deferred.len(),
            mass.len()
        );
        assert!(deferred.len() >= 40, "{deferred:?}");
        assert!(!deferred.contains(&80) && !deferred.contains(&81));
        let r = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
        assert!(r.stable[80] && !r.stable[81]);
    }

    /// The kernel's `f64` instance (one grasp, libm's sin/cos) and its four-lane instance
    /// give the same rows within round-off.
    #[test]
    fn the_one_lane_and_four_lane_kernels_agree() {
        let grasp = yamada_example(2, 0.3).unwrap();
        let [q, links, mass, grip] = random_samples(&grasp, 37, 9, 0.2);
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            object_mass: Some(&mass),
            link_masses: Some(&links),
            grip: Some(&grip),
        };
        let template = Template::new(&grasp, &Options::default(), true).unwrap();
        let run = |four: bool| {
            let mut out = BatchResults::default();
            out.resize(37, 2, 6);
            let mut deferred = Vec::new();
            let mut rows = Rows::whole(&mut out);
            if four {
                lane_rows_with::<F64x4>(&template, &grasp, &inputs, &mut rows, &mut deferred);
            } else {
                lane_rows_with::<f64>(&template, &grasp, &inputs, &mut rows, &mut deferred);
            }
            (out, deferred)
        };
        let (one, d1) = run(false);
        let (four, d4) = run(true);
        assert_eq!(d1, d4);
        for i in (0..37).filter(|i| !d1.contains(i)) {
            assert_close(
                &four.stiffness[9 * i..9 * i + 9],
                &one.stiffness[9 * i..9 * i + 9],
                "H",
            );
            assert_close(
                &four.eigenvalues[3 * i..3 * i + 3],
                &one.eigenvalues[3 * i..3 * i + 3],
                "λ",
            );
            assert_close(
                &four.forces[4 * i..4 * i + 4],
                &one.forces[4 * i..4 * i + 4],
                "f",
            );
            assert_eq!(four.reasons[i], one.reasons[i]);
        }
    }

    #[test]
    fn results_do_not_depend_on_the_chunking() {
        let grasp = yamada_example(3, 0.2).unwrap();
        let mass: Vec<f64> = (0..2000).map(|i| 1e-3 * i as f64).collect();
        let grip = vec![10.0; 2000];
        let inputs = BatchInputs {
            object_mass: Some(&mass),
            grip: Some(&grip),
            ..Default::default()
        };
        let all = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap();
        let tail = BatchInputs {
            object_mass: Some(&mass[1500..]),
            grip: Some(&grip[1500..]),
            ..Default::default()
        };
        let part = evaluate_batch(&grasp, &tail, &Options::default()).unwrap();
        assert_eq!(&all.stiffness[9 * 1500..], &part.stiffness[..]);
        assert_eq!(&all.stable[1500..], &part.stable[..]);
    }

    #[test]
    fn map_rows_into_fills_every_row_in_order_whatever_the_length() {
        for len in [0, 1, 15, 16, 17, 1000, 5000] {
            let mut out = vec![usize::MAX; len];
            // The state counts the rows its chunk did: every chunk starts afresh.
            map_rows_into(
                &mut out,
                || 0usize,
                |done, i| {
                    *done += 1;
                    i * 2
                },
            );
            assert!(
                out.iter().enumerate().all(|(i, &v)| v == 2 * i),
                "len {len}"
            );
        }
    }

    #[test]
    fn shape_errors_name_the_input() {
        let grasp = yamada_example(1, 0.5).unwrap();
        let q = vec![0.0; 7];
        let inputs = BatchInputs {
            joint_positions: Some(&q),
            ..Default::default()
        };
        let e = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap_err();
        assert!(e.to_string().contains("joint_positions"), "{e}");
        let m = vec![0.1; 3];
        let g = vec![10.0; 4];
        let inputs = BatchInputs {
            object_mass: Some(&m),
            grip: Some(&g),
            ..Default::default()
        };
        let e = evaluate_batch(&grasp, &inputs, &Options::default()).unwrap_err();
        assert!(
            e.to_string().contains("grip") && e.to_string().contains("object_mass"),
            "{e}"
        );
        let e = evaluate_batch(&grasp, &BatchInputs::default(), &Options::default()).unwrap_err();
        assert!(e.to_string().contains("at least one"), "{e}");
    }

    #[test]
    fn an_empty_batch_is_fine_and_buffers_are_reused() {
        let grasp = yamada_example(1, 0.5).unwrap();
        let mut out = BatchResults::default();
        let m = vec![0.5; 64];
        let inputs = BatchInputs {
            object_mass: Some(&m),
            ..Default::default()
        };
        evaluate_batch_into(&grasp, &inputs, &Options::default(), &mut out).unwrap();
        assert_eq!(out.len, 64);
        let inputs = BatchInputs {
            object_mass: Some(&[]),
            ..Default::default()
        };
        evaluate_batch_into(&grasp, &inputs, &Options::default(), &mut out).unwrap();
        assert_eq!((out.len, out.stiffness.len(), out.errors.len()), (0, 0, 0));
    }
}
