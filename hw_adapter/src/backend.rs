//! The one interface every I/O backend implements: read the sensors, write
//! the drive voltages, report the e-stop, and name its log columns.

use crate::safety::Fault;

/// One sensor's value this cycle: the newest value (or the last known one,
/// NaN before any), and the fault its watchdog raised, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorValue {
    pub value: [f64; 4],
    pub fault: Option<Fault>,
}

impl Reading {
    /// Each sensor's value with the sensor's name.
    pub fn sensors(&self) -> [(&'static str, &SensorValue); 3] {
        [
            ("encoders", &self.q_c),
            ("motion capture", &self.x_c),
            ("F/T sensor", &self.f_c),
        ]
    }
}

impl SensorValue {
    pub fn ok(value: [f64; 4]) -> SensorValue {
        SensorValue { value, fault: None }
    }
    pub fn fault(value: [f64; 4], fault: Fault) -> SensorValue {
        SensorValue {
            value,
            fault: Some(fault),
        }
    }
    pub fn is_ok(&self) -> bool {
        self.fault.is_none()
    }
}

/// The measured signals of one cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// Actuator lengths q_c (encoders), m.
    pub q_c: SensorValue,
    /// Platform pose X_c (motion capture), m and rad.
    pub x_c: SensorValue,
    /// Wrench F_c (F/T sensor), N and N m.
    pub f_c: SensorValue,
}

/// A source of sensor readings and a sink for drive voltages.
pub trait Backend {
    /// "sim" or "robot".
    fn name(&self) -> &'static str;
    /// Samples every sensor at the start of a cycle at loop time `t` (s).
    fn read(&mut self, t: f64) -> Reading;
    /// Samples every sensor while the start waits for the first valid
    /// sample of each (before the first cycle, drives at zero). None: the
    /// backend's readings are valid from the first cycle on (the
    /// simulation), nothing to wait for.
    fn read_before_start(&mut self) -> Option<Reading> {
        None
    }
    /// Writes the four drive voltages (already limited by the safety layer).
    fn write(&mut self, volts: [f64; 4]) -> Result<(), Fault>;
    /// Whether `write` reaches real drives (then a watchdog process guards
    /// them); false for the simulation.
    fn drives_hardware(&self) -> bool {
        false
    }
    /// Whether the e-stop input is active.
    fn estop_active(&mut self) -> bool;
    /// Extra `robot.*` columns beyond q_c, x_c, F_c (e.g. the true pose in sim).
    fn extra_columns(&self) -> Vec<String> {
        Vec::new()
    }
    /// Values of `extra_columns`, appended to `out`.
    fn extra_values(&mut self, _out: &mut Vec<f64>) {}
    /// Counters for the summary (e.g. frames received, lost records).
    fn statistics(&self) -> serde_json::Map<String, serde_json::Value> {
        serde_json::Map::new()
    }
}
