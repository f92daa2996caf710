//! What differs between the boards besides the UART: the core clock that SysTick counts.

/// Core clock (Hz): 25 MHz on the MPS2 AN386.
#[cfg(not(feature = "board-netduinoplus2"))]
pub const CLOCK_HZ: u32 = 25_000_000;
/// Core clock (Hz): 168 MHz on the STM32F405 of the Netduino Plus 2 (as QEMU models it).
#[cfg(feature = "board-netduinoplus2")]
pub const CLOCK_HZ: u32 = 168_000_000;

/// The board's name.
#[cfg(not(feature = "board-netduinoplus2"))]
pub const NAME: &str = "mps2-an386";
/// The board's name.
#[cfg(feature = "board-netduinoplus2")]
pub const NAME: &str = "netduinoplus2";
