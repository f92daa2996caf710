//! The core's f32 sine and cosine (`math::trig_f32`, f32 arithmetic only, for the flight
//! computer's single-precision FPU) against the exact values (std's f64 functions of the same
//! argument): within 2 ulp of f32 over |x| ≤ 1,000 rad, densely and at the quadrant
//! boundaries; exact at 0; NaN for NaN and infinities; libm's own reduction beyond 6,000 rad.
//! What it saves on board is in `dasmat bench --firmware` (instructions per RK4 step).

use dasmat_core::math::trig_f32::{cos, sin, sin_cos, REDUCED_UP_TO};

/// |got − exact| in units of the last place of f32 at the exact value.
fn ulps(got: f32, exact: f64) -> f64 {
    let e = exact as f32;
    let ulp = if e == 0.0 {
        f32::from_bits(1) as f64
    } else {
        (f32::from_bits(e.abs().to_bits() + 1) - e.abs()) as f64
    };
    (got as f64 - exact).abs() / ulp
}

#[test]
fn sine_and_cosine_are_within_two_ulp_of_the_exact_values() {
    let mut worst = (0.0f64, 0.0f32, "");
    let mut check = |x: f32| {
        let (s, c) = sin_cos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (sin(x).to_bits(), cos(x).to_bits()),
            "x = {x}"
        );
        let xd = x as f64;
        for (got, exact, what) in [(s, xd.sin(), "sin"), (c, xd.cos(), "cos")] {
            let u = ulps(got, exact);
            if u > worst.0 {
                worst = (u, x, what);
            }
        }
    };
    // Dense over ±1,000 rad (2·10⁶ points), and every f32 of [−4, 4] on a coarse bit stride.
    let n = 2_000_000;
    for i in 0..=n {
        check(-1000.0 + 2000.0 * i as f32 / n as f32);
    }
    for bits in (0..0x4080_0000u32).step_by(97) {
        check(f32::from_bits(bits));
        check(-f32::from_bits(bits));
    }
    // Around the quadrant boundaries k·π/4, where the reduction cancels most.
    for k in -1200..=1200 {
        let b = (k as f64 * std::f64::consts::FRAC_PI_4) as f32;
        let mut x = b;
        for _ in 0..40 {
            check(x);
            x = f32::from_bits(x.to_bits() + 1);
        }
        x = b;
        for _ in 0..40 {
            check(x);
            x = f32::from_bits(x.to_bits().wrapping_sub(1));
        }
    }
    println!("largest error {:.3} ulp: {} at x = {}", worst.0, worst.2, worst.1);
    assert!(worst.0 <= 2.0, "{:.3} ulp: {} at x = {}", worst.0, worst.2, worst.1);
}

#[test]
fn zeros_limits_and_non_finite_arguments() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    assert!(sin(-0.0).is_sign_negative() && sin(-0.0) == 0.0);
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}: {s} {c}");
    }
    // Beyond the reduced range: still within 2 ulp (libm's reduction).
    for x in [REDUCED_UP_TO, REDUCED_UP_TO * 1.0001, 1e5, 3.4e38, -7.7e6] {
        let (s, c) = sin_cos(x);
        assert!(
            ulps(s, (x as f64).sin()) <= 2.0 && ulps(c, (x as f64).cos()) <= 2.0,
            "{x}"
        );
    }
}
