//! The stack's high-water mark: at start-up the free RAM between the statics and the stack
//! pointer is filled with a pattern; later, the lowest word no longer holding it shows how deep
//! the stack has been. Together with `.data`, `.bss` and `.uninit` this is the RAM the firmware
//! really uses.

use core::ptr::{addr_of, read_volatile, write_volatile};

const PAINT: u32 = 0xA5A5_5A5A;
/// Words left unpainted below the stack pointer at start (the painting function's own frame).
const MARGIN: usize = 64;

extern "C" {
    /// End of the statics (cortex-m-rt's linker script).
    static __sheap: u32;
    /// Top of the stack (cortex-m-rt's linker script).
    static _stack_start: u32;
}

fn bounds() -> (usize, usize) {
    // Only the addresses of the linker symbols are taken, never their contents.
    (addr_of!(__sheap) as usize, addr_of!(_stack_start) as usize)
}

/// Fills the free stack with the pattern. Call first thing in `main`.
pub fn paint() {
    let (bottom, _) = bounds();
    let sp = cortex_m::register::msp::read() as usize;
    let end = sp.saturating_sub(4 * MARGIN) & !3;
    let mut a = bottom;
    while a < end {
        // SAFETY: [bottom, end) lies between the statics and the live stack: nothing uses it.
        unsafe { write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
}

/// The deepest the stack has been since [`paint`] (bytes).
pub fn peak() -> u32 {
    let (bottom, top) = bounds();
    let mut a = bottom;
    // SAFETY: reads of RAM between the statics and the stack top, all word-aligned.
    while a < top && unsafe { read_volatile(a as *const u32) } == PAINT {
        a += 4;
    }
    (top - a) as u32
}
