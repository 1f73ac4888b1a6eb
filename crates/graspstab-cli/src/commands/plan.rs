//! `graspstab plan FILE`: the grasp planner (`graspstab_core::plan`) over the ranges of a
//! grasp file (`graspstab_core::file::parse_plan_str`), its best grasps as JSON and, with
//! `--out DIR`, as explicit grasp files.

use graspstab_core::file::{grasp_to_toml, load_plan, FileError, ForcesMode};
use graspstab_core::plan::report::{rank_file_name, PlanReport};
use graspstab_core::plan::{PlanError, PlanOptions, Planner, Rank};

use crate::cli::{PlanArgs, RankArg};
use crate::error::CliError;
use crate::output::{warn, write_json, write_text_to};

/// Runs `graspstab plan`.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    let plan = load_plan(&args.file).map_err(|e| CliError::Input(vec![e]))?;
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
    let result = planner.run();
    warn(&format!(
        "graspstab plan: {} candidates in {:.2} s",
        result.candidates,
        started.elapsed().as_secs_f64()
    ));
    let mut report = PlanReport::new(&plan.file.grasp.name, &planner, &result);
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(CliError::Output)?;
        for (i, g) in result.top.iter().enumerate() {
            let path = dir.join(rank_file_name(i + 1));
            write_text_to(&path, &grasp_to_toml(&g.grasp, ForcesMode::Explicit))?;
        }
        report = report.with_files();
    }
    write_json(&report, args.pretty)
}
