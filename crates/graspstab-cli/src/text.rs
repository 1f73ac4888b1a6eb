//! Numbers and vectors formatted for people (`graspstab check`, `graspstab verify`).

/// `x` with about six significant digits: plain for ordinary magnitudes, with an
/// exponent for very small or large ones; exact zeros print as `0`.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        format!("{x}")
    } else if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = trim_zeros(&format!("{x:.decimals$}"));
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        match s.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim_zeros(mantissa)),
            None => s,
        }
    }
}

/// `1.2300` → `1.23`, `2.000` → `2`; integers stay as they are.
fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s.to_owned()
    }
}

/// `[a, b, c]` with [`num`] entries.
pub fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_significant_digits() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-10.0), "-10");
        assert_eq!(num(0.07242640687119284), "0.0724264");
        assert_eq!(num(2329.0787052020833), "2329.08");
        assert_eq!(num(5.9e-4), "5.9e-4");
        assert_eq!(num(1.5e-17), "1.5e-17");
        assert_eq!(num(-1.85290123e-13), "-1.8529e-13");
        assert_eq!(list(&[1.0, -2.45]), "[1, -2.45]");
    }
}
