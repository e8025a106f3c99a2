//! Live heap bytes of the process, counted by an allocator that a binary installs, so that a
//! script's memory can be bounded with a clear error ("memory limit reached") instead of the
//! operating system killing the process or an allocation failure aborting it.
//!
//! The `relmo` binary (and the test suite) install [`CountingAllocator`] as the global
//! allocator; the script engine puts [`live_bytes`] and its limit into the run's
//! [`Budget`](crate::astro::interrupt::Budget), which is asked at every script operation and
//! native step, and before each large allocation. A library user who does not install the
//! allocator sees `live_bytes() == 0` and so no memory limit.
//!
//! Written by hand because it is a dozen lines around `std::alloc::System` (the crates that do
//! this add features, such as per-thread statistics, that relmo does not need).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);

/// The system allocator, counting the bytes currently allocated.
pub struct CountingAllocator;

// SAFETY: every call is forwarded to `System` with the same arguments; the counter is only
// arithmetic on the sizes of successful calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            if new_size >= layout.size() {
                LIVE.fetch_add(new_size - layout.size(), Ordering::Relaxed);
            } else {
                LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
            }
        }
        p
    }
}

/// Bytes allocated and not yet freed, over all threads (0 without [`CountingAllocator`]).
pub fn live_bytes() -> usize {
    LIVE.load(Ordering::Relaxed)
}
