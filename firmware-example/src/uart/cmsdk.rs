//! The CMSDK APB UART of the MPS2 boards (UART0 at 0x4000_4000): polled transmit, and receive
//! either polled or by interrupt into the ring buffer [`super::RX`].
//!
//! Registers: DATA +0x00; STATE +0x04 (bit 0 TX buffer full, bit 1 RX buffer full, bits 2–3
//! overrun, write 1 to clear); CTRL +0x08 (bit 0 TX enable, bit 1 RX enable, bit 2 TX interrupt
//! enable, bit 3 RX interrupt enable); INTSTATUS/INTCLEAR +0x0C (bit 0 TX, bit 1 RX); BAUDDIV
//! +0x10 (≥ 16). UART0's receive interrupt is IRQ 0 of the NVIC.

use super::{RxConsumer, RxQueue, RX};
use core::ptr::{read_volatile, write_volatile};

/// The receive interrupt's number (UART0 RX on the NVIC).
pub const IRQ: i16 = 0;

const UART0: usize = 0x4000_4000;
const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const INTCLEAR: usize = 0x0C;
const BAUDDIV: usize = 0x10;
/// NVIC interrupt set-enable register 0 (IRQ 0–31).
const NVIC_ISER0: usize = 0xE000_E100;

/// UART0 of the MPS2 AN386.
pub struct Uart {
    base: usize,
}

fn reg(base: usize, off: usize) -> *mut u32 {
    (base + off) as *mut u32
}

impl Uart {
    /// UART0, with the transmitter enabled.
    pub fn uart0() -> Self {
        let u = Self { base: UART0 };
        // SAFETY: these are the documented UART0 registers of the board; nothing else owns them.
        unsafe {
            write_volatile(reg(u.base, BAUDDIV), 16);
            write_volatile(reg(u.base, CTRL), 1);
        }
        u
    }

    /// Sends one byte, waiting while the transmit buffer is full.
    pub fn write_byte(&mut self, b: u8) {
        // SAFETY: as above; polling STATE and writing DATA is the UART's transmit protocol.
        unsafe {
            while read_volatile(reg(self.base, STATE)) & 1 != 0 {}
            write_volatile(reg(self.base, DATA), b as u32);
        }
    }

    /// Sends bytes.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_byte(b);
        }
    }

    /// Enables the receiver too (polled with [`Uart::read_byte`]).
    pub fn enable_rx(&mut self) {
        // SAFETY: UART0's CTRL register: bit 0 TX enable, bit 1 RX enable.
        unsafe { write_volatile(reg(self.base, CTRL), 0b11) };
    }

    /// Enables the receiver with its interrupt: received bytes go through `queue` (attached to
    /// [`RX`]) to the consumer end returned. The handler is [`on_rx_interrupt`], to be called for
    /// [`IRQ`].
    pub fn enable_rx_interrupt(&mut self, queue: &'static mut RxQueue) -> RxConsumer {
        let rx = RX.attach(queue);
        // SAFETY: CTRL bits 0, 1 and 3 (TX, RX, RX interrupt); ISER0 bit 0 unmasks IRQ 0, whose
        // handler only touches the UART's receive side and the ring's producer end.
        unsafe {
            write_volatile(reg(self.base, CTRL), 0b1011);
            write_volatile(NVIC_ISER0 as *mut u32, 1);
        }
        rx
    }

    /// A received byte, if one is waiting (STATE bit 1: RX buffer full).
    pub fn read_byte(&mut self) -> Option<u8> {
        read_rx(self.base)
    }
}

fn read_rx(base: usize) -> Option<u8> {
    // SAFETY: polling STATE and reading DATA is the UART's receive protocol.
    unsafe {
        if read_volatile(reg(base, STATE)) & 2 != 0 {
            Some(read_volatile(reg(base, DATA)) as u8)
        } else {
            None
        }
    }
}

/// The receive interrupt: acknowledges it, then moves the waiting bytes into [`RX`]. In that
/// order: a byte that arrives after the acknowledgement raises the interrupt again, where
/// acknowledging last could clear the interrupt of a byte not yet read and stall the receiver.
pub fn on_rx_interrupt() {
    // SAFETY: INTCLEAR bit 1 acknowledges the receive interrupt.
    unsafe { write_volatile(reg(UART0, INTCLEAR), 2) };
    while let Some(b) = read_rx(UART0) {
        RX.push(b);
    }
}
