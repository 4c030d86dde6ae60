//! The named faults. A fault's `name()` is stable (it is what the summary
//! JSON lists and what tests match); `Display` adds the details.

use std::fmt;

/// Which sensor or limit raised a fault.
#[derive(Debug, Clone, PartialEq)]
pub enum Fault {
    /// No valid motion-capture frame within the watchdog time.
    MocapStale { age_ms: f64 },
    /// A rigid body was streamed with its tracking-valid flag clear.
    MocapTrackingLost { body: i32 },
    /// A configured rigid body is missing from the frames.
    MocapBodyMissing { body: i32 },
    /// A datagram that does not parse as the negotiated NatNet version.
    MocapMalformed { detail: String },
    /// No RDT record within the watchdog time.
    FtStale { age_ms: f64 },
    /// The Net F/T reported a non-zero status word.
    FtStatus { status: u32 },
    /// RDT sequence numbers skipped more records than allowed.
    FtSequenceGap { lost: u32 },
    /// A datagram that is not a 36-byte RDT record.
    FtMalformed { detail: String },
    /// An encoder moved more in one cycle than the robot can.
    EncoderJump { limb: usize, jump_m: f64 },
    /// The counter card failed (vendor error code by name).
    EncoderRead { detail: String },
    /// The analog output card failed (vendor error code by name).
    DriveWrite { detail: String },
    /// The vendor library could not be loaded or lacks a symbol.
    VendorLibrary { detail: String },
    /// A measured wrench component beyond its limit.
    WrenchLimit {
        axis: &'static str,
        value: f64,
        limit: f64,
    },
    /// An actuator length outside the joint range.
    JointRange {
        limb: usize,
        q: f64,
        min: f64,
        max: f64,
    },
    /// A commanded drive voltage beyond the limit.
    VoltageLimit {
        channel: usize,
        volts: f64,
        limit: f64,
    },
    /// A commanded drive voltage changing faster than allowed.
    VoltageRate {
        channel: usize,
        volts_per_s: f64,
        limit: f64,
    },
    /// A NaN or infinity where a number was needed.
    NonFinite { what: String },
    /// The controller FMU returned an error.
    Controller { detail: String },
    /// The controller host process was killed by a signal (e.g. SIGSEGV).
    ControllerCrashed { signal: String },
    /// The controller host process did not answer by its step deadline.
    ControllerHung { deadline_ms: f64 },
    /// The controller host process exited on its own, with this status.
    ControllerExited { status: i32 },
    /// The watchdog process zeroed the drives: the loop's heartbeat stopped.
    Watchdog { silent_ms: f64 },
    /// The CSV log could not be written.
    LogWrite { detail: String },
    /// The e-stop input is active.
    EStop,
    /// SIGINT or SIGTERM ended the run.
    Signal { signal: &'static str },
    /// The simulated robot (plant or leg FMU) failed.
    Simulation { detail: String },
    /// A sensor could not be set up (address, socket, no server).
    SensorSetup { detail: String },
    /// A sensor gave no valid sample within `io.sensor_ready_timeout_s` of
    /// the start: the loop never ran.
    SensorsNotReady { detail: String },
    /// The control socket for live parameter changes could not be set up.
    ControlSocket { detail: String },
}

impl Fault {
    /// The stable short name.
    pub fn name(&self) -> &'static str {
        match self {
            Fault::MocapStale { .. } => "mocap_stale",
            Fault::MocapTrackingLost { .. } => "mocap_tracking_lost",
            Fault::MocapBodyMissing { .. } => "mocap_body_missing",
            Fault::MocapMalformed { .. } => "mocap_malformed",
            Fault::FtStale { .. } => "ft_stale",
            Fault::FtStatus { .. } => "ft_status",
            Fault::FtSequenceGap { .. } => "ft_sequence_gap",
            Fault::FtMalformed { .. } => "ft_malformed",
            Fault::EncoderJump { .. } => "encoder_jump",
            Fault::EncoderRead { .. } => "encoder_read",
            Fault::DriveWrite { .. } => "drive_write",
            Fault::VendorLibrary { .. } => "vendor_library",
            Fault::WrenchLimit { .. } => "wrench_limit",
            Fault::JointRange { .. } => "joint_range",
            Fault::VoltageLimit { .. } => "voltage_limit",
            Fault::VoltageRate { .. } => "voltage_rate",
            Fault::NonFinite { .. } => "non_finite",
            Fault::Controller { .. } => "controller_error",
            Fault::ControllerCrashed { .. } => "controller_crashed",
            Fault::ControllerHung { .. } => "controller_hung",
            Fault::ControllerExited { .. } => "controller_exited",
            Fault::Watchdog { .. } => "watchdog",
            Fault::LogWrite { .. } => "log_write",
            Fault::EStop => "estop",
            Fault::Signal { .. } => "signal",
            Fault::Simulation { .. } => "simulation_error",
            Fault::SensorSetup { .. } => "sensor_setup",
            Fault::SensorsNotReady { .. } => "sensors_not_ready",
            Fault::ControlSocket { .. } => "control_socket",
        }
    }

    /// Whether the fault says only "no new sample lately" (a stream's
    /// watchdog), not what was wrong with one.
    pub fn is_stale(&self) -> bool {
        matches!(self, Fault::MocapStale { .. } | Fault::FtStale { .. })
    }

    /// Whether the encoders can still be trusted for a position hold.
    pub fn encoders_sound(&self) -> bool {
        !matches!(
            self,
            Fault::EncoderJump { .. }
                | Fault::EncoderRead { .. }
                | Fault::VendorLibrary { .. }
                | Fault::DriveWrite { .. }
                | Fault::Simulation { .. }
        )
    }

    /// Faults that demand zero volts whatever the encoders say: an operator's
    /// stop, and a drive card that cannot be trusted with a hold command.
    pub fn demands_zero_volts(&self) -> bool {
        matches!(
            self,
            Fault::EStop
                | Fault::Signal { .. }
                | Fault::DriveWrite { .. }
                | Fault::VendorLibrary { .. }
                | Fault::Watchdog { .. }
                | Fault::LogWrite { .. }
        )
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.name();
        match self {
            Fault::MocapStale { age_ms } => write!(f, "{n}: no valid frame for {age_ms:.1} ms"),
            Fault::MocapTrackingLost { body } => write!(f, "{n}: rigid body {body} not tracked"),
            Fault::MocapBodyMissing { body } => {
                write!(f, "{n}: rigid body {body} absent from the frame")
            }
            Fault::MocapMalformed { detail } => write!(f, "{n}: {detail}"),
            Fault::FtStale { age_ms } => write!(f, "{n}: no RDT record for {age_ms:.1} ms"),
            Fault::FtStatus { status } => write!(f, "{n}: Net F/T status 0x{status:08X}"),
            Fault::FtSequenceGap { lost } => write!(f, "{n}: {lost} RDT records lost"),
            Fault::FtMalformed { detail } => write!(f, "{n}: {detail}"),
            Fault::EncoderJump { limb, jump_m } => write!(
                f,
                "{n}: limb {limb} jumped {:.3} mm in one cycle",
                jump_m * 1e3
            ),
            Fault::EncoderRead { detail }
            | Fault::DriveWrite { detail }
            | Fault::VendorLibrary { detail } => {
                write!(f, "{n}: {detail}")
            }
            Fault::WrenchLimit { axis, value, limit } => {
                write!(f, "{n}: {axis} = {value:.3} beyond +-{limit}")
            }
            Fault::JointRange { limb, q, min, max } => {
                write!(f, "{n}: q{limb} = {q:.4} m outside [{min}, {max}]")
            }
            Fault::VoltageLimit {
                channel,
                volts,
                limit,
            } => write!(f, "{n}: u{channel} = {volts:.3} V beyond +-{limit} V"),
            Fault::VoltageRate {
                channel,
                volts_per_s,
                limit,
            } => {
                write!(
                    f,
                    "{n}: u{channel} changes at {volts_per_s:.1} V/s beyond {limit} V/s"
                )
            }
            Fault::NonFinite { what } => write!(f, "{n}: {what} is not finite"),
            Fault::Controller { detail }
            | Fault::Simulation { detail }
            | Fault::SensorSetup { detail }
            | Fault::SensorsNotReady { detail }
            | Fault::ControlSocket { detail } => {
                write!(f, "{n}: {detail}")
            }
            Fault::ControllerCrashed { signal } => {
                write!(f, "{n}: the controller host process was killed by {signal}")
            }
            Fault::ControllerHung { deadline_ms } => write!(
                f,
                "{n}: no controller outputs {deadline_ms:.1} ms after the cycle started; the host process was killed"
            ),
            Fault::ControllerExited { status } => {
                write!(f, "{n}: the controller host process exited with status {status}")
            }
            Fault::Watchdog { silent_ms } => write!(
                f,
                "{n}: the watchdog process zeroed the drives after {silent_ms:.1} ms without a loop heartbeat"
            ),
            Fault::LogWrite { detail } => write!(f, "{n}: {detail}"),
            Fault::EStop => write!(f, "{n}: e-stop input active"),
            Fault::Signal { signal } => write!(f, "{n}: {signal} received"),
        }
    }
}
