//! `graspstab optimize FILE`: the contact forces that make the grasp most stable
//! (`graspstab_core::optimize`), with their analysis, as JSON.

use graspstab_core::file::{grasp_to_toml, ForcesMode, GraspFile};
use graspstab_core::optimize::{
    margin_at_own_forces, optimize, ForceOptimum, Objective, OptimizeError, OptimizeOptions,
};
use graspstab_core::report::GraspReport;
use graspstab_core::ContactModel;
use serde_json::{json, Value};

use crate::cli::OptimizeArgs;
use crate::error::{file_error, CliError};
use crate::input::read_planar_file;
use crate::output::{non_finite_paths, warn, write_json, write_text_to};

/// Runs `graspstab optimize`.
pub fn run(args: &OptimizeArgs) -> Result<(), CliError> {
    let file = read_planar_file(&args.file, "optimize")?;
    let options = OptimizeOptions {
        f_min: args.fmin,
        f_max: args.fmax,
        length: args.length,
        objective: match args.min_grip {
            Some(margin) => Objective::MinGrip { margin },
            None => Objective::MaxMargin,
        },
        friction: args.mu,
    };
    let best = optimize(&file.grasp, &options).map_err(|e| error_of(&file, e))?;
    let analysis = GraspReport::new(&best.grasp, &best.analysis, None);
    let bad = non_finite_paths(&analysis);
    if let Some(first) = bad.first() {
        return Err(file_error(
            &file.origin,
            "",
            format!("the optimum gives a non-finite number at `{first}` of the output"),
        )
        .into());
    }
    let report = report_of(&file, &best, &options, analysis);
    if let Some(assumed) = assumed_note(&file, &options) {
        warn(&format!("graspstab optimize: {assumed}"));
    }
    if let Some(note) = best.bounds_decide(&file.grasp) {
        warn(&format!("graspstab optimize: {note}"));
    }
    if let Some(out) = &args.write {
        write_text_to(out, &grasp_to_toml(&best.grasp, ForcesMode::Explicit))?;
    }
    write_json(&report, args.pretty)
}

/// An optimiser error as the CLI reports it: bad options are usage errors (exit 2), the
/// rest input errors about the file (exit 1).
fn error_of(file: &GraspFile, e: OptimizeError) -> CliError {
    match e {
        OptimizeError::Grasp(g) => file.locate(&g).into(),
        OptimizeError::InvalidOption { option, .. } => {
            let flag = match option {
                "f_min" => "--fmin",
                "f_max" => "--fmax",
                "min_grip" => "--min-grip",
                "friction" => "--mu",
                other => other,
            };
            CliError::Usage(format!("{flag}: {e}"))
        }
        OptimizeError::InvalidTorqueLimit { .. } => {
            file_error(&file.origin, "", e.to_string()).into()
        }
        other => file_error(&file.origin, "", other.to_string()).into(),
    }
}

/// Where each finger's μ comes from: `file`, `assumed` (the `--mu` default) or `sliding`
/// (frictionless), with the μ (`None`: no cone).
fn friction_of(file: &GraspFile, options: &OptimizeOptions) -> Vec<(&'static str, Option<f64>)> {
    file.grasp
        .fingers
        .iter()
        .map(|f| {
            let mu = f
                .contact
                .friction_or(options.friction)
                .filter(|m| m.is_finite());
            let from = match (f.contact.model, f.contact.friction) {
                (ContactModel::Sliding, _) => "sliding",
                (_, Some(_)) => "file",
                (_, None) => "assumed",
            };
            (from, mu)
        })
        .collect()
}

/// The line that says which fingers take the assumed μ, `None` when none does.
fn assumed_note(file: &GraspFile, options: &OptimizeOptions) -> Option<String> {
    let names: Vec<&str> = friction_of(file, options)
        .iter()
        .zip(&file.grasp.fingers)
        .filter(|((from, _), _)| *from == "assumed")
        .map(|(_, f)| f.name.as_str())
        .collect();
    if names.is_empty() {
        return None;
    }
    let mu = if options.friction.is_finite() {
        format!("mu = {}", options.friction)
    } else {
        "no friction cone (mu = inf)".into()
    };
    Some(format!(
        "assumed {mu} at the rolling contacts without `friction` ({}); --mu changes it",
        names.join(", ")
    ))
}

fn report_of(
    file: &GraspFile,
    best: &ForceOptimum,
    options: &OptimizeOptions,
    analysis: GraspReport,
) -> Value {
    let active: Vec<Value> = best
        .active
        .iter()
        .map(|a| {
            json!({
                "code": a.code(),
                "finger": a.finger().map(|k| file.grasp.fingers[k].name.clone()),
                "joint": a.joint_number(),
                "side": a.side(),
                "message": a.describe(&file.grasp),
            })
        })
        .collect();
    let (objective, required) = match options.objective {
        Objective::MaxMargin => ("max_margin", None),
        Objective::MinGrip { margin } => ("min_grip", Some(margin)),
    };
    let solver_margin = best.solver_margin.is_finite().then_some(best.solver_margin);
    json!({
        "name": file.grasp.name,
        "objective": objective,
        "required_margin": required,
        "forces": best.forces.iter().map(|f| [f.x, f.y]).collect::<Vec<_>>(),
        "margin": best.margin,
        "solver_margin": solver_margin,
        "length": best.length,
        "total_normal_force": best.total_normal_force,
        "least_squeeze": best.least_squeeze,
        "active": active,
        "file_margin": margin_at_own_forces(&file.grasp, best.length).ok(),
        "f_min": options.f_min,
        "f_max": options.f_max,
        "friction": {
            "mu": options.friction.is_finite().then_some(options.friction),
            "fingers": friction_of(file, options)
                .iter()
                .zip(&file.grasp.fingers)
                .map(|((from, mu), f)| json!({"finger": f.name, "mu": mu, "from": from}))
                .collect::<Vec<_>>(),
        },
        "binding": best
            .finger_bounds()
            .iter()
            .flatten()
            .map(|a| json!({
                "finger": a.finger().map(|k| file.grasp.fingers[k].name.clone()),
                "bound": a.code(),
            }))
            .collect::<Vec<_>>(),
        "bounds_decide": best.bounds_decide(&file.grasp),
        "solver": {"status": best.solver.status, "iterations": best.solver.iterations},
        "analysis": analysis,
    })
}
