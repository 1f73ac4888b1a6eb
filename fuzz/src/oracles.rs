//! The fuzz targets' pipelines and oracles, as plain functions from an input to
//! `Err(what went wrong)`: the fuzz targets panic on an `Err`, and the regression tests of
//! the ordinary suite (`tests/fuzz_regressions.rs`) replay committed inputs through the
//! very same functions (they include this file by path).
//!
//! Oracles: no panic; an `Ok` result is finite everywhere (report JSON, SVG text);
//! `Evaluator` (reused across inputs) equals `analyse`; a file that parses writes back
//! (`GraspFile::to_toml`) to a file that parses to the same grasp; a `--vary` spec that
//! parses prints back to itself and its values stay inside its interval.

use std::cell::RefCell;

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::constant_force::{analyse_toml, is_constant_force_text};
use graspstab_core::draw::{grasp_svg, DrawOptions};
use graspstab_core::file::parse_str;
use graspstab_core::report::GraspReport;
use graspstab_core::{analyse, Evaluator, Grasp, GraspAnalysis, Options};

/// Every finding is a message naming the oracle that failed.
pub type Finding = Result<(), String>;

thread_local! {
    /// One evaluator for the whole run, so its buffers sized for one input meet the next
    /// (what a planner calling it in a loop does).
    static EVALUATOR: RefCell<Evaluator> = RefCell::new(Evaluator::new(Options::default()));
}

/// Every result of `analysis` (the report's numbers, printed in shortest round-trip form,
/// so equal text is equal bits), not the scratch buffers a `GraspAnalysis` carries (its
/// `PartialEq` compares those too: an `Evaluator`'s keep what an earlier grasp left).
pub fn results(grasp: &Grasp, analysis: &GraspAnalysis) -> String {
    let report = GraspReport::new(grasp, analysis, None);
    serde_json::to_string(&report).unwrap_or_else(|e| format!("report JSON: {e}"))
}

/// `analyse` and the reused `Evaluator` agree: both fail, or both give the same results
/// (bit for bit, [`results`]); the analysis of `analyse` is returned.
pub fn analyse_both(grasp: &Grasp) -> Result<Option<GraspAnalysis>, String> {
    let fresh = analyse(grasp, &Options::default());
    EVALUATOR.with(|e| {
        let mut evaluator = e.borrow_mut();
        match (fresh, evaluator.evaluate(grasp)) {
            (Ok(a), Ok(b)) => {
                let (x, y) = (results(grasp, &a), results(grasp, b));
                if x == y {
                    Ok(Some(a))
                } else {
                    Err(format!("Evaluator differs from analyse:\n{x}\n{y}"))
                }
            }
            (Err(_), Err(_)) => Ok(None),
            (Ok(_), Err(e)) => Err(format!("analyse is Ok, Evaluator fails: {e}")),
            (Err(e), Ok(_)) => Err(format!("Evaluator is Ok, analyse fails: {e}")),
        }
    })
}

/// `Err` naming every NaN or infinity of `value` once serialised (through TOML's value
/// type, which keeps non-finite floats, unlike JSON's, which turns them into `null`).
pub fn finite(value: &impl serde::Serialize, what: &str) -> Finding {
    let value = toml::Value::try_from(value).map_err(|e| format!("{what}: {e}"))?;
    let mut found = Vec::new();
    non_finite(&value, what, &mut found);
    if found.is_empty() {
        Ok(())
    } else {
        Err(format!("Ok with non-finite numbers: {}", found.join(", ")))
    }
}

fn non_finite(value: &toml::Value, path: &str, found: &mut Vec<String>) {
    match value {
        toml::Value::Float(x) if !x.is_finite() => found.push(format!("{path} = {x}")),
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                non_finite(v, &format!("{path}[{i}]"), found);
            }
        }
        toml::Value::Table(t) => {
            for (k, v) in t {
                non_finite(v, &format!("{path}.{k}"), found);
            }
        }
        _ => {}
    }
}

/// The report (with sensitivities when they exist) is finite and serialises to JSON; the
/// drawing, when it succeeds, holds no NaN or infinity.
pub fn report_and_draw(grasp: &Grasp, analysis: &GraspAnalysis) -> Finding {
    let sens = sensitivity(grasp, analysis).ok();
    let report = GraspReport::new(grasp, analysis, sens.as_ref());
    finite(&report, "report")?;
    serde_json::to_string(&report).map_err(|e| format!("report JSON: {e}"))?;
    if let Ok(svg) = grasp_svg(grasp, Some(analysis), &DrawOptions::default()) {
        // `NaN` or `inf` as a word of its own (labels may say "infinite").
        let word = |at: usize, len: usize| {
            let letter = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphabetic());
            !letter(svg[..at].chars().next_back()) && !letter(svg[at + len..].chars().next())
        };
        for bad in ["NaN", "inf"] {
            let found = svg
                .match_indices(bad)
                .map(|(at, _)| at)
                .find(|&at| word(at, bad.len()));
            if let Some(at) = found {
                let from = at.saturating_sub(60);
                let to = (at + 60).min(svg.len());
                let context = svg.get(from..to).unwrap_or("");
                return Err(format!("SVG holds {bad}: ...{context}..."));
            }
        }
    }
    Ok(())
}

/// Target `grasp_file`: bytes → parse → write back → analyse (twice) → sensitivities →
/// report JSON → drawing.
pub fn grasp_file(data: &[u8]) -> Finding {
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    let Ok(file) = parse_str(text, "fuzz.toml") else {
        return Ok(());
    };
    let written = file.to_toml();
    let again = parse_str(&written, "copy.toml")
        .map_err(|e| format!("the written file does not parse: {e}\n{written}"))?;
    if again.grasp != file.grasp || again.forces != file.forces {
        return Err(format!(
            "the written file parses to another grasp:\n{:?}\n{:?}\n{written}",
            file.grasp, again.grasp
        ));
    }
    let via_file = file.analyse(&Options::default());
    let Some(analysis) = analyse_both(&file.grasp)? else {
        return match via_file {
            Ok(_) => Err("GraspFile::analyse is Ok where analyse fails".into()),
            Err(_) => Ok(()),
        };
    };
    match via_file {
        Ok(a) if results(&file.grasp, &a) == results(&file.grasp, &analysis) => {}
        Ok(_) => return Err("GraspFile::analyse differs from analyse".into()),
        Err(e) => return Err(format!("GraspFile::analyse fails where analyse is Ok: {e}")),
    }
    report_and_draw(&file.grasp, &analysis)
}

/// Target `constant_force_file`: bytes → constant-force file → analysis → report.
pub fn constant_force_file(data: &[u8]) -> Finding {
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    let _ = is_constant_force_text(text);
    let Ok(report) = analyse_toml(text, "fuzz.toml") else {
        return Ok(());
    };
    finite(&report, "report")?;
    serde_json::to_string(&report).map_err(|e| format!("report JSON: {e}"))?;
    Ok(())
}
