//! USART1 of the STM32F405 (Netduino Plus 2) at 0x4001_1000: polled transmit, and receive
//! either polled or by interrupt into the ring buffer [`super::RX`].
//!
//! Registers: SR +0x00 (bit 5 RXNE: a byte waits; bit 7 TXE: room to send); DR +0x04; BRR
//! +0x08; CR1 +0x0C (bit 13 UE enable, bit 3 TE, bit 2 RE, bit 5 RXNEIE receive interrupt).
//! Bytes arriving before UE and RE are set are dropped. USART1 is interrupt 37 of the NVIC;
//! its clock is bit 4 of RCC_APB2ENR (0x4002_3844).

use super::{RxConsumer, RxQueue, RX};
use core::ptr::{read_volatile, write_volatile};

/// The receive interrupt's number (USART1 on the NVIC).
pub const IRQ: i16 = 37;

const USART1: usize = 0x4001_1000;
const SR: usize = 0x00;
const DR: usize = 0x04;
const BRR: usize = 0x08;
const CR1: usize = 0x0C;
const RCC_APB2ENR: usize = 0x4002_3844;
/// NVIC interrupt set-enable register 1 (IRQ 32–63).
const NVIC_ISER1: usize = 0xE000_E104;
const UE_TE: u32 = (1 << 13) | (1 << 3);
const RE: u32 = 1 << 2;
const RXNEIE: u32 = 1 << 5;

fn reg(off: usize) -> *mut u32 {
    (USART1 + off) as *mut u32
}

/// USART1.
pub struct Uart;

impl Uart {
    /// USART1 (named as on the MPS2 boards for the common API), with its clock on and the
    /// transmitter enabled.
    pub fn uart0() -> Self {
        // SAFETY: the documented RCC and USART1 registers; nothing else owns them. BRR 0x16D
        // is 921600 baud from an 84 MHz APB2 clock (QEMU ignores the rate).
        unsafe {
            let en = read_volatile(RCC_APB2ENR as *const u32);
            write_volatile(RCC_APB2ENR as *mut u32, en | (1 << 4));
            write_volatile(reg(BRR), 0x16D);
            write_volatile(reg(CR1), UE_TE);
        }
        Uart
    }

    /// Sends one byte, waiting for room.
    pub fn write_byte(&mut self, b: u8) {
        // SAFETY: polling SR.TXE and writing DR is the USART's transmit protocol.
        unsafe {
            while read_volatile(reg(SR)) & (1 << 7) == 0 {}
            write_volatile(reg(DR), b as u32);
        }
    }

    /// Sends bytes.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_byte(b);
        }
    }

    /// Enables the receiver (polled with [`Uart::read_byte`]).
    pub fn enable_rx(&mut self) {
        // SAFETY: CR1's enable bits.
        unsafe { write_volatile(reg(CR1), UE_TE | RE) };
    }

    /// Enables the receiver with its interrupt: received bytes go through `queue` (attached to
    /// [`RX`]) to the consumer end returned. The handler is [`on_rx_interrupt`], to be called for
    /// [`IRQ`].
    pub fn enable_rx_interrupt(&mut self, queue: &'static mut RxQueue) -> RxConsumer {
        let rx = RX.attach(queue);
        // SAFETY: CR1's enable bits; ISER1 bit 5 unmasks IRQ 37, whose handler only touches
        // the USART's receive side and the ring's producer end.
        unsafe {
            write_volatile(reg(CR1), UE_TE | RE | RXNEIE);
            write_volatile(NVIC_ISER1 as *mut u32, 1 << (IRQ as u32 - 32));
        }
        rx
    }

    /// A received byte, if one is waiting.
    pub fn read_byte(&mut self) -> Option<u8> {
        read_rx()
    }
}

fn read_rx() -> Option<u8> {
    // SAFETY: polling SR.RXNE and reading DR (which clears RXNE) is the receive protocol.
    unsafe {
        if read_volatile(reg(SR)) & (1 << 5) != 0 {
            Some(read_volatile(reg(DR)) as u8)
        } else {
            None
        }
    }
}

/// The receive interrupt: moves the waiting bytes into [`RX`]; reading DR clears the request.
pub fn on_rx_interrupt() {
    while let Some(b) = read_rx() {
        RX.push(b);
    }
}
