//! `PatientLeg`: the patient's limb on the foot plate (`plant::PatientLeg`)
//! as an FMU: passive hip/knee stiffness and damping about a rest pose, the
//! weight of foot and shank, and a voluntary effort of up to four smooth
//! pushes. Names of inputs and outputs follow `fmu-interfaces.md`. Start
//! values come from `plant::LegParams::patient()` (the paper's Phase II
//! patient); the README lists the mannequin preset's values.
//!
//! Value references: inputs 1..8, outputs 101.., parameters 201.. (fixed).

use plant::robot::is_rotation;
use plant::{Effort, LegParams, Push};

use model_description::units::{KILOGRAM, METRE, SECOND};
use model_description::{AxisQuantity, Variable};
use model_description::{Capabilities, DefaultExperiment, FmuDescription, ModelInfo};

/// Push slots of the FMU.
pub const PUSH_SLOTS: usize = 4;

fn defaults() -> LegParams {
    LegParams::patient()
}

/// The default pushes, padded with empty slots.
fn default_push(k: usize) -> Push {
    match defaults().effort {
        Effort::Pushes(p) if k < p.len() => p[k],
        _ => Push::mz(0.0, 0.0, 0.0, 0.0, 0.0),
    }
}

fn default_push_count() -> i32 {
    match defaults().effort {
        Effort::Pushes(p) => p.len() as i32,
        _ => 0,
    }
}

fn pose_input(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .input()
        .start_real(defaults().rest[axis])
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn velocity_input(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .input()
        .start_real(0.0)
        .axis_unit(AxisQuantity::Velocity, is_rotation(axis))
}

fn wrench_output(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .output()
        .discrete()
        .axis_unit(AxisQuantity::Force, is_rotation(axis))
}

fn rest(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().rest[axis])
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn stiffness(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().stiffness[axis])
        .min(0.0)
        .axis_unit(AxisQuantity::Stiffness, is_rotation(axis))
}

fn damping(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().damping[axis])
        .min(0.0)
        .axis_unit(AxisQuantity::Damping, is_rotation(axis))
}

fn push_time(name: &'static str, desc: &'static str, k: usize, field: usize) -> Variable {
    let p = default_push(k);
    let value = [p.start, p.rise, p.hold, p.fall][field];
    Variable::real(name, desc)
        .fixed()
        .start_real(value)
        .unit(&SECOND)
        .min(0.0)
}

fn push_amplitude(name: &'static str, desc: &'static str, k: usize, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(default_push(k).amplitude[axis])
        .axis_unit(AxisQuantity::Force, is_rotation(axis))
}

model_description::variable_table! {
    // Inputs
    X = 1 => pose_input("x", "Platform pose: x_m", 0);
    Z = 2 => pose_input("z", "Platform pose: z_m", 1);
    THETA = 3 => pose_input("theta", "Platform pose: theta", 2);
    PSI = 4 => pose_input("psi", "Platform pose: psi", 3);
    X_DOT = 5 => velocity_input("x_dot", "Platform velocity: x_m'", 0);
    Z_DOT = 6 => velocity_input("z_dot", "Platform velocity: z_m'", 1);
    THETA_DOT = 7 => velocity_input("theta_dot", "Platform velocity: theta'", 2);
    PSI_DOT = 8 => velocity_input("psi_dot", "Platform velocity: psi'", 3);

    // Outputs (the inputs as set before each step, at the step's end time)
    FX_EXT = 101 => wrench_output("Fx_ext", "Wrench the limb applies to the platform (generalised force conjugate to x): Fx", 0);
    FZ_EXT = 102 => wrench_output("Fz_ext", "Wrench the limb applies to the platform: Fz", 1);
    MY_EXT = 103 => wrench_output("My_ext", "Wrench the limb applies to the platform: My (conjugate to theta)", 2);
    MZ_EXT = 104 => wrench_output("Mz_ext", "Wrench the limb applies to the platform: Mz (conjugate to psi)", 3);
    MZ_VOLUNTARY = 105 => wrench_output("Mz_voluntary", "The voluntary part of Mz_ext (the patient's internal-external rotation effort)", 3);

    // Parameters (fixed)
    X_REST = 201 => rest("x_rest", "Pose at which the passive joints exert nothing: x", 0);
    Z_REST = 202 => rest("z_rest", "Rest pose: z", 1);
    THETA_REST = 203 => rest("theta_rest", "Rest pose: theta", 2);
    PSI_REST = 204 => rest("psi_rest", "Rest pose: psi", 3);
    STIFFNESS_X = 205 => stiffness("stiffness_x", "Passive hip/knee stiffness seen at the foot: x", 0);
    STIFFNESS_Z = 206 => stiffness("stiffness_z", "Passive stiffness: z", 1);
    STIFFNESS_THETA = 207 => stiffness("stiffness_theta", "Passive stiffness: theta", 2);
    STIFFNESS_PSI = 208 => stiffness("stiffness_psi", "Passive stiffness: psi (knee internal-external rotation)", 3);
    DAMPING_X = 209 => damping("damping_x", "Passive damping: x", 0);
    DAMPING_Z = 210 => damping("damping_z", "Passive damping: z", 1);
    DAMPING_THETA = 211 => damping("damping_theta", "Passive damping: theta", 2);
    DAMPING_PSI = 212 => damping("damping_psi", "Passive damping: psi", 3);
    LEG_MASS = 213 => Variable::real("leg_mass", "Mass of foot and shank carried by the plate").fixed().start_real(defaults().mass).unit(&KILOGRAM).min(0.0);
    COM_X = 214 => Variable::real("com_x", "Centre of mass of foot and shank in the mobile frame: x").fixed().start_real(defaults().com[0]).unit(&METRE);
    COM_Z = 215 => Variable::real("com_z", "Centre of mass of foot and shank in the mobile frame: z").fixed().start_real(defaults().com[1]).unit(&METRE);
    EFFORT_SCALE = 216 => Variable::real("effort_scale", "Factor on every push amplitude (sweeps of the patient's effort)").fixed().start_real(1.0);
    PUSH_COUNT = 217 => Variable::integer("push_count", "Number of push slots in use (0..4)").fixed().start_integer(default_push_count());
    PUSH1_START = 218 => push_time("push1_start", "Push 1: start time", 0, 0);
    PUSH1_RISE = 219 => push_time("push1_rise", "Push 1: half-cosine rise time", 0, 1);
    PUSH1_HOLD = 220 => push_time("push1_hold", "Push 1: hold time", 0, 2);
    PUSH1_FALL = 221 => push_time("push1_fall", "Push 1: half-cosine fall time", 0, 3);
    PUSH1_FX = 222 => push_amplitude("push1_Fx", "Push 1: peak Fx", 0, 0);
    PUSH1_FZ = 223 => push_amplitude("push1_Fz", "Push 1: peak Fz", 0, 1);
    PUSH1_MY = 224 => push_amplitude("push1_My", "Push 1: peak My", 0, 2);
    PUSH1_MZ = 225 => push_amplitude("push1_Mz", "Push 1: peak Mz (negative: internal rotation)", 0, 3);
    PUSH2_START = 226 => push_time("push2_start", "Push 2: start time", 1, 0);
    PUSH2_RISE = 227 => push_time("push2_rise", "Push 2: rise time", 1, 1);
    PUSH2_HOLD = 228 => push_time("push2_hold", "Push 2: hold time", 1, 2);
    PUSH2_FALL = 229 => push_time("push2_fall", "Push 2: fall time", 1, 3);
    PUSH2_FX = 230 => push_amplitude("push2_Fx", "Push 2: peak Fx", 1, 0);
    PUSH2_FZ = 231 => push_amplitude("push2_Fz", "Push 2: peak Fz", 1, 1);
    PUSH2_MY = 232 => push_amplitude("push2_My", "Push 2: peak My", 1, 2);
    PUSH2_MZ = 233 => push_amplitude("push2_Mz", "Push 2: peak Mz", 1, 3);
    PUSH3_START = 234 => push_time("push3_start", "Push 3: start time", 2, 0);
    PUSH3_RISE = 235 => push_time("push3_rise", "Push 3: rise time", 2, 1);
    PUSH3_HOLD = 236 => push_time("push3_hold", "Push 3: hold time", 2, 2);
    PUSH3_FALL = 237 => push_time("push3_fall", "Push 3: fall time", 2, 3);
    PUSH3_FX = 238 => push_amplitude("push3_Fx", "Push 3: peak Fx", 2, 0);
    PUSH3_FZ = 239 => push_amplitude("push3_Fz", "Push 3: peak Fz", 2, 1);
    PUSH3_MY = 240 => push_amplitude("push3_My", "Push 3: peak My", 2, 2);
    PUSH3_MZ = 241 => push_amplitude("push3_Mz", "Push 3: peak Mz", 2, 3);
    PUSH4_START = 242 => push_time("push4_start", "Push 4: start time", 3, 0);
    PUSH4_RISE = 243 => push_time("push4_rise", "Push 4: rise time", 3, 1);
    PUSH4_HOLD = 244 => push_time("push4_hold", "Push 4: hold time", 3, 2);
    PUSH4_FALL = 245 => push_time("push4_fall", "Push 4: fall time", 3, 3);
    PUSH4_FX = 246 => push_amplitude("push4_Fx", "Push 4: peak Fx", 3, 0);
    PUSH4_FZ = 247 => push_amplitude("push4_Fz", "Push 4: peak Fz", 3, 1);
    PUSH4_MY = 248 => push_amplitude("push4_My", "Push 4: peak My", 3, 2);
    PUSH4_MZ = 249 => push_amplitude("push4_Mz", "Push 4: peak Mz", 3, 3);
}

pub const X_VRS: [u32; 4] = [X, Z, THETA, PSI];
pub const XD_VRS: [u32; 4] = [X_DOT, Z_DOT, THETA_DOT, PSI_DOT];
pub const F_EXT_VRS: [u32; 4] = [FX_EXT, FZ_EXT, MY_EXT, MZ_EXT];
pub const REST_VRS: [u32; 4] = [X_REST, Z_REST, THETA_REST, PSI_REST];
pub const STIFFNESS_VRS: [u32; 4] = [STIFFNESS_X, STIFFNESS_Z, STIFFNESS_THETA, STIFFNESS_PSI];
pub const DAMPING_VRS: [u32; 4] = [DAMPING_X, DAMPING_Z, DAMPING_THETA, DAMPING_PSI];
/// Per push slot: start, rise, hold, fall, Fx, Fz, My, Mz.
pub const PUSH_VRS: [[u32; 8]; PUSH_SLOTS] = [
    [
        PUSH1_START,
        PUSH1_RISE,
        PUSH1_HOLD,
        PUSH1_FALL,
        PUSH1_FX,
        PUSH1_FZ,
        PUSH1_MY,
        PUSH1_MZ,
    ],
    [
        PUSH2_START,
        PUSH2_RISE,
        PUSH2_HOLD,
        PUSH2_FALL,
        PUSH2_FX,
        PUSH2_FZ,
        PUSH2_MY,
        PUSH2_MZ,
    ],
    [
        PUSH3_START,
        PUSH3_RISE,
        PUSH3_HOLD,
        PUSH3_FALL,
        PUSH3_FX,
        PUSH3_FZ,
        PUSH3_MY,
        PUSH3_MZ,
    ],
    [
        PUSH4_START,
        PUSH4_RISE,
        PUSH4_HOLD,
        PUSH4_FALL,
        PUSH4_FX,
        PUSH4_FZ,
        PUSH4_MY,
        PUSH4_MZ,
    ],
];

/// The PatientLeg FMU.
pub fn description() -> FmuDescription {
    FmuDescription {
        info: ModelInfo {
            model_name: "PatientLeg",
            model_identifier: "PatientLeg",
            description: "Virtual patient's leg on the foot plate: passive hip/knee stiffness and damping, \
                          weight of foot and shank, and a voluntary effort of smooth pushes (default: three \
                          internal-rotation pushes of the paper's knee-rotation experiment)",
            author: "knee-rehab project",
            version: env!("CARGO_PKG_VERSION"),
            license: "MIT OR Apache-2.0",
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 60.0, step_size: 0.001 },
            capabilities: Capabilities {
                can_handle_variable_communication_step_size: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
            },
        },
        variables: variables(),
    }
}
