//! Freeing an instance frees the FMU states it still holds. Measured by the
//! process's resident set size, so this test has a process of its own: tests
//! running beside it in other threads would grow the same RSS.

mod fixtures;

use fmi_import::{Fmu, InstanceOptions};

extern "C" {
    /// glibc: returns the free memory at the top of every malloc arena to the
    /// system, so what stays resident is what is still allocated.
    fn malloc_trim(pad: usize) -> i32;
}

/// Resident set size of this process in bytes (Linux), after the allocator
/// has given back what is free.
fn rss_bytes() -> u64 {
    // SAFETY: malloc_trim takes a plain integer, touches only the allocator's
    // own free lists, and is safe to call from any thread at any time.
    unsafe { malloc_trim(0) };
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[test]
fn dropping_an_instance_frees_the_fmu_states_it_still_holds() {
    for name in ["CFeedthrough2", "CFeedthrough3"] {
        let fmu = Fmu::open(&fixtures::fmu(name)).unwrap();
        let opts = InstanceOptions::default();
        let round = || {
            let mut inst = fmu.instantiate("states", &opts).unwrap();
            inst.enter_initialization_mode(None, 0.0, None).unwrap();
            inst.exit_initialization_mode().unwrap();
            for _ in 0..10_000 {
                // Handles dropped unfreed: the instance owns what they point to.
                let _ = inst.get_fmu_state().unwrap();
            }
        };
        round();
        let before = rss_bytes();
        for _ in 0..5 {
            round();
        }
        let grown = rss_bytes().saturating_sub(before);
        // One round's states take over 10 MB (10^4 copies of the frame's
        // instance); five leaked rounds would add 50 MB or more.
        assert!(
            grown < 8 << 20,
            "{name}: RSS grew {grown} bytes over 5 rounds"
        );
    }
}
