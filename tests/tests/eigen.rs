//! The fixed-size eigen-solver: known spectra, residuals ‖A v − λ v‖, trace and determinant.

use dasmat_core::math::eigen::{eigenvalues, eigenvector, EigenError};
use dasmat_core::math::Complex;

/// Companion matrix of the monic polynomial with the given roots (real coefficients).
fn companion<const N: usize>(roots: &[Complex; N]) -> [[f64; N]; N] {
    // Expand Π (x − r) with complex arithmetic; the result is real for conjugate pairs.
    let mut c = vec![Complex::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![Complex::ZERO; c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i] = next[i] + *ci;
            next[i + 1] = next[i + 1] - *ci * *r;
        }
        c = next;
    }
    let mut a = [[0.0; N]; N];
    for j in 0..N {
        a[0][j] = -c[j + 1].re;
    }
    for i in 1..N {
        a[i][i - 1] = 1.0;
    }
    a
}

fn residual<const N: usize>(a: &[[f64; N]; N], l: Complex, v: &[Complex; N]) -> f64 {
    (0..N)
        .map(|i| {
            let mut s = Complex::ZERO;
            for j in 0..N {
                s = s + v[j].scale(a[i][j]);
            }
            (s - l * v[i]).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn companion_matrix_roots_are_found() {
    let roots = [
        Complex::new(-1.0, 0.0),
        Complex::new(-2.5, 0.0),
        Complex::new(-0.3, 1.7),
        Complex::new(-0.3, -1.7),
        Complex::new(0.05, 0.2),
        Complex::new(0.05, -0.2),
        Complex::new(-4.0, 0.0),
    ];
    let a = companion(&roots);
    let ev = eigenvalues(&a).unwrap();
    for r in &roots {
        let best = ev.iter().map(|e| (*e - *r).abs()).fold(f64::INFINITY, f64::min);
        assert!(best < 1e-9, "root {r:?} not found in {ev:?}");
    }
}

#[test]
fn general_matrix_eigenpairs_satisfy_the_definition() {
    // A fixed pseudo-random 12×12 matrix.
    let mut seed = 12345u64;
    let mut a = [[0.0; 12]; 12];
    for row in a.iter_mut() {
        for v in row.iter_mut() {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            *v = ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
        }
    }
    let ev = eigenvalues(&a).unwrap();
    let trace: f64 = (0..12).map(|i| a[i][i]).sum();
    let sum: Complex = ev.iter().fold(Complex::ZERO, |s, e| s + *e);
    assert!((sum.re - trace).abs() < 1e-12 && sum.im.abs() < 1e-12);
    for l in &ev {
        let v = eigenvector(&a, *l).unwrap();
        assert!(residual(&a, *l, &v) < 1e-8, "residual for {l:?}");
    }
}

#[test]
fn defective_and_zero_matrices() {
    // Jordan block: double eigenvalue 2, and zeros.
    let a = [[2.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]];
    let ev = eigenvalues(&a).unwrap();
    assert!(ev.iter().filter(|e| (e.re - 2.0).abs() < 1e-7).count() == 2);
    assert!(ev.iter().any(|e| e.abs() < 1e-12));
    assert_eq!(eigenvalues(&[[0.0; 4]; 4]).unwrap(), [Complex::ZERO; 4]);
    assert_eq!(eigenvalues(&[[f64::NAN, 0.0], [0.0, 1.0]]), Err(EigenError::NotFinite));
}
