//! The hardware edge of the example firmware (Cortex-M4F: the MPS2 AN386, or the Netduino Plus 2
//! with the feature `board-netduinoplus2`): the board's clock, the UART driver, the boot counter
//! and the stack's high-water mark. Everything else the binaries run is portable `dasmat-core` code.
#![no_std]

pub mod board;
pub mod boot;
pub mod stack;
pub mod uart;
