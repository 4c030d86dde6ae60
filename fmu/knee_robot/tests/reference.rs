//! The committed reference output `reference/KneeRobot.csv` reproduced in process, to
//! 1e-12 absolute plus 1e-9 relative (the same build gives the same bits;
//! the margin is for another CPU's or libm's rounding of sin, cos, exp).
//! `cargo xtask gen-md` rewrites the file after a deliberate model change.

use fmu_export::reference::Recording;

#[test]
fn the_reference_output_is_reproduced() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(knee_robot::reference::FILE);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (run `cargo xtask gen-md`)", path.display()));
    let reference = Recording::from_csv(&text).unwrap();
    let actual = knee_robot::reference::run().unwrap();
    assert!(reference.rows.len() > 100, "a scenario worth the name");
    actual
        .compare(&reference, 1e-12, 1e-9)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}
