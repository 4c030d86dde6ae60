//! The master allocates nothing per communication step: a run of 1000 steps
//! makes exactly as many allocations as a run of 100 (set-up and
//! initialization only), for Float64, Integer and Boolean connections, with
//! the rows kept in memory (reserved up front) or streamed as CSV; also for
//! FMI 3 arrays of those types and for String outputs recorded every step.

mod common;

use common::{temp_dir, write_ssd, Comp, Conn};
use cosim::{Master, RunOptions, SystemSpec};

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

fn allocations_of_run(sys: &SystemSpec, algorithm: cosim::Algorithm, steps: u64) -> u64 {
    allocations_recording(sys, algorithm, steps, None)
}

fn allocations_recording(
    sys: &SystemSpec,
    algorithm: cosim::Algorithm,
    steps: u64,
    outputs: Option<&[&str]>,
) -> u64 {
    let mut o = RunOptions::for_system(sys);
    o.outputs = outputs.map(|names| names.iter().map(|n| sys.resolve(n).unwrap()).collect());
    o.step = 1e-3;
    o.stop_time = steps as f64 * 1e-3;
    o.algorithm = algorithm;
    let master = Master::new(sys, o.clone()).unwrap();
    let (summary, allocations) = alloc_count::count(|| master.run(&mut |_| {}).unwrap());
    assert_eq!(summary.steps, steps);
    // Streamed as CSV: the writer's buffer and row are allocated once.
    let master = Master::new(sys, o).unwrap();
    let mut sink = cosim::CsvSink::new(std::io::sink());
    let (stats, streamed) = alloc_count::count(|| master.run_into(&mut sink, &mut |_| {}).unwrap());
    assert_eq!((stats.steps, sink.rows()), (steps, steps + 1));
    allocations as u64 * 1_000_000 + streamed as u64
}

#[test]
fn per_step_cost_allocates_nothing() {
    let dir = temp_dir("noalloc");
    let ssd = write_ssd(
        &dir,
        &[
            Comp("src", "CSource2"),
            Comp("a", "CFeedthrough2"),
            Comp("b", "CFeedthrough2"),
        ],
        &[
            Conn("src", "y", "a", "real_in", 2.0, 1.0),
            Conn("src", "steps", "a", "int_in", 1.0, 0.0),
            Conn("a", "gain_out", "b", "real_in", 1.0, 0.0),
            Conn("a", "int_out", "b", "int_in", 1.0, 0.0),
            Conn("a", "bool_out", "b", "bool_in", 1.0, 0.0),
        ],
        &[],
        1.0,
    );
    let sys = SystemSpec::open(&ssd).unwrap();
    for algorithm in [cosim::Algorithm::Jacobi, cosim::Algorithm::GaussSeidel] {
        let short = allocations_of_run(&sys, algorithm, 100);
        let long = allocations_of_run(&sys, algorithm, 1000);
        assert!(short > 0, "the counter sees the set-up allocations");
        assert_eq!(
            short, long,
            "{algorithm:?}: {short} allocations for 100 steps, {long} for 1000"
        );
    }
}

#[test]
fn arrays_of_lane_types_allocate_nothing_per_step() {
    let sys = SystemSpec::open(&common::fmu("CArrays3")).unwrap();
    let outputs: &[&str] = &["y", "x", "M", "flags"];
    let short = allocations_recording(&sys, cosim::Algorithm::Jacobi, 100, Some(outputs));
    let long = allocations_recording(&sys, cosim::Algorithm::Jacobi, 1000, Some(outputs));
    assert!(short > 0);
    assert_eq!(
        short, long,
        "{short} allocations for 100 steps, {long} for 1000"
    );
}
