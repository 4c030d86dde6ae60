//! The knee-rotation SSP from the project's FMUs in dist/fmi2 (run
//! `cargo xtask dist` first; then `cargo test -p knee_system --test knee_system -- --ignored`).

use std::path::Path;

use cosim::{simulate, Algorithm, RunOptions, SystemSpec};
use knee_system::write_knee_rotation_ssp;

#[test]
#[ignore = "needs dist/fmi2/{AdmittanceController,KneeRobot,PatientLeg}.fmu from `cargo xtask dist`"]
fn knee_rotation_ssp_is_written_loaded_and_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let dist = std::env::var_os("KNEE_DIST_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("harness_knee_dist_{}", std::process::id()))
        });
    let _ = std::fs::remove_dir_all(&dist);
    std::fs::create_dir_all(dist.join("fmi2")).unwrap();
    for f in ["AdmittanceController", "KneeRobot", "PatientLeg"] {
        std::fs::copy(
            root.join("dist/fmi2").join(format!("{f}.fmu")),
            dist.join("fmi2").join(format!("{f}.fmu")),
        )
        .unwrap();
    }
    let ssp = write_knee_rotation_ssp(&dist).unwrap();
    assert_eq!(ssp, dist.join("systems/knee_rotation.ssp"));
    let sys = SystemSpec::open(&ssp).unwrap();
    assert_eq!(sys.connections.len(), 28);
    assert_eq!(sys.stop_time, Some(60.0));
    let mut o = RunOptions::for_system(&sys);
    o.stop_time = 2.0;
    o.algorithm = Algorithm::Jacobi;
    let run = simulate(&sys, o, &mut |_| {}).map_err(|f| f.error).unwrap();
    let z = run.results.column("robot.z").unwrap();
    assert!(z.iter().all(|v| v.is_finite()));
    // The controller's commands reach the robot: tau is recorded and not all zero.
    let tau = run.results.column("controller.tau1").unwrap();
    assert!(tau.iter().any(|&v| v != 0.0));
    if std::env::var_os("KNEE_DIST_OUT").is_none() {
        std::fs::remove_dir_all(&dist).unwrap();
    }
}
