//! The scalar type the models are generic over: `f64` on the host, `f32` on a flight computer.
//!
//! All transcendental functions go through `libm`, so the host and the flight computer run the
//! same accurate algorithms (see `reference/embedded.md`: no fast approximations in model math).

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real floating-point scalar with the operations the flight-dynamics models need.
///
/// Implemented for `f32` and `f64`. Constants are converted with [`Scalar::c`], so a model writes
/// its coefficients once, as `f64` literals, and they round to the nearest `f32` on board.
pub trait Scalar:
    Copy
    + Clone
    + Debug
    + Default
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Machine epsilon of the type.
    const EPSILON: Self;
    /// π.
    const PI: Self;
    /// True for `f64`. Generic code may take a path of its own there, through
    /// [`Scalar::to_f64`] and [`Scalar::c`] (both free for f64): f64 tables that f32, on a
    /// flight computer without a double-precision unit, must not convert at run time (FDC's
    /// atmosphere's pressure, [`crate::atmosphere::FdcAtmosphere`]).
    const DOUBLE: bool;

    /// Converts an `f64` constant to this type (rounding to nearest for `f32`).
    fn c(v: f64) -> Self;
    /// Widens to `f64` (exact for both `f32` and `f64`).
    fn to_f64(self) -> f64;
    /// ⌊x⌋ as an index: 0 for negative values and NaN, `usize::MAX` beyond it (Rust's
    /// saturating `as usize`, one conversion instruction on both targets).
    fn to_index(self) -> usize;

    /// sin x (x in rad).
    fn sin(self) -> Self;
    /// cos x (x in rad).
    fn cos(self) -> Self;
    /// (sin x, cos x), computed together.
    fn sin_cos(self) -> (Self, Self);
    /// tan x (x in rad).
    fn tan(self) -> Self;
    /// asin x, in [−π/2, π/2].
    fn asin(self) -> Self;
    /// acos x, in [0, π].
    fn acos(self) -> Self;
    /// atan x, in (−π/2, π/2).
    fn atan(self) -> Self;
    /// atan2(y = self, x), in (−π, π].
    fn atan2(self, x: Self) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// ∛x (real, of either sign).
    fn cbrt(self) -> Self;
    /// xʸ.
    fn powf(self, y: Self) -> Self;
    /// xʸ for x > 0 as e^(y ln x): libm's exp and ln cost about half its pow (139 against
    /// 289 instructions in f64), and are up to 3 or 4 ulp from the exact value where the
    /// atmospheres use it (x a temperature ratio in 0.7 … 1.3, |y| ≤ 34). NaN for x < 0, where
    /// pow would give a value for whole y. f64 computes it with a logarithm and an exponential
    /// of shorter latency ([`crate::math::power`]), f32 with libm's.
    fn pow_positive(self, y: Self) -> Self;
    /// eˣ.
    fn exp(self) -> Self;
    /// ln x.
    fn ln(self) -> Self;
    /// log10 x.
    fn log10(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// Largest integer ≤ x.
    fn floor(self) -> Self;
    /// True when neither NaN nor ±∞.
    fn is_finite(self) -> bool;

    /// x².
    #[inline(always)]
    fn sq(self) -> Self {
        self * self
    }
    /// The smaller of two values (NaN-propagating: returns `self` if it is NaN).
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        if o < self {
            o
        } else {
            self
        }
    }
    /// The larger of two values (NaN-propagating: returns `self` if it is NaN).
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        if o > self {
            o
        } else {
            self
        }
    }
    /// x limited to [lo, hi].
    #[inline(always)]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    /// −1, 0 or +1 with the sign of x (0 for 0 and NaN).
    #[inline(always)]
    fn signum0(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ZERO
        }
    }
}

macro_rules! impl_scalar {
    ($t:ty, $m:ident, $sin:path, $cos:path, $sincos:path, $tan:ident, $asin:ident, $acos:ident,
     $atan:ident, $atan2:ident, $sqrt:ident, $cbrt:ident, $pow:ident, $exp:ident, $log:ident, $log10:ident,
     $fabs:ident, $floor:ident, $pow_positive:path) => {
        impl Scalar for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const EPSILON: Self = <$t>::EPSILON;
            const PI: Self = core::$m::consts::PI;
            const DOUBLE: bool = <$t>::MANTISSA_DIGITS == f64::MANTISSA_DIGITS;

            #[inline(always)]
            fn c(v: f64) -> Self {
                v as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline(always)]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline(always)]
            fn tan(self) -> Self {
                libm::$tan(self)
            }
            #[inline(always)]
            fn asin(self) -> Self {
                libm::$asin(self)
            }
            #[inline(always)]
            fn acos(self) -> Self {
                libm::$acos(self)
            }
            #[inline(always)]
            fn atan(self) -> Self {
                libm::$atan(self)
            }
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                libm::$atan2(self, x)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                libm::$sqrt(self)
            }
            #[inline(always)]
            fn cbrt(self) -> Self {
                libm::$cbrt(self)
            }
            #[inline(always)]
            fn powf(self, y: Self) -> Self {
                libm::$pow(self, y)
            }
            #[inline(always)]
            fn pow_positive(self, y: Self) -> Self {
                $pow_positive(self, y)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                libm::$exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                libm::$log(self)
            }
            #[inline(always)]
            fn log10(self) -> Self {
                libm::$log10(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline(always)]
            fn floor(self) -> Self {
                libm::$floor(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn to_index(self) -> usize {
                self as usize
            }
        }
    };
}

impl_scalar!(
    f64,
    f64,
    libm::sin,
    libm::cos,
    libm::sincos,
    tan,
    asin,
    acos,
    atan,
    atan2,
    sqrt,
    cbrt,
    pow,
    exp,
    log,
    log10,
    fabs,
    floor,
    crate::math::power::pow_positive
);
// f32's sine and cosine in f32 arithmetic (libm's compute in f64, in software on a
// single-precision FPU): `math::trig_f32`.
impl_scalar!(
    f32,
    f32,
    crate::math::trig_f32::sin,
    crate::math::trig_f32::cos,
    crate::math::trig_f32::sin_cos,
    tanf,
    asinf,
    acosf,
    atanf,
    atan2f,
    sqrtf,
    cbrtf,
    powf,
    expf,
    logf,
    log10f,
    fabsf,
    floorf,
    pow_positive_f32
);

/// f32's xʸ for x > 0: libm's e^(y ln x), the same on the host and on the flight computer.
#[inline(always)]
fn pow_positive_f32(x: f32, y: f32) -> f32 {
    libm::expf(y * libm::logf(x))
}

/// True when every element of the slice is finite.
#[inline]
pub fn all_finite<S: Scalar>(v: &[S]) -> bool {
    v.iter().all(|x| x.is_finite())
}
