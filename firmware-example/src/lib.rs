//! The hardware edge of the example firmware (MPS2 AN386, Cortex-M4F): the UART driver and the
//! boot counter. Everything else the binaries run is portable `dasmat-core` code.
#![no_std]

pub mod boot;
pub mod uart;
