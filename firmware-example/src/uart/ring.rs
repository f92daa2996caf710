//! The receive ring between the UART interrupt and the main loop: a `heapless::spsc::Queue`
//! split into its producer end (held here, for the interrupt) and its consumer end (handed to
//! the main loop), with a count of the bytes lost to a full ring. No `unsafe`: the queue is the
//! entry function's `static mut`, which cortex-m-rt hands over as a `&'static mut` (once), and
//! the producer end crosses to the interrupt in a critical-section mutex.

use core::cell::RefCell;
use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::interrupt::Mutex;
use heapless::spsc::{Consumer, Producer, Queue};

/// Capacity of the receive ring in bytes: four full link frames.
pub const RING: usize = 1024;

/// The queue behind the ring (`heapless` keeps one slot free: N = capacity + 1).
pub type RxQueue = Queue<u8, { RING + 1 }>;

/// The main loop's end of the ring.
pub type RxConsumer = Consumer<'static, u8, { RING + 1 }>;

/// The interrupt's end of the ring, installed by [`RxRing::attach`], and the overflow count.
pub struct RxRing {
    producer: Mutex<RefCell<Option<Producer<'static, u8, { RING + 1 }>>>>,
    /// Bytes lost because the ring was full (or not attached yet).
    pub overflows: AtomicU32,
}

impl Default for RxRing {
    fn default() -> Self {
        Self::new()
    }
}

impl RxRing {
    /// A ring with no queue attached: every byte pushed is counted lost.
    pub const fn new() -> Self {
        Self {
            producer: Mutex::new(RefCell::new(None)),
            overflows: AtomicU32::new(0),
        }
    }

    /// Splits `queue`: keeps its producer end for [`RxRing::push`] and returns the consumer end
    /// for the main loop. Attaching again replaces the producer (the old consumer then sees no
    /// more bytes).
    pub fn attach(&self, queue: &'static mut RxQueue) -> RxConsumer {
        let (producer, consumer) = queue.split();
        cortex_m::interrupt::free(|cs| {
            if let Ok(mut slot) = self.producer.borrow(cs).try_borrow_mut() {
                *slot = Some(producer);
            }
        });
        consumer
    }

    /// Adds a byte (the interrupt only); counts it lost when the ring is full.
    pub fn push(&self, b: u8) {
        let stored = cortex_m::interrupt::free(|cs| match self.producer.borrow(cs).try_borrow_mut() {
            Ok(mut slot) => slot.as_mut().is_some_and(|p| p.enqueue(b).is_ok()),
            Err(_) => false,
        });
        if !stored {
            self.overflows.fetch_add(1, Ordering::Relaxed);
        }
    }
}
