//! The Beaver's state derivatives against FDC's stored values
//! (`reference/beaver/golden_derivatives.csv`), and the f32 model against the f64 model.

use dasmat_core::aircraft::beaver::{beaver, NU, NX};
use dasmat_core::wind::WindInput;
use dasmat_core::Scalar;
use dasmat_tests::{reference_dir, Csv};

const STATES: [&str; 12] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
];
const INPUTS: [&str; 6] = ["deltae", "deltaa", "deltar", "deltaf", "n", "pz"];

/// State and inputs of one golden row (absent columns — p, q, r, ψ, φ, xe, ye — are zero).
fn point(csv: &Csv, row: usize) -> ([f64; NX], [f64; NU]) {
    let mut x = [0.0; NX];
    for (i, s) in STATES.iter().enumerate() {
        if csv.header.iter().any(|h| h == s) {
            x[i] = csv.num(row, s);
        }
    }
    let u = core::array::from_fn(|i| csv.num(row, INPUTS[i]));
    (x, u)
}

fn golden() -> Csv {
    Csv::read(&reference_dir().join("beaver/golden_derivatives.csv"))
}

#[test]
fn beaver_derivatives_match_fdc_to_1e_12() {
    let csv = golden();
    assert!(csv.rows.len() >= 4, "expected the four FDC trim files");
    let ac = beaver::<f64>();
    let mut worst = 0.0f64;
    for row in 0..csv.rows.len() {
        let (x, u) = point(&csv, row);
        let xdot = ac
            .derivatives(&x, &u, &WindInput::CALM)
            .expect("golden point evaluates");
        for (i, s) in STATES.iter().enumerate() {
            let want = csv.num(row, &format!("{s}dot"));
            let err = (xdot[i] - want).abs();
            worst = worst.max(err);
            assert!(
                err <= 1e-12,
                "{}: {s}dot = {:.17e}, FDC {want:.17e}, error {err:.3e}",
                csv.rows[row][0],
                xdot[i]
            );
        }
    }
    println!("worst absolute error over {} rows: {worst:.3e}", csv.rows.len());
}

/// Scale of each derivative used for the f32 comparison: g for V̇, g/V for α̇ and β̇, the
/// angular acceleration a 1 % moment coefficient gives for the rates, V for the positions.
fn scale(i: usize, x: &[f64; NX]) -> f64 {
    let g = 9.80665;
    match i {
        0 => g,
        1 | 2 => g / x[0],
        3..=5 => 0.01 * 0.5 * 1.0 * x[0] * x[0] * 23.23 * 14.63 / 5368.39,
        6..=8 => g / x[0],
        _ => x[0],
    }
}

#[test]
fn f32_model_agrees_with_f64_model() {
    // Each derivative is a sum of terms of the size of its scale (forces of order m g cancel
    // to leave V̇ ~ 1e-4): f32 rounds each term to about 6e-8 relative, and some tens of
    // operations accumulate, so the f32 result should lie within 2e-6 of the scale.
    const REL: f64 = 2e-6;
    let csv = golden();
    let (a64, a32) = (beaver::<f64>(), beaver::<f32>());
    let mut worst = 0.0f64;
    for row in 0..csv.rows.len() {
        let (x, u) = point(&csv, row);
        let d64 = a64.derivatives(&x, &u, &WindInput::CALM).unwrap();
        let x32 = x.map(|v| v as f32);
        let u32_ = u.map(|v| v as f32);
        let d32 = a32.derivatives(&x32, &u32_, &WindInput::CALM).unwrap();
        for i in 0..NX {
            let rel = (d32[i].to_f64() - d64[i]).abs() / scale(i, &x);
            worst = worst.max(rel);
            assert!(
                rel <= REL,
                "row {row} {}dot: f32 {} vs f64 {}, {rel:.2e} of scale",
                STATES[i],
                d32[i],
                d64[i]
            );
        }
    }
    println!("worst f32 deviation: {worst:.2e} of the derivative's scale");
}
