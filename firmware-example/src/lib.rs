//! The hardware edge of the example firmware (MPS2 AN386, Cortex-M4F): the UART driver, the
//! boot counter and the stack's high-water mark. Everything else the binaries run is portable `dasmat-core` code.
#![no_std]

pub mod boot;
pub mod stack;
pub mod uart;
