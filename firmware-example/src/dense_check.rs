//! The common half of `eig_core` and `eig_nalgebra` (feature `measure-nalgebra`): the same
//! dense work done with the core's own code or with `nalgebra`, so that the two ELF files'
//! flash and the two runs' SysTick ticks compare the libraries: the eigenvalues of a 12×12 f64
//! matrix (the size of the Beaver's A) and a 12-unknown f32 linear solve (the trim's Newton
//! step). Output is integers and bit patterns only, so that `prove-no-panic` builds link when
//! the library itself has no panic path.

use crate::{board, uart};
use core::fmt::Write;
use core::hint::black_box;
use cortex_m_semihosting::debug;

/// The size of the problems.
pub const N: usize = 12;

/// A dense 12×12 matrix with real and complex eigenvalues, from arguments the compiler cannot
/// see through: aᵢⱼ = (sin(1 + 12 i + j) + sign(j − i)) / (1 + |i − j|), minus 2 on the
/// diagonal (the skew part gives complex pairs).
pub fn matrix() -> [[f64; N]; N] {
    let mut a = [[0.0; N]; N];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let k = black_box((1 + N * i + j) as f64);
            let skew = if j > i {
                1.0
            } else if j < i {
                -1.0
            } else {
                0.0
            };
            *v = (libm::sin(k) + skew) / (1.0 + libm::fabs(i as f64 - j as f64));
            if i == j {
                *v -= 2.0;
            }
        }
    }
    a
}

/// SysTick ticks of one call of `f` (under 2^24 ticks).
pub fn ticks<R>(f: impl FnOnce() -> R) -> (R, u32) {
    let a = cortex_m::peripheral::SYST::get_current();
    let r = f();
    let b = cortex_m::peripheral::SYST::get_current();
    (r, a.wrapping_sub(b) & 0x00FF_FFFF)
}

/// Starts SysTick, free running at the core clock.
pub fn start_systick() {
    use cortex_m::peripheral::syst::SystClkSource;
    if let Some(p) = cortex_m::Peripherals::take() {
        let mut s = p.SYST;
        s.set_clock_source(SystClkSource::Core);
        s.set_reload(0x00FF_FFFF);
        s.clear_current();
        s.enable_counter();
    }
}

/// Prints the results (the sum of the eigenvalues' real parts and of |imaginary parts| as f64
/// bits, the solution's bits) and the ticks, then ends the emulation.
pub fn report(lib: &str, eig: Option<[(f64, f64); N]>, eig_ticks: u32, x: Option<[f32; N]>, lu_ticks: u32) -> ! {
    let mut out = uart::Uart::uart0();
    let _ = writeln!(out, "dense_check: {lib} on Cortex-M4F ({})", board::NAME);
    if let Some(e) = eig {
        let re: f64 = e.iter().map(|v| v.0).sum();
        let im: f64 = e.iter().map(|v| libm::fabs(v.1)).sum();
        let _ = writeln!(out, "eig sum_re {:016x} sum_abs_im {:016x}", re.to_bits(), im.to_bits());
    }
    if let Some(x) = x {
        let _ = write!(out, "x");
        for v in x {
            let _ = write!(out, " {:08x}", v.to_bits());
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(out, "ticks eig {eig_ticks} lu {lu_ticks} clock_hz {}", board::CLOCK_HZ);
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}
