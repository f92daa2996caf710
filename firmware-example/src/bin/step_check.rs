//! Example flight-computer firmware: links `dasmat-core`, runs the Beaver model (f32) on board
//! and reports over UART0.
//!
//! For now it evaluates the Beaver's derivatives and takes one RK4 step from FDC's 45 m/s,
//! 6000 ft trim, printing the results with their f32 bit patterns so the host can compare them
//! with its own f32 run bit for bit. Then it ends the emulation through semihosting.
#![no_std]
#![no_main]

#[path = "../uart.rs"]
#[allow(dead_code)] // the receive half serves the flight-computer binary
mod uart;

use core::fmt::Write;
use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use dasmat_core::aircraft::beaver::{beaver, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
#[cfg(feature = "panic-halt")]
use panic_halt as _;

#[cfg(all(feature = "prove-no-panic", not(feature = "panic-halt")))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    extern "C" {
        /// Deliberately undefined: referencing it makes any reachable panic a link error.
        fn dasmat_core_code_reachable_from_main_can_panic() -> !;
    }
    // SAFETY: never called when the link succeeds; the link fails if it could be.
    unsafe { dasmat_core_code_reachable_from_main_can_panic() }
}

/// FDC's trim at 45 m/s, 1828.8 m (reference README), as f32.
const X0: [f32; NX] = [
    45.0,
    0.144_388_76,
    -0.014_713_3,
    0.0,
    0.0,
    0.0,
    0.0,
    0.144_388_76,
    0.0,
    0.0,
    0.0,
    1828.8,
];
const U0: [f32; 6] = [-0.042_522_08, 0.009_141_45, -0.045_971_38, 0.0, 1800.0, 21.071_626];

#[entry]
fn main() -> ! {
    let mut out = uart::Uart::uart0();
    let ac = beaver::<f32>();
    let _ = writeln!(out, "dasmat-firmware: {} f32 model on Cortex-M4F", ac.name);
    let mut f = |_t: f32, x: &[f32; NX]| ac.derivatives(x, &U0, &WindInput::CALM);
    match (f(0.0, &X0), rk4_step(&mut f, 0.0, &X0, 0.01)) {
        (Ok(xdot), Ok(x1)) => {
            for (name, v) in [("xdot", &xdot), ("x1", &x1)] {
                let _ = write!(out, "{name}");
                for e in v.iter() {
                    let _ = write!(out, " {:08x}", e.to_bits());
                }
                let _ = writeln!(out);
            }
            // Integers only: core's float formatting carries panic paths (see `prove-no-panic`).
            let _ = writeln!(
                out,
                "V1 = {} mm/s, H1 = {} mm",
                (x1[0] * 1000.0) as i32,
                (x1[11] * 1000.0) as i32
            );
            let _ = writeln!(out, "dasmat-firmware: ok");
            debug::exit(debug::EXIT_SUCCESS);
        }
        (Err(e), _) | (_, Err(e)) => {
            let _ = writeln!(out, "dasmat-firmware: model error: {e}");
            debug::exit(debug::EXIT_FAILURE);
        }
    }
    loop {
        cortex_m::asm::wfi();
    }
}
