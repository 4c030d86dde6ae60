//! One counting global allocator for the tests that check the hot paths
//! (kinematics, controller step, FMU doStep, master step, live loop) are
//! allocation-free, so each of them does not carry its own copy.
//!
//! A test binary installs it and counts a region on its own thread:
//!
//! ```
//! #[global_allocator]
//! static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;
//!
//! fn main() {
//!     let mut buf = [0.0f64; 8];
//!     let ((), hot) = alloc_count::count(|| buf.iter_mut().for_each(|v| *v += 1.0));
//!     assert_eq!(hot, 0);
//!     // The counter does see this thread's allocations.
//!     let (v, probe) = alloc_count::count(|| vec![1u8; 64]);
//!     assert!(probe >= 1 && v.len() == 64);
//! }
//! ```
//!
//! Only threads that are watching count: the test runner's own threads may
//! allocate at any time. Allocations, zeroed allocations and reallocations
//! count; frees do not. Without the `#[global_allocator]` line every count is
//! zero, so a test should also check that a probe allocation is seen.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::marker::PhantomData;

thread_local! {
    // Const-initialised cells without destructors: reading them from inside
    // the allocator never allocates and is valid during thread teardown.
    static WATCHING: Cell<bool> = const { Cell::new(false) };
    static COUNTED: Cell<usize> = const { Cell::new(0) };
}

/// `System`, counting the allocations of watching threads.
pub struct CountingAllocator;

fn note() {
    if WATCHING.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNTED.try_with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: every method forwards to `System` with the caller's arguments
// unchanged; counting touches only thread-locals and never allocates.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: the caller's `layout` contract is passed on to `System`.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: as in `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: as in `dealloc`; `new_size` as the caller guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Counting on the current thread, from [`watch`] until [`Watch::stop`].
/// Dropping it (also on a panic) puts the thread back as it was.
#[must_use = "stop() gives the number of allocations"]
pub struct Watch {
    before: usize,
    was_watching: bool,
    // The count lives in this thread: the watch must end on it.
    _this_thread: PhantomData<*const ()>,
}

/// Starts counting the current thread's allocations (for a region that is
/// not one closure, e.g. cycles 20 to 120 of a loop).
pub fn watch() -> Watch {
    let was_watching = WATCHING.with(|w| w.replace(true));
    Watch {
        before: COUNTED.with(Cell::get),
        was_watching,
        _this_thread: PhantomData,
    }
}

impl Watch {
    /// Ends the watch: the allocations this thread made since [`watch`].
    pub fn stop(self) -> usize {
        COUNTED.with(Cell::get) - self.before
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        WATCHING.with(|w| w.set(self.was_watching));
    }
}

/// Runs `f` and returns its result with the number of allocations it made
/// on this thread.
pub fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let w = watch();
    let r = f();
    (r, w.stop())
}
