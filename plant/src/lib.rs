//! The simulated world of the knee-rotation experiment: the 3UPS+RPU robot's
//! rigid-body dynamics with its ball-screw drives and sensors (`KneeRobot`),
//! and the patient's leg on the foot plate (`PatientLeg`). Plain Rust; the
//! FMUs in `fmu/knee_robot` and `fmu/patient_leg` wrap these types.

pub mod drive;
pub mod error;
pub mod knee_robot;
pub mod leg;
pub mod motion;
pub mod sensors;
pub mod solve4;

pub use drive::{Drive, Drives};
pub use error::PlantError;
pub use knee_robot::{KneeRobot, KneeRobotMemory, KneeRobotParams, Outputs};
pub use leg::{Effort, EffortTable, LegParams, LegWrench, PatientLeg, Push};
pub use motion::{Energy, Load, State};
/// The robot model the plant integrates (re-exported for the FMU crates).
pub use robot;
pub use sensors::{ForceTorqueMemory, MocapMemory, SensorParams};
