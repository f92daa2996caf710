//! Example flight-computer firmware: links `dasmat-core`, runs the Beaver model (f32) on board
//! and reports over UART0.
//!
//! For now it evaluates the Beaver's derivatives and takes one RK4 step from FDC's 45 m/s,
//! 6000 ft trim, printing the results with their f32 bit patterns so the host can compare them
//! with its own f32 run bit for bit. Then it times `BENCH_STEPS` more RK4 steps with SysTick
//! (the core clock: 25 MHz on the MPS2 AN386, 168 MHz on the Netduino Plus 2) and prints the
//! total ticks: without `-icount` that is QEMU's wall-clock proxy for steps per second; with
//! `-icount shift=0` one instruction is one nanosecond of guest time, so a 25 MHz tick is 40
//! instructions. Then it ends the emulation through
//! semihosting.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use dasmat_core::aircraft::beaver::{beaver, fdc_cruise_trim, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
use dasmat_firmware_example::{board, stack, uart};

/// RK4 steps timed for the benchmark line.
const BENCH_STEPS: u32 = 200;

/// SysTick's 24-bit down-counter, free running at the core clock.
fn start_systick() -> Option<cortex_m::peripheral::SYST> {
    use cortex_m::peripheral::syst::SystClkSource;
    let mut syst = cortex_m::Peripherals::take()?.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(0x00FF_FFFF);
    syst.clear_current();
    syst.enable_counter();
    Some(syst)
}

/// Ticks of `f` by SysTick (correct while one call takes under 2^24 ticks, 0.67 s at 25 MHz).
fn ticks(f: &mut impl FnMut()) -> u32 {
    let a = cortex_m::peripheral::SYST::get_current();
    f();
    let b = cortex_m::peripheral::SYST::get_current();
    a.wrapping_sub(b) & 0x00FF_FFFF
}

#[entry]
fn main() -> ! {
    stack::paint();
    let mut out = uart::Uart::uart0();
    let ac = beaver::<f32>();
    let _ = writeln!(
        out,
        "dasmat-firmware: {} f32 model on Cortex-M4F ({})",
        ac.name,
        board::NAME
    );
    // FDC's published cruise trim, as f32: the host test computes from the same numbers.
    let (x0, u0) = fdc_cruise_trim::<f32>();
    let mut f = |_t: f32, x: &[f32; NX]| ac.derivatives(x, &u0, &WindInput::CALM);
    match (f(0.0, &x0), rk4_step(&mut f, 0.0, &x0, 0.01)) {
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
            // The benchmark: a warm-up step (QEMU translates the code once), then the timed ones.
            if start_systick().is_some() {
                let mut x = x1;
                let mut t = 0.01f32;
                let mut failed = false;
                let mut step = || match rk4_step(&mut f, t, &x, 0.01) {
                    Ok(n) => {
                        x = n;
                        t += 0.01;
                    }
                    Err(_) => failed = true,
                };
                ticks(&mut step);
                let mut total = 0u64;
                for _ in 0..BENCH_STEPS {
                    total += ticks(&mut step) as u64;
                }
                if !failed {
                    let _ = writeln!(
                        out,
                        "rk4_bench steps {BENCH_STEPS} ticks {total} clock_hz {}",
                        board::CLOCK_HZ
                    );
                }
            }
            let _ = writeln!(out, "stack peak {} bytes", stack::peak());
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
