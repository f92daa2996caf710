//! The process's heap, counted: a global allocator that keeps the bytes in use, so that a
//! script's total memory (all its values together, not only each one) can be held to a budget
//! (`dasmat run --max-memory-mb`).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator with a count of the bytes in use.
pub struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
/// The budget in bytes (0: none).
static BUDGET: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged; the counter only observes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract is the system allocator's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            IN_USE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            IN_USE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as for `alloc`; `ptr` and `layout` come from this allocator.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
            IN_USE.fetch_add(new_size, Ordering::Relaxed);
        }
        p
    }
}

/// Bytes of heap in use now.
pub fn in_use() -> usize {
    IN_USE.load(Ordering::Relaxed)
}

/// True when [`Counting`] is the program's global allocator (the `dasmat` binary's; a program
/// using the library installs it with `#[global_allocator] static A: dasmat::memory::Counting =
/// dasmat::memory::Counting;`). Without it nothing is counted.
pub fn counting() -> bool {
    let probe = std::hint::black_box(Box::new(0u64));
    let counted = in_use() > 0;
    drop(probe);
    counted
}

/// Sets the budget (bytes; 0 for none); an error when nothing counts the heap ([`counting`]),
/// since a budget that cannot be kept must not look kept.
pub fn set_budget(bytes: usize) -> Result<(), String> {
    if bytes > 0 && !counting() {
        return Err("a memory budget needs dasmat::memory::Counting as the program's global allocator (the dasmat binary has it); install it with #[global_allocator], or run without a budget".into());
    }
    BUDGET.store(bytes, Ordering::Relaxed);
    Ok(())
}

/// Bytes left of the budget (None: no budget); what one call may still allocate at once.
pub fn left() -> Option<usize> {
    let budget = BUDGET.load(Ordering::Relaxed);
    (budget > 0).then(|| budget.saturating_sub(in_use()))
}

/// The message when `extra` bytes more would take the heap over the budget, else `None`: for a
/// call that is about to allocate that much at once.
pub fn over_budget_by(extra: usize) -> Option<String> {
    let budget = BUDGET.load(Ordering::Relaxed);
    let used = in_use().saturating_add(extra);
    (budget > 0 && used > budget).then(|| {
        format!(
            "the script's values would take {} MB, over its memory budget of {} MB (a sandbox limit over all its values together); raise it with --max-memory-mb if the work is real",
            used >> 20,
            budget >> 20
        )
    })
}

/// The message when the heap exceeds the budget, else `None`.
pub fn over_budget() -> Option<String> {
    let budget = BUDGET.load(Ordering::Relaxed);
    let used = in_use();
    (budget > 0 && used > budget).then(|| {
        format!(
            "the script's values take {} MB, over its memory budget of {} MB (a sandbox limit over all its values together); raise it with --max-memory-mb if the work is real",
            used >> 20,
            budget >> 20
        )
    })
}
