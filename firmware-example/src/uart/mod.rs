//! The board's serial port: the same API on both boards (`Uart::uart0`, `write_all`,
//! `enable_rx_interrupt`, which returns the main loop's end of the receive ring [`RX`], the
//! interrupt handler `on_rx_interrupt` for interrupt [`IRQ`]). The CMSDK APB UART of the MPS2
//! AN386 by default; the STM32F405's USART1 with the feature `board-netduinoplus2`.

mod ring;
pub use ring::{RxConsumer, RxQueue, RxRing, RING};

#[cfg(not(feature = "board-netduinoplus2"))]
mod cmsdk;
#[cfg(not(feature = "board-netduinoplus2"))]
pub use cmsdk::{on_rx_interrupt, Uart, IRQ};

#[cfg(feature = "board-netduinoplus2")]
mod stm32;
#[cfg(feature = "board-netduinoplus2")]
pub use stm32::{on_rx_interrupt, Uart, IRQ};

/// The receive ring's interrupt end (the received bytes go in here).
pub static RX: RxRing = RxRing::new();

impl core::fmt::Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        self.write_all(s.as_bytes());
        Ok(())
    }
}
