//! The committed reference output `reference/KneeRobot.csv` reproduced in
//! process (`fmu_export::reference::check_committed`: 1e-12 absolute plus
//! 1e-9 relative). `cargo xtask gen-md` rewrites the file after a
//! deliberate model change.

#[test]
fn the_reference_output_is_reproduced() {
    let actual = knee_robot::reference::run().unwrap();
    assert!(actual.rows.len() > 100, "a scenario worth the name");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(knee_robot::reference::FILE);
    if let Err(e) = fmu_export::reference::check_committed(&path, &actual) {
        panic!("{e}");
    }
}
