//! `graspstab check FILE`: what the file describes, for a human reader, with warnings; a
//! format 2 (spatial) file gets the summary of `crate::spatial`.

use std::fmt::Write as _;
use std::io::Write as _;

use graspstab_core::analysis::advice::{Advice, REQUIRED_FRICTION_WARNING};
use graspstab_core::file::{parse_str_partial, FileError, ForcesMode, GraspFile};
use graspstab_core::placement::geometry::outline_contact;
use graspstab_core::placement::outline::OutlineAt;
use graspstab_core::report::{FingerReport, GraspReport};
use graspstab_core::se2::Pose;
use graspstab_core::{GraspAnalysis, Options};
use nalgebra::Vector2;

use crate::cli::CheckArgs;
use crate::error::{file_error, CliError};
use crate::input::{analyse_file_with, is_format_2, read_text, why_of};
use crate::output::stdout;
use crate::singularity::jacobian_singular_ratio;
use crate::text::{list, num};

/// Runs `graspstab check`: validates and analyses the file, prints the summary. A file
/// whose keys read but whose grasp cannot be analysed (a singular finger, forces that
/// cannot be solved, ...) prints what it describes (contact points, frames, the forces
/// where they could be solved) and then fails with the error (exit 1).
pub fn run(args: &CheckArgs) -> Result<(), CliError> {
    if !(args.singularity_threshold >= 0.0 && args.singularity_threshold <= 1.0) {
        return Err(CliError::Usage(format!(
            "--singularity-threshold must be between 0 and 1 (got {})",
            args.singularity_threshold
        )));
    }
    let (text, origin) = read_text(&args.file)?;
    if is_format_2(&text) {
        return run_spatial(&text, &origin, args);
    }
    let partial = parse_str_partial(&text, &origin)?;
    let file = &partial.file;
    let options = Options {
        length: args.length,
        ..Options::default()
    };
    let failure = match partial.error {
        Some(e) => Err(e),
        None => analyse_file_with(file, &options),
    };
    let analysis = match failure {
        Ok(analysis) => analysis,
        Err(e) => {
            print(&geometry_only(file, partial.forces_solved))?;
            return Err(e.into());
        }
    };
    let why = why_of(file, &analysis, &options)?;
    let report = GraspReport::new(&file.grasp, &analysis, None).with_why(&file.grasp, &why);
    if let Some(bad) = crate::output::non_finite_paths(&report).first() {
        return Err(CliError::Input(vec![file_error(
            &file.origin,
            "",
            format!("the analysis gives a non-finite number at `{bad}`; the grasp is degenerate"),
        )]));
    }
    print(&summary(
        file,
        &analysis,
        &report,
        args.singularity_threshold,
    ))
}

/// `check` of a format 2 (spatial) file: its summary ([`crate::spatial::summary`]); a
/// file whose keys read but whose grasp cannot be analysed prints what it describes, then
/// fails with the error (exit 1), as for format 1.
fn run_spatial(text: &str, origin: &str, args: &CheckArgs) -> Result<(), CliError> {
    let file = graspstab_core::file::spatial::parse_str(text, origin)?;
    let options = Options {
        length: args.length,
        ..Options::default()
    };
    match crate::spatial::report_of(&file, &options) {
        Ok((analysis, report)) => print(&crate::spatial::summary(&file, &analysis, &report)),
        Err(e) => {
            print(&crate::spatial::geometry_only(&file))?;
            Err(e.into())
        }
    }
}

fn print(text: &str) -> Result<(), CliError> {
    let mut out = stdout();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// What the file describes when its grasp cannot be analysed: the header and each
/// finger's geometry and force, then a verdict line announcing the error (on stderr).
fn geometry_only(file: &GraspFile, forces_solved: bool) -> String {
    let mut s = String::new();
    header(&mut s, file);
    for (k, finger) in file.grasp.fingers.iter().enumerate() {
        let force = forces_solved.then_some((finger.contact.force, finger.contact.presses()));
        finger_geometry(&mut s, k, file, model_frames(file, k), force);
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "verdict: none, the grasp cannot be analysed (the error follows on stderr)"
    );
    s
}

/// The whole human-readable summary.
fn summary(
    file: &GraspFile,
    analysis: &GraspAnalysis,
    report: &GraspReport,
    threshold: f64,
) -> String {
    let mut s = String::new();
    // The file's own warnings first (e.g. per-joint stiffness overridden by a full matrix).
    let mut warnings: Vec<String> = file.warnings().iter().map(|w| w.to_string()).collect();
    header(&mut s, file);
    for (k, finger) in report.fingers.iter().enumerate() {
        let ratio = jacobian_singular_ratio(&file.grasp.fingers[k], &analysis.fingers[k].jacobian);
        finger_section(&mut s, k, finger, file, ratio);
        finger_warnings(&mut warnings, k, finger, ratio, threshold);
        torque_limit_warnings(&mut warnings, k, finger, &file.grasp.fingers[k]);
        joint_limit_warnings(&mut warnings, k, &file.grasp.fingers[k]);
    }
    // The plausibility warnings (unit slips, the friction a contact needs), at their keys.
    warnings.extend(located(&file.origin, &report.warnings, |key| {
        file.position(key)
    }));
    equilibrium_section(&mut s, report);
    warnings_section(&mut s, &warnings);
    s
}

/// The plausibility warnings `advice` of the file `origin`, each at its key's line and
/// column (`position`), as `check` prints them.
pub(crate) fn located(
    origin: &str,
    advice: &[Advice],
    position: impl Fn(&str) -> Option<(usize, usize)>,
) -> Vec<String> {
    advice
        .iter()
        .map(|w| {
            let pos = position(&w.key);
            FileError {
                file: origin.to_owned(),
                line: pos.map(|p| p.0),
                column: pos.map(|p| p.1),
                key: w.key.clone(),
                reason: w.message.clone(),
            }
            .to_string()
        })
        .collect()
}

/// The closing `warnings:` list (or `warnings: none`), after a blank line.
pub(crate) fn warnings_section(s: &mut String, warnings: &[String]) {
    let _ = writeln!(s);
    if warnings.is_empty() {
        let _ = writeln!(s, "warnings: none");
    } else {
        let _ = writeln!(s, "warnings:");
        for w in warnings {
            let _ = writeln!(s, "  - {w}");
        }
    }
}

/// How the file gives its contact forces, in words.
pub(crate) fn forces_words(forces: ForcesMode) -> String {
    match forces {
        ForcesMode::Explicit => "explicit (given in the file)".to_owned(),
        ForcesMode::Balance { grip } => {
            format!("balance (solved against gravity, grip {} N)", num(grip))
        }
    }
}

fn header(s: &mut String, file: &GraspFile) {
    let g = &file.grasp;
    let _ = writeln!(s, "file: {}", file.origin);
    if !g.name.is_empty() {
        let _ = writeln!(s, "name: {}", g.name);
    }
    let forces = forces_words(file.forces);
    let _ = writeln!(s, "fingers: {}    forces: {forces}", g.fingers.len());
    let _ = writeln!(
        s,
        "gravity: {} m/s^2 (base frame)",
        list(&[g.gravity.x, g.gravity.y])
    );
    let o = &g.object;
    let _ = writeln!(
        s,
        "object: mass {} kg, centre of mass {} m (object frame)",
        num(o.mass),
        list(&[o.com.x, o.com.y])
    );
    let p = o.pose.translation();
    let how = if file.pose_defaulted {
        "defaulted: centroid of the contact points, axes parallel to the base"
    } else {
        "from the file"
    };
    let size = p.norm();
    let _ = writeln!(
        s,
        "object pose used: x = {} m, y = {} m, angle = {} rad ({} deg)  [{how}]",
        num(tidy(p.x, size)),
        num(tidy(p.y, size)),
        num(o.pose.angle()),
        num(o.pose.angle().to_degrees())
    );
}

fn finger_section(s: &mut String, k: usize, f: &FingerReport, file: &GraspFile, ratio: f64) {
    let force = Vector2::new(f.force[0], f.force[1]);
    let frames = (f.contact_frame_base, f.object_contact_frame);
    finger_geometry(s, k, file, frames, Some((force, f.presses)));
    let _ = writeln!(
        s,
        "  joint torques tau_s   {} (N m or N)",
        list(&f.joint_torques)
    );
    let verdict = if f.stable { "holds" } else { "FAILS" };
    let _ = writeln!(
        s,
        "  stability condition   eigenvalues {} ({verdict})",
        list(&f.stability_condition_eigenvalues)
    );
    let _ = writeln!(
        s,
        "  Jacobian conditioning smallest/largest singular value {}",
        num(ratio)
    );
    let needs = match f.required_friction {
        Some(mu) => format!("needs mu >= {} (|f_y|/(-f_x))", num(mu)),
        None => "needs: undefined, the finger does not press".into(),
    };
    if let Some(fr) = &f.friction {
        let inside = if fr.inside_cone {
            "inside the cone"
        } else {
            "OUTSIDE the cone"
        };
        let _ = writeln!(
            s,
            "  friction              |f_y|/|f_x| = {} vs mu = {} ({inside})",
            num(fr.ratio),
            num(fr.coefficient)
        );
    } else if f.contact == "sliding" {
        let _ = writeln!(
            s,
            "  friction              none: a sliding contact is frictionless"
        );
    } else {
        let _ = writeln!(
            s,
            "  friction              {needs}; no `friction` given: assumed not to slip \
             (warned above mu = {})",
            num(REQUIRED_FRICTION_WARNING)
        );
    }
}

/// The finger's contact frame Σ_Lfk in the base frame and the object's contact frame in
/// the object frame, as (x, y, angle), computed from the model alone (eqs 3, 12).
fn model_frames(file: &GraspFile, k: usize) -> Frames {
    let base_frame = file.grasp.fingers[k].contact_frame();
    let object_frame = file.grasp.object.pose.inverse() * base_frame * Pose::half_turn();
    let v = |p: Pose| p.to_vector().into();
    (v(base_frame), v(object_frame))
}

/// Two frames as (x, y, angle): Σ_Lfk in the base frame, Σ_Lok in the object frame.
type Frames = ([f64; 3], [f64; 3]);

/// A finger's joints, curvatures, contact point and normal in the base and object frames
/// and its contact force with whether it presses (`None`: not solved).
fn finger_geometry(
    s: &mut String,
    k: usize,
    file: &GraspFile,
    frames: Frames,
    force: Option<(Vector2<f64>, bool)>,
) {
    let finger = &file.grasp.fingers[k];
    let joints: Vec<_> = finger.joints.iter().map(|j| (j.kind, j.position)).collect();
    let curvatures = format!(
        "kappa_o = {} 1/m, kappa_f = {} 1/m",
        num(finger.contact.object_curvature),
        num(finger.tip_curvature())
    );
    finger_header(
        s,
        k,
        &finger.name,
        &joints,
        finger.contact.model,
        &curvatures,
    );
    let [bx, by, ba] = frames.0;
    let [ox, oy, oa] = frames.1;
    // Round-off (1e-17 m, 1e-14 deg) would only distract here.
    let size = bx.hypot(by).max(ox.hypot(oy));
    let (bx, by, ox, oy) = (
        tidy(bx, size),
        tidy(by, size),
        tidy(ox, size),
        tidy(oy, size),
    );
    let (ba, oa) = (tidy(ba.to_degrees(), 360.0), tidy(oa.to_degrees(), 360.0));
    let _ = writeln!(
        s,
        "  contact point         base frame {} m, finger normal at {} deg",
        list(&[bx, by]),
        num(ba)
    );
    let _ = writeln!(
        s,
        "                        object frame {} m, object normal at {} deg",
        list(&[ox, oy]),
        num(oa)
    );
    outline_lines(s, k, file);
    let Some((force, presses)) = force else {
        let _ = writeln!(s, "  contact force Lf f    not solved (see the error)");
        return;
    };
    let source = match file.forces {
        ForcesMode::Explicit => "given",
        ForcesMode::Balance { .. } => "solved",
    };
    let presses = if presses { "presses" } else { "PULLS" };
    let _ = writeln!(
        s,
        "  contact force Lf f    {} N ({source}; {presses})",
        list(&[force.x, force.y])
    );
}

/// A finger's first lines (either format): its name, its joints (kind, position), its
/// contact law and `tip` (what the format says about the fingertip).
pub(crate) fn finger_header(
    s: &mut String,
    k: usize,
    name: &str,
    joints: &[(graspstab_core::JointKind, f64)],
    contact: graspstab_core::ContactModel,
    tip: &str,
) {
    let kinds: Vec<&str> = joints.iter().map(|j| j.0.as_str()).collect();
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "finger[{}] '{name}': {} joints ({}), {} contact, {tip}",
        k + 1,
        joints.len(),
        kinds.join(", "),
        contact.as_str(),
    );
    let positions: Vec<f64> = joints.iter().map(|j| j.1).collect();
    let _ = writeln!(s, "  joint positions       {} (rad or m)", list(&positions));
}

/// With an object outline: where finger `k` touches it (s, the ray angle from the object
/// origin, the point in the object frame, κ_o) and, for a placed finger, its placement.
fn outline_lines(s: &mut String, k: usize, file: &GraspFile) {
    let Some(shape) = &file.grasp.object.shape else {
        return;
    };
    let finger = &file.grasp.fingers[k];
    let record = file.placements().get(k).and_then(Option::as_ref);
    let touch = match record {
        Some(r) => Some((r.s, r.contact_point, r.object_curvature)),
        None => outline_contact(shape, &file.grasp.object.pose, finger)
            .ok()
            .map(|q| (q.s, q.point, q.curvature)),
    };
    let Some((at_s, point, curvature)) = touch else {
        let _ = writeln!(s, "  on the outline        NO (see the error)");
        return;
    };
    let size = shape.size();
    let angle = tidy(point.y.atan2(point.x).to_degrees(), 360.0);
    let _ = writeln!(
        s,
        "  on the outline        s = {}, angle {} deg, point {} m (object frame), kappa_o = {} 1/m",
        num(tidy(at_s, 1.0)),
        num(angle),
        list(&[tidy(point.x, size), tidy(point.y, size)]),
        num(curvature)
    );
    if let Some(snap) = file.snaps().get(k).and_then(Option::as_ref) {
        let _ = writeln!(
            s,
            "  snapped               joint positions moved by dq = {} (rad or m); the given posture was {} m off the outline, normals {} rad apart",
            list(&snap.delta),
            num(snap.distance),
            num(snap.angle)
        );
    }
    let (Some(r), Some(Some(place))) = (record, file.places().get(k)) else {
        return;
    };
    let at = match place.at {
        OutlineAt::Angle(a) => format!("at angle {} deg", num(tidy(a.to_degrees(), 360.0))),
        OutlineAt::S(v) => format!("at s = {}", num(v)),
    };
    let tip = match (r.tip_angle, place.tip_angle) {
        (Some(theta), Some(_)) => format!(", tip angle {} deg (given)", num(theta.to_degrees())),
        (Some(theta), None) => format!(", tip angle {} deg (solved)", num(theta.to_degrees())),
        (None, _) => String::new(),
    };
    let _ = writeln!(
        s,
        "  placed                {at}{tip}: joint positions solved, residual {} m",
        num(r.residual)
    );
}

/// `x`, or 0 when it is round-off relative to `scale`.
pub(crate) fn tidy(x: f64, scale: f64) -> f64 {
    if x.abs() <= 1e-12 * scale {
        0.0
    } else {
        x
    }
}

fn finger_warnings(
    warnings: &mut Vec<String>,
    k: usize,
    f: &FingerReport,
    ratio: f64,
    threshold: f64,
) {
    let who = format!("finger[{}] '{}'", k + 1, f.name);
    if ratio < threshold {
        warnings.push(format!(
            "{who} is near a kinematic singularity: Jacobian singular-value ratio {} < {}",
            num(ratio),
            num(threshold)
        ));
    }
    if let Some(fr) = &f.friction {
        if !fr.inside_cone {
            warnings.push(format!(
                "{who}: friction cone violated: |f_y| = {} N > mu |f_x| = {} N",
                num(f.force[1].abs()),
                num(fr.coefficient * f.force[0].abs())
            ));
        }
    }
    if !f.presses {
        warnings.push(format!(
            "{who} does not press on the object (f_x = {} N; pressing needs -f_x above 1e-9 of the force scale)",
            num(f.force[0])
        ));
    }
}

/// A joint whose spring torque |τ_s| (eq 41) exceeds its `torque_limit` (the force
/// optimiser's constraint; the analysis itself does not use it).
fn torque_limit_warnings(
    warnings: &mut Vec<String>,
    k: usize,
    f: &FingerReport,
    finger: &graspstab_core::Finger,
) {
    for (l, (joint, tau)) in finger.joints.iter().zip(&f.joint_torques).enumerate() {
        if let Some(limit) = joint.torque_limit {
            if !(tau.abs() <= limit) {
                warnings.push(format!(
                    "finger[{}] '{}' joint[{}]: |tau_s| = {} exceeds its torque_limit {} ({})",
                    k + 1,
                    f.name,
                    l + 1,
                    num(tau.abs()),
                    num(limit),
                    match joint.kind {
                        graspstab_core::JointKind::Revolute => "N m",
                        graspstab_core::JointKind::Prismatic => "N",
                    }
                ));
            }
        }
    }
}

/// A joint at or past one of its `limits` (within `LIMIT_TOLERANCE` of the span counts as
/// at it): a warning, not an error, for an explicit posture (a placement never leaves
/// the limits).
fn joint_limit_warnings(warnings: &mut Vec<String>, k: usize, finger: &graspstab_core::Finger) {
    use graspstab_core::model::LimitState;
    for (l, joint) in finger.joints.iter().enumerate() {
        let (Some(state), Some([lower, upper])) = (joint.limit_state(joint.position), joint.limits)
        else {
            continue;
        };
        let (what, limit) = match state {
            LimitState::Within => continue,
            LimitState::AtLower => ("is at its lower limit", lower),
            LimitState::AtUpper => ("is at its upper limit", upper),
            LimitState::BelowLower => ("is below its lower limit", lower),
            LimitState::AboveUpper => ("is above its upper limit", upper),
        };
        let unit = match joint.kind {
            graspstab_core::JointKind::Revolute => "rad",
            graspstab_core::JointKind::Prismatic => "m",
        };
        warnings.push(format!(
            "finger[{}] '{}' joint[{}]: position {} {unit} {what} {} {unit} (limits [{}, {}])",
            k + 1,
            finger.name,
            l + 1,
            num(joint.position),
            num(limit),
            num(lower),
            num(upper)
        ));
    }
}

/// The equilibrium line (after a blank line): the residual G in `units`, whether it is in
/// equilibrium, and the magnitude of its force part (the first `forces` entries).
pub(crate) fn equilibrium_line(
    s: &mut String,
    wrench: &[f64],
    forces: usize,
    units: &str,
    equilibrium: bool,
) {
    let _ = writeln!(s);
    let state = if equilibrium {
        "in equilibrium"
    } else {
        "NOT in equilibrium"
    };
    let force = wrench[..forces].iter().map(|x| x * x).sum::<f64>().sqrt();
    let _ = writeln!(
        s,
        "equilibrium residual G = {} ({units}): {state}, |force| = {} N",
        list(wrench),
        num(force)
    );
}

fn equilibrium_section(s: &mut String, report: &GraspReport) {
    equilibrium_line(s, &report.wrench, 2, "N, N, N m", report.equilibrium);
    let _ = writeln!(
        s,
        "eigenvalues of H: {} (ascending)",
        list(&report.eigenvalues)
    );
    if let Some(cf) = &report.constant_force {
        let _ = writeln!(
            s,
            "rotational stiffness: H_zz = {} N m/rad; the contact forces alone (ideal force \
             sources, Svinin eq 6) give K = {}, finger compliance adds {}",
            num(cf.spring_model_stiffness),
            num(cf.stiffness),
            num(cf.added_by_finger_model)
        );
    }
    let _ = writeln!(
        s,
        "scaled eigenvalues (D H D, D = diag(1, 1, 1/L), L = {} m): {} N/m (ascending)",
        num(report.length),
        list(&report.scaled_eigenvalues)
    );
    if report.stable {
        let _ = writeln!(s, "verdict: stable");
    } else {
        let _ = writeln!(s, "verdict: NOT stable");
        for r in &report.reasons {
            let _ = writeln!(s, "  - {}", r.message);
        }
    }
    if let Some(why) = &report.why {
        why_section(s, why);
    }
}

/// The margin split by finger and by term.
fn why_section(s: &mut String, why: &graspstab_core::report::WhyReport) {
    let _ = writeln!(
        s,
        "why: margin (smallest scaled eigenvalue) {} N/m along (x, y, L*zeta) = {}; its parts (N/m):",
        num(why.margin),
        list(&why.direction)
    );
    let _ = writeln!(s, "  object gravity        {}", num(why.object_gravity));
    for f in &why.fingers {
        let _ = writeln!(
            s,
            "  finger '{}': joint springs {}, link gravity {}, contact force {}, contact curvature {}; total {}",
            f.name,
            num(f.joint_springs),
            num(f.link_gravity),
            num(f.contact_force),
            num(f.contact_curvature),
            num(f.total)
        );
    }
    let _ = writeln!(s, "  sum                   {}", num(why.total));
}
