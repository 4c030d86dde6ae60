//! Same master, same numbers: the knee-rotation system run with its three
//! models in process equals the run of `dist/systems/knee_rotation.ssp`
//! (the FMUs through their shared libraries) bit for bit, in every
//! recorded variable at every row (run `cargo xtask dist` first).

use std::path::Path;

use cosim::{simulate, Algorithm, Results, RunOptions, SystemSpec};

fn dist_ssp() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("dist/systems/knee_rotation.ssp")
}

/// Every number and boolean of every component, one row per controller cycle.
fn run(mut sys: SystemSpec, algorithm: Algorithm, sets: &[&str], stop: f64) -> Results {
    for s in sets {
        sys.set_from_text(s).unwrap();
    }
    let mut o = RunOptions::for_system(&sys);
    o.algorithm = algorithm;
    o.stop_time = stop;
    o.record_every = 10;
    o.outputs = Some(
        sys.components
            .iter()
            .enumerate()
            .flat_map(|(ci, c)| {
                c.variables()
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| {
                        !v.is_array
                            && (v.var_type.is_real()
                                || v.var_type.is_integer()
                                || v.var_type == fmi_import::VarType::Boolean)
                    })
                    .map(move |(vi, _)| (ci, vi))
            })
            .collect(),
    );
    simulate(&sys, o, &mut |_| {})
        .map_err(|f| f.error)
        .unwrap()
        .results
}

fn assert_bitwise_equal(fmu: &Results, in_process: &Results) {
    assert_eq!(fmu.columns, in_process.columns);
    assert_eq!(fmu.rows(), in_process.rows());
    assert!(fmu.rows() > 100);
    for r in 0..fmu.rows() {
        for (k, (a, b)) in fmu.row(r).iter().zip(in_process.row(r)).enumerate() {
            assert!(
                a.to_bits() == b.to_bits(),
                "row {r}, {}: FMU {a:e}, in process {b:e}",
                if k == 0 { "time" } else { &fmu.columns[k - 1] }
            );
        }
    }
}

#[test]
#[ignore = "needs dist/systems/knee_rotation.ssp from `cargo xtask dist`"]
fn in_process_run_equals_the_fmu_run_bit_for_bit() {
    let ssp = dist_ssp();
    for (algorithm, sets, stop) in [
        // The experiment's run: multi-rate Gauss-Seidel over the whole exercise.
        (Algorithm::GaussSeidel, &[][..], 60.0),
        // Parameters through the same bindings, and the other algorithm.
        (
            Algorithm::Jacobi,
            &[
                "controller.avoidance=false",
                "robot.noise_seed=7",
                "leg.effort_scale=1.2",
            ][..],
            15.0,
        ),
    ] {
        let fmu = run(SystemSpec::open(&ssp).unwrap(), algorithm, sets, stop);
        let in_process = run(
            knee_system::in_process_system().unwrap(),
            algorithm,
            sets,
            stop,
        );
        assert_bitwise_equal(&fmu, &in_process);
    }
}

#[test]
fn in_process_system_has_the_ssps_wiring() {
    let sys = knee_system::in_process_system().unwrap();
    let names: Vec<_> = sys.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["controller", "robot", "leg"]);
    assert_eq!(sys.connections.len(), 28);
    assert_eq!(sys.stop_time, Some(knee_system::STOP_TIME));
    let controller = sys.component_index("controller").unwrap();
    assert_eq!(sys.component_steps, vec![(controller, 0.01)]);
    // A bad value is refused with the variable named, as for the FMU.
    let mut sys = sys;
    let e = sys
        .set_from_text("robot.no_such=1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no_such"), "{e}");
}
