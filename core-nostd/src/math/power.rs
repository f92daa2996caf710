//! xʸ for x > 0 in f64 as e^(y ln x), with a logarithm and an exponential of short latency.
//!
//! Why not libm's: an atmosphere's pressure, p = p_b (T_b/T)^(g₀/(R L)) in the ISA's layers,
//! heads the longest chain of dependent operations in an evaluation of the aircraft (height →
//! temperature → pressure → density → dynamic pressure → loads → state derivatives), and in an
//! RK4 step each stage waits for the last. (FDC's atmosphere, the Beaver's, went further: its
//! f64 pressure is a tabulated polynomial of the height, `atmosphere/fdc.rs`.) libm's `log`
//! (fdlibm's) divides, s = f/(2 + f), before its polynomial;
//! its `exp` and `log` together take about 150 cycles (47 ns) from x to xʸ on the development
//! machine (a Zen 3 at 3.2 GHz, measured as a dependent chain), and leaving them out of an
//! evaluation (an experiment) saved 44 of its 133 ns. Here both are table-driven, without a
//! division: about 100 cycles (the figures are in the design notes). The method is the one of
//! ARM's optimized-routines (also glibc's and musl's since 2018) in its form without fused
//! multiply-add; the tables are our own (`tools/power_tables.py`).
//!
//! ln x: x = 2ᵏ z with z in [0.6855, 1.3711), picked by x's bit pattern; the top 7 bits of z's
//! mantissa (offset) pick an interval of centre c (1 exactly for the interval that holds 1, so
//! that ln x keeps its relative accuracy near x = 1), and with invc ≈ 1/c (a double) and
//! chi + clo = 1/invc,
//!
//! r = ((z − chi) − clo) · invc = z · invc − 1 (|r| < 2⁻⁸; z − chi is exact),
//! ln x = k ln 2 + ln(1/invc) + ln(1 + r), ln(1 + r) ≈ r − r²/2 + r³/3 − … + r⁷/7,
//!
//! the sums k ln 2 + ln c and + r with their rounding errors kept and added back with the low
//! parts of ln 2 and ln c.
//!
//! eʷ: n = round(w · 128/ln 2) (by adding 1.5 · 2⁵² and reading the bits), r = w − n ln 2/128
//! (ln 2/128 in two parts, the first short enough that n times it is exact). n is taken from
//! y (k ln 2 + ln c + r), which is known before the polynomial of ln(1 + r) is and differs from
//! w by at most 7.7 · 10⁻⁶ |y|: it is w's n except near a rounding boundary, where r stays
//! within 0.0028 for |y| up to about 12; where it does not, n is taken from w itself (never on
//! FDC's atmosphere; once in 10⁴ at the ISA's y = −17.1).
//! eʷ = 2^(n/128) eʳ, with 2^(n/128) = 2^⌊n/128⌋ · 2^(j/128) from the table (j = n mod 128,
//! the exponent added to the bits) and eʳ − 1 ≈ r + r²/2 + r³/6 + r⁴/24 + r⁵/120.
//!
//! Accuracy: that of the e^(y ln x) it replaces. ln x and the product w = y ln x are rounded to
//! doubles, which alone can put the result up to 3 |w| ulp off (|δw| ≤ |y| |ln x| 2⁻⁵² +
//! |w| 2⁻⁵³ is a relative error of xʸ); the atmospheres have |w| < 2. Against the exact xʸ
//! (`tests/tests/power.rs`, Python's decimal at 50 digits), the largest error of 1,500 random
//! points on FDC's atmosphere is 2.3 ulp (libm's e^(y ln x) 2.5), of 1,500 on the ISA layers
//! 3.1 (3.1), of 1,000 with x within 2⁻⁵ of 1 and |y| ≤ 50 0.7 (1.7); a single point can be an
//! ulp or two worse than libm's (a review's 150,000 points: FDC 2.6, ISA 4.2, against libm's
//! 2.8 and 4.2). The logarithm alone is within 0.77 ulp of ln x, the exponential within 0.51 of
//! eʷ. Where x is not positive and normal (zero, subnormal, negative, infinite, NaN) or
//! |w| > 700 (near over- and underflow), it is libm's e^(y ln x), bit for bit.

use super::power_tables::{EXP2, LOG, OFF};

/// ln 2 in two parts; the first has 11 trailing zero bits, so k times it is exact (|k| ≤ 1024
/// for normal x).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fefa_3800);
const LN2_LO: f64 = f64::from_bits(0x3d2e_f357_93c7_6730);
/// 128/ln 2.
const INV_LN2_N: f64 = f64::from_bits(0x4067_1547_652b_82fe);
/// ln 2/128 in two parts; the first has 20 trailing zero bits (n times it is exact for
/// |n| < 2²⁰, that is |w| < 5,600).
const LN2_HI_N: f64 = f64::from_bits(0x3f76_2e42_fef0_0000);
const LN2_LO_N: f64 = f64::from_bits(0x3d64_73de_6af2_78ed);
/// 1.5 · 2⁵²: w · 128/ln 2 + SHIFT rounds to an integer held in the low mantissa bits.
const SHIFT: f64 = f64::from_bits(0x4338_0000_0000_0000);
/// Largest |y ln x| computed here; beyond it eʷ is near over- or underflow.
const W_MAX: f64 = 700.0;
/// Largest |r| of the exponential's polynomial: ln 2/256 and the slack of an n taken early.
const R_MAX: f64 = 0.0028;

/// xʸ for x > 0 (see the module's documentation); NaN for x < 0.
#[inline(always)]
pub fn pow_positive(x: f64, y: f64) -> f64 {
    let ix = x.to_bits();
    if positive_normal(ix) {
        let (early, ln_x) = ln_normal(ix);
        let w = y * ln_x;
        if w.abs() <= W_MAX {
            return exp_small(w, y * early);
        }
    }
    // Zero, subnormal, negative, infinite or NaN x, or |y ln x| > 700 or NaN: libm's.
    libm::exp(y * libm::log(x))
}

/// ln x for x > 0: the power's logarithm (libm's `log` where x is not positive and normal).
/// Exposed for its accuracy test; within 0.77 ulp of the exact ln x on the 2,384 tested points.
pub fn ln(x: f64) -> f64 {
    let ix = x.to_bits();
    if !positive_normal(ix) {
        return libm::log(x);
    }
    ln_normal(ix).1
}

/// eʷ: the power's exponential (libm's `exp` where |w| > 700 or w is NaN). Exposed for its
/// accuracy test; within 0.51 ulp of the exact eʷ on the 2,100 tested points.
pub fn exp(w: f64) -> f64 {
    if w.abs() <= W_MAX {
        exp_small(w, w)
    } else {
        libm::exp(w)
    }
}

/// Whether the bit pattern `ix` is a positive normal number: from the smallest normal (bits
/// 0x0010…) up to, not including, +∞.
#[inline(always)]
fn positive_normal(ix: u64) -> bool {
    ix.wrapping_sub(0x0010_0000_0000_0000) < 0x7fe0_0000_0000_0000
}

/// ln x for x positive and normal, from its bit pattern `ix`, and a first part of it known
/// sooner, k ln 2 + ln c + r rounded (without ln(1 + r) − r, the low parts and the rounding
/// errors).
#[inline(always)]
fn ln_normal(ix: u64) -> (f64, f64) {
    let tmp = ix.wrapping_sub(OFF);
    let i = ((tmp >> 45) & 127) as usize;
    let k = (tmp as i64 >> 52) as f64;
    let z = f64::from_bits(ix.wrapping_sub(tmp & (0xfff << 52)));
    let [invc, chi, clo, logc_hi, logc_lo] = LOG[i];
    let r = ((z - chi) - clo) * invc;
    let r2 = r * r;
    // ln(1 + r) − r, in Estrin's order: −r²/2 + r³/3 − r⁴/4 + r⁵/5 − r⁶/6 + r⁷/7.
    let p = r2 * (-0.5 + r * (1.0 / 3.0)) + r2 * r2 * ((-0.25 + r * 0.2) + r2 * (-(1.0 / 6.0) + r * (1.0 / 7.0)));
    // k ln 2 + ln c + r with the rounding errors of both sums kept (Fast2Sum: |k ln 2| ≥ |ln c|
    // where k ≠ 0, and |k ln 2 + ln c| ≥ |r| or it is 0), added back with the low parts.
    let kl = k * LN2_HI;
    let t1 = kl + logc_hi;
    let e1 = (kl - t1) + logc_hi;
    let hi = t1 + r;
    let e2 = (t1 - hi) + r;
    let lo = k * LN2_LO + logc_lo;
    (hi, hi + (((lo + e1) + e2) + p))
}

/// eʷ for |w| ≤ [`W_MAX`], its n taken from `early` (an approximation of w) where that puts r
/// within [`R_MAX`].
#[inline(always)]
fn exp_small(w: f64, early: f64) -> f64 {
    let reduce = |v: f64| {
        let kd = v * INV_LN2_N + SHIFT;
        let n = kd - SHIFT;
        (kd.to_bits(), (w - n * LN2_HI_N) - n * LN2_LO_N)
    };
    let (mut ki, mut r) = reduce(early);
    if !(r.abs() <= R_MAX) {
        (ki, r) = reduce(w);
    }
    let (sbits, tail) = EXP2[(ki & 127) as usize];
    let scale = f64::from_bits(sbits.wrapping_add(ki << 45));
    let r2 = r * r;
    // eʳ − 1 (with the table's tail): r + r²/2 + r³/6 + r⁴/24 + r⁵/120.
    let q = tail + r + r2 * (0.5 + r * (1.0 / 6.0)) + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
    scale + scale * q
}
