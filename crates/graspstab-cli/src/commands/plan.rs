//! `graspstab plan FILE`: the grasp planner (`graspstab_core::plan`) over the ranges of a
//! grasp file (`graspstab_core::file::parse_plan_str`), its best grasps as JSON, with
//! `--out DIR` as explicit grasp files, and with `--picture` the plan's picture
//! (`graspstab_core::draw::PlanPicture`), written after the JSON. The warnings of the top
//! grasps (`PlanReport::warnings`: at a bound, fragile, not converged) go to stderr.

use graspstab_core::draw::{PlanPicture, PlanPictureOptions};
use graspstab_core::file::{grasp_to_toml, parse_plan_str, FileError, ForcesMode};
use graspstab_core::plan::report::{rank_file_name, PlanReport};
use graspstab_core::plan::{PlanError, PlanOptions, Planner, Rank};

use crate::cli::{PlanArgs, RankArg};
use crate::error::{file_error, CliError};
use crate::output::{picture_format, warn, write_json, write_picture_to, write_text_to};
use crate::progress::Progress;

/// Runs `graspstab plan`.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    let picture = match &args.picture {
        Some(path) if path.as_os_str() == crate::input::STDIN_ARG => return Err(CliError::Usage(
            "--picture -: stdout carries the JSON; give a file name (OUT.svg, OUT.png or OUT.pdf)"
                .into(),
        )),
        Some(path) => Some((path, picture_format("--picture", path)?)),
        None => None,
    };
    let (text, origin) = crate::input::read_planar_text(&args.file, "plan")?;
    let plan = parse_plan_str(&text, &origin).map_err(|e| CliError::Input(vec![e]))?;
    let rank = match args.rank {
        RankArg::Margin => Rank::Margin,
        RankArg::FingerMargin => Rank::FingerMargin,
        RankArg::Epsilon => Rank::Epsilon,
        RankArg::SigmaMin => Rank::SigmaMin,
    };
    let options = PlanOptions {
        samples: args.samples,
        top: args.top,
        seed: args.seed,
        length: args.length,
        mu: args.mu,
        rank,
        refine_evaluations: args.refine,
        distinct: args.distinct,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&plan.template, &plan.space, options).map_err(|e| {
        let (key, reason) = match &e {
            PlanError::Invalid { key, reason } => (key.clone(), reason.clone()),
            other => (String::new(), other.to_string()),
        };
        let pos = plan.file.position(&key);
        CliError::Input(vec![FileError {
            file: plan.file.origin.clone(),
            line: pos.map(|p| p.0),
            column: pos.map(|p| p.1),
            key,
            reason,
        }])
    })?;
    let started = std::time::Instant::now();
    let progress = Progress::new(planner.candidates(), "candidates", args.no_progress);
    let result = planner.run_with_progress(&|done| progress.tick(done));
    progress.finish();
    warn(&format!(
        "graspstab plan: {} candidates in {:.2} s",
        result.candidates,
        started.elapsed().as_secs_f64()
    ));
    let mut report = PlanReport::new(&plan.file.grasp.name, &planner, &result);
    for line in report.warnings() {
        warn(&format!("graspstab plan: {line}"));
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(CliError::Output)?;
        for (i, g) in result.top.iter().enumerate() {
            let path = dir.join(rank_file_name(i + 1));
            write_text_to(&path, &grasp_to_toml(&g.grasp, ForcesMode::Explicit))?;
        }
        report = report.with_files();
    }
    write_json(&report, args.pretty)?;
    if let Some((path, format)) = picture {
        let options = PlanPictureOptions {
            font_size: args.font_size,
            ..PlanPictureOptions::default()
        };
        let svg = PlanPicture::new(&planner, &result, &options)
            .and_then(|p| p.to_svg())
            .map_err(|e| {
                CliError::Input(vec![file_error(
                    &path.display().to_string(),
                    "",
                    e.to_string(),
                )])
            })?;
        write_picture_to(path, &svg, format)?;
    }
    Ok(())
}
