//! The dense check with the core's own code: `dasmat_core::math::eigen::eigenvalues` and
//! `dasmat_core::math::dense::solve_in_place` (see `dense_check`).
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use dasmat_core::math::dense::solve_in_place;
use dasmat_core::math::eigen::eigenvalues;
use dasmat_firmware_example::dense_check::{matrix, report, start_systick, ticks, N};

#[entry]
fn main() -> ! {
    start_systick();
    let a = matrix();
    let (eig, te) = ticks(|| eigenvalues(&a).ok());
    let eig = eig.map(|e| e.map(|c| (c.re, c.im)));
    let mut j: [[f32; N]; N] = a.map(|r| r.map(|v| v as f32));
    let mut b = [1.0f32; N];
    let (ok, tl) = ticks(|| solve_in_place(&mut j, &mut b, N));
    report("core", eig, te, ok.then_some(b), tl)
}
