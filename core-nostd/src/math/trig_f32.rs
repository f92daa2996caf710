//! Sine and cosine of an f32 in f32 arithmetic only.
//!
//! libm's `sinf`, `cosf` and `sincosf` reduce and evaluate in f64: exact, but on a Cortex-M4F,
//! whose FPU is single precision, every f64 operation is a software routine, and one `sincosf`
//! costs about 1,300 instructions, two thirds of the Beaver's f32 RK4 step (five per
//! evaluation: α, β and the three Euler angles). Here the argument is reduced by π/2 in four
//! parts (Cody–Waite): r = (((x − k·A) − k·B) − k·C) − k·D with A + B + C + D ≈ π/2, A, B and C
//! short enough that their products with k are exact for |k| < 2¹², so that r near a zero of
//! the result keeps its relative accuracy; then
//! sin r and cos r on |r| ≤ π/4 are the odd and even minimax polynomials (Cephes' single
//! precision coefficients):
//!
//! sin r ≈ r + r³ (s₁ + r² (s₂ + r² s₃)),  cos r ≈ 1 − r²/2 + r⁴ (c₁ + r² (c₂ + r² c₃)),
//!
//! and the quadrant k mod 4 picks and signs them. Largest error against the exact values over
//! |x| ≤ 1,000 and at the quadrant boundaries (`tests/tests/trig_f32.rs`): 1.6 ulp of f32
//! (libm's: under 1 ulp). Beyond
//! [`REDUCED_UP_TO`] rad, and for infinities and NaN, libm's functions are used. The same code
//! runs on the host and on the flight computer, so the two still agree bit for bit.

/// Largest |x| (rad) reduced here; beyond it libm's `sincosf` (its exact reduction) is used.
pub const REDUCED_UP_TO: f32 = 6000.0;

/// 2/π.
const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
/// π/2 in four parts: A = 1.5703125 (8 significant bits), B ≈ 4.8375e-4 and C ≈ 7.5495e-8 (12
/// bits each), D ≈ 2.5633e-12 (the rest, rounded); |A + B + C + D − π/2| ≈ 8e-20.
const A: f32 = f32::from_bits(0x3fc9_0000);
const B: f32 = f32::from_bits(0x39fd_a000);
const C: f32 = f32::from_bits(0x33a2_2000);
const D: f32 = f32::from_bits(0x2c34_611a);
/// Below this |x|, sin x rounds to x and cos x to 1 (x³/6 and x²/2 are under half an ulp).
const TINY: f32 = 1.0 / 8192.0;
/// sin: r + r³ (S1 + r² (S2 + r² S3)).
const S1: f32 = -1.666_665_5e-1;
const S2: f32 = 8.332_161e-3;
const S3: f32 = -1.951_529_6e-4;
/// cos: 1 − r²/2 + r⁴ (C1 + r² (C2 + r² C3)).
const C1: f32 = 4.166_664_6e-2;
const C2: f32 = -1.388_731_6e-3;
const C3: f32 = 2.443_315_7e-5;

/// (sin x, cos x). Not inlined: one copy serves every call site (flash on the board).
#[inline(never)]
pub fn sin_cos(x: f32) -> (f32, f32) {
    if !(x.abs() <= REDUCED_UP_TO) {
        return libm::sincosf(x);
    }
    if x.abs() < TINY {
        return (x, 1.0);
    }
    // The nearest quadrant k (|k| < 4,000: a conversion that cannot saturate).
    let t = x * FRAC_2_PI;
    let k = (t + if t < 0.0 { -0.5 } else { 0.5 }) as i32;
    let kf = k as f32;
    let r = (((x - kf * A) - kf * B) - kf * C) - kf * D;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * S3));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * C3));
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x.
#[inline]
pub fn sin(x: f32) -> f32 {
    sin_cos(x).0
}

/// cos x.
#[inline]
pub fn cos(x: f32) -> f32 {
    sin_cos(x).1
}
