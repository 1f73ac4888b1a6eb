//! The command line: subcommands, their arguments and their help texts.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use graspstab_core::Terms;

use crate::commands::sweep::VarySpec;

const MAIN_AFTER_HELP: &str = "\
Grasp files are TOML (docs/grasp-files.md): format 1 (planar) for every command, format 2
(spatial, `format = 2`) for `eval` and `check`; the other commands answer a format 2 file
with \"not yet for format 2\" (exit code 1). Units are SI.

Exit codes: 0 success (an unstable grasp is a result: `stable` is data), 1 invalid input
(the error says file:line:column: key: reason), 2 wrong command-line usage.

Examples:
  graspstab eval examples/yamada-example-1.toml --pretty
  graspstab check examples/yamada-example-1.toml
  graspstab sweep examples/yamada-example-1.toml --vary object.mass=0:1:101 > mass.csv
  graspstab boundary examples/yamada-example-3.toml --vary object.mass=0:2:65
  graspstab verify examples/three-finger-prismatic.toml
  graspstab forces examples/constant-force-planar-squeeze.toml
  graspstab draw examples/yamada-example-1.toml -o grasp.svg --stiffness
  graspstab export mjcf examples/yamada-example-2.toml -o grasp.xml
  graspstab place examples/yamada-example-1-stadium.toml -o explicit.toml
  graspstab optimize examples/yamada-example-1.toml --pretty
  graspstab embed examples/yamada-example-1.toml -o example-1-3d.toml";

/// Static stability of planar grasps held by spring-loaded fingers (Yamada et al. 2015).
#[derive(Debug, Parser)]
#[command(name = "graspstab", version, after_help = MAIN_AFTER_HELP)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Analyse grasp files and print the results as JSON.
    Eval(EvalArgs),
    /// Validate a grasp file and print what it describes, with warnings, for humans.
    Check(CheckArgs),
    /// Vary file parameters over a grid and print one result row per grid point.
    Sweep(SweepArgs),
    /// Find where the grasp turns unstable (or invalid) as one file parameter varies.
    Boundary(BoundaryArgs),
    /// Compare the closed forms with the exact-energy verifier on a grasp file.
    Verify(VerifyArgs),
    /// Constant-force rotational stability (Svinin et al.) of a constant-force file, as JSON.
    Forces(ForcesArgs),
    /// Draw a grasp file as a picture (SVG, PNG or PDF).
    Draw(DrawArgs),
    /// Export a grasp file for a simulator (MuJoCo MJCF).
    Export(ExportArgs),
    /// The contact forces that make a grasp most stable (or the least squeeze with a margin).
    Optimize(OptimizeArgs),
    /// Solve the placed fingers of a grasp file and write the explicit file.
    Place(PlaceArgs),
    /// Search the placements of a grasp file's ranges for the most stable grasps.
    Plan(PlanArgs),
    /// Write the format 2 (spatial) file of a format 1 grasp file (the planar embedding).
    Embed(EmbedArgs),
}

const EMBED_AFTER_HELP: &str = "\
The planar embedding of docs/grasp-files.md (\"Format 2\"): poses (x, y, angle) become
xyz = [x, y, 0], rpy = [0, 0, angle]; revolute axes [0, 0, 1]; prismatic joints keep their
in-plane axis [1, 0, 0]; com, gravity and forces get a zero z; a round tip becomes a
sphere of the same radius with contact_direction (cos(theta_k + a), sin(theta_k + a), 0);
an explicit tip of curvature kappa_f > 0 a sphere of radius 1/kappa_f (a flat or concave
tip is an error); kappa_o becomes object_curvature = [kappa_o, k_z] along the in-plane
tangent. A balance file stays balance with the same grip (the spatial rule gives the same
forces). A 2-D shape is not embedded: its fingers are written as placed, and its size R as
`length` when the file gives none. The (x, y, theta_z) block of the spatial analysis of
OUT is the planar analysis of FILE; k_z (--kz, default kappa_o of each contact) is the
object's curvature across the plane, which only the out-of-plane directions see.

Examples:
  graspstab embed examples/yamada-example-1.toml
  graspstab embed examples/yamada-example-1.toml --kz 0 -o example-1-3d.toml";

/// Arguments of `graspstab embed`.
#[derive(Debug, Args)]
#[command(
    long_about = "Write the format 2 (spatial) grasp file of a format 1 grasp file: the same \
grasp in the plane z = 0 of space (the planar embedding).",
    after_help = EMBED_AFTER_HELP
)]
pub struct EmbedArgs {
    /// The format 1 grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The object's curvature across the plane k_z (1/m) at every contact; default: the
    /// in-plane curvature kappa_o of each contact.
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub kz: Option<f64>,
    /// Where to write the format 2 file; standard output when absent (or `-`).
    #[arg(short, long, value_name = "OUT.toml")]
    pub output: Option<PathBuf>,
}

const PLACE_AFTER_HELP: &str = "\
A finger with a `[finger.place]` table is placed on the object's outline (`[object.shape]`)
when the file is read: its joint positions (and its tip angle theta_k unless
`place.tip_angle` is given) are solved so that the fingertip touches the outline at
`place.at` with the normals opposed, from the file's joint positions as initial guesses
(the nearest posture). `place` writes the explicit file of that grasp: every placed
finger with its solved joint positions, theta_k as `contact_angle` and the outline's
curvature as `object_curvature`, without `[finger.place]`; the object pose and shape
kept, and `length` = the shape's size R when the file gives none. Numbers are written so
that they read back to the same values: OUT evaluates exactly like FILE, and so it does
with its `[object.shape]` table removed. A placement that cannot be solved is an error
naming the finger and the distance left (exit 1).

Examples:
  graspstab place examples/yamada-example-1-stadium.toml -o explicit.toml
  graspstab place examples/three-finger-ellipse.toml -o -";

/// Arguments of `graspstab place`.
#[derive(Debug, Args)]
#[command(
    long_about = "Solve the placed fingers of a grasp file (`[finger.place]`) and write the \
explicit file: `graspstab place FILE -o OUT.toml` writes joint positions, tip angles and \
object curvatures instead of placements.",
    after_help = PLACE_AFTER_HELP
)]
pub struct PlaceArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The explicit grasp file to write; `-` writes to standard output.
    #[arg(short, long, value_name = "OUT.toml")]
    pub output: PathBuf,
}

const PLAN_AFTER_HELP: &str = "\
A placed finger may give ranges instead of values: `at = { angle_deg = [-60.0, 60.0] }`,
`{ s = [0.0, 1.0] }` (an s range may end at 1.0, the point 0.0 again), `tip_angle_deg =
[20.0, 70.0]`, and `forces.grip = [2.0, 20.0]` (forces.mode = \"balance\"). The product
of the ranges (d dimensions) is sampled: a grid of n = floor(N^(1/d)) points per range
for d <= 2, else N points of a seeded Kronecker (R_d) low-discrepancy sequence
(N = --samples). Each candidate is placed from the file's guesses, checked (links vs
object, fingers vs each other), balanced with its grip, analysed; the first failure is its
rejection reason: unreachable, joint_limit (no touching posture within the joints'
limits), penetration, finger_collision, no_balancing_forces, not_analysable, torque (a
spring torque above its joint's torque_limit), outside_friction_cone (a rolling contact
outside the cone of its `friction`, else of --mu, default 0.5), unstable. Stable candidates are ranked (--rank:
margin = smallest eigenvalue of D H D, D = diag(1, 1, 1/L); finger_margin; epsilon =
Ferrari-Canny, cones linearised with contact.friction, 0 for sliding contacts, --mu for
rolling ones without friction; sigma_min of the grasp matrix; torque rows / L), and the
best are refined by a mesh adaptive direct search (a new orthonormal basis of poll
directions each iteration, so it follows ridges between rejections; it stops when its
step falls below 1e-6 of each range's width, `converged`, or after --refine evaluations;
0: none). The top grasps are at least --distinct D apart (default 0.05): the distance of
two grasps is the largest |difference| / width over the searched ranges (wrapped on a
whole loop). L = --length, else the file's `length`, else R of the shape.

Warnings (stderr, one line each; also in the JSON): a top grasp's searched keys at a
bound of their range (within 0.1 % of its width: a better grasp may lie outside), its
fragile contacts (kappa_o L > 10: kappa_o the object's curvature at the contact, L as
above), a refinement that did not converge.

Output (JSON on stdout, no timings): name, candidates, accepted, sampling {kind,
per_axis|seed}, length, rank, distinct, mu, parameters [{key, low, high}], rejected
{reason: count}, top [{rank, file, sample, values {key: value}, metrics {margin,
finger_margin, epsilon, sigma_min, finger_margins}, sampled (metrics before refinement),
gain, evaluations, converged, at_bounds [{key, bound: low|high, value}],
fragile_contacts [{finger, object_curvature, curvature_length}], analysis (the `eval`
report)}]. --out DIR writes rank-1.toml ... rank-K.toml: explicit
files (solved postures, explicit forces, `length` = L) that `graspstab eval` reproduces
exactly. Threads: RAYON_NUM_THREADS; results do not depend on it. A progress bar appears
on stderr when it is a terminal and the search takes long (--no-progress: never).

--picture OUT.svg|png|pdf (by the extension) draws the plan after the JSON is printed (the
JSON is the same with or without it): when exactly two of the searched parameters are
outline positions (or only two parameters are searched), a map of the ranking metric over
them (axes in degrees, perimeter fraction or N; a grid is drawn cell by cell, a Kronecker
sampling as a raster of about 4 candidates per cell or more, coarser while over 1 % of its
cells would be empty; each cell shows the best of its candidates over the other searched
parameters, else the most frequent rejection reason, hatched, named in the legend with its
count), the top grasps numbered where they are, with an arrow from the sampled candidate;
otherwise (e.g. three placed fingers) a histogram of the metric over the stable candidates
with the top grasps marked. Beside it, the drawings of the top three grasps (as
`graspstab draw`) and the list of the top.

Examples:
  graspstab plan examples/plan/yamada-example-1-plan.toml --top 3 --pretty
  graspstab plan examples/plan/yamada-example-1-plan.toml --samples 10000 --out best/
  graspstab plan examples/plan/yamada-example-1-plan.toml --picture plan.svg > plan.json";

/// What ranks the candidates of `graspstab plan`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RankArg {
    /// The stability margin (smallest eigenvalue of D H D).
    Margin,
    /// The smallest finger stability-condition margin.
    FingerMargin,
    /// The Ferrari-Canny epsilon.
    Epsilon,
    /// The smallest singular value of the grasp matrix.
    SigmaMin,
}

/// Arguments of `graspstab plan`.
#[derive(Debug, Args)]
#[command(
    long_about = "Sample the ranges of a grasp file's placed fingers (outline positions, tip \
angles) and grip, keep the stable grasps, rank and refine them, and print the best as JSON.",
    after_help = PLAN_AFTER_HELP
)]
pub struct PlanArgs {
    /// The grasp file (TOML) with ranges.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The most candidates to sample.
    #[arg(long, default_value_t = 4096, value_name = "N")]
    pub samples: usize,
    /// How many of the best grasps to report.
    #[arg(long, default_value_t = 5, value_name = "K")]
    pub top: usize,
    /// Write the best grasps as explicit files rank-1.toml ... rank-K.toml into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The seed of the Kronecker sequence's offset.
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// The length L (m, > 0) of the margins, epsilon and sigma_min.
    #[arg(long, value_name = "METRES", value_parser = parse_length)]
    pub length: Option<f64>,
    /// Friction coefficient of rolling contacts without `friction`: candidates outside
    /// its cone are rejected (outside_friction_cone), and epsilon's cones use it.
    #[arg(long, default_value_t = graspstab_core::model::DEFAULT_FRICTION, value_name = "MU")]
    pub mu: f64,
    /// What ranks the candidates.
    #[arg(long, value_enum, default_value_t = RankArg::Margin)]
    pub rank: RankArg,
    /// The most candidate evaluations of each refinement; it stops earlier once it has
    /// converged (0: no refinement).
    #[arg(long, default_value_t = graspstab_core::plan::PlanOptions::default().refine_evaluations, value_name = "EVALUATIONS")]
    pub refine: usize,
    /// Keep the top grasps at least D apart: D is a fraction of each searched range's
    /// width, the distance the largest |difference| / width over the searched keys.
    #[arg(long, default_value_t = graspstab_core::plan::PlanOptions::default().distinct, value_name = "D", value_parser = parse_distinct)]
    pub distinct: f64,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
    /// Also draw the plan: a map (two outline positions) or a histogram of the ranking
    /// metric, the rejections, the top grasps marked and the top three drawn. OUT.svg,
    /// OUT.png or OUT.pdf, by the extension; written after the JSON.
    #[arg(long, value_name = "OUT.svg|png|pdf")]
    pub picture: Option<PathBuf>,
    /// Font size of the picture's labels in pixels (with --picture).
    #[arg(long, default_value_t = 14, value_parser = clap::value_parser!(u32).range(8..=32))]
    pub font_size: u32,
    /// Never show a progress bar.
    #[arg(long)]
    pub no_progress: bool,
}

const OPTIMIZE_AFTER_HELP: &str = "\
The configuration of FILE is kept (explicit or balance forces alike); only the contact
forces vary. Maximised: the stability margin, the smallest eigenvalue of D H D with
D = diag(1, 1, 1/L), in N/m (L: --length, else the file's `length`, else the largest
distance from the object frame to a contact). Constraints: object equilibrium under
gravity, sliding contacts without tangential force, f_min <= -f_x <= f_max at every finger,
|f_y| <= mu * (-f_x) at rolling contacts (mu = `contact.friction`, else --mu, default 0.5;
--mu inf: no cone where the file gives no friction), |joint torque| <=
`torque_limit` where given, and every finger's stability condition. The margin cannot be
unbounded (the forces are bounded by f_max). --min-grip MARGIN instead minimises the total
normal force with a margin >= MARGIN; when the least squeeze already has it, that is the
answer (`least_squeeze`: true).

Output (JSON): `forces` (one [f_x, f_y] per finger, file order, the contact.force
convention), `margin` (N/m, by the analysis at these forces), `solver_margin`, `length`,
`total_normal_force`, `active` (the constraints holding with equality: code, finger,
joint, side, message), `file_margin` (the file's own forces; null if they cannot be
analysed), `least_squeeze`, `f_min`, `f_max`, `friction` ({mu, fingers: [{finger, mu,
from: file|assumed|sliding}]}: the mu used, null for none), `binding` (per finger on a force
bound: {finger, bound: min_force|max_force|friction_cone}) and `bounds_decide` (a sentence
when every finger is on a bound, e.g. all at f_min: the margin rises as the squeeze falls,
your f_min decides; else null; also printed on stderr), `objective`, `solver` ({status,
iterations}) and `analysis` (the `eval` report at these forces). No feasible forces: exit
1 with the binding constraint named (e.g. `torque limit of finger-2 joint 1`, or the
friction cones with the weight and the normal force they would need).

Examples:
  graspstab optimize examples/yamada-example-1.toml --pretty
  graspstab optimize examples/three-finger-prismatic.toml --fmin 0.5 --fmax 20
  graspstab optimize examples/three-finger-prismatic.toml --min-grip 851
  graspstab optimize examples/yamada-example-1.toml --mu 1.0
  graspstab optimize examples/yamada-example-1.toml --write optimal.toml";

/// Arguments of `graspstab optimize`.
#[derive(Debug, Args)]
#[command(
    long_about = "Find the contact forces that maximise the grasp's stability margin (a \
semidefinite program solved by an interior-point conic solver), or with --min-grip the \
least total squeeze that reaches a margin, and print them with their analysis as JSON.",
    after_help = OPTIMIZE_AFTER_HELP
)]
pub struct OptimizeArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Least normal force -f_x of every finger (N).
    #[arg(long, value_name = "N", default_value_t = graspstab_core::optimize::DEFAULT_F_MIN)]
    pub fmin: f64,
    /// Largest normal force -f_x of every finger (N).
    #[arg(long, value_name = "N", default_value_t = graspstab_core::optimize::DEFAULT_F_MAX)]
    pub fmax: f64,
    /// Minimise the total normal force subject to a margin >= MARGIN (N/m).
    #[arg(long, value_name = "MARGIN", allow_negative_numbers = true)]
    pub min_grip: Option<f64>,
    /// The length L of the margin (m).
    #[arg(long, value_name = "L")]
    pub length: Option<f64>,
    /// Friction coefficient of rolling contacts without `friction` (>= 0; `inf`: no
    /// cone there, the paper's contact that never slips).
    #[arg(long, value_name = "MU", default_value_t = graspstab_core::model::DEFAULT_FRICTION)]
    pub mu: f64,
    /// Also write the grasp file with the optimal forces (explicit) to OUT.
    #[arg(long, value_name = "OUT")]
    pub write: Option<PathBuf>,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
}

/// Which terms enter the grasp stiffness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TermsArg {
    /// The complete model: joint springs, link and object gravity, contact forces and
    /// curvatures.
    Full,
    /// Joint springs and kinematics only, no force- or gravity-dependent terms (the
    /// springs-in-series model of SynGrasp-like tools, for comparison).
    Structural,
}

impl From<TermsArg> for Terms {
    fn from(t: TermsArg) -> Self {
        match t {
            TermsArg::Full => Terms::Full,
            TermsArg::Structural => Terms::Structural,
        }
    }
}

const EVAL_AFTER_HELP: &str = "\
Output (docs/grasp-files.md): `report_format`, `wrench` G and `stiffness` H in the
object frame (eq 40), `eigenvalues` ascending with `eigenvectors[i]` belonging to
`eigenvalues[i]`, `length` L and `scaled_eigenvalues` (of D H D, D = diag(1, 1, 1/L), all
in N/m: the verdict's positivity test is on these), `stable` and `reasons`, `why` (the
smallest scaled eigenvalue split by finger and by term: joint springs, link gravity,
contact force, contact curvature, object gravity), `units`, the object's own terms, and per finger `force`, `joint_torques` (eq 41),
`stability_condition` (1x1 rolling, 2x2 sliding), `wrench`, `stiffness` and more.
One file: its JSON object; if it is invalid, nothing on stdout, the error on stderr,
exit code 1. Several files: one JSON array in argument order with an element per file:
its report with a `file` key added, or, for a file that cannot be read or analysed,
{\"file\": ..., \"error\": {\"line\", \"column\", \"key\", \"reason\", \"message\"}} in its place;
each error is also printed on stderr and the exit code is 1 when any file failed.
A constant-force file (docs/constant-force.md) is refused as `check` refuses it (exit
code 1, the error says to use `graspstab forces`). An unstable grasp exits 0: `stable` is false and `reasons` says why. Files larger than
16 MiB, or with more than 64 fingers or 64 joints in a finger, are refused.

A format 2 (spatial) file gives the spatial report (docs/grasp-files.md, \"Format 2\"):
`format` 2, `chart`, 6-vectors (x, y, z, theta_x, theta_y, theta_z) and 6x6 matrices,
`free_dimension`, `feasible_basis`, `blocked_directions` and `neutral_directions` (named,
e.g. the rotation about the line through two contacts; D = diag(1, 1, 1, 1/L, 1/L, 1/L)),
the reason `neutral_direction`, `warnings`, and `why` with the rolling term per finger.
--sensitivity is not yet for format 2 (an error); --terms and --length apply.

Examples:
  graspstab eval examples/yamada-example-1.toml --pretty
  graspstab eval examples/yamada-example-*.toml > all.json
  graspstab eval --sensitivity grasp.toml
  graspstab eval --terms structural grasp.toml
  graspstab eval --length 0.05 grasp.toml     # the margin for a 5 cm lever arm
  graspstab eval examples/spatial/ellipsoid-three-finger.toml --pretty
  cat grasp.toml | graspstab eval -";

/// Arguments of `graspstab eval`.
#[derive(Debug, Args)]
#[command(
    long_about = "Analyse grasp files and print, as JSON on stdout, the grasp wrench and \
stiffness, their eigen-decomposition, the per-finger results and the stability verdict.",
    after_help = EVAL_AFTER_HELP
)]
pub struct EvalArgs {
    /// Grasp files (TOML); `-` reads one from standard input.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Add the `sensitivity` key: dH/d(curvatures) per finger (eqs 28, 36), the
    /// rolling-minus-sliding difference (eq 37), dH/d(object mass) and dH/d(link masses).
    #[arg(long)]
    pub sensitivity: bool,
    /// Which terms enter the stiffness.
    #[arg(long, value_enum, default_value_t = TermsArg::Full)]
    pub terms: TermsArg,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
    /// The length L (m, > 0) of the unit-free margin: the scaled eigenvalues are those of
    /// D H D, D = diag(1, 1, 1/L). Overrides the file's `length`; default: the largest
    /// distance from the object-frame origin to a contact point.
    #[arg(long, value_name = "METRES", value_parser = parse_length)]
    pub length: Option<f64>,
}

const BOUNDARY_AFTER_HELP: &str = "\
KEY is any key `graspstab sweep` takes (`object.mass`, `forces.grip`,
`finger[*].joint[2].position`, ...). --length L sets the margin's length as for `eval`.
The interval FROM..TO is first sampled at SAMPLES
evenly spaced values (both ends included, SAMPLES >= 2); every change of the verdict
between neighbouring samples is then narrowed by bisection to a bracket of --tolerance
times the interval's width. The verdict has three states: stable, unstable, and invalid
(a value the grasp cannot take, e.g. a negative mass or a singular finger). Changes
closer together than the sample spacing can be missed: raise SAMPLES.

Output (JSON): `key`, `lower`, `upper`, the states `at_lower` and `at_upper`, and
`boundaries` in increasing value, each with `value` (the middle of its bracket), and
`below` and `above`: the value, state, eigenvalues of H and reasons (codes and messages)
just below and just above it. At a boundary caused by H the smallest scaled eigenvalue
crosses the verdict's threshold (1e-12 times the largest; see `eval`). In balance mode the
forces are solved again at every value. An interval with no change gives `boundaries: []`
and exits 0.

Examples:
  graspstab boundary examples/yamada-example-1.toml --vary object.mass=0:0.01:65
  graspstab boundary examples/yamada-example-3.toml --vary object.mass=0:2:65 --pretty
  graspstab boundary ex1.toml --vary forces.grip=1:20:39 --tolerance 1e-6";

/// Arguments of `graspstab boundary`.
#[derive(Debug, Args)]
#[command(
    long_about = "Find the values of one grasp-file parameter at which the grasp changes \
from stable to unstable or invalid (the heaviest object it holds, the least grip that holds \
it, the joint range over which it is stable), located by bisection and printed as JSON.",
    after_help = BOUNDARY_AFTER_HELP
)]
pub struct BoundaryArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The parameter, its interval and the number of first samples: KEY=FROM:TO:SAMPLES.
    #[arg(long = "vary", value_name = "KEY=FROM:TO:SAMPLES", value_parser = VarySpec::parse_interval)]
    pub vary: VarySpec,
    /// Width of the final bracket of each boundary, relative to TO - FROM.
    #[arg(long, value_name = "REL", default_value = "1e-12")]
    pub tolerance: f64,
    /// Which terms enter the stiffness.
    #[arg(long, value_enum, default_value_t = TermsArg::Full)]
    pub terms: TermsArg,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
    /// The length L (m, > 0) of the unit-free margin: the scaled eigenvalues are those of
    /// D H D, D = diag(1, 1, 1/L). Overrides the file's `length`; default: the largest
    /// distance from the object-frame origin to a contact point.
    #[arg(long, value_name = "METRES", value_parser = parse_length)]
    pub length: Option<f64>,
}

const CHECK_AFTER_HELP: &str = "\
Prints the object pose used (and whether it was defaulted to the contact centroid), each
contact point in the base and in the object frame, the contact forces (solved by
forces.mode = \"balance\" or given), the equilibrium residual, the verdict, and warnings:
a finger near a kinematic singularity, a friction cone violated (when contact.friction
is given), a finger that does not press. After the verdict, why: the margin (smallest
scaled eigenvalue, N/m) split into each finger's joint springs, link gravity, contact
force and contact curvature terms and the object's gravity. Warnings do not change the
exit code; an invalid file exits 1 with file:line:column: key: reason. A file that reads
but whose grasp cannot be analysed (e.g. a singular finger, or forces that cannot be
solved) still prints what it describes (contact points, normals, the forces when they
were solved), then the error.

A format 2 (spatial) file: the same in 3-D (contact points and normals, where each
contact meets the object's solid, 3-component forces, the friction each rolling contact
needs, sqrt(f_y^2 + f_z^2)/(-f_x), warned above 1 without `friction`), then the feasible
and blocked directions and the neutral directions in words (\"rotation about the line
through the contacts of right and left\"), the scaled eigenvalues, the margin, the
verdict and why (with each finger's rolling term).

Examples:
  graspstab check examples/yamada-example-1.toml
  graspstab check examples/spatial/sphere-pinch.toml
  graspstab check --singularity-threshold 0.05 grasp.toml
  graspstab check --length 0.05 grasp.toml";

/// Arguments of `graspstab check`.
#[derive(Debug, Args)]
#[command(
    long_about = "Validate a grasp file and print, for a human reader, what it describes: \
contact points, object pose, forces, equilibrium residual and warnings.",
    after_help = CHECK_AFTER_HELP
)]
pub struct CheckArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Warn when a finger Jacobian's smallest singular value, relative to its largest
    /// (translational rows divided by the finger's length), is below this.
    #[arg(long, value_name = "RATIO", default_value_t = 0.02)]
    pub singularity_threshold: f64,
    /// The length L (m, > 0) of the unit-free margin: the scaled eigenvalues are those of
    /// D H D, D = diag(1, 1, 1/L). Overrides the file's `length`; default: the largest
    /// distance from the object-frame origin to a contact point.
    #[arg(long, value_name = "METRES", value_parser = parse_length)]
    pub length: Option<f64>,
}

/// Output format of `graspstab sweep`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SweepFormat {
    /// One header line, then one line per grid point.
    Csv,
    /// One JSON object with `parameters` and `rows`.
    Json,
}

const SWEEP_AFTER_HELP: &str = "\
KEY is a key path of the grasp file: `object.mass`, `forces.grip`, `gravity[1]`,
`finger[1].joint[2].position`, `finger[2].contact.object_curvature`,
`finger[1].tip.radius`, `finger[1].stiffness[0][1]`, ... Fingers and joints count from 1,
array elements from 0, and `*` means all: `finger[*].joint[*].mass` sets every link mass.
FROM:TO:STEPS gives STEPS evenly spaced values from FROM to TO, both included (STEPS = 1
means FROM alone, which then must equal TO). Several --vary make the cartesian product;
the last one varies fastest. In balance mode the forces are solved again at every point.

Each CSV row: the parameter values, the margin `scaled_eigenvalue_1..3` (of D H D, N/m,
ascending: the verdict tests these), `stable`, `reasons` (codes, `;`-separated),
`equilibrium`, the eigenvalues of H ascending, `length` L, per finger the contact force,
the joint torques, the eigenvalues of the stability condition and whether the finger is
stable, `error`, and per finger `presses` and, for a contact with a friction coefficient,
`friction_ratio` |f_y|/(-f_x) and `inside_friction_cone`. JSON rows have the same values
by name.
A grid point where the grasp is invalid (e.g. a singular finger) gives a row with the
`error` column set; the exit code is 1 only when no point at all could be evaluated.
The grid points are evaluated on all cores (RAYON_NUM_THREADS=N limits them); the rows
come out in grid order whatever the thread count. A progress bar appears on stderr when
it is a terminal and the sweep takes long.
--plot OUT.svg (one --vary, at least 2 steps; .png and .pdf too, by the extension) draws
the panels of Figs 3c-h against the parameter, with the zero line and the stability
boundary marked, and grid points that could not be evaluated hatched (the legend names
their reason); the rows are still printed on stdout.

Examples:
  graspstab sweep examples/yamada-example-1.toml --vary object.mass=0:1:101
  graspstab sweep ex1.toml --vary 'finger[*].joint[*].mass=0:0.08:9' --format json
  graspstab sweep ex1.toml --vary object.mass=0:1:100 --vary forces.grip=1:20:100
  graspstab sweep ex1.toml --vary object.mass=0:1:51 --plot mass.svg > /dev/null";

/// Arguments of `graspstab sweep`.
#[derive(Debug, Args)]
#[command(
    long_about = "A parameter study like Figures 3-8 of Yamada et al. 2015: vary keys of \
a grasp file over a grid and print the stability results of every grid point as CSV or JSON.",
    after_help = SWEEP_AFTER_HELP
)]
pub struct SweepArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// A parameter and its values: KEY=FROM:TO:STEPS (repeat for a grid).
    #[arg(long = "vary", value_name = "KEY=FROM:TO:STEPS", required = true)]
    pub vary: Vec<VarySpec>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = SweepFormat::Csv)]
    pub format: SweepFormat,
    /// Which terms enter the stiffness.
    #[arg(long, value_enum, default_value_t = TermsArg::Full)]
    pub terms: TermsArg,
    /// Never show a progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// Also draw the results against the parameter (one --vary only, at least 2 steps):
    /// contact forces, joint torques, finger conditions and each eigenvalue, as Figs
    /// 3c-h. OUT.svg, OUT.png or OUT.pdf, by the extension.
    #[arg(long, value_name = "OUT.svg|png|pdf")]
    pub plot: Option<PathBuf>,
    /// The length L (m, > 0) of the unit-free margin: the scaled eigenvalues are those of
    /// D H D, D = diag(1, 1, 1/L). Overrides the file's `length`; default: the largest
    /// distance from the object-frame origin to a contact point.
    #[arg(long, value_name = "METRES", value_parser = parse_length)]
    pub length: Option<f64>,
    /// Font size of the plot's labels in pixels (with --plot).
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(6..=72))]
    pub font_size: u32,
}

/// Output format of `graspstab verify`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum VerifyFormat {
    /// A side-by-side table and a summary.
    Text,
    /// The comparison as JSON (`entries`, `largest_relative_diff`, `agrees`, ...).
    Json,
}

const VERIFY_AFTER_HELP: &str = "\
Every entry of G, H, the eigenvalues of H, and per finger G_k, H_k, the joint torques,
the spring preload, the gravity torque, the Jacobian and (three joints) the stability
condition, computed twice: by the closed forms of the analysis and by the exact-energy
verifier, which differentiates the nonlinear potential energy of the grasp numerically
(closure of eq 12 solved by Newton, Richardson-extrapolated central differences) and uses
none of the paper's derivative formulas. Differences are relative to the largest entry of
the same matrix or vector (G: to the largest finger wrench), as the reference vectors'
tolerance. The verifier is accurate to about 1e-12; the exit code is 0 either way (an
invalid file exits 1).

Examples:
  graspstab verify examples/yamada-example-1.toml
  graspstab verify --tolerance 1e-6 --format json grasp.toml";

/// Arguments of `graspstab verify`.
#[derive(Debug, Args)]
#[command(
    long_about = "Compare the closed-form analysis of a grasp file with the exact-energy \
verifier, entry by entry, side by side, and print the largest difference.",
    after_help = VERIFY_AFTER_HELP
)]
pub struct VerifyArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Relative difference up to which the two are said to agree.
    #[arg(long, value_name = "REL", default_value_t = 1e-9)]
    pub tolerance: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = VerifyFormat::Text)]
    pub format: VerifyFormat,
    /// Also list entries that are exactly zero in both (text format).
    #[arg(long)]
    pub all: bool,
    /// Indent the JSON (json format).
    #[arg(long)]
    pub pretty: bool,
}

const FORCES_AFTER_HELP: &str = "\
The file (docs/constant-force.md) gives contact points from the centre of mass and either
the contact forces on the body or the virtual-spring internal-force parameters alpha,
with mass and gravity, in 2D or 3D. The JSON has the stiffness K (eqs 5, 6), its
eigenvalues, the decomposition f = f_G + f_I (eqs 8-13), alpha (eq 14), K_G, K_I, gamma and
the verdict of conditions (22), (27), (33).

Examples:
  graspstab forces examples/constant-force-planar-squeeze.toml --pretty
  graspstab forces examples/constant-force-spatial-tripod.toml";

/// Arguments of `graspstab forces`.
#[derive(Debug, Args)]
#[command(
    long_about = "Analyse a constant-force file: the rotational stability of a rigid body \
under constant contact forces (Svinin, Kaneko, Tsuji), printed as JSON.",
    after_help = FORCES_AFTER_HELP
)]
pub struct ForcesArgs {
    /// The constant-force file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
}

const DRAW_AFTER_HELP: &str = "\
The picture (metres, base frame, equal scales): the palm and finger bases, each finger's
links and joints (revolute joints as circles, prismatic ones as sliders), the fingertip
arcs with their radius, the object surface near each contact (an arc of curvature
kappa_o, a line when flat), the contact frames, the contact forces on the object (arrows
to scale, with a legend), the centre of mass and gravity. With --stiffness: the
translational stiffness ellipse of H and its eigen-directions, unstable directions in red.
A file whose grasp cannot be analysed (e.g. a singular finger) is still drawn, without
the verdict, and the error is printed on stderr; --stiffness then fails (exit 1).
When the object is small in the picture, a zoom inset shows it magnified (the object, the
contacts with their frames, forces and labels, the centre of mass and gravity, with a scale
bar): --zoom auto draws it when it magnifies at least 2 times, --zoom on always, --zoom off
never.
The extension of -o chooses the format: .svg, .png (twice the pixel size, for print) or
.pdf (vector, one point per pixel); `-o -` writes SVG to standard output.

Examples:
  graspstab draw examples/yamada-example-1.toml -o grasp.svg
  graspstab draw examples/yamada-example-1.toml -o grasp.pdf --stiffness --font-size 20
  graspstab draw examples/yamada-example-1.toml -o grasp.png --zoom on
  graspstab draw examples/three-finger-prismatic.toml -o - --stiffness > grasp.svg";

/// Arguments of `graspstab draw`.
#[derive(Debug, Args)]
#[command(
    long_about = "Draw a grasp file as a picture (SVG, PNG or PDF, by the extension of -o): \
mechanism, object, contact frames and forces, centre of mass and gravity, and optionally the \
stiffness ellipse.",
    after_help = DRAW_AFTER_HELP
)]
pub struct DrawArgs {
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The picture to write: OUT.svg, OUT.png or OUT.pdf (by the extension); `-` writes
    /// SVG to standard output.
    #[arg(short, long, value_name = "OUT.svg|png|pdf")]
    pub output: PathBuf,
    /// Draw the translational stiffness ellipse and the eigen-directions of H.
    #[arg(long)]
    pub stiffness: bool,
    /// Picture width in pixels (a 330 px legend included).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(530..=20000))]
    pub width: u32,
    /// Picture height in pixels.
    #[arg(long, default_value_t = 680, value_parser = clap::value_parser!(u32).range(200..=20000))]
    pub height: u32,
    /// Metres of force arrow per newton (default: the largest force drawn 0.6 times the
    /// largest contact distance from the object frame).
    #[arg(long, value_name = "M_PER_N", value_parser = positive_number)]
    pub force_scale: Option<f64>,
    /// Title (default: the grasp name and the verdict).
    #[arg(long)]
    pub title: Option<String>,
    /// No text labels in the picture (the legend stays).
    #[arg(long)]
    pub no_labels: bool,
    /// Font size of labels and legend in pixels (the title is 1.3 times larger).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(6..=72))]
    pub font_size: u32,
    /// The zoom inset around the object: auto (drawn when it magnifies the object region
    /// at least 2 times), on or off.
    #[arg(long, value_name = "auto|on|off", default_value = "auto", value_parser = parse_zoom)]
    pub zoom: graspstab_core::draw::Zoom,
}

fn parse_zoom(s: &str) -> Result<graspstab_core::draw::Zoom, String> {
    s.parse()
}

/// A finite number > 0.
const EXPORT_AFTER_HELP: &str = "\
The MuJoCo model (docs/mujoco.md) is planar in MuJoCo's x-z plane (grasp y = MuJoCo z,
gravity along -z), hinges turn about (0, -1, 0) so positive angles are counter-clockwise
as in the file, and qpos = 0 is the file's configuration, in equilibrium: the joint
springs give the analysis's joint torques (eq 41). The object is the body `object` with
the joints object_x, object_y, object_zeta, whose qpos is the displacement (x_o, y_o,
zeta_o) of the analysis, so the model's static stiffness is H. Rolling contacts stick
(friction with noslip iterations; mu = `contact.friction`, else --mu, default 0.5; a
contact whose force needs more is an error), sliding contacts are frictionless (condim 1); the
contacts' solref is a direct stiffness and damping (negative values).
Masses and inertias: the file's `object.inertia` and `joint.inertia` (kg m^2 about the
centre of mass), else a uniform disc for the object and a uniform rod per link.
With an object outline ([object.shape]) the object is that outline (cylinders, an
ellipsoid, boxes, or convex mesh pieces within 1e-3 R of it), and at each contact a local
patch with the contact's curvature is what meets the fingertip (explicit pairs; a concave
patch becomes its tangent plane). Each pair's margin is the contact's equilibrium depth,
so the contacts carry the file's forces at qpos = 0. A concave fingertip, a concave object
patch without an outline, and a grasp out of equilibrium are errors (exit 1); an option
value that is not a finite number > 0 (>= 0 for --damping) is wrong usage (exit 2).

Watch it: python -m mujoco.viewer --mjcf=grasp.xml (double-click the object, then
Ctrl + right-drag to push it).

Examples:
  graspstab export mjcf examples/yamada-example-2.toml -o grasp.xml
  graspstab export mjcf examples/yamada-example-1.toml -o - --damping 1.0
  graspstab export mjcf grasp.toml -o grasp.xml --contact-stiffness 4e7";

/// Arguments of `graspstab export`.
#[derive(Debug, Args)]
#[command(
    long_about = "Export a grasp file as a simulator model: `graspstab export mjcf FILE -o \
OUT.xml` writes a MuJoCo model that starts in the file's equilibrium.",
    after_help = EXPORT_AFTER_HELP
)]
pub struct ExportArgs {
    /// The format to write (only `mjcf`, MuJoCo's XML, for now).
    #[arg(value_enum, value_name = "FORMAT")]
    pub format: ExportFormat,
    /// The grasp file (TOML); `-` reads it from standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The model file to write; `-` writes to standard output.
    #[arg(short, long, value_name = "OUT.xml")]
    pub output: PathBuf,
    /// Joint damping as a fraction of each joint spring's critical damping (default 0.5).
    #[arg(long, value_name = "RATIO", value_parser = non_negative_number)]
    pub damping: Option<f64>,
    /// The contacts' direct stiffness K of solref = (-K, -B), per unit effective mass in
    /// 1/s^2 (default 1e7).
    #[arg(long, value_name = "K", value_parser = positive_number)]
    pub contact_stiffness: Option<f64>,
    /// Simulation time step in seconds (default 0.2/sqrt(K): 6.3e-5 s at K = 1e7).
    #[arg(long, value_name = "SECONDS", value_parser = positive_number)]
    pub timestep: Option<f64>,
    /// Friction coefficient of rolling contacts without `friction` (default 0.5).
    #[arg(long, value_name = "MU", value_parser = non_negative_number)]
    pub mu: Option<f64>,
}

/// The export formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// MuJoCo's MJCF XML.
    Mjcf,
}

fn non_negative_number(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("'{s}' is not a non-negative number")),
    }
}

fn positive_number(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("'{s}' is not a positive number")),
    }
}

/// A `--length` value: a finite number > 0 (metres).
/// `--distinct D` of `graspstab plan`: a fraction of each range's width in [0, 1].
fn parse_distinct(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(d) if (0.0..=1.0).contains(&d) => Ok(d),
        Ok(d) => Err(format!(
            "the distance must be a fraction of each range's width in [0, 1], got {d}"
        )),
        Err(e) => Err(format!("not a number: {e}")),
    }
}

fn parse_length(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(l) if l > 0.0 && l.is_finite() => Ok(l),
        Ok(l) => Err(format!(
            "the length must be a finite number > 0 (metres), got {l}"
        )),
        Err(e) => Err(format!("not a number: {e}")),
    }
}
