//! The search space of a plan and how it is sampled.
//!
//! Each placed finger contributes its outline position (a ray angle or a perimeter
//! fraction s) and, when given, its tip angle θ_k; the grasp contributes the grip. Each
//! of them is fixed or searched over a closed interval; the searched ones are the plan's
//! *dimensions* d, in that order (finger by finger, position before tip angle, the grip
//! last). Candidate i is a point of the unit cube [0, 1]^d mapped linearly onto the
//! intervals:
//!
//! * **grid**: n points per dimension, n = ⌊N^(1/d)⌋ for N = `samples`, so nᵈ ≤ N
//!   candidates, row-major (the last dimension fastest). An interval that is a whole
//!   loop (an s range of length 1, whose end 1.0 is the point 0.0, or an angle range of
//!   2π) gets the n points i/n; others include both ends, i/(n − 1) (the midpoint when
//!   n = 1).
//! * **Kronecker (R_d)**: N points of the d-dimensional Kronecker sequence
//!   `u_i = frac(s + i·α)`, α_j = φ_d^−(j+1) with φ_d the root > 1 of x^(d+1) = x + 1
//!   (Roberts' R_d sequence, the generalised golden ratio; the one the placement's starts
//!   use), shifted by a random s drawn from `seed` (a Cranley-Patterson rotation). Why this
//!   one: it has low discrepancy for *any* N (Sobol's balance needs powers of two), every
//!   point is computed from its index alone (chunks on different threads draw the same
//!   points), it has no length limit and full double precision (the Sobol crates at hand
//!   stop at 2^16 points of single precision), and every axis gets N distinct values,
//!   where a grid of d ≥ 3 dimensions has only N^(1/d). The fractional parts are computed
//!   in 64-bit fixed point (`i·α mod 1` exactly), so they lose no precision for large i.
//!
//! [`Sampling::Auto`] takes the grid for d ≤ 2 (an exact raster, which the margin map of
//! two finger positions draws) and the Kronecker sequence for d ≥ 3.

/// A parameter's values: fixed, or searched over the closed interval `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Span {
    /// One value.
    Fixed(f64),
    /// Every value from `lo` to `hi` (`lo < hi`; `lo == hi` is one value).
    Range {
        /// The lower end.
        lo: f64,
        /// The upper end.
        hi: f64,
    },
}

impl Span {
    /// The interval's ends (a fixed value is both).
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Span::Fixed(v) => (v, v),
            Span::Range { lo, hi } => (lo, hi),
        }
    }

    /// Whether the span is searched (an interval of positive length).
    pub fn is_searched(&self) -> bool {
        let (lo, hi) = self.bounds();
        hi > lo
    }
}

/// Where on the outline a placed finger may touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PositionSpan {
    /// A ray angle (rad) from the object's x axis ([`crate::placement::outline::OutlineAt::Angle`]).
    Angle(Span),
    /// A perimeter fraction s ([`crate::placement::outline::OutlineAt::S`]); a range may
    /// run past 1.0 (which is 0.0 again), e.g. `[0.9, 1.1]` across the start point, at most
    /// one loop long.
    S(Span),
}

/// The search space of one placed finger.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerSearch {
    /// Its outline position.
    pub at: PositionSpan,
    /// Its round tip's θ_k (rad); `None` solves θ_k at every candidate, as a placement
    /// without `tip_angle` does.
    pub tip_angle: Option<Span>,
}

/// What a plan searches: per finger (index as in the grasp) its placement, or `None` for
/// a finger that stays where the template has it; and the grip (N) of the balancing forces.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSpace {
    /// One entry per finger of the template.
    pub fingers: Vec<Option<FingerSearch>>,
    /// The grip of [`crate::forces::balance`] (N, > 0).
    pub grip: Span,
}

/// What one parameter of the plan is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// The ray angle of finger `k`'s position (rad).
    Angle(usize),
    /// The perimeter fraction of finger `k`'s position.
    S(usize),
    /// Finger `k`'s tip angle θ_k (rad).
    TipAngle(usize),
    /// The grip (N).
    Grip,
}

impl ParamKind {
    /// Its key, as in the grasp file (fingers counted from 1): `finger[1].place.at.angle`,
    /// `finger[1].place.at.s`, `finger[1].place.tip_angle`, `forces.grip`.
    pub fn key(&self) -> String {
        match *self {
            ParamKind::Angle(k) => format!("finger[{}].place.at.angle", k + 1),
            ParamKind::S(k) => format!("finger[{}].place.at.s", k + 1),
            ParamKind::TipAngle(k) => format!("finger[{}].place.tip_angle", k + 1),
            ParamKind::Grip => "forces.grip".into(),
        }
    }

    /// The length of one full loop of the parameter (2π for angles, 1 for s), `None` for
    /// the grip.
    pub fn period(&self) -> Option<f64> {
        match self {
            ParamKind::Angle(_) | ParamKind::TipAngle(_) => Some(std::f64::consts::TAU),
            ParamKind::S(_) => Some(1.0),
            ParamKind::Grip => None,
        }
    }
}

/// One parameter of the plan with its span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// What it is.
    pub kind: ParamKind,
    /// Its values.
    pub span: Span,
}

impl Param {
    /// Whether its interval is one whole loop (its two ends are the same point).
    pub fn is_loop(&self) -> bool {
        let (lo, hi) = self.span.bounds();
        self.kind
            .period()
            .is_some_and(|p| (hi - lo - p).abs() <= 1e-12 * p)
    }

    /// The value at the unit coordinate `u` ∈ [0, 1] (an s wrapped into [0, 1)).
    pub fn value_at(&self, u: f64) -> f64 {
        let (lo, hi) = self.span.bounds();
        let v = if u <= 0.0 {
            lo
        } else if u >= 1.0 {
            hi
        } else {
            lo + (hi - lo) * u
        };
        match self.kind {
            ParamKind::S(_) if v >= 1.0 => v - 1.0,
            _ => v,
        }
    }
}

/// How candidates are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Sampling {
    /// A grid for up to two dimensions, the Kronecker sequence for more.
    #[default]
    Auto,
    /// Always a grid.
    Grid,
    /// Always the Kronecker sequence.
    Kronecker,
}

/// How the candidates of a plan were drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplingKind {
    /// Nothing is searched: the single candidate.
    Single,
    /// A grid of `per_axis` points per dimension.
    Grid {
        /// Points per dimension.
        per_axis: usize,
    },
    /// The Kronecker sequence shifted by the offset drawn from this seed.
    Kronecker {
        /// The seed of the offset.
        seed: u64,
    },
}

impl SamplingKind {
    /// `"single"`, `"grid"` or `"kronecker"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            SamplingKind::Single => "single",
            SamplingKind::Grid { .. } => "grid",
            SamplingKind::Kronecker { .. } => "kronecker",
        }
    }

    /// Chooses the sampling of `dims` dimensions with at most `samples` candidates, and
    /// returns it with the number of candidates.
    pub(crate) fn choose(
        sampling: Sampling,
        dims: usize,
        samples: usize,
        seed: u64,
    ) -> (Self, usize) {
        if dims == 0 {
            return (SamplingKind::Single, 1);
        }
        let samples = samples.max(1);
        let n = per_axis(samples, dims);
        let grid = match sampling {
            Sampling::Auto => dims <= 2,
            Sampling::Grid => true,
            Sampling::Kronecker => false,
        };
        if grid {
            (SamplingKind::Grid { per_axis: n }, n.pow(dims as u32))
        } else {
            (SamplingKind::Kronecker { seed }, samples)
        }
    }

    /// The unit coordinates of candidate `index` into `u` (one per dimension); `loops[j]`
    /// says whether dimension j is a whole loop; `steps` are the Kronecker sequence's
    /// (offset, α) in 64-bit fixed point ([`kronecker`]).
    pub(crate) fn unit_point(
        &self,
        index: usize,
        loops: &[bool],
        steps: &[(u64, u64)],
        u: &mut [f64],
    ) {
        match *self {
            SamplingKind::Single => {}
            SamplingKind::Grid { per_axis: n } => {
                let mut rest = index;
                for j in (0..u.len()).rev() {
                    let i = rest % n;
                    rest /= n;
                    u[j] = if loops[j] {
                        i as f64 / n as f64
                    } else if n == 1 {
                        0.5
                    } else {
                        i as f64 / (n - 1) as f64
                    };
                }
            }
            SamplingKind::Kronecker { .. } => {
                for (x, &(offset, alpha)) in u.iter_mut().zip(steps) {
                    let fraction = offset.wrapping_add((index as u64).wrapping_mul(alpha));
                    // The top 53 bits: a double in [0, 1).
                    *x = (fraction >> 11) as f64 / (1u64 << 53) as f64;
                }
            }
        }
    }

    /// A step (in unit coordinates) of the order of the spacing between candidates: where
    /// the refinement starts.
    pub(crate) fn spacing(&self, candidates: usize, dims: usize) -> f64 {
        match *self {
            SamplingKind::Single => 0.0,
            SamplingKind::Grid { per_axis } => 1.0 / per_axis.max(2) as f64,
            SamplingKind::Kronecker { .. } => {
                (candidates.max(1) as f64).powf(-1.0 / dims.max(1) as f64)
            }
        }
    }
}

/// The offsets and steps of the `dims`-dimensional Kronecker sequence of `seed`, as
/// fractions of 2^64: α_j = φ_d^−(j+1) (the placement's own Kronecker steps), offsets
/// from SplitMix64 of the seed.
pub(crate) fn kronecker(dims: usize, seed: u64) -> Vec<(u64, u64)> {
    let mut alpha = vec![0.0; dims];
    crate::placement::kronecker_steps(&mut alpha);
    let mut state = seed;
    alpha
        .iter()
        .map(|&a| {
            // SplitMix64 (Steele, Lea & Flood 2014).
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            // α ∈ (0, 1): its 64-bit fraction, exact to the double's 53 bits.
            (z ^ (z >> 31), (a * 18_446_744_073_709_551_616.0) as u64)
        })
        .collect()
}

/// The largest n with nᵈ ≤ `samples` (at least 1).
fn per_axis(samples: usize, dims: usize) -> usize {
    let mut n = (samples as f64).powf(1.0 / dims as f64).round().max(1.0) as usize;
    let fits = |n: usize| {
        (0..dims)
            .try_fold(1usize, |p, _| p.checked_mul(n))
            .is_some_and(|p| p <= samples)
    };
    while n > 1 && !fits(n) {
        n -= 1;
    }
    while n.checked_add(1).is_some_and(fits) {
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_axis_is_the_integer_root() {
        assert_eq!(per_axis(1000, 3), 10);
        assert_eq!(per_axis(999, 3), 9);
        assert_eq!(per_axis(4096, 2), 64);
        assert_eq!(per_axis(4097, 2), 64);
        assert_eq!(per_axis(1, 5), 1);
        assert_eq!(per_axis(usize::MAX, 1), usize::MAX);
    }

    #[test]
    fn a_loop_grid_does_not_repeat_its_end_and_an_interval_grid_has_both() {
        let kind = SamplingKind::Grid { per_axis: 4 };
        let mut u = [0.0; 2];
        let mut seen = Vec::new();
        for i in 0..16 {
            kind.unit_point(i, &[true, false], &[], &mut u);
            seen.push(u);
        }
        assert_eq!(seen[0], [0.0, 0.0]);
        assert_eq!(seen[3], [0.0, 1.0]); // the last dimension runs fastest
        assert_eq!(seen[15], [0.75, 1.0]);
    }

    #[test]
    fn kronecker_points_are_the_golden_ratio_sequence_in_one_dimension() {
        let kind = SamplingKind::Kronecker { seed: 5 };
        let steps = kronecker(1, 5);
        let offset = (steps[0].0 >> 11) as f64 / (1u64 << 53) as f64;
        let golden = 2.0 / (1.0 + 5f64.sqrt());
        let mut u = [0.0];
        for i in [0usize, 1, 2, 1000, 123_456_789] {
            kind.unit_point(i, &[false], &steps, &mut u);
            let expected = (offset + i as f64 * golden).rem_euclid(1.0);
            // f64 loses ~log2(i) bits of i·α; the fixed point does not.
            assert!(
                (u[0] - expected).abs() < 1e-16 * (i as f64).max(1.0) * 4.0,
                "{i}: {} vs {expected}",
                u[0]
            );
        }
    }

    #[test]
    fn s_values_past_one_wrap_to_the_start() {
        let p = Param {
            kind: ParamKind::S(0),
            span: Span::Range { lo: 0.5, hi: 1.5 },
        };
        assert!(p.is_loop());
        assert_eq!(p.value_at(0.0), 0.5);
        assert_eq!(p.value_at(0.5), 0.0);
        assert!((p.value_at(0.75) - 0.25).abs() < 1e-15);
    }
}
