//! A boot counter in RAM that the start-up code does not clear (`.uninit`): it survives a reset
//! (QEMU's `system_reset`, a watchdog, the reset button), not a power cycle. The flight computer
//! derives its link session id from it, so that the simulator sees a new session after every
//! restart, as the link protocol asks.

use core::mem::MaybeUninit;
use core::ptr::{addr_of_mut, read_volatile, write_volatile};

const MAGIC: u32 = 0xB007_C0DE;

#[link_section = ".uninit.dasmat_boot"]
static mut BOOT: MaybeUninit<[u32; 2]> = MaybeUninit::uninit();

/// Counts this boot and returns the count: 1 after power-on, 2 after the first reset, ….
pub fn count_boot() -> u32 {
    // SAFETY: called once, at start-up, before interrupts are enabled; the words are plain
    // integers, so any leftover bit pattern is a valid (if meaningless) value.
    unsafe {
        let p = addr_of_mut!(BOOT) as *mut u32;
        let magic = read_volatile(p);
        let n = if magic == MAGIC {
            read_volatile(p.add(1)).wrapping_add(1)
        } else {
            1
        };
        write_volatile(p, MAGIC);
        write_volatile(p.add(1), n);
        n
    }
}

/// A session id for boot `n`: a fixed base mixed with the count (never 0).
pub fn session_id(n: u32) -> u32 {
    (0xDA5A_F1C0 ^ n.wrapping_mul(0x9E37_79B9)) | 1
}
