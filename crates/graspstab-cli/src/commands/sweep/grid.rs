//! `--vary KEY=FROM:TO:STEPS` and the cartesian grid of several of them.

use std::fmt;
use std::str::FromStr;

/// The largest grid a sweep accepts (rows).
pub const MAX_ROWS: usize = 100_000_000;

/// One `--vary KEY=FROM:TO:STEPS`: `steps` evenly spaced values from `from` to `to`.
#[derive(Clone, Debug, PartialEq)]
pub struct VarySpec {
    /// The grasp-file key path, possibly with `*`.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub steps: usize,
}

impl VarySpec {
    /// The `i`-th value (0-based); the last one is exactly `to`, and none lies outside
    /// [`from`, `to`] (the interpolation can round one ulp past `to`: it is clamped).
    pub fn value(&self, i: usize) -> f64 {
        if self.steps <= 1 || i == 0 {
            self.from
        } else if i + 1 == self.steps {
            self.to
        } else {
            let v = self.from + (self.to - self.from) * (i as f64 / (self.steps - 1) as f64);
            v.clamp(self.from.min(self.to), self.from.max(self.to))
        }
    }
}

impl fmt::Display for VarySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}={}:{}:{}",
            self.key,
            short(self.from),
            short(self.to),
            self.steps
        )
    }
}

/// A number as typed on a command line: as written for ordinary magnitudes, in exponent
/// form when very large or small (`1e308`, not its 309 digits).
pub fn short(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

impl VarySpec {
    /// `KEY=FROM:TO:SAMPLES` of `graspstab boundary`: SAMPLES >= 2 evenly spaced values
    /// with both ends included, so FROM and TO must differ (a sweep's one-value form
    /// `FROM:FROM:1` is no interval to search).
    pub fn parse_interval(s: &str) -> Result<Self, String> {
        let spec = Self::parse_parts(s)?;
        if spec.steps < 2 {
            return Err(format!(
                "SAMPLES must be at least 2 (both ends of the interval are sampled), got {}; \
                 e.g. {}={}:{}:65",
                spec.steps,
                spec.key,
                spec.from,
                if spec.from == spec.to {
                    spec.from + 1.0
                } else {
                    spec.to
                }
            ));
        }
        if spec.from == spec.to {
            return Err(format!(
                "FROM and TO must differ (got {} for both): give the interval to search",
                spec.from
            ));
        }
        Ok(spec)
    }

    /// KEY, FROM, TO and STEPS (>= 1) read and checked as numbers.
    fn parse_parts(s: &str) -> Result<Self, String> {
        let (key, range) = s
            .split_once('=')
            .ok_or_else(|| format!("'{s}' is not KEY=FROM:TO:STEPS (no '=')"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(format!("'{s}': the KEY before '=' is empty"));
        }
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [from, to, steps] = parts[..] else {
            return Err(format!(
                "'{range}' is not FROM:TO:STEPS (e.g. object.mass=0:1:11)"
            ));
        };
        let number = |text: &str, what: &str| -> Result<f64, String> {
            let x: f64 = text
                .parse()
                .map_err(|_| format!("{what} '{text}' is not a number"))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("{what} '{text}' is not a finite number"))
            }
        };
        let from = number(from, "FROM")?;
        let to = number(to, "TO")?;
        let steps: usize = steps
            .parse()
            .map_err(|_| format!("STEPS '{steps}' is not a positive whole number"))?;
        if steps == 0 {
            return Err("STEPS must be at least 1".into());
        }
        Ok(VarySpec {
            key: key.to_owned(),
            from,
            to,
            steps,
        })
    }
}

impl FromStr for VarySpec {
    type Err = String;

    /// `KEY=FROM:TO:STEPS` of `graspstab sweep` (STEPS = 1 means FROM alone, = TO).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let spec = Self::parse_parts(s)?;
        let (from, to, steps) = (spec.from, spec.to, spec.steps);
        if steps == 1 && from != to {
            return Err(format!(
                "one step cannot span {from}..{to}: use STEPS >= 2, or FROM:FROM:1 for one value"
            ));
        }
        Ok(spec)
    }
}

/// The cartesian product of several [`VarySpec`]s, in odometer order: the last spec
/// varies fastest.
#[derive(Clone, Debug)]
pub struct Grid<'a> {
    specs: &'a [VarySpec],
    rows: usize,
}

impl<'a> Grid<'a> {
    /// The grid of `specs`, or why it is too large.
    pub fn new(specs: &'a [VarySpec]) -> Result<Self, String> {
        let rows = specs
            .iter()
            .try_fold(1usize, |acc, s| acc.checked_mul(s.steps))
            .filter(|&n| n <= MAX_ROWS)
            .ok_or_else(|| format!("the grid has more than {MAX_ROWS} points; use fewer STEPS"))?;
        Ok(Grid { specs, rows })
    }

    /// The varied keys, in `--vary` order.
    pub fn keys(&self) -> impl Iterator<Item = &'a str> {
        self.specs.iter().map(|s| s.key.as_str())
    }

    /// Number of grid points.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Writes the parameter values of grid point `row` into `values` (one per spec).
    pub fn values(&self, row: usize, values: &mut [f64]) {
        let mut rest = row;
        for (spec, value) in self.specs.iter().zip(values.iter_mut()).rev() {
            *value = spec.value(rest % spec.steps);
            rest /= spec.steps;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_key_and_range() {
        let v: VarySpec = "finger[*].joint[*].mass=0:0.08:9".parse().unwrap();
        assert_eq!(v.key, "finger[*].joint[*].mass");
        assert_eq!((v.from, v.to, v.steps), (0.0, 0.08, 9));
        assert_eq!(v.value(0), 0.0);
        assert!((v.value(4) - 0.04).abs() < 1e-15);
        assert_eq!(v.value(8), 0.08);
        let neg: VarySpec = "gravity[1]=-9.8:-1e-3:3".parse().unwrap();
        assert_eq!((neg.from, neg.to), (-9.8, -1e-3));
    }

    #[test]
    fn values_stay_inside_the_interval() {
        // Found by the fuzzer (tests/data/fuzz/cli_specs/value-past-to): unclamped, the
        // value n - 2 of 0.5 -> 0.1 was 0.09999999999999998, below TO.
        let v = VarySpec::parse_interval("3=.5:.1:41424281673182542").unwrap();
        assert_eq!(v.value(41424281673182540), 0.1);
        let w: VarySpec = "object.mass=0.5:0.1:11".parse().unwrap();
        for i in 0..11 {
            assert!((0.1..=0.5).contains(&w.value(i)), "{}", w.value(i));
        }
        assert!((w.value(5) - 0.3).abs() < 1e-15);
    }

    #[test]
    fn rejects_malformed_specs() {
        for bad in [
            "object.mass",
            "=0:1:2",
            "object.mass=0:1",
            "object.mass=0:1:2:3",
            "object.mass=a:1:2",
            "object.mass=0:inf:2",
            "object.mass=0:1:0",
            "object.mass=0:1:1",
            "object.mass=0:1:-2",
            "object.mass=0:1:2.5",
        ] {
            assert!(bad.parse::<VarySpec>().is_err(), "{bad} was accepted");
        }
        assert!("object.mass=0.5:0.5:1".parse::<VarySpec>().is_ok());
    }

    #[test]
    fn grid_is_the_cartesian_product_last_fastest() {
        let specs: Vec<VarySpec> = ["a=0:1:2", "b=10:30:3"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        let grid = Grid::new(&specs).unwrap();
        assert_eq!(grid.rows(), 6);
        let mut v = [0.0; 2];
        let all: Vec<[f64; 2]> = (0..6)
            .map(|r| {
                grid.values(r, &mut v);
                v
            })
            .collect();
        assert_eq!(
            all,
            vec![
                [0., 10.],
                [0., 20.],
                [0., 30.],
                [1., 10.],
                [1., 20.],
                [1., 30.]
            ]
        );
    }

    #[test]
    fn refuses_huge_grids() {
        let specs: Vec<VarySpec> = (0..5).map(|_| "a=0:1:100".parse().unwrap()).collect();
        assert!(Grid::new(&specs).is_err());
    }
}
