//! The complemented admittance controller of the 3UPS+RPU knee
//! rehabilitation robot (Pulloquinga et al., section 3 and Appendix A):
//!
//! - [`wrench`]: conditioning of the measured wrench (low-pass, bias and
//!   tare, end-effector weight, saturation);
//! - [`admittance`]: first layer, `DeltaX(s) = e_F / (k + c s + m s²)`,
//!   exact zero-order-hold discretisation, and the F/T dead zone;
//! - [`avoidance`]: second layer, the Type II singularity avoidance
//!   (Algorithms 1 and 2, `M_av`), producing `q_d` and `ext_pin`;
//! - [`anti_chatter`]: options (off by default) against the avoid/return
//!   chatter of Algorithm 1;
//! - [`inner_loop`]: PD+G on the actuator lengths and the drive voltage;
//! - [`controller`]: [`Controller::step`], one allocation-free cycle;
//! - [`metrics`](mod@metrics): MAE (16), MAPE (17), AVR (18) over the avoidance periods;
//! - [`params`]: defaults (Table 1, Table A.1, the spec's gains), validation;
//! - [`names`]: the parameters by their FMU names, set from text between
//!   cycles.
//!
//! Geometry, kinematics, Omega and gravity come from the `robot` crate.
//!
//! ```
//! use controller::{Controller, Inputs, Params};
//!
//! let mut ctl = Controller::new(Params::default()).unwrap();
//! let x = controller::robot::Pose::NEUTRAL.to_array(); // (m, m, rad, rad)
//! let q = ctl.robot().ik(&controller::robot::Pose::from(x)).unwrap().q;
//! let inputs = Inputs {
//!     x_r: x,
//!     f_r: [0.0; 4],
//!     f_c: [0.0, 0.0, 0.0, 2.0], // the limb's reaction moment Mz_c (N·m)
//!     x_c: x,
//!     q_c: [q[0], q[1], q[2], q[3]],
//! };
//! let out = ctl.step(&inputs).unwrap();
//! assert!(out.ext_pin && out.d_iota == [0; 4]);
//! assert!(out.u.iter().all(|u| u.abs() <= 9.5));
//! ```

// Index loops over the four axes / actuators read like the equations.
#![allow(clippy::needless_range_loop)]

pub mod admittance;
pub mod anti_chatter;
pub mod avoidance;
pub mod controller;
pub mod inner_loop;
pub mod metrics;
pub mod names;
pub mod params;
pub mod wrench;

pub use admittance::{AdmittanceModel, AxisZoh};
pub use anti_chatter::{AntiChatter, AntiChatterMode};
pub use avoidance::{AvoidanceReport, Branch, Candidate, M_AV};
pub use controller::{
    Controller, ControllerMemory, Inputs, LoopState, OmegaHold, Outputs, Status, StepError,
    INPUT_NAMES,
};
pub use metrics::{
    avoidance_periods, metrics, Metrics, MetricsError, Period, PeriodMetrics, RunView,
};
pub use params::{parse_selected_axes, ExtPinGate, ParamError, Params, Tunable};
pub use robot;
pub use wrench::{EndEffector, WrenchConditioning};
