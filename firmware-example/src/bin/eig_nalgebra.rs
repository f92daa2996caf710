//! The dense check with `nalgebra` (no_std, `libm`): `complex_eigenvalues` (Schur) and
//! `lu().solve` on fixed-size matrices (see `dense_check`). Built only with the feature
//! `measure-nalgebra`.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use dasmat_firmware_example::dense_check::{matrix, report, start_systick, ticks, N};
use nalgebra::{SMatrix, SVector};

#[entry]
fn main() -> ! {
    start_systick();
    let a = matrix();
    let m = SMatrix::<f64, N, N>::from_fn(|i, j| a[i][j]);
    let (eig, te) = ticks(|| m.complex_eigenvalues());
    let eig: [(f64, f64); N] = core::array::from_fn(|k| eig.get(k).map(|c| (c.re, c.im)).unwrap_or_default());
    let j = SMatrix::<f32, N, N>::from_fn(|r, c| a[r][c] as f32);
    let b = SVector::<f32, N>::repeat(1.0);
    let (x, tl) = ticks(|| j.lu().solve(&b));
    let x = x.map(|x| core::array::from_fn(|k| x.get(k).copied().unwrap_or_default()));
    report("nalgebra", Some(eig), te, x, tl)
}
