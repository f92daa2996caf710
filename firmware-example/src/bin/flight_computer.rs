//! The example flight computer: the link session and the f32 autopilot of `dasmat-core` on the
//! Cortex-M4F, talking over UART0. The hardware edge is this file and `uart.rs`; everything else
//! is the same portable code the software-in-the-loop process runs.
#![no_std]
#![no_main]

#[path = "../uart.rs"]
mod uart;

use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use dasmat_core::fc::{FcSession, Gains, Reply};
use dasmat_core::link::MAX_WIRE;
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

/// A session id that differs from boot to boot would come from a hardware RNG or a counter in
/// non-volatile memory; under QEMU the cycle counter at start-up is the same every boot, so the
/// id mixes in a build-time constant only. The simulator still notices a restart: a restarted
/// session answers sensor frames with a handshake until it gets the trim again.
const SESSION: u32 = 0xDA5A_F1C0;

#[entry]
fn main() -> ! {
    let mut uart = uart::Uart::uart0();
    uart.enable_rx();
    let mut fc = FcSession::new(SESSION, 0.02, Gains::default());
    let mut out = [0u8; MAX_WIRE];
    loop {
        let Some(byte) = uart.read_byte() else { continue };
        let Some(Ok((h, m))) = fc.decoder.push(byte) else {
            continue;
        };
        match fc.on_message(&h, &m, &mut out) {
            Reply::None => {}
            Reply::Send(n) => uart.write_all(out.get(..n).unwrap_or(&[])),
            Reply::SendAndStop(n) => {
                uart.write_all(out.get(..n).unwrap_or(&[]));
                debug::exit(debug::EXIT_SUCCESS);
            }
        }
    }
}
