//! The 3UPS+RPU knee-rehabilitation parallel robot model: geometry and limits,
//! closed-form inverse kinematics, Newton-Raphson forward kinematics, the
//! analytic Jacobian, transmission wrench / Output Twist Screws and the
//! singularity index `Omega_ij`, and the rigid-body dynamics of its bodies in
//! the pose coordinates `X = [x_m, z_m, theta, psi]`.
//!
//! Equations of motion in X: `M(X) X'' + C(X,X')X' + dV/dX = Jᵀ tau + Q_ext`.
//! Every hot call works on fixed-size values and allocates nothing.

pub use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

mod ad;
mod bodies;
mod dynamics;
mod geometry;
mod gravity;
mod kinematics;
mod map;
mod mass;
mod omega;
mod report;

mod coordinates;

pub use coordinates::{
    is_rotation, JointRange, Joints, Pose, GEOMETRY_NAMES, POSE_AXES, WRENCH_AXES,
};

pub use ad::{Dual4, Jet2, Real};
#[doc(hidden)]
pub use bodies::__bench;
pub use bodies::{BodyPose, BODY_COUNT, BODY_NAMES};
pub use dynamics::{Dynamics, DynamicsModel};
pub use geometry::{GeometryError, Limits, RParam, Robot, ACTUATOR_STROKE};
pub use gravity::{GRAVITY, GRAVITY_BASE_PARAMETERS};
pub use kinematics::{
    angles_from_rotation, det4, rotation, FkSolution, Ik, KinematicsError, LimitViolation, Passive,
    DET_SINGULAR, FK_MAX_ITERATIONS, FK_TOLERANCE,
};
pub use map::{GridAxis, MapCell, MapError, MapSummary, DEFAULT_MAP_RANGES};
pub use mass::{BodyInertia, MassProperties};
pub use omega::{
    adjugate, omega_from_jacobian, omega_from_twists, OmegaReport, OutputTwist, Screw, M_PA,
};
pub use report::PoseReport;
