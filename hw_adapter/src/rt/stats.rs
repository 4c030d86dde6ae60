//! Timing of the loop: wake-up latency (how late each cycle starts after its
//! deadline), cycle time (work from wake-up to the end of the cycle), and
//! overruns (cycles whose work ran past the next deadline).
//!
//! Samples go into fixed 1 us histograms up to 100 ms (beyond: one overflow
//! bin; the maximum is kept exactly), so a session of any length records
//! without allocating and with constant memory.

const BINS: usize = 100_000; // 1 us bins up to 100 ms

/// A 1 us histogram up to 100 ms with the exact maximum.
#[derive(Debug, Clone)]
pub struct Histogram {
    bins: Vec<u32>,
    n: u64,
    max_ns: i64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram::new()
    }
}

impl Histogram {
    pub fn new() -> Histogram {
        Histogram {
            bins: vec![0; BINS + 1],
            n: 0,
            max_ns: 0,
        }
    }
    pub fn count(&self) -> u64 {
        self.n
    }
    pub fn max_us(&self) -> f64 {
        self.max_ns as f64 / 1e3
    }
    pub fn add(&mut self, ns: i64) {
        let ns = ns.max(0);
        let i = ((ns / 1000) as usize).min(BINS);
        self.bins[i] = self.bins[i].saturating_add(1);
        self.n += 1;
        self.max_ns = self.max_ns.max(ns);
    }
    /// The value (us, bin centre) below which a fraction `p` of the samples lie.
    pub fn percentile_us(&self, p: f64) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let rank = ((self.n - 1) as f64 * p).round() as u64;
        let mut seen = 0u64;
        for (i, &c) in self.bins.iter().enumerate() {
            seen += u64::from(c);
            if seen > rank {
                return if i == BINS {
                    self.max_ns as f64 / 1e3
                } else {
                    i as f64 + 0.5
                };
            }
        }
        self.max_ns as f64 / 1e3
    }
}

#[derive(Debug, Clone)]
pub struct Timing {
    wake: Histogram,
    cycle: Histogram,
    pub overruns: u64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct TimingSummary {
    pub cycles: u64,
    pub overruns: u64,
    pub wake_latency_median_us: f64,
    pub wake_latency_p99_us: f64,
    pub wake_latency_max_us: f64,
    pub cycle_time_median_us: f64,
    pub cycle_time_max_us: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing::new()
    }
}

impl Timing {
    pub fn new() -> Timing {
        Timing {
            wake: Histogram::new(),
            cycle: Histogram::new(),
            overruns: 0,
        }
    }

    pub fn record(&mut self, wake_latency_ns: i64, cycle_ns: i64, overrun: bool) {
        self.wake.add(wake_latency_ns);
        self.cycle.add(cycle_ns);
        if overrun {
            self.overruns += 1;
        }
    }

    pub fn summary(&self) -> TimingSummary {
        TimingSummary {
            cycles: self.wake.n,
            overruns: self.overruns,
            wake_latency_median_us: self.wake.percentile_us(0.5),
            wake_latency_p99_us: self.wake.percentile_us(0.99),
            wake_latency_max_us: self.wake.max_ns as f64 / 1e3,
            cycle_time_median_us: self.cycle.percentile_us(0.5),
            cycle_time_max_us: self.cycle.max_ns as f64 / 1e3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summarises_median_and_worst() {
        let mut t = Timing::new();
        for (w, c, o) in [
            (10_200, 100_000, false),
            (30_700, 200_000, false),
            (20_400, 120_000_000, true),
        ] {
            t.record(w, c, o);
        }
        let s = t.summary();
        assert_eq!(s.cycles, 3);
        assert_eq!(s.overruns, 1);
        assert_eq!(s.wake_latency_median_us, 20.5, "bin centre of 20 us");
        assert_eq!(s.wake_latency_max_us, 30.7, "exact maximum");
        assert_eq!(
            s.cycle_time_max_us, 120_000.0,
            "beyond the histogram: exact maximum"
        );
        assert_eq!(s.cycle_time_median_us, 200.5);
    }

    #[test]
    fn empty_is_zero() {
        let s = Timing::new().summary();
        assert_eq!(
            (s.cycles, s.wake_latency_median_us, s.cycle_time_max_us),
            (0, 0.0, 0.0)
        );
    }
}
