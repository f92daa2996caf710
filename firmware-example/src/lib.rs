//! The hardware edge of the example firmware (Cortex-M4F: the MPS2 AN386, or the Netduino Plus 2
//! with the feature `board-netduinoplus2`): the board's clock, the UART driver, the boot counter
//! and the stack's high-water mark. Everything else the binaries run is portable `dasmat-core` code.
#![no_std]

pub mod aircraft;
pub mod board;
pub mod boot;
pub mod dense_check;
pub mod stack;
pub mod step;
pub mod uart;

// The panic behaviour of both programs: halt, or with `prove-no-panic` a link-time proof that
// no panic path survives in the code the firmware uses.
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
