//! The example flight computer: the link session and the f32 autopilot of `dasmat-core` on the
//! Cortex-M4F, talking over UART0. The hardware edge is this file and the crate's `uart` and
//! `boot` modules; everything else is the same portable code the software-in-the-loop process
//! runs. Received bytes come in by interrupt; between frames the core sleeps (WFI).
#![no_std]
#![no_main]

use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::debug;
use dasmat_core::fc::{FcSession, Gains, Reply};
use dasmat_core::link::MAX_WIRE;
use dasmat_firmware_example::{boot, stack, uart};

/// Every interrupt without a handler of its own: the UART's receive interrupt among them.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    if irqn == uart::IRQ {
        uart::on_rx_interrupt();
    }
}

/// The next received byte; sleeps until one comes. Interrupts are masked between the check and
/// the WFI, so a byte arriving in between still wakes the core (WFI wakes on a pending
/// interrupt even when it is masked) and is never left waiting for the next one.
fn next_byte(rx: &mut uart::RxConsumer) -> u8 {
    loop {
        if let Some(b) = rx.dequeue() {
            return b;
        }
        cortex_m::interrupt::free(|_| {
            if !rx.ready() {
                cortex_m::asm::wfi();
            }
        });
    }
}

#[entry]
fn main() -> ! {
    // cortex-m-rt hands this to `main` as a `&'static mut` (main runs once): the ring's storage.
    static mut RX_QUEUE: uart::RxQueue = uart::RxQueue::new();
    stack::paint();
    let session = boot::session_id(boot::count_boot());
    let mut uart = uart::Uart::uart0();
    let mut rx = uart.enable_rx_interrupt(RX_QUEUE);
    let mut fc = FcSession::new(session, 0.02, Gains::default());
    let mut out = [0u8; MAX_WIRE];
    loop {
        let byte = next_byte(&mut rx);
        let Some(Ok((h, m))) = fc.decoder.push(byte) else {
            continue;
        };
        match fc.on_message(&h, &m, &mut out) {
            Reply::None => {}
            Reply::Send(n) => uart.write_all(out.get(..n).unwrap_or(&[])),
            Reply::SendAndStop(n) => {
                uart.write_all(out.get(..n).unwrap_or(&[]));
                // Give the acknowledgement time to leave before the board stops (about 10 ms
                // at 25 MHz; under QEMU, exiting drops what the host has not read yet).
                cortex_m::asm::delay(250_000);
                cortex_m_semihosting::hprintln!("flight_computer: stack peak {} bytes", stack::peak());
                debug::exit(debug::EXIT_SUCCESS);
            }
        }
    }
}
