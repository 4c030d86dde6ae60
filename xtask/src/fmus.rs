//! THE list of the project's FMUs: one line per FMU folder. Everything else
//! about an FMU (its name = modelIdentifier = `.fmu` file name, its variables)
//! comes from the table in that folder; the folder holds the committed
//! `FMI2.xml` / `FMI3.xml` the table generates. A test checks that every
//! folder with an `FMI2.xml` is listed here and every entry has one.

use fmu_export::reference::{Recording, ReferenceError};
use model_description::FmuDescription;

/// How the FMU's shared library is built: a cdylib example of a package,
/// `examples/lib<example>.so` (the package itself is a plain library, so
/// several models link into one program).
#[derive(Debug, Clone, Copy)]
pub struct Build {
    pub package: &'static str,
    pub example: &'static str,
}

/// Runs an FMU's reference scenario.
pub type Scenario = fn() -> Result<Recording, ReferenceError>;

#[derive(Debug, Clone, Copy)]
pub struct Fmu {
    /// The FMU's folder, relative to the workspace root.
    pub folder: &'static str,
    pub build: Build,
    pub description: fn() -> FmuDescription,
    /// The reference output: its file in the folder and the scenario that
    /// writes it (the FMU crate's `reference` module).
    pub reference: Option<(&'static str, Scenario)>,
}

impl Fmu {
    /// Model name = modelIdentifier = the `.fmu` file name, from the table.
    pub fn name(&self) -> &'static str {
        (self.description)().info.model_identifier
    }
}

pub const FMUS: &[Fmu] = &[
    Fmu {
        folder: "fmu/admittance_controller",
        build: Build {
            package: "admittance_controller",
            example: "admittance_controller_fmu",
        },
        description: admittance_controller_table::description,
        reference: Some((
            admittance_controller::reference::FILE,
            admittance_controller::reference::run,
        )),
    },
    Fmu {
        folder: "fmu/knee_robot",
        build: Build {
            package: "knee_robot",
            example: "knee_robot_fmu",
        },
        description: knee_robot_table::description,
        reference: Some((knee_robot::reference::FILE, knee_robot::reference::run)),
    },
    Fmu {
        folder: "fmu/patient_leg",
        build: Build {
            package: "patient_leg",
            example: "patient_leg_fmu",
        },
        description: patient_leg_table::description,
        reference: Some((patient_leg::reference::FILE, patient_leg::reference::run)),
    },
    // The export layer's own test model.
    Fmu {
        folder: "fmu/export/examples/sampled_lag",
        build: Build {
            package: "fmu_export",
            example: "sampled_lag",
        },
        description: fmu_export::sampled_lag::table::description,
        // The layer's tests check its behaviour call by call.
        reference: None,
    },
];
