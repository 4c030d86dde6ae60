//! `SampledLag`: the export layer's own test model, a first-order lag
//! `y' = (u - y) / tau` sampled every `t_s` (exact discretisation). It has
//! every kind of variable the project's FMUs have (Real/Integer/Boolean,
//! inputs, fixed and tunable parameters, held outputs, angles shown in deg),
//! so the FMI layer can be tested before the real FMUs exist.

use model_description::units::{RADIAN, SECOND};
use model_description::{variable_table, Variable};
use model_description::{Capabilities, DefaultExperiment, FmuDescription, ModelInfo};

variable_table! {
    U = 1 => Variable::real("u", "Input angle the lag follows").input().start_real(0.0)
        .unit_displayed(&RADIAN, "deg");
    ENABLE = 2 => Variable::boolean("enable", "Follow u when true, hold y when false")
        .input().start_bool(true);
    TAU = 3 => Variable::real("tau", "Time constant of the lag").tunable().start_real(0.1)
        .unit(&SECOND).min(1e-6);
    T_S = 4 => Variable::real("t_s", "Sample period: one update of y per t_s of simulated time")
        .fixed().start_real(0.01).unit(&SECOND).min(1e-6).max(10.0);
    Y0 = 5 => Variable::real("y0", "Value of y before the first sample").fixed().start_real(0.0)
        .unit_displayed(&RADIAN, "deg");
    U_MAX = 6 => Variable::real("u_max", "Largest |u| the model accepts; doStep fails beyond it")
        .tunable().start_real(100.0).unit(&RADIAN).min(0.0);
    LIMIT = 7 => Variable::real("limit", "saturated is true when |y| exceeds this").tunable()
        .start_real(1.0).unit_displayed(&RADIAN, "deg").min(0.0);
    Y = 8 => Variable::real("y", "Lag output, held between samples").output().discrete()
        .unit_displayed(&RADIAN, "deg");
    CYCLES = 9 => Variable::integer("cycles", "Number of samples taken so far").output();
    SATURATED = 10 => Variable::boolean("saturated", "|y| > limit").output();
}

/// The SampledLag FMU.
pub fn description() -> FmuDescription {
    FmuDescription {
        info: ModelInfo {
            model_name: "SampledLag",
            model_identifier: "SampledLag",
            description: "Test model of the FMI export layer: a first-order lag sampled every t_s",
            author: "knee-rehab project",
            version: env!("CARGO_PKG_VERSION"),
            license: "MIT OR Apache-2.0",
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.01,
            },
            capabilities: Capabilities {
                can_handle_variable_communication_step_size: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
            },
        },
        variables: variables(),
    }
}
