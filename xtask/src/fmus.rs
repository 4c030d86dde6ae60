//! THE list of the project's FMUs. Adding an FMU is one line here (plus its
//! table module in `model_description::tables` and its cdylib crate).

use model_description::tables;
use model_description::FmuDescription;

/// How the FMU's shared library is built.
#[derive(Debug, Clone, Copy)]
pub enum Build {
    /// A workspace package with `crate-type = ["cdylib", ...]`: `lib<crate>.so`.
    Package {
        package: &'static str,
        lib: &'static str,
    },
    /// A cdylib example of a package: `examples/lib<example>.so`.
    Example {
        package: &'static str,
        example: &'static str,
    },
}

#[derive(Debug, Clone, Copy)]
pub struct Fmu {
    /// Model name = modelIdentifier = the `.fmu` file name.
    pub name: &'static str,
    pub build: Build,
    pub description: fn() -> FmuDescription,
}

pub const FMUS: &[Fmu] = &[
    Fmu {
        name: "AdmittanceController",
        build: Build::Example {
            package: "admittance_controller",
            example: "admittance_controller_fmu",
        },
        description: tables::admittance_controller::description,
    },
    Fmu {
        name: "KneeRobot",
        build: Build::Example {
            package: "knee_robot",
            example: "knee_robot_fmu",
        },
        description: tables::knee_robot::description,
    },
    Fmu {
        name: "PatientLeg",
        build: Build::Example {
            package: "patient_leg",
            example: "patient_leg_fmu",
        },
        description: tables::patient_leg::description,
    },
    Fmu {
        name: "SampledLag",
        build: Build::Example {
            package: "fmu_export",
            example: "sampled_lag",
        },
        description: tables::sampled_lag::description,
    },
];
