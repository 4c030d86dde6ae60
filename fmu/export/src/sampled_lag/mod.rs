//! `SampledLag`, the layer's own test model (variables in [`table`]): a first-order lag updated once
//! per `t_s` of simulated time whatever the communication step, the same
//! timing rule the controller FMU follows. Exported as an FMU by
//! `examples/sampled_lag/`; used by the layer's tests and benchmark.

pub mod table;

use self::table::{self as t, description};
use model_description::FmuDescription;
use thiserror::Error;

use crate::sample_clock::SampleClock;
use crate::{Model, StateError, StateFields, Values};

#[derive(Debug, Error, Clone, PartialEq)]
pub enum LagError {
    #[error("input u = {u} exceeds u_max = {u_max} at t = {t}")]
    InputTooLarge { u: f64, u_max: f64, t: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct SampledLag {
    clock: SampleClock,
    y: f64,
    cycles: i32,
}

impl SampledLag {
    /// At `y0`, before its first sample.
    fn new(values: &Values, start_time: f64) -> SampledLag {
        SampledLag {
            clock: SampleClock::new(start_time, values.real(t::T_S)),
            y: values.real(t::Y0),
            cycles: 0,
        }
    }

    fn write_outputs(&self, values: &mut Values) {
        values.set_real(t::Y, self.y);
        values.set_integer(t::CYCLES, self.cycles);
        values.set_boolean(t::SATURATED, self.y.abs() > values.real(t::LIMIT));
    }

    /// One sample at time `time`: the exact discretisation of `y' = (u - y)/tau`
    /// over one period with `u` held.
    pub fn sample(&mut self, values: &Values, time: f64) -> Result<(), LagError> {
        let u = values.real(t::U);
        let u_max = values.real(t::U_MAX);
        if u.abs() > u_max {
            return Err(LagError::InputTooLarge { u, u_max, t: time });
        }
        if values.boolean(t::ENABLE) {
            let a = (-self.clock.period() / values.real(t::TAU)).exp();
            self.y = u + (self.y - u) * a;
        }
        self.cycles += 1;
        Ok(())
    }
}

impl Model for SampledLag {
    type Error = LagError;

    fn description() -> FmuDescription {
        description()
    }

    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, LagError> {
        let lag = SampledLag::new(values, start_time);
        lag.write_outputs(values);
        Ok(lag)
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), LagError> {
        let end = values.time() + h;
        while let Some(time) = self.clock.next_before(end) {
            self.sample(values, time)?;
            self.clock.advance();
        }
        self.write_outputs(values);
        Ok(())
    }

    fn snapshot(&self) -> Option<Self> {
        Some(self.clone())
    }

    fn rebuild(values: &Values, start_time: f64) -> Option<Result<Self, LagError>> {
        Some(Ok(SampledLag::new(values, start_time)))
    }

    fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        self.clock.state_fields("clock.next", f)?;
        f.f64("y", &mut self.y)?;
        f.i32("cycles", &mut self.cycles)
    }
}
