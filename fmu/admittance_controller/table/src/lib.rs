//! `AdmittanceController`: the complemented admittance controller of the
//! `controller` crate as an FMU. Names follow `fmu-interfaces.md` (a public
//! interface); parameter names follow the controller's own `ParamError`
//! names and the robot's `RParam`. Every start value of a parameter is read
//! from the library that owns it (`controller::Params::default()`), never
//! repeated here.
//!
//! Value references: inputs 1..21, outputs 101.., structural parameters
//! 201.., tunable parameters 301...
//!
//! The outputs are a controller state from initialization on (the FMU
//! shows the cycle at the start time computed from the start inputs), so
//! every output's initial value depends on the inputs.

use controller::anti_chatter::MAX_BAND_DEG;
use controller::names::SELECTED_NAMES;
use controller::robot::{is_rotation, Pose, Robot};
use controller::wrench::{
    BIAS_NAMES, COM_NAMES, CUTOFF_NAMES, MAX_MASS, MAX_OFFSET, SENSOR_ANGLE_NAMES,
    SENSOR_ORIGIN_NAMES,
};
use controller::{Params, INPUT_NAMES};

use model_description::units::{
    DEGREE_UNIT, KILOGRAM, METRE, METRE_PER_SECOND, NEWTON, NEWTON_METRE, NEWTON_PER_METRE,
    NEWTON_PER_VOLT, NEWTON_SECOND_PER_METRE, PER_SECOND, RADIAN, SECOND, VOLT,
};
use model_description::{AxisQuantity, Variable};
use model_description::{Capabilities, DefaultExperiment, FmuDescription, ModelInfo};

/// The neutral pose of the spec, start value of the pose inputs.
const NEUTRAL_POSE: [f64; 4] = Pose::NEUTRAL.to_array();

fn defaults() -> Params {
    Params::default()
}

/// Start values of the measured lengths: the inverse kinematics of the
/// neutral pose, so the FMU's defaults describe a robot at rest there.
fn neutral_lengths() -> [f64; 4] {
    let p = NEUTRAL_POSE;
    let ik = Robot::paper()
        .ik(&Pose::new(p[0], p[1], p[2], p[3]))
        .expect("the neutral pose of the paper's robot has an inverse kinematics");
    [ik.q[0], ik.q[1], ik.q[2], ik.q[3]]
}

fn pose_input(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .input()
        .start_real(NEUTRAL_POSE[axis])
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn wrench(v: Variable, axis: usize) -> Variable {
    v.axis_unit(AxisQuantity::Force, is_rotation(axis))
}

fn pose_output(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .output()
        .discrete()
        .axis_unit(AxisQuantity::Position, is_rotation(axis))
}

fn length_output(name: &'static str, desc: &'static str) -> Variable {
    Variable::real(name, desc).output().discrete().unit(&METRE)
}

fn omega_output(name: &'static str, desc: &'static str) -> Variable {
    Variable::real(name, desc)
        .output()
        .discrete()
        .unit(&DEGREE_UNIT)
}

fn adm_m(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.admittance.m[axis])
        .min(0.0)
        .axis_unit(AxisQuantity::Inertia, is_rotation(axis))
}

fn adm_c(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.admittance.c[axis])
        .min(0.0)
        .axis_unit(AxisQuantity::Damping, is_rotation(axis))
}

fn adm_k(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.admittance.k[axis])
        .min(0.0)
        .axis_unit(AxisQuantity::Stiffness, is_rotation(axis))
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
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().robot.limits.q_min[i])
        .unit(&METRE)
        .min(0.0)
}

fn q_max(name: &'static str, desc: &'static str, i: usize) -> Variable {
    Variable::real(name, desc)
        .fixed()
        .start_real(defaults().robot.limits.q_max[i])
        .unit(&METRE)
        .min(0.0)
}

fn kp(name: &'static str, desc: &'static str, i: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.kp[i])
        .unit(&NEWTON_PER_METRE)
        .min(0.0)
}

fn kd(name: &'static str, desc: &'static str, i: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.kd[i])
        .unit(&NEWTON_SECOND_PER_METRE)
        .min(0.0)
}

fn nv(name: &'static str, desc: &'static str, i: usize) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(defaults().tunable.force_per_volt[i])
        .unit(&NEWTON_PER_VOLT)
        .min(0.0)
}

fn dead_zone(name: &'static str, desc: &'static str, axis: usize) -> Variable {
    wrench(
        Variable::real(name, desc)
            .tunable()
            .start_real(defaults().tunable.dead_zone[axis])
            .min(0.0),
        axis,
    )
}

fn cutoff(axis: usize) -> Variable {
    Variable::real(
        CUTOFF_NAMES[axis],
        "Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter",
    )
    .tunable()
    .start_real(defaults().tunable.wrench.cutoff_hz[axis])
    .unit(&PER_SECOND)
    .min(0.0)
}

fn bias(axis: usize) -> Variable {
    wrench(
        Variable::real(
            BIAS_NAMES[axis],
            "Bias subtracted from this component of F_c (before the tare offset)",
        )
        .tunable()
        .start_real(defaults().tunable.wrench.bias[axis]),
        axis,
    )
}

fn offset(name: &'static str, desc: &'static str, value: f64) -> Variable {
    Variable::real(name, desc)
        .tunable()
        .start_real(value)
        .unit(&METRE)
        .min(-MAX_OFFSET)
        .max(MAX_OFFSET)
}

fn ee_com(i: usize) -> Variable {
    offset(
        COM_NAMES[i],
        "End effector after the F/T sensor: centre of mass in the sensor frame",
        defaults().tunable.wrench.end_effector.com[i],
    )
}

fn sensor_origin(i: usize) -> Variable {
    offset(
        SENSOR_ORIGIN_NAMES[i],
        "Origin of the F/T sensor frame in the platform (mobile) frame",
        defaults().tunable.wrench.end_effector.sensor_origin[i],
    )
}

fn sensor_angle(i: usize) -> Variable {
    Variable::real(
        SENSOR_ANGLE_NAMES[i],
        "Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)",
    )
    .tunable()
    .start_real(defaults().tunable.wrench.end_effector.sensor_rpy[i])
    .unit_displayed(&RADIAN, "deg")
    .min(-std::f64::consts::PI)
    .max(std::f64::consts::PI)
}

fn selected(axis: usize) -> Variable {
    Variable::boolean(
        SELECTED_NAMES[axis],
        "Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there",
    )
    .tunable()
    .start_bool(defaults().tunable.selected_axes[axis])
}

fn conditioned(name: &'static str, axis: usize) -> Variable {
    wrench(
        Variable::real(
            name,
            "Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone",
        )
        .output()
        .discrete(),
        axis,
    )
}

model_description::variable_table! {
    // Inputs
    X_R = 1 => pose_input(INPUT_NAMES[0][0], "Reference pose X_r: x", 0);
    Z_R = 2 => pose_input(INPUT_NAMES[0][1], "Reference pose X_r: z", 1);
    THETA_R = 3 => pose_input(INPUT_NAMES[0][2], "Reference pose X_r: theta", 2);
    PSI_R = 4 => pose_input(INPUT_NAMES[0][3], "Reference pose X_r: psi (internal-external rotation)", 3);
    FX_R = 5 => wrench(Variable::real(INPUT_NAMES[1][0], "Reference wrench F_r: Fx").input().start_real(0.0), 0);
    FZ_R = 6 => wrench(Variable::real(INPUT_NAMES[1][1], "Reference wrench F_r: Fz").input().start_real(0.0), 1);
    MY_R = 7 => wrench(Variable::real(INPUT_NAMES[1][2], "Reference wrench F_r: My").input().start_real(0.0), 2);
    MZ_R = 8 => wrench(Variable::real(INPUT_NAMES[1][3], "Reference wrench F_r: Mz").input().start_real(0.0), 3);
    FX_C = 9 => wrench(Variable::real(INPUT_NAMES[2][0], "Measured wrench F_c (F/T sensor, platform on limb): Fx").input().start_real(0.0), 0);
    FZ_C = 10 => wrench(Variable::real(INPUT_NAMES[2][1], "Measured wrench F_c: Fz").input().start_real(0.0), 1);
    MY_C = 11 => wrench(Variable::real(INPUT_NAMES[2][2], "Measured wrench F_c: My").input().start_real(0.0), 2);
    MZ_C = 12 => wrench(Variable::real(INPUT_NAMES[2][3], "Measured wrench F_c: Mz").input().start_real(0.0), 3);
    X_C = 13 => pose_input(INPUT_NAMES[3][0], "Measured pose X_c (motion capture): x", 0);
    Z_C = 14 => pose_input(INPUT_NAMES[3][1], "Measured pose X_c: z", 1);
    THETA_C = 15 => pose_input(INPUT_NAMES[3][2], "Measured pose X_c: theta", 2);
    PSI_C = 16 => pose_input(INPUT_NAMES[3][3], "Measured pose X_c: psi", 3);
    Q1_C = 17 => Variable::real(INPUT_NAMES[4][0], "Measured length of actuator 1 (q13, encoder)").input().start_real(neutral_lengths()[0]).unit(&METRE);
    Q2_C = 18 => Variable::real(INPUT_NAMES[4][1], "Measured length of actuator 2 (q23, encoder)").input().start_real(neutral_lengths()[1]).unit(&METRE);
    Q3_C = 19 => Variable::real(INPUT_NAMES[4][2], "Measured length of actuator 3 (q33, encoder)").input().start_real(neutral_lengths()[2]).unit(&METRE);
    Q4_C = 20 => Variable::real(INPUT_NAMES[4][3], "Measured length of actuator 4 (q42, encoder)").input().start_real(neutral_lengths()[3]).unit(&METRE);
    FT_TARE = 21 => Variable::boolean("ft_tare", "Tare: on a rising edge the cycle captures the offset that makes its conditioned wrench zero").input().start_bool(false);

    // Outputs (held between control cycles)
    X_A = 101 => pose_output("x_a", "Admittance-adapted pose X_a = X_r + DeltaX: x", 0);
    Z_A = 102 => pose_output("z_a", "Admittance-adapted pose X_a: z", 1);
    THETA_A = 103 => pose_output("theta_a", "Admittance-adapted pose X_a: theta", 2);
    PSI_A = 104 => pose_output("psi_a", "Admittance-adapted pose X_a: psi", 3);
    Q1_A = 105 => length_output("q1_a", "Inverse kinematics of X_a: actuator 1");
    Q2_A = 106 => length_output("q2_a", "Inverse kinematics of X_a: actuator 2");
    Q3_A = 107 => length_output("q3_a", "Inverse kinematics of X_a: actuator 3");
    Q4_A = 108 => length_output("q4_a", "Inverse kinematics of X_a: actuator 4");
    Q1_D = 109 => length_output("q1_d", "Singularity-free joint reference q_ind_d: actuator 1");
    Q2_D = 110 => length_output("q2_d", "Singularity-free joint reference q_ind_d: actuator 2");
    Q3_D = 111 => length_output("q3_d", "Singularity-free joint reference q_ind_d: actuator 3");
    Q4_D = 112 => length_output("q4_d", "Singularity-free joint reference q_ind_d: actuator 4");
    TAU1 = 113 => Variable::real("tau1", "PD+G actuator force command, actuator 1").output().discrete().unit(&NEWTON);
    TAU2 = 114 => Variable::real("tau2", "PD+G actuator force command, actuator 2").output().discrete().unit(&NEWTON);
    TAU3 = 115 => Variable::real("tau3", "PD+G actuator force command, actuator 3").output().discrete().unit(&NEWTON);
    TAU4 = 116 => Variable::real("tau4", "PD+G actuator force command, actuator 4").output().discrete().unit(&NEWTON);
    U1 = 117 => Variable::real("u1", "Drive voltage of actuator 1 (tau1 / forcePerVolt1, saturated)").output().discrete().unit(&VOLT);
    U2 = 118 => Variable::real("u2", "Drive voltage of actuator 2, saturated").output().discrete().unit(&VOLT);
    U3 = 119 => Variable::real("u3", "Drive voltage of actuator 3, saturated").output().discrete().unit(&VOLT);
    U4 = 120 => Variable::real("u4", "Drive voltage of actuator 4, saturated").output().discrete().unit(&VOLT);
    MIN_OMEGA_A = 121 => omega_output("minOmega_a", "Minimum Omega_ij of X_a");
    MIN_OMEGA_C = 122 => omega_output("minOmega_c", "Minimum Omega_ij of X_c");
    OMEGA_12_C = 123 => omega_output("Omega_12_c", "Omega_12 of X_c");
    OMEGA_13_C = 124 => omega_output("Omega_13_c", "Omega_13 of X_c");
    OMEGA_14_C = 125 => omega_output("Omega_14_c", "Omega_14 of X_c");
    OMEGA_23_C = 126 => omega_output("Omega_23_c", "Omega_23 of X_c");
    OMEGA_24_C = 127 => omega_output("Omega_24_c", "Omega_24 of X_c");
    OMEGA_34_C = 128 => omega_output("Omega_34_c", "Omega_34 of X_c");
    MIN_PAIR_C = 129 => Variable::integer("minPair_c", "Row of M_pa (1..6) behind minOmega_c; 0 before a valid X_c").output();
    EXT_PIN = 130 => Variable::boolean("ext_pin", "Admittance enabled (true) or gated off by the avoidance").output();
    D_IOTA1 = 131 => Variable::integer("dIota1", "Integer deviation vector: actuator 1").output();
    D_IOTA2 = 132 => Variable::integer("dIota2", "Integer deviation vector: actuator 2").output();
    D_IOTA3 = 133 => Variable::integer("dIota3", "Integer deviation vector: actuator 3").output();
    D_IOTA4 = 134 => Variable::integer("dIota4", "Integer deviation vector: actuator 4").output();
    TAU_G1 = 135 => Variable::real("tau_g1", "Gravity-compensation force used in tau1").output().discrete().unit(&NEWTON);
    TAU_G2 = 136 => Variable::real("tau_g2", "Gravity-compensation force used in tau2").output().discrete().unit(&NEWTON);
    TAU_G3 = 137 => Variable::real("tau_g3", "Gravity-compensation force used in tau3").output().discrete().unit(&NEWTON);
    TAU_G4 = 138 => Variable::real("tau_g4", "Gravity-compensation force used in tau4").output().discrete().unit(&NEWTON);
    MIN_PAIR_A = 139 => Variable::integer("minPair_a", "Row of M_pa (1..6) behind minOmega_a").output();
    U_SATURATED = 140 => Variable::boolean("u_saturated", "At least one drive voltage was clipped to +-u_max this cycle").output();
    CYCLES = 141 => Variable::integer("cycles", "Number of the control cycle the outputs come from (1: the cycle at the start time, shown from initialization on)").output();
    FX_COND = 142 => conditioned("Fx_cond", 0);
    FZ_COND = 143 => conditioned("Fz_cond", 1);
    MY_COND = 144 => conditioned("My_cond", 2);
    MZ_COND = 145 => conditioned("Mz_cond", 3);
    WRENCH_SATURATED = 146 => Variable::boolean("wrench_saturated", "The conditioned wrench is beyond wrench_limit_force or wrench_limit_moment: the admittance holds instead of integrating").output();

    // Structural parameters: settable before initialization only.
    R1 = 201 => geometry_length("R1", "Geometry (RParam): base joint of limb 1 at A0 = (-R1, 0, 0)", defaults().robot.geometry.r1);
    R2 = 202 => geometry_length("R2", "Geometry (RParam): radius of base joint B0 of limb 2 (angle beta_FD)", defaults().robot.geometry.r2);
    R3 = 203 => geometry_length("R3", "Geometry (RParam): radius of base joint C0 of limb 3 (angle beta_FI)", defaults().robot.geometry.r3);
    D_S = 204 => geometry_length("d_s", "Geometry (RParam): base joint of the central limb at D0 = (d_s, 0, 0)", defaults().robot.geometry.d_s);
    BETA_FD = 205 => geometry_angle("beta_FD", "Geometry (RParam): angle of base joint B0", defaults().robot.geometry.beta_fd);
    BETA_FI = 206 => geometry_angle("beta_FI", "Geometry (RParam): angle of base joint C0", defaults().robot.geometry.beta_fi);
    RM1 = 207 => geometry_length("Rm1", "Geometry (RParam): platform joint of limb 1 at A1 = (-Rm1, 0, 0)", defaults().robot.geometry.rm1);
    RM2 = 208 => geometry_length("Rm2", "Geometry (RParam): radius of platform joint B1 of limb 2 (angle beta_MD)", defaults().robot.geometry.rm2);
    RM3 = 209 => geometry_length("Rm3", "Geometry (RParam): radius of platform joint C1 of limb 3 (angle beta_MI)", defaults().robot.geometry.rm3);
    BETA_MD = 210 => geometry_angle("beta_MD", "Geometry (RParam): angle of platform joint B1", defaults().robot.geometry.beta_md);
    BETA_MI = 211 => geometry_angle("beta_MI", "Geometry (RParam): angle of platform joint C1", defaults().robot.geometry.beta_mi);
    Q_MIN1 = 212 => q_min("q_min1", "Joint limit: minimum length of actuator 1", 0);
    Q_MIN2 = 213 => q_min("q_min2", "Joint limit: minimum length of actuator 2", 1);
    Q_MIN3 = 214 => q_min("q_min3", "Joint limit: minimum length of actuator 3", 2);
    Q_MIN4 = 215 => q_min("q_min4", "Joint limit: minimum length of actuator 4", 3);
    Q_MAX1 = 216 => q_max("q_max1", "Joint limit: maximum length of actuator 1", 0);
    Q_MAX2 = 217 => q_max("q_max2", "Joint limit: maximum length of actuator 2", 1);
    Q_MAX3 = 218 => q_max("q_max3", "Joint limit: maximum length of actuator 3", 2);
    Q_MAX4 = 219 => q_max("q_max4", "Joint limit: maximum length of actuator 4", 3);
    SPHERICAL_MAX = 220 => Variable::real("spherical_max", "Spherical-joint limit: largest angle between a limb and the platform normal")
        .fixed().start_real(defaults().robot.limits.spherical_max).unit_displayed(&RADIAN, "deg").min(0.0);
    UNIVERSAL_MAX = 221 => Variable::real("universal_max", "Central universal-joint limit: largest |theta + q41|")
        .fixed().start_real(defaults().robot.limits.universal_max).unit_displayed(&RADIAN, "deg").min(0.0);
    T_S = 222 => Variable::real("t_s", "Controller sample time: one control cycle per t_s of simulated time (Table A.1)")
        .fixed().start_real(defaults().t_s).unit(&SECOND).min(1e-6).max(1.0);

    // Tunable parameters: settable between steps.
    AVOIDANCE = 301 => Variable::boolean("avoidance", "false runs the conventional admittance controller (q_d = q_a, ext_pin = true)")
        .tunable().start_bool(defaults().tunable.avoidance);
    M_X = 302 => adm_m("m_x", "Admittance model mass, x (Table 1)", 0);
    M_Z = 303 => adm_m("m_z", "Admittance model mass, z (Table 1)", 1);
    M_THETA = 304 => adm_m("m_theta", "Admittance model inertia, theta (Table 1)", 2);
    M_PSI = 305 => adm_m("m_psi", "Admittance model inertia, psi (Table 1)", 3);
    C_X = 306 => adm_c("c_x", "Admittance model damping, x (Table 1)", 0);
    C_Z = 307 => adm_c("c_z", "Admittance model damping, z (Table 1)", 1);
    C_THETA = 308 => adm_c("c_theta", "Admittance model damping, theta (Table 1)", 2);
    C_PSI = 309 => adm_c("c_psi", "Admittance model damping, psi (Table 1)", 3);
    K_X = 310 => adm_k("k_x", "Admittance model stiffness, x (Table 1)", 0);
    K_Z = 311 => adm_k("k_z", "Admittance model stiffness, z (Table 1)", 1);
    K_THETA = 312 => adm_k("k_theta", "Admittance model stiffness, theta (Table 1)", 2);
    K_PSI = 313 => adm_k("k_psi", "Admittance model stiffness, psi (Table 1)", 3);
    V_D = 314 => Variable::real("v_d", "Avoidance velocity per actuator (Table A.1)").tunable()
        .start_real(defaults().tunable.v_d).unit(&METRE_PER_SECOND).min(0.0);
    OMEGA_LIM = 315 => Variable::real("Omega_lim", "Singularity threshold on Omega_ij (Table A.1)").tunable()
        .start_real(defaults().tunable.omega_lim_deg).unit(&DEGREE_UNIT).min(0.0).max(90.0);
    KP1 = 316 => kp("Kp1", "Proportional gain of the PD+G loop, actuator 1", 0);
    KP2 = 317 => kp("Kp2", "Proportional gain of the PD+G loop, actuator 2", 1);
    KP3 = 318 => kp("Kp3", "Proportional gain of the PD+G loop, actuator 3", 2);
    KP4 = 319 => kp("Kp4", "Proportional gain of the PD+G loop, actuator 4", 3);
    KD1 = 320 => kd("Kd1", "Derivative gain of the PD+G loop, actuator 1", 0);
    KD2 = 321 => kd("Kd2", "Derivative gain of the PD+G loop, actuator 2", 1);
    KD3 = 322 => kd("Kd3", "Derivative gain of the PD+G loop, actuator 3", 2);
    KD4 = 323 => kd("Kd4", "Derivative gain of the PD+G loop, actuator 4", 3);
    DERIVATIVE_FILTER_TIME = 324 => Variable::real("derivative_filter_time", "Time constant of the filter on the error derivative (0: backward difference)")
        .tunable().start_real(defaults().tunable.derivative_filter_time).unit(&SECOND).min(0.0);
    NV1 = 325 => nv("forcePerVolt1", "Drive constant of actuator 1: u1 = tau1 / forcePerVolt1", 0);
    NV2 = 326 => nv("forcePerVolt2", "Drive constant of actuator 2", 1);
    NV3 = 327 => nv("forcePerVolt3", "Drive constant of actuator 3", 2);
    NV4 = 328 => nv("forcePerVolt4", "Drive constant of actuator 4", 3);
    U_MAX = 329 => Variable::real("u_max", "Drive voltage saturation (symmetric)").tunable()
        .start_real(defaults().tunable.u_max).unit(&VOLT).min(0.0);
    DEAD_ZONE_FX = 330 => dead_zone("deadZone_Fx", "Dead zone half-width on Fx_c", 0);
    DEAD_ZONE_FZ = 331 => dead_zone("deadZone_Fz", "Dead zone half-width on Fz_c", 1);
    DEAD_ZONE_MY = 332 => dead_zone("deadZone_My", "Dead zone half-width on My_c", 2);
    DEAD_ZONE_MZ = 333 => dead_zone("deadZone_Mz", "Dead zone half-width on Mz_c", 3);
    GATE_ON_OMEGA_C = 334 => Variable::boolean("ext_pin_gate_c", "Not in the paper (default false): also gate the admittance while minOmega_c <= Omega_lim")
        .tunable().start_bool(false);
    WRENCH_CUTOFF_FX = 335 => cutoff(0);
    WRENCH_CUTOFF_FZ = 336 => cutoff(1);
    WRENCH_CUTOFF_MY = 337 => cutoff(2);
    WRENCH_CUTOFF_MZ = 338 => cutoff(3);
    FT_BIAS_FX = 339 => bias(0);
    FT_BIAS_FZ = 340 => bias(1);
    FT_BIAS_MY = 341 => bias(2);
    FT_BIAS_MZ = 342 => bias(3);
    EE_MASS = 343 => Variable::real("ee_mass", "Mass of the end effector after the F/T sensor (foot plate), removed from F_c at the measured pose; 0: none")
        .tunable().start_real(defaults().tunable.wrench.end_effector.mass).unit(&KILOGRAM).min(0.0).max(MAX_MASS);
    EE_COM_X = 344 => ee_com(0);
    EE_COM_Y = 345 => ee_com(1);
    EE_COM_Z = 346 => ee_com(2);
    FT_ORIGIN_X = 347 => sensor_origin(0);
    FT_ORIGIN_Y = 348 => sensor_origin(1);
    FT_ORIGIN_Z = 349 => sensor_origin(2);
    FT_ROLL = 350 => sensor_angle(0);
    FT_PITCH = 351 => sensor_angle(1);
    FT_YAW = 352 => sensor_angle(2);
    WRENCH_LIMIT_FORCE = 353 => Variable::real("wrench_limit_force", "Admittance saturation: beyond this |(Fx, Fz)| of the conditioned wrench the admittance holds; 0: no limit")
        .tunable().start_real(defaults().tunable.wrench.force_limit).unit(&NEWTON).min(0.0);
    WRENCH_LIMIT_MOMENT = 354 => Variable::real("wrench_limit_moment", "Admittance saturation: beyond this |(My, Mz)| of the conditioned wrench the admittance holds; 0: no limit")
        .tunable().start_real(defaults().tunable.wrench.moment_limit).unit(&NEWTON_METRE).min(0.0);
    SELECTED_X = 355 => selected(0);
    SELECTED_Z = 356 => selected(1);
    SELECTED_THETA = 357 => selected(2);
    SELECTED_PSI = 358 => selected(3);
    ANTI_CHATTER = 359 => Variable::integer("anti_chatter", "Not in the paper (default 0, the published Algorithm 1): 1 hysteresis (return only while minOmega_a and minOmega_c > Omega_lim + anti_chatter_band), 2 dwell (return only anti_chatter_dwell cycles after the last avoiding move)")
        .tunable().start_integer(defaults().tunable.anti_chatter.mode.code());
    ANTI_CHATTER_BAND = 360 => Variable::real("anti_chatter_band", "Hysteresis band above Omega_lim of anti_chatter = 1")
        .tunable().start_real(defaults().tunable.anti_chatter.band_deg).unit(&DEGREE_UNIT).min(0.0).max(MAX_BAND_DEG);
    ANTI_CHATTER_DWELL = 361 => Variable::integer("anti_chatter_dwell", "Dwell (cycles, 1..60000) of anti_chatter = 2")
        .tunable().start_integer(defaults().tunable.anti_chatter.dwell_cycles as i32);
}

/// Value references of the pose, wrench and length groups, in axis order.
pub const X_R_VRS: [u32; 4] = [X_R, Z_R, THETA_R, PSI_R];
pub const F_R_VRS: [u32; 4] = [FX_R, FZ_R, MY_R, MZ_R];
pub const F_C_VRS: [u32; 4] = [FX_C, FZ_C, MY_C, MZ_C];
pub const X_C_VRS: [u32; 4] = [X_C, Z_C, THETA_C, PSI_C];
pub const Q_C_VRS: [u32; 4] = [Q1_C, Q2_C, Q3_C, Q4_C];
pub const X_A_VRS: [u32; 4] = [X_A, Z_A, THETA_A, PSI_A];
pub const Q_A_VRS: [u32; 4] = [Q1_A, Q2_A, Q3_A, Q4_A];
pub const Q_D_VRS: [u32; 4] = [Q1_D, Q2_D, Q3_D, Q4_D];
pub const TAU_VRS: [u32; 4] = [TAU1, TAU2, TAU3, TAU4];
pub const TAU_G_VRS: [u32; 4] = [TAU_G1, TAU_G2, TAU_G3, TAU_G4];
pub const U_VRS: [u32; 4] = [U1, U2, U3, U4];
pub const OMEGA_C_VRS: [u32; 6] = [
    OMEGA_12_C, OMEGA_13_C, OMEGA_14_C, OMEGA_23_C, OMEGA_24_C, OMEGA_34_C,
];
pub const D_IOTA_VRS: [u32; 4] = [D_IOTA1, D_IOTA2, D_IOTA3, D_IOTA4];
pub const M_VRS: [u32; 4] = [M_X, M_Z, M_THETA, M_PSI];
pub const C_VRS: [u32; 4] = [C_X, C_Z, C_THETA, C_PSI];
pub const K_VRS: [u32; 4] = [K_X, K_Z, K_THETA, K_PSI];
/// The geometry in the order of `RParam::from_array`.
pub const GEOMETRY_VRS: [u32; 11] = [
    R1, R2, R3, D_S, BETA_FD, BETA_FI, RM1, RM2, RM3, BETA_MD, BETA_MI,
];
pub const Q_MIN_VRS: [u32; 4] = [Q_MIN1, Q_MIN2, Q_MIN3, Q_MIN4];
pub const Q_MAX_VRS: [u32; 4] = [Q_MAX1, Q_MAX2, Q_MAX3, Q_MAX4];
pub const KP_VRS: [u32; 4] = [KP1, KP2, KP3, KP4];
pub const KD_VRS: [u32; 4] = [KD1, KD2, KD3, KD4];
pub const NV_VRS: [u32; 4] = [NV1, NV2, NV3, NV4];
pub const DEAD_ZONE_VRS: [u32; 4] = [DEAD_ZONE_FX, DEAD_ZONE_FZ, DEAD_ZONE_MY, DEAD_ZONE_MZ];
pub const F_COND_VRS: [u32; 4] = [FX_COND, FZ_COND, MY_COND, MZ_COND];
pub const WRENCH_CUTOFF_VRS: [u32; 4] = [
    WRENCH_CUTOFF_FX,
    WRENCH_CUTOFF_FZ,
    WRENCH_CUTOFF_MY,
    WRENCH_CUTOFF_MZ,
];
pub const FT_BIAS_VRS: [u32; 4] = [FT_BIAS_FX, FT_BIAS_FZ, FT_BIAS_MY, FT_BIAS_MZ];
pub const EE_COM_VRS: [u32; 3] = [EE_COM_X, EE_COM_Y, EE_COM_Z];
pub const FT_ORIGIN_VRS: [u32; 3] = [FT_ORIGIN_X, FT_ORIGIN_Y, FT_ORIGIN_Z];
pub const FT_ANGLE_VRS: [u32; 3] = [FT_ROLL, FT_PITCH, FT_YAW];
pub const SELECTED_VRS: [u32; 4] = [SELECTED_X, SELECTED_Z, SELECTED_THETA, SELECTED_PSI];
/// Every input, in value-reference order: what the outputs' initial values
/// depend on.
pub const INPUT_VRS: [u32; 21] = [
    X_R, Z_R, THETA_R, PSI_R, FX_R, FZ_R, MY_R, MZ_R, FX_C, FZ_C, MY_C, MZ_C, X_C, Z_C, THETA_C,
    PSI_C, Q1_C, Q2_C, Q3_C, Q4_C, FT_TARE,
];

/// The AdmittanceController FMU.
pub fn description() -> FmuDescription {
    FmuDescription {
        info: ModelInfo {
            model_name: "AdmittanceController",
            model_identifier: "AdmittanceController",
            description: "Complemented admittance controller of the 3UPS+RPU knee rehabilitation robot: \
                          admittance model, Type II singularity avoidance (Algorithms 1 and 2), PD+G and drive volts; \
                          one control cycle per t_s",
            author: "knee-rehab project",
            version: env!("CARGO_PKG_VERSION"),
            license: "MIT OR Apache-2.0",
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 60.0, step_size: defaults().t_s },
            capabilities: Capabilities {
                can_handle_variable_communication_step_size: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
            },
        },
        variables: variables()
            .into_iter()
            .map(|v| {
                if v.causality == model_description::Causality::Output {
                    v.initially_depends_on(&INPUT_VRS)
                } else {
                    v
                }
            })
            .collect(),
    }
}
