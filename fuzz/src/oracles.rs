//! The fuzz targets' pipelines and oracles, as plain functions from an input to
//! `Err(what went wrong)`: the fuzz targets panic on an `Err`, and the regression tests of
//! the ordinary suite (`tests/fuzz_regressions.rs`) replay committed inputs through the
//! very same functions (they include this file by path).
//!
//! Oracles: no panic; an `Ok` result is finite everywhere (report JSON, SVG text);
//! `Evaluator` (reused across inputs) equals `analyse`; a file that parses writes back
//! (`GraspFile::to_toml`) to a file that parses to the same grasp; a `--vary` spec that
//! parses prints back to itself and its values stay inside its interval. Format 2
//! (spatial) files the same way: written back (`SpatialGraspFile::to_toml`) to the same
//! grasp, `spatial::analyse` equal to a reused `SpatialEvaluator`, the report finite.

use std::cell::RefCell;
use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::constant_force::{analyse_toml, is_constant_force_text};
use graspstab_core::draw::{grasp_svg, DrawOptions};
use graspstab_core::file::parse_str;
use graspstab_core::report::{non_finite, GraspReport};
use graspstab_core::spatial::report::SpatialReport;
use graspstab_core::spatial::{SpatialAnalysis, SpatialEvaluator, SpatialGrasp};
use graspstab_core::{analyse, Evaluator, Grasp, GraspAnalysis, Options};

/// Every finding is a message naming the oracle that failed.
pub type Finding = Result<(), String>;

/// Known findings whose fix is under way elsewhere: (name, a text of the finding's
/// message that identifies it). Their inputs are under `tests/data/fuzz/open/<target>/`
/// (named after them), which the regression tests check still fail this way; a fuzz run
/// does not stop at them (it would find nothing else) but counts them (`fuzz_targets/`).
/// Once fixed, the input moves to `tests/data/fuzz/<target>/` and its entry goes.
pub const OPEN: &[(&str, &str)] = &[];

/// The name of the open finding (see [`OPEN`]) that `finding` is, if any.
pub fn open_finding(finding: &str) -> Option<&'static str> {
    OPEN.iter()
        .find(|(_, text)| finding.contains(text))
        .map(|(name, _)| *name)
}

/// What a fuzz target does with its pipeline's result: panics on a finding (libFuzzer
/// then keeps the input in `fuzz/artifacts/`), except on an open one ([`OPEN`]), which
/// is counted on stderr (at the 1st, 2nd, 4th, 8th, ... input) and let pass.
pub fn verdict(result: Finding) {
    static OPEN_SEEN: AtomicUsize = AtomicUsize::new(0);
    if let Err(finding) = result {
        match open_finding(&finding) {
            Some(name) => {
                let n = OPEN_SEEN.fetch_add(1, Ordering::Relaxed) + 1;
                if n.is_power_of_two() {
                    eprintln!("open finding {name}: {n} inputs so far (not stopping)");
                }
            }
            None => panic!("{finding}"),
        }
    }
}

thread_local! {
    /// One evaluator for the whole run, so its buffers sized for one input meet the next
    /// (what a planner calling it in a loop does).
    static EVALUATOR: RefCell<Evaluator> = RefCell::new(Evaluator::new(Options::default()));
    /// The same for spatial grasps.
    static SPATIAL_EVALUATOR: RefCell<SpatialEvaluator> =
        RefCell::new(SpatialEvaluator::new(Options::default()));
    /// The grasps whose drawing passed ([`report_and_draw`]), as their `Debug` text (every
    /// number in round-trip form: equal text, equal grasp).
    static DRAWN: RefCell<HashSet<String>> = RefCell::new(HashSet::new());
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

/// `Err` naming every NaN or infinity of `value` once serialised
/// (`graspstab_core::report::non_finite`), its paths starting with `what`.
pub fn finite(value: &impl serde::Serialize, what: &str) -> Finding {
    let found = non_finite(value, what).map_err(|e| format!("{what}: {e}"))?;
    if found.is_empty() {
        Ok(())
    } else {
        let found: Vec<String> = found.iter().map(ToString::to_string).collect();
        Err(format!("Ok with non-finite numbers: {}", found.join(", ")))
    }
}

/// The report (with sensitivities when they exist) is finite and serialises to JSON; the
/// drawing, when it succeeds, holds no NaN or infinity.
pub fn report_and_draw(grasp: &Grasp, analysis: &GraspAnalysis) -> Finding {
    let sens = sensitivity(grasp, analysis).ok();
    let report = GraspReport::new(grasp, analysis, sens.as_ref());
    finite(&report, "report")?;
    serde_json::to_string(&report).map_err(|e| format!("report JSON: {e}"))?;
    // The drawing is the slowest step and a function of the grasp alone (its analysis is
    // too): a grasp that passed once passes again. Many inputs repeat a grasp (a
    // mutation of a comment, of an edit that does not apply, of the boundary spec).
    let key = format!("{grasp:?}");
    if DRAWN.with(|d| d.borrow().contains(&key)) {
        return Ok(());
    }
    draw(grasp, analysis)?;
    DRAWN.with(|d| {
        let mut drawn = d.borrow_mut();
        if drawn.len() >= DRAWN_MAX {
            drawn.clear();
        }
        drawn.insert(key);
    });
    Ok(())
}

/// How many drawn grasps [`DRAWN`] remembers (then it starts again).
const DRAWN_MAX: usize = 4096;

/// The drawing, when it succeeds, holds no NaN or infinity.
fn draw(grasp: &Grasp, analysis: &GraspAnalysis) -> Finding {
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

/// `a` and `b` are equal but for the rotations of their poses, which differ by at most
/// 4e-16 in each component of the unit complex number: the writer's documented limit (it
/// writes the angle whose (cos, sin) is the stored rotation exactly, which exists nearly
/// always; a rotation set from an angle far outside (−π, π] may have none, and then the
/// angle written is `atan2`'s, one or two ulps off).
///
/// A zero's sign is not compared (`-0.0 == 0.0`, as `Grasp`'s `PartialEq` has it; the
/// writer may write a stiffness matrix's −0 as 0).
pub fn same_but_rotations(a: &Grasp, b: &Grasp) -> bool {
    let (a, b) = (format!("{a:?}"), format!("{b:?}"));
    let (ra, rest_a) = rotations(&a);
    let (rb, rest_b) = rotations(&b);
    unsigned_zeros(&rest_a) == unsigned_zeros(&rest_b)
        && ra.len() == rb.len()
        && ra.iter().zip(&rb).all(|(x, y)| (x - y).abs() <= 4e-16)
}

/// `debug` with every `-0.0` (the number, not the start of `-0.05` or `-0.0e3`) as `0.0`.
fn unsigned_zeros(debug: &str) -> String {
    let mut out = String::with_capacity(debug.len());
    let mut rest = debug;
    while let Some(at) = rest.find("-0.0") {
        let after = &rest[at + 4..];
        let number_goes_on = after
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit() || c == 'e' || c == 'E');
        out.push_str(&rest[..at]);
        out.push_str(if number_goes_on { "-0.0" } else { "0.0" });
        rest = after;
    }
    out.push_str(rest);
    out
}

/// The numbers of every `Complex { re: .., im: .. }` of a `Debug` text, and the text
/// without them.
fn rotations(debug: &str) -> (Vec<f64>, String) {
    let mut numbers = Vec::new();
    let mut rest = String::new();
    let mut text = debug;
    while let Some(at) = text.find("Complex { ") {
        rest.push_str(&text[..at]);
        let Some(end) = text[at..].find('}') else {
            break;
        };
        for part in text[at + 10..at + end].split(',') {
            if let Some((_, v)) = part.split_once(':') {
                numbers.push(v.trim().parse().unwrap_or(f64::NAN));
            }
        }
        text = &text[at + end + 1..];
    }
    rest.push_str(text);
    (numbers, rest)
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
    let same = again.grasp == file.grasp || same_but_rotations(&file.grasp, &again.grasp);
    if !same || again.forces != file.forces {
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

/// The spatial report of `analysis` as JSON (equal text, equal bits).
fn spatial_results(grasp: &SpatialGrasp, analysis: &SpatialAnalysis) -> String {
    let report = SpatialReport::new(grasp, analysis);
    serde_json::to_string(&report).unwrap_or_else(|e| format!("report JSON: {e}"))
}

/// Target `spatial_file`: bytes → format 2 grasp file → written back
/// (`SpatialGraspFile::to_toml`) → read again → `spatial::analyse` and a reused
/// `SpatialEvaluator` → the report with the margin's breakdown (`SpatialReport::analyse`)
/// → JSON. Oracles: the written file reads back to the same grasp and forces mode; the
/// two analyses both fail or agree bit for bit; every number of an `Ok` report is finite.
pub fn spatial_file(data: &[u8]) -> Finding {
    use graspstab_core::file::spatial::parse_str as parse_spatial;
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    let Ok(file) = parse_spatial(text, "fuzz.toml") else {
        return Ok(());
    };
    let written = file.to_toml();
    let again = parse_spatial(&written, "copy.toml")
        .map_err(|e| format!("the written spatial file does not parse: {e}\n{written}"))?;
    if again.grasp != file.grasp || again.forces != file.forces {
        return Err(format!(
            "the written spatial file parses to another grasp:\n{:?}\n{:?}\n{written}",
            file.grasp, again.grasp
        ));
    }
    let options = Options::default();
    let fresh = graspstab_core::spatial::analyse(&file.grasp, &options);
    let reused = SPATIAL_EVALUATOR.with(|e| {
        e.borrow_mut()
            .evaluate(&file.grasp)
            .map(|a| spatial_results(&file.grasp, a))
    });
    match (fresh, reused) {
        (Err(_), Err(_)) => return Ok(()),
        (Ok(a), Ok(r)) if spatial_results(&file.grasp, &a) == r => {}
        (Ok(_), Ok(_)) => return Err("the reused SpatialEvaluator differs from analyse".into()),
        (Ok(_), Err(e)) => return Err(format!("SpatialEvaluator fails where analyse is Ok: {e}")),
        (Err(e), Ok(_)) => return Err(format!("analyse fails where SpatialEvaluator is Ok: {e}")),
    }
    let (_, report) = SpatialReport::analyse(&file.grasp, &options)
        .map_err(|e| format!("SpatialReport::analyse fails where analyse is Ok: {e}"))?;
    finite(&report, "report")?;
    serde_json::to_string(&report).map_err(|e| format!("report JSON: {e}"))?;
    Ok(())
}
