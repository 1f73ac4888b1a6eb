//! Target `cli_specs`: the `--vary KEY=FROM:TO:STEPS` parser of `graspstab sweep` and
//! `graspstab boundary` (the CLI's own source file, `crate::vary`), one spec per line.
//!
//! Oracles: a spec that parses has a trimmed non-empty key, finite ends, STEPS ≥ 1 (≥ 2
//! and two different ends for `boundary`), prints back (`Display`) to a spec that parses
//! to itself, and every value it yields is finite and inside [FROM, TO]; a grid of several
//! has the product of their STEPS as rows and its values come from the specs.

use crate::oracles::Finding;
use crate::vary::{Grid, VarySpec};

fn check_spec(line: &str, spec: &VarySpec, interval: bool) -> Finding {
    let what = if interval { "boundary" } else { "sweep" };
    if spec.key.is_empty() || spec.key.trim() != spec.key {
        return Err(format!("{what} '{line}': key {:?}", spec.key));
    }
    if !(spec.from.is_finite() && spec.to.is_finite()) || spec.steps == 0 {
        return Err(format!("{what} '{line}': accepted {spec:?}"));
    }
    if interval && (spec.steps < 2 || spec.from == spec.to) {
        return Err(format!("{what} '{line}': no interval {spec:?}"));
    }
    let printed = spec.to_string();
    let again = if interval {
        VarySpec::parse_interval(&printed)
    } else {
        printed.parse::<VarySpec>()
    };
    if again.as_ref() != Ok(spec) {
        return Err(format!(
            "{what} '{line}' = {spec:?} prints as '{printed}', which reads {again:?}"
        ));
    }
    let (lo, hi) = (spec.from.min(spec.to), spec.from.max(spec.to));
    let n = spec.steps;
    let mut indices = vec![0, n - 1, n / 2, n / 3, n.saturating_sub(2)];
    indices.retain(|&i| i < n);
    for i in indices {
        let v = spec.value(i);
        if !(v.is_finite() && lo <= v && v <= hi) {
            return Err(format!(
                "{what} '{line}': value {i} of {n} is {v}, outside [{lo}, {hi}]"
            ));
        }
    }
    if spec.value(0) != spec.from || spec.value(n - 1) != spec.to {
        return Err(format!(
            "{what} '{line}': the ends are not FROM and TO exactly"
        ));
    }
    Ok(())
}

/// One spec per line (at most 4 lines), each read as `sweep` and as `boundary` reads it;
/// the lines `sweep` accepts make a grid.
pub fn cli_specs(data: &[u8]) -> Finding {
    let Ok(text) = std::str::from_utf8(data) else {
        return Ok(());
    };
    let mut specs = Vec::new();
    for line in text.split('\n').take(4) {
        if let Ok(spec) = VarySpec::parse_interval(line) {
            check_spec(line, &spec, true)?;
        }
        if let Ok(spec) = line.parse::<VarySpec>() {
            check_spec(line, &spec, false)?;
            specs.push(spec);
        }
    }
    let Ok(grid) = Grid::new(&specs) else {
        return Ok(());
    };
    let product = specs.iter().map(|s| s.steps as u128).product::<u128>();
    if grid.rows() as u128 != product {
        return Err(format!(
            "grid of {product} points says {} rows",
            grid.rows()
        ));
    }
    if grid.keys().count() != specs.len() {
        return Err("grid keys".into());
    }
    let mut values = vec![0.0; specs.len()];
    for row in [0, grid.rows() - 1, grid.rows() / 2] {
        grid.values(row, &mut values);
        for (spec, v) in specs.iter().zip(&values) {
            let (lo, hi) = (spec.from.min(spec.to), spec.from.max(spec.to));
            if !(lo <= *v && *v <= hi) {
                return Err(format!("grid row {row}: {v} outside {spec}"));
            }
        }
    }
    Ok(())
}
