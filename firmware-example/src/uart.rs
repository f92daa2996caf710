//! The CMSDK APB UART of the MPS2 boards (UART0 at 0x4000_4000): polled transmit, and receive
//! either polled or by interrupt into a ring buffer.
//!
//! Registers: DATA +0x00; STATE +0x04 (bit 0 TX buffer full, bit 1 RX buffer full, bits 2–3
//! overrun, write 1 to clear); CTRL +0x08 (bit 0 TX enable, bit 1 RX enable, bit 2 TX interrupt
//! enable, bit 3 RX interrupt enable); INTSTATUS/INTCLEAR +0x0C (bit 0 TX, bit 1 RX); BAUDDIV
//! +0x10 (≥ 16). UART0's receive interrupt is IRQ 0 of the NVIC.

use core::cell::UnsafeCell;
use core::ptr::{read_volatile, write_volatile};
use core::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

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

    /// Enables the receiver with its interrupt: received bytes go to [`RX`], to be taken with
    /// [`RxRing::pop`]. The handler is [`on_rx_interrupt`], to be called for IRQ 0.
    pub fn enable_rx_interrupt(&mut self) {
        // SAFETY: CTRL bits 0, 1 and 3 (TX, RX, RX interrupt); ISER0 bit 0 unmasks IRQ 0, whose
        // handler only touches the UART's receive side and the ring's producer end.
        unsafe {
            write_volatile(reg(self.base, CTRL), 0b1011);
            write_volatile(NVIC_ISER0 as *mut u32, 1);
        }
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

impl core::fmt::Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        self.write_all(s.as_bytes());
        Ok(())
    }
}

/// Capacity of the receive ring (a power of two): four full link frames.
const RING: usize = 1024;

/// A single-producer (the interrupt), single-consumer (the main loop) byte ring.
pub struct RxRing {
    buf: UnsafeCell<[u8; RING]>,
    head: AtomicUsize,
    tail: AtomicUsize,
    /// Bytes lost because the ring was full.
    pub overflows: AtomicU32,
}

// SAFETY: `push` writes only the slot at `head` and is called only from the one interrupt;
// `pop` reads only the slot at `tail` and is called only from the main loop; the atomics order
// each slot's write before its read.
unsafe impl Sync for RxRing {}

impl RxRing {
    const fn new() -> Self {
        Self {
            buf: UnsafeCell::new([0; RING]),
            head: AtomicUsize::new(0),
            tail: AtomicUsize::new(0),
            overflows: AtomicU32::new(0),
        }
    }

    fn push(&self, b: u8) {
        let head = self.head.load(Ordering::Relaxed);
        if head.wrapping_sub(self.tail.load(Ordering::Acquire)) >= RING {
            self.overflows.fetch_add(1, Ordering::Relaxed);
            return;
        }
        // SAFETY: only the producer writes, and only this slot, which the consumer has freed.
        unsafe { (*self.buf.get())[head % RING] = b };
        self.head.store(head.wrapping_add(1), Ordering::Release);
    }

    /// The oldest received byte, if any.
    pub fn pop(&self) -> Option<u8> {
        let tail = self.tail.load(Ordering::Relaxed);
        if tail == self.head.load(Ordering::Acquire) {
            return None;
        }
        // SAFETY: the producer published this slot (Release/Acquire on `head`) and will not
        // touch it again until `tail` moves past it.
        let b = unsafe { (*self.buf.get())[tail % RING] };
        self.tail.store(tail.wrapping_add(1), Ordering::Release);
        Some(b)
    }

    /// Whether nothing is waiting.
    pub fn is_empty(&self) -> bool {
        self.tail.load(Ordering::Relaxed) == self.head.load(Ordering::Acquire)
    }
}

/// UART0's received bytes.
pub static RX: RxRing = RxRing::new();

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
