//! Measurements behind the design notes' "The design card's packages" (issue 15): `nalgebra`
//! against the core's own dense math (the Beaver's eigenvalues, the Newton step's LU solve) on
//! the host, and `micromath` against `libm` on the emulated board (`math_check`). Ignored: they
//! print figures, they do not check a contract. Run with
//! `cargo test -j 1 --release -p dasmat-tests --test packages_measure -- --ignored --nocapture`
//! (release: the figures are per-call times).

use dasmat_core::aircraft::beaver::{beaver, cruise_request, NX};
use dasmat_core::math::dense::solve_in_place;
use dasmat_core::math::eigen::eigenvalues;
use dasmat_core::math::Complex;
use dasmat_core::outputs::SignalId;
use dasmat_tests::qemu::{firmware, firmware_available, Qemu, Serial};
use nalgebra::{DMatrix, SMatrix, SVector};
use std::hint::black_box;
use std::time::{Duration, Instant};

type C64 = nalgebra::Complex<f64>;

/// The Beaver's 12×12 A at FDC's cruise trim (the core's own trim and linearization, f64).
fn beaver_a() -> [[f64; NX]; NX] {
    let ac = beaver::<f64>();
    let t = ac.trim(&cruise_request()).unwrap();
    ac.linearize(&t.x, &t.u, [SignalId::Alpha]).unwrap().a
}

/// Microseconds per call of `f`: the fastest of 7 batches of `n` calls (the machine is shared;
/// the fastest batch is the least disturbed one).
fn micros(n: u32, mut f: impl FnMut()) -> f64 {
    (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed()
        })
        .min()
        .unwrap_or(Duration::ZERO)
        .as_secs_f64()
        * 1e6
        / n as f64
}

/// The backward error of an eigenvalue λ = a + ib of A: σ_min(A − λI) / ‖A‖₂ (0 for an exact
/// one; a small multiple of ε for a backward-stable algorithm), the complex matrix taken as its
/// real 2N×2N form [[A − aI, bI], [−bI, A − aI]], whose singular values are its own, twice.
/// nalgebra's SVD sets singular values below about ε‖A‖ to 0, so 0 here means "below ε".
fn backward_error(a: &[[f64; NX]; NX], l: C64) -> f64 {
    let m = DMatrix::<f64>::from_fn(2 * NX, 2 * NX, |r, c| {
        let (i, j) = (r % NX, c % NX);
        let diag = if i == j { 1.0 } else { 0.0 };
        match (r < NX, c < NX) {
            (true, true) | (false, false) => a[i][j] - l.re * diag,
            (true, false) => l.im * diag,
            (false, true) => -l.im * diag,
        }
    });
    let norm = DMatrix::<f64>::from_fn(NX, NX, |i, j| a[i][j]).singular_values().max();
    m.singular_values().iter().fold(f64::INFINITY, |s, v| s.min(*v)) / norm
}

/// The two spectra matched greedily: the largest |λ_core − λ_nalgebra| / max(|λ|, 1e-3).
fn spectrum_gap(core: &[Complex], na: &[C64]) -> f64 {
    let mut left: Vec<C64> = na.to_vec();
    let mut worst = 0.0f64;
    for c in core {
        let c = C64::new(c.re, c.im);
        let (k, d) = left
            .iter()
            .enumerate()
            .map(|(k, l)| (k, (l - c).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        worst = worst.max(d / c.norm().max(1e-3));
        left.swap_remove(k);
    }
    worst
}

#[test]
#[ignore = "prints the nalgebra figures of the design notes"]
fn nalgebra_against_the_core_dense_math() {
    let a = beaver_a();
    // Eigenvalues of the 12×12 A: the core's Hessenberg + Francis QR against nalgebra's Schur.
    let core = eigenvalues(&a).unwrap();
    let m = SMatrix::<f64, NX, NX>::from_fn(|i, j| a[i][j]);
    let na = m.complex_eigenvalues();
    let na: Vec<C64> = na.iter().copied().collect();
    let core_bw = core
        .iter()
        .map(|l| backward_error(&a, C64::new(l.re, l.im)))
        .fold(0.0, f64::max);
    let na_bw = na.iter().map(|&l| backward_error(&a, l)).fold(0.0, f64::max);
    let trace: f64 = (0..NX).map(|i| a[i][i]).sum();
    let core_tr = (core.iter().map(|l| l.re).sum::<f64>() - trace).abs();
    let na_tr = (na.iter().map(|l| l.re).sum::<f64>() - trace).abs();
    let t_core = micros(2000, || {
        black_box(eigenvalues(black_box(&a)).ok());
    });
    let t_na = micros(2000, || {
        black_box(black_box(&m).complex_eigenvalues());
    });
    println!("eigenvalues of the Beaver's A (12x12, cruise):");
    for (c, n) in core.iter().zip(&na) {
        println!(
            "  core {:+.9e} {:+.9e}i   nalgebra {:+.9e} {:+.9e}i",
            c.re, c.im, n.re, n.im
        );
    }
    println!(
        "  largest relative gap between the spectra {:.2e}",
        spectrum_gap(&core, &na)
    );
    println!("  backward error max sigma_min(A - lI)/|A|: core {core_bw:.2e}, nalgebra {na_bw:.2e} (0: below eps)");
    let l0 = C64::new(core[0].re, core[0].im);
    println!(
        "  control: the same measure at l1 (1 + 1e-9): {:.2e}",
        backward_error(&a, l0 * (1.0 + 1e-9))
    );
    println!("  |sum l - trace A|: core {core_tr:.2e}, nalgebra {na_tr:.2e}");
    println!("  time per call: core {t_core:.2} us, nalgebra {t_na:.2} us");

    // The Newton step's linear solve, 12 unknowns: the core's Gaussian elimination with partial
    // pivoting against nalgebra's LU (partial pivoting), on the trim's own kind of matrix (A
    // plus the identity, nonsingular) and a right-hand side of ones.
    let mut j = a;
    for (i, row) in j.iter_mut().enumerate() {
        row[i] += 1.0;
    }
    let b = [1.0f64; NX];
    let core_x = {
        let (mut jj, mut bb) = (j, b);
        assert!(solve_in_place(&mut jj, &mut bb, NX));
        bb
    };
    let jm = SMatrix::<f64, NX, NX>::from_fn(|r, c| j[r][c]);
    let bv = SVector::<f64, NX>::from_column_slice(&b);
    let na_x = jm.lu().solve(&bv).unwrap();
    let resid = |x: &[f64]| {
        (0..NX)
            .map(|r| ((0..NX).map(|c| j[r][c] * x[c]).sum::<f64>() - b[r]).abs())
            .fold(0.0, f64::max)
    };
    let t_core = micros(20_000, || {
        let (mut jj, mut bb) = (black_box(j), black_box(b));
        black_box(solve_in_place(&mut jj, &mut bb, NX));
        black_box(bb);
    });
    let t_na = micros(20_000, || {
        black_box(black_box(jm).lu().solve(&black_box(bv)));
    });
    println!("linear solve 12x12 (A + I) x = 1, f64:");
    println!(
        "  residual max|Jx - b|: core {:.2e}, nalgebra {:.2e}",
        resid(&core_x),
        resid(na_x.as_slice())
    );
    println!("  time per call: core {t_core:.3} us, nalgebra {t_na:.3} us");

    // The same in f32 (the firmware's precision; the core's solver is generic).
    let j32: [[f32; NX]; NX] = core::array::from_fn(|r| core::array::from_fn(|c| j[r][c] as f32));
    let b32 = [1.0f32; NX];
    let jm32 = SMatrix::<f32, NX, NX>::from_fn(|r, c| j32[r][c]);
    let bv32 = SVector::<f32, NX>::from_column_slice(&b32);
    let core32 = {
        let (mut jj, mut bb) = (j32, b32);
        assert!(solve_in_place(&mut jj, &mut bb, NX));
        bb
    };
    let na32 = jm32.lu().solve(&bv32).unwrap();
    let err32 = |x: &[f32]| {
        (0..NX)
            .map(|k| (x[k] as f64 - core_x[k]).abs() / core_x[k].abs().max(1e-3))
            .fold(0.0, f64::max)
    };
    let t_core = micros(20_000, || {
        let (mut jj, mut bb) = (black_box(j32), black_box(b32));
        black_box(solve_in_place(&mut jj, &mut bb, NX));
        black_box(bb);
    });
    let t_na = micros(20_000, || {
        black_box(black_box(jm32).lu().solve(&black_box(bv32)));
    });
    println!("linear solve 12x12, f32:");
    println!(
        "  largest relative error against the f64 solution: core {:.2e}, nalgebra {:.2e}",
        err32(&core32),
        err32(na32.as_slice())
    );
    println!("  time per call: core {t_core:.3} us, nalgebra {t_na:.3} us");
}

/// The value after `key` in a whitespace-separated line.
fn word<'a>(words: &[&'a str], key: &str) -> &'a str {
    let k = words
        .iter()
        .position(|w| *w == key)
        .unwrap_or_else(|| panic!("no {key} in {words:?}"));
    words[k + 1]
}

/// A number after `key`.
fn field(words: &[&str], key: &str) -> f64 {
    word(words, key).parse().unwrap()
}

/// An f64 after `key`, printed as its bit pattern in hex.
fn bits(words: &[&str], key: &str) -> f64 {
    f64::from_bits(u64::from_str_radix(word(words, key), 16).unwrap())
}

#[test]
#[ignore = "prints the micromath figures of the design notes (QEMU)"]
fn micromath_against_libm_on_the_board() {
    if !firmware_available(true) {
        return;
    }
    let elf = firmware("math_check");
    // -icount shift=0: a guest nanosecond is one instruction, a 25 MHz tick 40 of them.
    let (status, text) = Qemu::boot(&elf, Serial::Stdio, true).finish(Duration::from_secs(120));
    assert_eq!(status, Some(0), "{text}");
    println!("| function | range | libm max rel. error | micromath max rel. error | micromath max abs. error |");
    for l in text.lines().filter(|l| l.starts_with("math ")) {
        let w: Vec<&str> = l.split_whitespace().collect();
        println!(
            "| {} | {} | {:.1e} | {:.1e} | {:.1e} |",
            w[1],
            w[2],
            bits(&w, "libm_rel"),
            bits(&w, "micromath_rel"),
            bits(&w, "micromath_abs")
        );
    }
    println!("| function | libm instructions/call | micromath instructions/call |");
    for l in text.lines().filter(|l| l.starts_with("cost ")) {
        let w: Vec<&str> = l.split_whitespace().collect();
        let per = 1e9 / field(&w, "clock_hz") / field(&w, "calls");
        let empty = field(&w, "ticks_empty");
        println!(
            "| {} | {:.0} | {:.0} |",
            w[1],
            (field(&w, "ticks_libm") - empty) * per,
            (field(&w, "ticks_micromath") - empty) * per
        );
    }
}
