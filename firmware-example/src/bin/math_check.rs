//! The design card's `micromath` measured on the board against `libm`: for sqrt, atan2, sin,
//! cos, tan and powf over the ranges the autopilot (and, for powf, the atmosphere) uses, the
//! largest error of each f32 library against libm's f64 result, and the cost of one call in
//! SysTick ticks (under QEMU's `-icount shift=0` a tick at 25 MHz is 40 guest instructions).
//!
//! Lines: `math FUNC RANGE points N libm_rel E libm_abs E micromath_rel E micromath_abs E` (each
//! E an f64's bit pattern in hex: core's float formatting has panic paths, and every program of
//! the firmware links under `prove-no-panic`) and
//! `cost FUNC calls K ticks_libm T ticks_micromath T ticks_empty T clock_hz F`. The relative
//! error is |y − y₆₄| / max(|y₆₄|, 1e-3) (the floor keeps zero crossings of atan2, sin, cos, tan
//! from dividing by nothing).
#![no_std]
#![no_main]

use core::fmt::Write;
use core::hint::black_box;
use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use dasmat_firmware_example::{board, uart};
use micromath::F32Ext;

/// Points per accuracy sweep.
const POINTS: u32 = 4096;
/// Calls per cost measurement.
const CALLS: usize = 256;

// One wrapper per function and library, never inlined: their sizes in the ELF are each
// library's flash cost (`llvm-nm --size-sort`), and each timed call is a real call.
#[inline(never)]
fn libm_sqrt(x: f32) -> f32 {
    libm::sqrtf(x)
}
#[inline(never)]
fn mm_sqrt(x: f32) -> f32 {
    F32Ext::sqrt(x)
}
#[inline(never)]
fn libm_atan2(y: f32, x: f32) -> f32 {
    libm::atan2f(y, x)
}
#[inline(never)]
fn mm_atan2(y: f32, x: f32) -> f32 {
    F32Ext::atan2(y, x)
}
#[inline(never)]
fn libm_sin(x: f32) -> f32 {
    libm::sinf(x)
}
#[inline(never)]
fn mm_sin(x: f32) -> f32 {
    F32Ext::sin(x)
}
#[inline(never)]
fn libm_cos(x: f32) -> f32 {
    libm::cosf(x)
}
#[inline(never)]
fn mm_cos(x: f32) -> f32 {
    F32Ext::cos(x)
}
#[inline(never)]
fn libm_tan(x: f32) -> f32 {
    libm::tanf(x)
}
#[inline(never)]
fn mm_tan(x: f32) -> f32 {
    F32Ext::tan(x)
}
#[inline(never)]
fn libm_powf(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}
#[inline(never)]
fn mm_powf(x: f32, y: f32) -> f32 {
    F32Ext::powf(x, y)
}
#[inline(never)]
fn empty(x: f32, _y: f32) -> f32 {
    x
}

/// A function of one or two f32 arguments (the second ignored by those of one).
type F2 = fn(f32, f32) -> f32;

/// The ISA troposphere's pressure exponent g₀/(R·L) (the atmosphere's powf).
const ISA_EXPONENT: f32 = 5.255_88;
/// π in f64.
const PI: f64 = core::f64::consts::PI;

/// A function of the sweep: its name, the range's label, the point k of `POINTS` as (a, b)
/// arguments, the f64 reference and the two f32 libraries.
struct Case {
    name: &'static str,
    range: &'static str,
    point: fn(f64) -> (f64, f64),
    reference: fn(f64, f64) -> f64,
    libm: F2,
    micromath: F2,
}

/// Largest (relative, absolute) error of `f` against `reference` over the sweep of `case`.
fn errors(case: &Case, f: F2) -> (f64, f64) {
    let (mut rel, mut abs) = (0.0f64, 0.0f64);
    for k in 0..POINTS {
        let (a, b) = (case.point)(k as f64 / (POINTS - 1) as f64);
        // The f32 arguments are what both libraries see; the reference takes the same values.
        let (a32, b32) = (a as f32, b as f32);
        let r = (case.reference)(a32 as f64, b32 as f64);
        let y = f(black_box(a32), black_box(b32)) as f64;
        let e = libm::fabs(y - r);
        abs = abs.max(e);
        rel = rel.max(e / libm::fabs(r).max(1e-3));
    }
    (rel, abs)
}

/// SysTick ticks of `CALLS` calls of `f` on the first `CALLS` points of the sweep.
fn cost(case: &Case, f: F2, syst: bool) -> u32 {
    let mut args = [(0.0f32, 0.0f32); CALLS];
    for (k, a) in args.iter_mut().enumerate() {
        let (x, y) = (case.point)(k as f64 / (CALLS - 1) as f64);
        *a = (x as f32, y as f32);
    }
    if !syst {
        return 0;
    }
    // Warm-up: QEMU translates the code once.
    let mut acc = 0.0f32;
    for &(a, b) in args.iter() {
        acc += black_box(f)(black_box(a), black_box(b));
    }
    let start = cortex_m::peripheral::SYST::get_current();
    for &(a, b) in args.iter() {
        acc += black_box(f)(black_box(a), black_box(b));
    }
    let end = cortex_m::peripheral::SYST::get_current();
    black_box(acc);
    start.wrapping_sub(end) & 0x00FF_FFFF
}

#[entry]
fn main() -> ! {
    let mut out = uart::Uart::uart0();
    let _ = writeln!(
        out,
        "math_check: micromath against libm on Cortex-M4F ({})",
        board::NAME
    );
    let syst = cortex_m::Peripherals::take().map(|p| {
        use cortex_m::peripheral::syst::SystClkSource;
        let mut s = p.SYST;
        s.set_clock_source(SystClkSource::Core);
        s.set_reload(0x00FF_FFFF);
        s.clear_current();
        s.enable_counter();
        s
    });
    let cases = [
        Case {
            // vn² + ve² for a horizontal speed of 0.5 to 120 m/s, log-spaced.
            name: "sqrt",
            range: "0.25..14400",
            point: |s| (0.25 * libm::pow(14_400.0 / 0.25, s), 0.0),
            reference: |a, _| libm::sqrt(a),
            libm: |a, _| libm_sqrt(a),
            micromath: |a, _| mm_sqrt(a),
        },
        Case {
            // The track χ = atan2(v_E, v_N): all headings at 50 m/s, short of the branch cut at
            // ±π by 0.001 rad (where the two libraries may pick opposite signs of π).
            name: "atan2",
            range: "track,all_headings",
            point: |s| {
                let c = (-PI + 2.0 * PI * s) * (1.0 - 1e-3 / PI);
                (50.0 * libm::sin(c), 50.0 * libm::cos(c))
            },
            reference: libm::atan2,
            libm: libm_atan2,
            micromath: mm_atan2,
        },
        Case {
            // The flight-path angle γ = atan2(−v_D, v_hor): climb and sink to ±15 m/s at 40 m/s.
            name: "atan2",
            range: "gamma,vd+-15,vhor40",
            point: |s| (-15.0 + 30.0 * s, 40.0),
            reference: libm::atan2,
            libm: libm_atan2,
            micromath: mm_atan2,
        },
        Case {
            name: "sin",
            range: "-pi..pi",
            point: |s| (-PI + 2.0 * PI * s, 0.0),
            reference: |a, _| libm::sin(a),
            libm: |a, _| libm_sin(a),
            micromath: |a, _| mm_sin(a),
        },
        Case {
            name: "cos",
            range: "-pi..pi",
            point: |s| (-PI + 2.0 * PI * s, 0.0),
            reference: |a, _| libm::cos(a),
            libm: |a, _| libm_cos(a),
            micromath: |a, _| mm_cos(a),
        },
        Case {
            // The ILS beam deviations (localizer and glideslope angles).
            name: "tan",
            range: "-0.5..0.5",
            point: |s| (-0.5 + s, 0.0),
            reference: |a, _| libm::tan(a),
            libm: |a, _| libm_tan(a),
            micromath: |a, _| mm_tan(a),
        },
        Case {
            // The atmosphere's (T/T₀)^(g₀/RL): 0 to 11 km and a little below sea level.
            name: "powf",
            range: "0.75..1.02^5.256",
            point: |s| (0.75 + 0.27 * s, ISA_EXPONENT as f64),
            reference: libm::pow,
            libm: libm_powf,
            micromath: mm_powf,
        },
    ];
    for case in cases.iter() {
        let (lr, la) = errors(case, case.libm);
        let (mr, ma) = errors(case, case.micromath);
        let _ = writeln!(
            out,
            "math {} {} points {POINTS} libm_rel {:016x} libm_abs {:016x} micromath_rel {:016x} micromath_abs {:016x}",
            case.name,
            case.range,
            lr.to_bits(),
            la.to_bits(),
            mr.to_bits(),
            ma.to_bits()
        );
    }
    // The cost: the wrappers themselves (the closures above only forward to them).
    let timed: [(&str, F2, F2); 6] = [
        ("sqrt", |a, _| libm_sqrt(a), |a, _| mm_sqrt(a)),
        ("atan2", libm_atan2, mm_atan2),
        ("sin", |a, _| libm_sin(a), |a, _| mm_sin(a)),
        ("cos", |a, _| libm_cos(a), |a, _| mm_cos(a)),
        ("tan", |a, _| libm_tan(a), |a, _| mm_tan(a)),
        ("powf", libm_powf, mm_powf),
    ];
    let on = syst.is_some();
    for (name, l, m) in timed {
        let Some(case) = cases.iter().find(|c| c.name == name) else {
            continue;
        };
        let (tl, tm, te) = (cost(case, l, on), cost(case, m, on), cost(case, empty, on));
        let _ = writeln!(
            out,
            "cost {name} calls {CALLS} ticks_libm {tl} ticks_micromath {tm} ticks_empty {te} clock_hz {}",
            board::CLOCK_HZ
        );
    }
    let _ = writeln!(out, "math_check: ok");
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}
