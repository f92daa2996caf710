//! The receive ring between the UART interrupt and the main loop.

use core::cell::UnsafeCell;
use core::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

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

impl Default for RxRing {
    fn default() -> Self {
        Self::new()
    }
}

impl RxRing {
    /// An empty ring.
    pub const fn new() -> Self {
        Self {
            buf: UnsafeCell::new([0; RING]),
            head: AtomicUsize::new(0),
            tail: AtomicUsize::new(0),
            overflows: AtomicU32::new(0),
        }
    }

    /// Adds a byte (the interrupt only); counts it lost when the ring is full.
    pub fn push(&self, b: u8) {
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
