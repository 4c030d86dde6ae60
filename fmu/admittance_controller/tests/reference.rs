//! The committed reference output `reference/AdmittanceController.csv` reproduced in
//! process (`fmu_export::reference::check_committed`: 1e-12 absolute plus
//! 1e-9 relative). `cargo xtask gen-md` rewrites the file after a
//! deliberate model change.

#[test]
fn the_reference_output_is_reproduced() {
    let actual = admittance_controller::reference::run().unwrap();
    assert!(actual.rows.len() > 100, "a scenario worth the name");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(admittance_controller::reference::FILE);
    if let Err(e) = fmu_export::reference::check_committed(&path, &actual) {
        panic!("{e}");
    }
}
