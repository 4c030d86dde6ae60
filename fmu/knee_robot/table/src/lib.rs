//! `KneeRobot`: the simulated 3UPS+RPU robot of the `plant` crate (rigid
//! body, ball-screw drives, end stops, encoders, motion capture, F/T
//! sensor) as an FMU. Names follow `fmu-interfaces.md` (a public
//! interface); the geometry parameters follow the robot's `RParam`. Every
//! start value of a parameter is read from the library that owns it
//! (`plant::KneeRobotParams::default()`), never repeated here.
//!
//! Value references: inputs 1..8, outputs 101.., parameters 201.. (all
//! fixed: settable before initialization only).

use plant::robot::is_rotation;
use plant::KneeRobotParams;

use model_description::units::{
    DEGREE_UNIT, KILOGRAM, METRE, METRE_PER_SECOND, NEWTON, NEWTON_METRE, NEWTON_PER_METRE,
    NEWTON_SECOND_PER_METRE, PER_SECOND, RADIAN, SECOND,
};
use model_description::{AxisQuantity, Variable};
use model_description::{Capabilities, DefaultExperiment, FmuDescription, ModelInfo};

fn defaults() -> KneeRobotParams {
    KneeRobotParams::default()
}

fn pose_output(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .output()
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn velocity_output(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .output()
        .axis_unit(AxisQuantity::Velocity, is_rotation(axis))
}

fn sampled_pose(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    pose_output(name, desc, axis).discrete()
}

fn wrench_input(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .input()
        .start_real(0.0)
        .axis_unit(AxisQuantity::Force, is_rotation(axis))
}

fn wrench_output(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .output()
        .discrete()
        .axis_unit(AxisQuantity::Force, is_rotation(axis))
}

fn start_pose(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().start[axis])
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn fixed_real(
    name: &'static str,
    desc: &'static str,
    value: f64,
    unit: &'static model_description::Unit,
) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(value)
        .unit(unit)
        .min(0.0)
}

fn mass(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(name, desc, defaults().drives.drive[i].mass, &KILOGRAM)
}

fn damping(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(
        name,
        desc,
        defaults().drives.drive[i].damping,
        &NEWTON_SECOND_PER_METRE,
    )
}

fn coulomb(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(name, desc, defaults().drives.drive[i].coulomb, &NEWTON)
}

fn breakaway(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(name, desc, defaults().drives.drive[i].breakaway, &NEWTON)
}

fn geometry_length(name: &'static str, desc: &'static str, value: f64) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(value)
        .unit(&METRE)
}

fn geometry_angle(name: &'static str, desc: &'static str, value: f64) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(value)
        .unit_displayed(&RADIAN, "deg")
}

fn q_min(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(name, desc, defaults().drives.q_min[i], &METRE)
}

fn q_max(name: &'static str, desc: &'static str, i: usize) -> Variable {
    fixed_real(name, desc, defaults().drives.q_max[i], &METRE)
}

fn encoder_resolution(name: &'static str, desc: &'static str, i: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().sensors.encoder_resolution[i])
        .unit(&METRE)
        .min(1e-12)
}

fn ft_value(name: &'static str, desc: &'static str, value: f64, axis: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(value)
        .min(0.0)
        .axis_unit(AxisQuantity::Force, is_rotation(axis))
}

fn ft_resolution(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    ft_value(name, desc, defaults().sensors.ft_resolution[axis], axis).min(1e-12)
}

fn ft_noise(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    ft_value(name, desc, defaults().sensors.ft_noise[axis], axis)
}

model_description::variable_table! {
    // Inputs
    TAU1 = 1 => Variable::real("tau1", "Actuator force of actuator 1 (q13), positive extends").input().start_real(0.0).unit(&NEWTON);
    TAU2 = 2 => Variable::real("tau2", "Actuator force of actuator 2 (q23)").input().start_real(0.0).unit(&NEWTON);
    TAU3 = 3 => Variable::real("tau3", "Actuator force of actuator 3 (q33)").input().start_real(0.0).unit(&NEWTON);
    TAU4 = 4 => Variable::real("tau4", "Actuator force of actuator 4 (q42)").input().start_real(0.0).unit(&NEWTON);
    FX_EXT = 5 => wrench_input("Fx_ext", "Wrench the limb applies to the platform (generalised force conjugate to x): Fx", 0);
    FZ_EXT = 6 => wrench_input("Fz_ext", "Wrench the limb applies to the platform: Fz", 1);
    MY_EXT = 7 => wrench_input("My_ext", "Wrench the limb applies to the platform: My (conjugate to theta)", 2);
    MZ_EXT = 8 => wrench_input("Mz_ext", "Wrench the limb applies to the platform: Mz (conjugate to psi)", 3);

    // Outputs
    X = 101 => pose_output("x", "True pose: x_m", 0);
    Z = 102 => pose_output("z", "True pose: z_m", 1);
    THETA = 103 => pose_output("theta", "True pose: theta", 2);
    PSI = 104 => pose_output("psi", "True pose: psi (internal-external rotation)", 3);
    X_DOT = 105 => velocity_output("x_dot", "True velocity: x_m'", 0);
    Z_DOT = 106 => velocity_output("z_dot", "True velocity: z_m'", 1);
    THETA_DOT = 107 => velocity_output("theta_dot", "True velocity: theta'", 2);
    PSI_DOT = 108 => velocity_output("psi_dot", "True velocity: psi'", 3);
    Q1 = 109 => Variable::real("q1", "True length of actuator 1 (q13)").output().unit(&METRE);
    Q2 = 110 => Variable::real("q2", "True length of actuator 2 (q23)").output().unit(&METRE);
    Q3 = 111 => Variable::real("q3", "True length of actuator 3 (q33)").output().unit(&METRE);
    Q4 = 112 => Variable::real("q4", "True length of actuator 4 (q42)").output().unit(&METRE);
    Q1_C = 113 => Variable::real("q1_c", "Encoder reading of actuator 1 (quantised)").output().discrete().unit(&METRE);
    Q2_C = 114 => Variable::real("q2_c", "Encoder reading of actuator 2 (quantised)").output().discrete().unit(&METRE);
    Q3_C = 115 => Variable::real("q3_c", "Encoder reading of actuator 3 (quantised)").output().discrete().unit(&METRE);
    Q4_C = 116 => Variable::real("q4_c", "Encoder reading of actuator 4 (quantised)").output().discrete().unit(&METRE);
    X_C = 117 => sampled_pose("x_c", "Motion-capture pose (sampled, noisy, delayed): x", 0);
    Z_C = 118 => sampled_pose("z_c", "Motion-capture pose: z", 1);
    THETA_C = 119 => sampled_pose("theta_c", "Motion-capture pose: theta", 2);
    PSI_C = 120 => sampled_pose("psi_c", "Motion-capture pose: psi", 3);
    FX_C = 121 => wrench_output("Fx_c", "F/T sensor reading of the limb's wrench (-Fx_ext plus sensor errors): Fx", 0);
    FZ_C = 122 => wrench_output("Fz_c", "F/T sensor reading: Fz", 1);
    MY_C = 123 => wrench_output("My_c", "F/T sensor reading: My", 2);
    MZ_C = 124 => wrench_output("Mz_c", "F/T sensor reading: Mz", 3);
    MIN_OMEGA = 125 => Variable::real("minOmega", "Minimum Omega_ij of the true pose (singularity index)").output().unit(&DEGREE_UNIT);
    DET_J = 126 => Variable::real("detJ", "det(dq/dX) of the true pose (changes sign through a Type II singularity)").output();
    E_KINETIC = 127 => Variable::real("E_kinetic", "Kinetic energy of bodies and drives (J = N.m); 0 unless energy_outputs").output().unit(&NEWTON_METRE);
    E_POTENTIAL = 128 => Variable::real("E_potential", "Gravity potential energy plus end-stop spring energy (J = N.m); 0 unless energy_outputs").output().unit(&NEWTON_METRE);
    E_DISSIPATED = 129 => Variable::real("E_dissipated", "Energy dissipated by friction and end-stop dampers since the start (J = N.m)").output().unit(&NEWTON_METRE);
    W_IN = 130 => Variable::real("W_in", "Work done by tau and the limb's wrench since the start (J = N.m)").output().unit(&NEWTON_METRE);

    // Parameters (fixed)
    X_START = 201 => start_pose("x_start", "Initial pose (at rest): x", 0);
    Z_START = 202 => start_pose("z_start", "Initial pose: z", 1);
    THETA_START = 203 => start_pose("theta_start", "Initial pose: theta", 2);
    PSI_START = 204 => start_pose("psi_start", "Initial pose: psi", 3);
    MASS1 = 205 => mass("actuator_mass1", "Reflected drive mass of actuator 1: rotor inertia x (2 pi / lead)^2", 0);
    MASS2 = 206 => mass("actuator_mass2", "Reflected drive mass of actuator 2", 1);
    MASS3 = 207 => mass("actuator_mass3", "Reflected drive mass of actuator 3", 2);
    MASS4 = 208 => mass("actuator_mass4", "Reflected drive mass of actuator 4 (8.6x the transmission ratio)", 3);
    DAMPING1 = 209 => damping("actuator_damping1", "Viscous friction of actuator 1", 0);
    DAMPING2 = 210 => damping("actuator_damping2", "Viscous friction of actuator 2", 1);
    DAMPING3 = 211 => damping("actuator_damping3", "Viscous friction of actuator 3", 2);
    DAMPING4 = 212 => damping("actuator_damping4", "Viscous friction of actuator 4", 3);
    COULOMB1 = 213 => coulomb("actuator_coulomb1", "Coulomb friction force of actuator 1", 0);
    COULOMB2 = 214 => coulomb("actuator_coulomb2", "Coulomb friction force of actuator 2", 1);
    COULOMB3 = 215 => coulomb("actuator_coulomb3", "Coulomb friction force of actuator 3", 2);
    COULOMB4 = 216 => coulomb("actuator_coulomb4", "Coulomb friction force of actuator 4", 3);
    BREAKAWAY1 = 262 => breakaway("actuator_breakaway1", "Breakaway (static) friction of actuator 1: the force a held actuator needs to start, where above its Coulomb force (stick-slip only)", 0);
    BREAKAWAY2 = 263 => breakaway("actuator_breakaway2", "Breakaway (static) friction of actuator 2", 1);
    BREAKAWAY3 = 264 => breakaway("actuator_breakaway3", "Breakaway (static) friction of actuator 3", 2);
    BREAKAWAY4 = 265 => breakaway("actuator_breakaway4", "Breakaway (static) friction of actuator 4", 3);
    COULOMB_VELOCITY = 217 => fixed_real("coulomb_velocity", "Coulomb model: 0 = stick-slip (exact friction impulse per step), > 0 = smooth F tanh(q'/v) with this velocity", defaults().drives.coulomb_velocity, &METRE_PER_SECOND);
    ENDSTOP_STIFFNESS = 218 => fixed_real("endstop_stiffness", "Spring of the stroke end stops beyond q_min / q_max", defaults().drives.endstop_stiffness, &NEWTON_PER_METRE);
    ENDSTOP_DAMPING = 219 => fixed_real("endstop_damping", "Damper of the end stops (acts while penetrating, never pulls)", defaults().drives.endstop_damping, &NEWTON_SECOND_PER_METRE);
    Q_MIN1 = 220 => q_min("q_min1", "End stop: minimum length of actuator 1", 0);
    Q_MIN2 = 221 => q_min("q_min2", "End stop: minimum length of actuator 2", 1);
    Q_MIN3 = 222 => q_min("q_min3", "End stop: minimum length of actuator 3", 2);
    Q_MIN4 = 223 => q_min("q_min4", "End stop: minimum length of actuator 4", 3);
    Q_MAX1 = 224 => q_max("q_max1", "End stop: maximum length of actuator 1", 0);
    Q_MAX2 = 225 => q_max("q_max2", "End stop: maximum length of actuator 2", 1);
    Q_MAX3 = 226 => q_max("q_max3", "End stop: maximum length of actuator 3", 2);
    Q_MAX4 = 227 => q_max("q_max4", "End stop: maximum length of actuator 4", 3);
    INTEGRATION_STEP = 228 => Variable::real("integration_step", "Internal fixed RK4 step; a communication step is split into equal steps no longer than this")
        .fixed().start_real(defaults().integration_step).unit(&SECOND).min(1e-7).max(0.01);
    NOISE_ENABLED = 229 => Variable::boolean("noise_enabled", "Gaussian noise of motion capture and F/T sensor on (quantisation is separate)")
        .fixed().start_bool(defaults().sensors.noise_enabled);
    NOISE_SEED = 230 => Variable::integer("noise_seed", "Seed of the sensor noise (runs with the same seed repeat exactly)")
        .fixed().start_integer(defaults().sensors.noise_seed as i32);
    ENCODER_QUANTIZATION = 231 => Variable::boolean("encoder_quantization", "Round the encoder readings to whole counts")
        .fixed().start_bool(defaults().sensors.encoder_quantization);
    ENCODER_RES1 = 232 => encoder_resolution("encoder_resolution1", "Encoder resolution of actuator 1 (m per count)", 0);
    ENCODER_RES2 = 233 => encoder_resolution("encoder_resolution2", "Encoder resolution of actuator 2", 1);
    ENCODER_RES3 = 234 => encoder_resolution("encoder_resolution3", "Encoder resolution of actuator 3", 2);
    ENCODER_RES4 = 235 => encoder_resolution("encoder_resolution4", "Encoder resolution of actuator 4", 3);
    MOCAP_RATE = 236 => Variable::real("mocap_rate", "Motion-capture frame rate").fixed().start_real(defaults().sensors.mocap_rate).unit(&PER_SECOND).min(1e-3);
    MOCAP_LATENCY = 237 => fixed_real("mocap_latency", "Motion capture: delay from a frame's exposure to its arrival", defaults().sensors.mocap_latency, &SECOND);
    MOCAP_NOISE_POSITION = 238 => fixed_real("mocap_noise_position", "Motion capture: standard deviation of x_c and z_c", defaults().sensors.mocap_noise_position, &METRE);
    MOCAP_NOISE_ANGLE = 239 => Variable::real("mocap_noise_angle", "Motion capture: standard deviation of theta_c and psi_c")
        .fixed().start_real(defaults().sensors.mocap_noise_angle).unit_displayed(&RADIAN, "deg").min(0.0);
    FT_QUANTIZATION = 240 => Variable::boolean("ft_quantization", "Round the F/T readings to the sensor's resolution")
        .fixed().start_bool(defaults().sensors.ft_quantization);
    FT_RES_FX = 241 => ft_resolution("ft_resolution_Fx", "F/T resolution of Fx", 0);
    FT_RES_FZ = 242 => ft_resolution("ft_resolution_Fz", "F/T resolution of Fz", 1);
    FT_RES_MY = 243 => ft_resolution("ft_resolution_My", "F/T resolution of My", 2);
    FT_RES_MZ = 244 => ft_resolution("ft_resolution_Mz", "F/T resolution of Mz", 3);
    FT_NOISE_FX = 245 => ft_noise("ft_noise_Fx", "F/T noise standard deviation of Fx", 0);
    FT_NOISE_FZ = 246 => ft_noise("ft_noise_Fz", "F/T noise standard deviation of Fz", 1);
    FT_NOISE_MY = 247 => ft_noise("ft_noise_My", "F/T noise standard deviation of My", 2);
    FT_NOISE_MZ = 248 => ft_noise("ft_noise_Mz", "F/T noise standard deviation of Mz", 3);
    FT_TARE = 249 => Variable::boolean("ft_tare", "Bias the F/T sensor on the limb's wrench at the start of the first step (resting foot reads 0)")
        .fixed().start_bool(defaults().sensors.ft_tare);
    ENERGY_OUTPUTS = 261 => Variable::boolean("energy_outputs", "Compute E_kinetic and E_potential at every communication point (costs about one dynamics evaluation)")
        .fixed().start_bool(false);
    R1 = 250 => geometry_length("R1", "Geometry RParam: base radius of limb 1", defaults().robot.geometry.r1);
    R2 = 251 => geometry_length("R2", "Geometry RParam: base radius of limb 2", defaults().robot.geometry.r2);
    R3 = 252 => geometry_length("R3", "Geometry RParam: base radius of limb 3", defaults().robot.geometry.r3);
    D_S = 253 => geometry_length("d_s", "Geometry RParam: offset d_s", defaults().robot.geometry.d_s);
    BETA_FD = 254 => geometry_angle("beta_FD", "Geometry RParam: base angle beta_FD", defaults().robot.geometry.beta_fd);
    BETA_FI = 255 => geometry_angle("beta_FI", "Geometry RParam: base angle beta_FI", defaults().robot.geometry.beta_fi);
    RM1 = 256 => geometry_length("Rm1", "Geometry RParam: platform radius of limb 1", defaults().robot.geometry.rm1);
    RM2 = 257 => geometry_length("Rm2", "Geometry RParam: platform radius of limb 2", defaults().robot.geometry.rm2);
    RM3 = 258 => geometry_length("Rm3", "Geometry RParam: platform radius of limb 3", defaults().robot.geometry.rm3);
    BETA_MD = 259 => geometry_angle("beta_MD", "Geometry RParam: platform angle beta_MD", defaults().robot.geometry.beta_md);
    BETA_MI = 260 => geometry_angle("beta_MI", "Geometry RParam: platform angle beta_MI", defaults().robot.geometry.beta_mi);
}

/// Value references of the groups, in axis / actuator order.
pub const TAU_VRS: [u32; 4] = [TAU1, TAU2, TAU3, TAU4];
pub const F_EXT_VRS: [u32; 4] = [FX_EXT, FZ_EXT, MY_EXT, MZ_EXT];
pub const X_VRS: [u32; 4] = [X, Z, THETA, PSI];
pub const XD_VRS: [u32; 4] = [X_DOT, Z_DOT, THETA_DOT, PSI_DOT];
pub const Q_VRS: [u32; 4] = [Q1, Q2, Q3, Q4];
pub const Q_C_VRS: [u32; 4] = [Q1_C, Q2_C, Q3_C, Q4_C];
pub const X_C_VRS: [u32; 4] = [X_C, Z_C, THETA_C, PSI_C];
pub const F_C_VRS: [u32; 4] = [FX_C, FZ_C, MY_C, MZ_C];
pub const START_VRS: [u32; 4] = [X_START, Z_START, THETA_START, PSI_START];
pub const MASS_VRS: [u32; 4] = [MASS1, MASS2, MASS3, MASS4];
pub const DAMPING_VRS: [u32; 4] = [DAMPING1, DAMPING2, DAMPING3, DAMPING4];
pub const COULOMB_VRS: [u32; 4] = [COULOMB1, COULOMB2, COULOMB3, COULOMB4];
pub const BREAKAWAY_VRS: [u32; 4] = [BREAKAWAY1, BREAKAWAY2, BREAKAWAY3, BREAKAWAY4];
/// The geometry in the order of `RParam::from_array`.
pub const GEOMETRY_VRS: [u32; 11] = [
    R1, R2, R3, D_S, BETA_FD, BETA_FI, RM1, RM2, RM3, BETA_MD, BETA_MI,
];
pub const Q_MIN_VRS: [u32; 4] = [Q_MIN1, Q_MIN2, Q_MIN3, Q_MIN4];
pub const Q_MAX_VRS: [u32; 4] = [Q_MAX1, Q_MAX2, Q_MAX3, Q_MAX4];
pub const ENCODER_RES_VRS: [u32; 4] = [ENCODER_RES1, ENCODER_RES2, ENCODER_RES3, ENCODER_RES4];
pub const FT_RES_VRS: [u32; 4] = [FT_RES_FX, FT_RES_FZ, FT_RES_MY, FT_RES_MZ];
pub const FT_NOISE_VRS: [u32; 4] = [FT_NOISE_FX, FT_NOISE_FZ, FT_NOISE_MY, FT_NOISE_MZ];

/// The KneeRobot FMU.
pub fn description() -> FmuDescription {
    FmuDescription {
        info: ModelInfo {
            model_name: "KneeRobot",
            model_identifier: "KneeRobot",
            description: "Simulated 3UPS+RPU knee rehabilitation robot: rigid-body dynamics in the pose coordinates \
                          with ball-screw drives (reflected mass, viscous and stick-slip Coulomb friction, end stops), \
                          fixed-step RK4, encoders, 120 Hz motion capture and F/T sensor",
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
