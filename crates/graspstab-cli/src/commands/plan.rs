//! `graspstab plan FILE`: the grasp planner (`graspstab_core::plan`) over the ranges of a
//! grasp file (`graspstab_core::file::parse_plan_str`), its best grasps as JSON, with
//! `--out DIR` as explicit grasp files, and with `--picture` the plan's picture
//! (`graspstab_core::draw::PlanPicture`), written after the JSON.

use std::collections::BTreeMap;
use std::path::PathBuf;

use graspstab_core::draw::{PlanPicture, PlanPictureOptions};
use graspstab_core::file::{grasp_to_toml, load_plan, FileError, ForcesMode};
use graspstab_core::plan::{
    Metrics, PlanError, PlanOptions, Planner, Rank, Rejection, SamplingKind,
};
use graspstab_core::report::GraspReport;
use serde::Serialize;

use crate::cli::{PlanArgs, RankArg};
use crate::error::{file_error, CliError};
use crate::output::{picture_format, warn, write_json, write_picture_to, write_text_to};
use crate::progress::Progress;

#[derive(Serialize)]
struct Sampling {
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    per_axis: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
}

#[derive(Serialize)]
struct Parameter {
    key: String,
    low: f64,
    high: f64,
}

#[derive(Serialize)]
struct MetricsJson {
    margin: f64,
    finger_margin: f64,
    epsilon: f64,
    sigma_min: f64,
}

impl From<&Metrics> for MetricsJson {
    fn from(m: &Metrics) -> Self {
        MetricsJson {
            margin: m.margin,
            finger_margin: m.finger_margin,
            epsilon: m.epsilon,
            sigma_min: m.sigma_min,
        }
    }
}

#[derive(Serialize)]
struct TopJson {
    rank: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<String>,
    sample: usize,
    values: BTreeMap<String, f64>,
    metrics: MetricsJson,
    finger_margins: Vec<f64>,
    sampled: MetricsJson,
    gain: f64,
    evaluations: usize,
    analysis: Box<GraspReport>,
}

#[derive(Serialize)]
struct PlanJson {
    name: String,
    candidates: usize,
    accepted: usize,
    sampling: Sampling,
    length: f64,
    rank: &'static str,
    mu: f64,
    parameters: Vec<Parameter>,
    rejected: BTreeMap<&'static str, usize>,
    top: Vec<TopJson>,
}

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
    let progress = Progress::new(planner.candidates(), "candidates", args.no_progress);
    let result = planner.run_with_progress(&|done| progress.tick(done));
    progress.finish();
    warn(&format!(
        "graspstab plan: {} candidates in {:.2} s",
        result.candidates,
        started.elapsed().as_secs_f64()
    ));
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(CliError::Output)?;
    }
    let params = planner.params();
    let mut top = Vec::new();
    for (i, g) in result.top.iter().enumerate() {
        let file = args.out.as_ref().map(|_| format!("rank-{}.toml", i + 1));
        if let (Some(dir), Some(name)) = (&args.out, &file) {
            let path: PathBuf = dir.join(name);
            write_text_to(&path, &grasp_to_toml(&g.grasp, ForcesMode::Explicit))?;
        }
        let values = params
            .iter()
            .zip(&g.values)
            .map(|(p, v)| (p.kind.key(), *v))
            .collect();
        top.push(TopJson {
            rank: i + 1,
            file,
            sample: g.sample,
            values,
            metrics: MetricsJson::from(&g.metrics),
            finger_margins: g
                .analysis
                .fingers
                .iter()
                .map(|f| f.condition.min_eigenvalue())
                .collect(),
            sampled: MetricsJson::from(&g.sampled),
            gain: rank.value(&g.metrics) - rank.value(&g.sampled),
            evaluations: g.evaluations,
            analysis: Box::new(
                GraspReport::new(&g.grasp, &g.analysis, None).with_placements(&g.placements),
            ),
        });
    }
    let (per_axis, seed) = match result.sampling {
        SamplingKind::Grid { per_axis } => (Some(per_axis), None),
        SamplingKind::Kronecker { seed } => (None, Some(seed)),
        SamplingKind::Single => (None, None),
    };
    let json = PlanJson {
        name: plan.file.grasp.name.clone(),
        candidates: result.candidates,
        accepted: result.accepted(),
        sampling: Sampling {
            kind: result.sampling.as_str(),
            per_axis,
            seed,
        },
        length: result.length,
        rank: rank.as_str(),
        mu: args.mu,
        parameters: result
            .dims
            .iter()
            .map(|p| {
                let (low, high) = p.span.bounds();
                Parameter {
                    key: p.kind.key(),
                    low,
                    high,
                }
            })
            .collect(),
        rejected: Rejection::ALL
            .iter()
            .map(|r| (r.code(), result.count(*r)))
            .collect(),
        top,
    };
    write_json(&json, args.pretty)?;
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
