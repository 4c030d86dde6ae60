//! When a sampled model runs its cycles: at `start + k * period`, k = 0, 1, ...
//! A `doStep(t, h)` runs every cycle with `t <= start + k*period < t + h`, so a
//! communication step longer than the period runs several cycles and a
//! shorter one runs none (outputs hold). Counting cycles with an integer
//! keeps the instants exact over long runs (no accumulated `t += period`).

/// Fraction of a period by which a cycle instant may precede the end of a
/// step and still count as the next step's (absorbs rounding of `t + h`).
const EDGE: f64 = 1e-9;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    start: f64,
    period: f64,
    next: u64,
}

impl SampleClock {
    pub fn new(start: f64, period: f64) -> Self {
        SampleClock {
            start,
            period,
            next: 0,
        }
    }

    pub fn period(&self) -> f64 {
        self.period
    }

    /// The instant of the next cycle if it lies before `end`.
    pub fn next_before(&self, end: f64) -> Option<f64> {
        let time = self.start + self.next as f64 * self.period;
        (time < end - EDGE * self.period).then_some(time)
    }

    pub fn advance(&mut self) {
        self.next += 1;
    }

    /// Number of cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.next
    }

    /// The clock's state for a serialized FMU state: the cycle count (the
    /// start and period are rebuilt from the parameters).
    pub fn state_fields(
        &mut self,
        name: &'static str,
        f: &mut crate::StateFields,
    ) -> Result<(), crate::StateError> {
        f.u64(name, &mut self.next)
    }
}
