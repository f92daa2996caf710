//! The CMSDK APB UART of the MPS2 boards (UART0 at 0x4000_4000): transmit only, polled.
//!
//! Registers: DATA +0x00, STATE +0x04 (bit 0: TX buffer full), CTRL +0x08 (bit 0: TX enable),
//! BAUDDIV +0x10 (≥ 16).

use core::ptr::{read_volatile, write_volatile};

/// UART0 of the MPS2 AN386.
pub struct Uart {
    base: usize,
}

impl Uart {
    /// UART0, with the transmitter enabled.
    pub fn uart0() -> Self {
        let u = Self { base: 0x4000_4000 };
        // SAFETY: these are the documented UART0 registers of the board; nothing else owns them.
        unsafe {
            write_volatile((u.base + 0x10) as *mut u32, 16);
            write_volatile((u.base + 0x08) as *mut u32, 1);
        }
        u
    }

    /// Sends one byte, waiting while the transmit buffer is full.
    pub fn write_byte(&mut self, b: u8) {
        // SAFETY: as above; polling STATE and writing DATA is the UART's transmit protocol.
        unsafe {
            while read_volatile((self.base + 0x04) as *const u32) & 1 != 0 {}
            write_volatile(self.base as *mut u32, b as u32);
        }
    }
}

impl core::fmt::Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for b in s.bytes() {
            self.write_byte(b);
        }
        Ok(())
    }
}

impl Uart {
    /// Enables the receiver too.
    pub fn enable_rx(&mut self) {
        // SAFETY: UART0's CTRL register: bit 0 TX enable, bit 1 RX enable.
        unsafe { write_volatile((self.base + 0x08) as *mut u32, 0b11) };
    }

    /// A received byte, if one is waiting (STATE bit 1: RX buffer full).
    pub fn read_byte(&mut self) -> Option<u8> {
        // SAFETY: polling STATE and reading DATA is the UART's receive protocol.
        unsafe {
            if read_volatile((self.base + 0x04) as *const u32) & 2 != 0 {
                Some(read_volatile(self.base as *const u32) as u8)
            } else {
                None
            }
        }
    }

    /// Sends bytes.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_byte(b);
        }
    }
}
