//! Many grasps of one structure per instruction: the batch's closed forms written once
//! over a scalar type [`Real`] that is either `f64` (one grasp) or [`F64x4`] (four
//! grasps, one per SIMD lane).
//!
//! The formulas of [`kernel`] (eqs 3, 14, 19, 20, 32-34, 38-41, A2, A4, B6, Svinin's
//! eqs 12, 13) and the Jacobi eigen-solver of [`eigen`] are generic over [`Real`]:
//! branches that depend on a sample's numbers are lane masks and selects; branches on
//! the template's structure (joint kinds, contact models, options) stay branches, as
//! every lane shares them. Whatever a lane cannot decide exactly as the scalar
//! [`super::Evaluator::evaluate`] would (an error of any kind, a value within 1e-12
//! relative of a verdict threshold, an ill-conditioned eigenvector) is flagged in the
//! lane's `fallback` mask, and the batch evaluates that sample with the scalar path.
//!
//! [`F64x4`] is four `f64` in an array with element-wise operations: compiled with AVX2
//! enabled (the batch dispatches at run time, [`crate::batch`]) each operation is one
//! 256-bit instruction; on any other x86-64 (SSE2) two 128-bit ones. Its sine and cosine
//! are those of the `wide` crate (Agner Fog's vector class library polynomials), not
//! the `libm` ones of the scalar path: `tests::lane_sin_cos_is_within_two_ulp_of_libm`
//! bounds the difference.

// Index loops over rows and columns mirror the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

pub(crate) mod eigen;
pub(crate) mod kernel;

use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, MulAssign, Neg, Not, Sub, SubAssign};

/// `[f(0), f(1), f(2)]`, always inlined: `[0, 1, 2].map(f)` and `std::array::from_fn`
/// go through a generic function that the compiler keeps out of line, and so compiled
/// without the AVX2 of the batch's dispatching function (a call and a copy of the
/// array through memory per use).
#[inline(always)]
pub(crate) fn arr3<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

/// `F64x4` of `f` applied to each lane, inlined (as [`arr3`]).
macro_rules! lanes4 {
    ($x:expr, $f:expr) => {
        F64x4([$f($x.0[0]), $f($x.0[1]), $f($x.0[2]), $f($x.0[3])])
    };
}

/// The scalar of the generic closed forms: `f64` or a vector of lanes.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A boolean per lane.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Grasps per value.
    const LANES: usize;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// From one value per lane.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// √x per lane (correctly rounded, like `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// |x| per lane.
    fn abs(self) -> Self;
    /// (sin x, cos x) per lane.
    fn sin_cos(self) -> (Self, Self);
    /// `self < o` per lane (false on NaN).
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o` per lane (false on NaN).
    fn le(self, o: Self) -> Self::Mask;
    /// `self == o` per lane.
    fn eq(self, o: Self) -> Self::Mask;
    /// Finite per lane.
    fn is_finite(self) -> Self::Mask;
    /// `if m { a } else { b }` per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// True when any lane of `m` is.
    fn any(m: Self::Mask) -> bool;
    /// Lane `i` of `m`.
    fn mask_lane(m: Self::Mask, i: usize) -> bool;
    /// A mask of `v` in every lane.
    fn mask_splat(v: bool) -> Self::Mask;

    /// `f64::max` per lane for operands that are not NaN.
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Self::select(self.lt(o), o, self)
    }
    /// `f64::signum` per lane for values that are not NaN: 1 for +0 and above, −1 below.
    #[inline(always)]
    fn signum(self) -> Self {
        Self::select(self.is_sign_negative(), Self::splat(-1.0), Self::splat(1.0))
    }
    /// The sign bit per lane (true for −0).
    fn is_sign_negative(self) -> Self::Mask;
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn mask_lane(m: bool, _: usize) -> bool {
        m
    }
    #[inline(always)]
    fn mask_splat(v: bool) -> bool {
        v
    }
    #[inline(always)]
    fn is_sign_negative(self) -> bool {
        f64::is_sign_negative(self)
    }
}

/// Four `f64` lanes. Element-wise operations on an aligned array: the compiler turns
/// each into one AVX instruction where the caller enables AVX, two SSE2 ones otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct F64x4(pub [f64; 4]);

/// A lane mask of [`F64x4`]: all bits set (true) or clear (false) per lane, so a select
/// is three bitwise operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub(crate) struct M64x4(pub [u64; 4]);

macro_rules! lanewise {
    ($a:expr, $b:expr, $op:tt) => {
        F64x4([$a.0[0] $op $b.0[0], $a.0[1] $op $b.0[1], $a.0[2] $op $b.0[2], $a.0[3] $op $b.0[3]])
    };
}

macro_rules! maskwise {
    ($a:expr, $b:expr, $op:tt) => {
        M64x4([$a.0[0] $op $b.0[0], $a.0[1] $op $b.0[1], $a.0[2] $op $b.0[2], $a.0[3] $op $b.0[3]])
    };
}

macro_rules! binary_ops {
    ($($trait:ident $method:ident $assign:ident $assign_method:ident $op:tt;)*) => {$(
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, o: F64x4) -> F64x4 {
                lanewise!(self, o, $op)
            }
        }
        impl $assign for F64x4 {
            #[inline(always)]
            fn $assign_method(&mut self, o: F64x4) {
                *self = lanewise!(*self, o, $op);
            }
        }
    )*};
}

binary_ops! {
    Add add AddAssign add_assign +;
    Sub sub SubAssign sub_assign -;
    Mul mul MulAssign mul_assign *;
    Div div DivAssign div_assign /;
}

use std::ops::DivAssign;

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4([-self.0[0], -self.0[1], -self.0[2], -self.0[3]])
    }
}

impl BitAnd for M64x4 {
    type Output = M64x4;
    #[inline(always)]
    fn bitand(self, o: M64x4) -> M64x4 {
        maskwise!(self, o, &)
    }
}

impl BitOr for M64x4 {
    type Output = M64x4;
    #[inline(always)]
    fn bitor(self, o: M64x4) -> M64x4 {
        maskwise!(self, o, |)
    }
}

impl Not for M64x4 {
    type Output = M64x4;
    #[inline(always)]
    fn not(self) -> M64x4 {
        M64x4([!self.0[0], !self.0[1], !self.0[2], !self.0[3]])
    }
}

#[inline(always)]
fn bits(b: bool) -> u64 {
    if b {
        u64::MAX
    } else {
        0
    }
}

macro_rules! compare {
    ($a:expr, $b:expr, $op:tt) => {
        M64x4([
            bits($a.0[0] $op $b.0[0]),
            bits($a.0[1] $op $b.0[1]),
            bits($a.0[2] $op $b.0[2]),
            bits($a.0[3] $op $b.0[3]),
        ])
    };
}

impl Real for F64x4 {
    type Mask = M64x4;
    const LANES: usize = 4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        F64x4([f(0), f(1), f(2), f(3)])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        lanes4!(self, f64::sqrt)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        lanes4!(self, f64::abs)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = wide::f64x4::from(self.0).sin_cos();
        (F64x4(s.to_array()), F64x4(c.to_array()))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M64x4 {
        compare!(self, o, <)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M64x4 {
        compare!(self, o, <=)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M64x4 {
        compare!(self, o, ==)
    }
    #[inline(always)]
    fn is_finite(self) -> M64x4 {
        // x · 0 is 0 for a finite x and NaN for ±∞ and NaN.
        let zero = self * F64x4::splat(0.0);
        compare!(zero, zero, ==)
    }
    #[inline(always)]
    fn select(m: M64x4, a: Self, b: Self) -> Self {
        let pick =
            |i: usize| f64::from_bits((m.0[i] & a.0[i].to_bits()) | (!m.0[i] & b.0[i].to_bits()));
        F64x4([pick(0), pick(1), pick(2), pick(3)])
    }
    #[inline(always)]
    fn any(m: M64x4) -> bool {
        (m.0[0] | m.0[1] | m.0[2] | m.0[3]) != 0
    }
    #[inline(always)]
    fn mask_lane(m: M64x4, i: usize) -> bool {
        m.0[i] != 0
    }
    #[inline(always)]
    fn mask_splat(v: bool) -> M64x4 {
        M64x4([bits(v); 4])
    }
    #[inline(always)]
    fn is_sign_negative(self) -> M64x4 {
        let neg = |i: usize| bits(self.0[i].is_sign_negative());
        M64x4([neg(0), neg(1), neg(2), neg(3)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON
    }

    /// The lanes' sin/cos (`wide`) against `libm`'s, which the scalar path uses: over
    /// joint angles (|x| ≤ 4π), near multiples of π/2 (where the reduction cancels) and
    /// at large arguments (|x| ≤ 1e5). The bound is absolute, 2 ulp of 1 (4.4e-16): the
    /// values are at most 1 in magnitude and enter the kinematics as products with
    /// lengths, so an absolute error is what the results see.
    #[test]
    fn lane_sin_cos_is_within_two_ulp_of_libm() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = (0..40_000)
            .map(|_| 8.0 * std::f64::consts::PI * (uniform() - 0.5))
            .collect();
        for k in -16..=16 {
            let c = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-300, 1e-17, -1e-17, 1e-12, -1e-9, 3e-6] {
                xs.push(c + d);
            }
        }
        xs.extend((0..4000).map(|_| 2e5 * (uniform() - 0.5)));
        xs.extend([0.0, -0.0, 1e-310, -1e-310]);
        let mut worst = 0.0_f64;
        for chunk in xs.chunks(4) {
            let x = F64x4::from_fn(|i| chunk[i % chunk.len()]);
            let (s, c) = x.sin_cos();
            for i in 0..chunk.len() {
                let (ws, wc) = chunk[i].sin_cos();
                worst = worst.max(ulps(s.lane(i), ws)).max(ulps(c.lane(i), wc));
            }
        }
        assert!(worst <= 2.0, "worst difference {worst} ulp of 1");
        // Exact where the scalar path is exact.
        let (s, c) = F64x4::splat(0.0).sin_cos();
        assert_eq!((s, c), (F64x4::splat(0.0), F64x4::splat(1.0)));
        // Not finite stays not finite (such a sample is an error of the scalar path).
        let (s, c) = F64x4([f64::NAN, f64::INFINITY, 1.0, 2.0]).sin_cos();
        assert!(s.lane(0).is_nan() && c.lane(0).is_nan() && !s.lane(1).is_finite());
    }

    #[test]
    fn lane_operations_act_per_lane() {
        let a = F64x4([1.0, -2.0, f64::NAN, 0.0]);
        let b = F64x4([3.0, -2.0, 1.0, -0.0]);
        let sum = a + b;
        assert_eq!([sum.0[0], sum.0[1], sum.0[3]], [4.0, -4.0, 0.0]);
        assert!(sum.0[2].is_nan());
        assert_eq!((a * b).0[1], 4.0);
        assert_eq!((a - b).0[0], -2.0);
        assert_eq!((-b).0[3].to_bits(), 0.0f64.to_bits());
        let m = a.lt(b);
        assert_eq!(m, M64x4([u64::MAX, 0, 0, 0]));
        assert_eq!(a.le(b), M64x4([u64::MAX, u64::MAX, 0, u64::MAX]));
        assert_eq!(a.eq(b), M64x4([0, u64::MAX, 0, u64::MAX]));
        assert_eq!(a.is_finite(), M64x4([u64::MAX, u64::MAX, 0, u64::MAX]));
        assert_eq!(
            F64x4([1.0, f64::INFINITY, -1e308, f64::NEG_INFINITY]).is_finite(),
            M64x4([u64::MAX, 0, u64::MAX, 0])
        );
        assert_eq!(F64x4::select(m, a, b), F64x4([1.0, -2.0, 1.0, -0.0]));
        assert_eq!(
            F64x4([0.0, -0.0, 2.0, -3.0]).signum(),
            F64x4([1.0, -1.0, 1.0, -1.0])
        );
        assert!(F64x4::any(m) && !F64x4::any(!F64x4::mask_splat(true)));
        assert!(F64x4::mask_lane(m, 0) && !F64x4::mask_lane(m, 1));
        assert_eq!((b / F64x4::splat(2.0)).abs().sqrt().lane(0), 1.5f64.sqrt());
        assert_eq!(
            F64x4([1.0, 5.0, -1.0, 0.0]).max(F64x4::splat(2.0)),
            F64x4([2.0, 5.0, 2.0, 2.0])
        );
    }
}
