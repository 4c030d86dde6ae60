//! One drive log, whatever file format it came from: the ticks of each
//! segment on a uniform grid, the controller that produced the command and
//! the drive constants that turn it into actuator force.

use std::path::PathBuf;

use robot::Robot;

/// How the logged command was produced (the lab's `controller.toml`).
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerLaw {
    /// `F = kp (ref - q) - kd v + q_grav` (N), sent as `V = F / force_per_volt`.
    Pdg { kp: [f64; 4], kd: [f64; 4] },
    /// The lab's two-loop law whose output is the drive voltage:
    /// `up1_k = (ref_k - k1 ref_{k-1} - (1-k1) q_{k-1}) / t_s`,
    /// `V_k = (up1_k - k2 up1_{k-1} - (1-k2) v_k) / t_s`.
    Voltage { k1: f64, k2: f64 },
    /// A live run of the admittance-controller FMU (`hw_adapter`): the volts
    /// are known, the law is the FMU's, not one that can be replayed here.
    AdmittanceFmu,
}

impl ControllerLaw {
    pub fn name(&self) -> &'static str {
        match self {
            ControllerLaw::Pdg { .. } => "pdg",
            ControllerLaw::Voltage { .. } => "voltage",
            ControllerLaw::AdmittanceFmu => "admittance_fmu",
        }
    }
}

/// Absolute encoders give the lengths in the geometry's frame; relative ones
/// only displacements from an unknown start (pose, Jacobian and gravity
/// unknown).
#[derive(Debug, Clone)]
pub enum Encoders {
    Absolute(Box<Robot>),
    Relative,
}

/// The drive chain between command and force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveConstants {
    /// N/V per actuator.
    pub force_per_volt: [f64; 4],
    /// |V| clipped here (V).
    pub saturation_v: f64,
    /// Tick period (s).
    pub t_s: f64,
}

impl DriveConstants {
    /// Saturated voltage.
    pub fn sat(&self, v: f64) -> f64 {
        v.clamp(-self.saturation_v, self.saturation_v)
    }
}

/// One tick. `q` is `None` where the position line of the tick is missing;
/// other streams are `None` where they have no line for it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Tick {
    /// Encoder lengths (m).
    pub q: Option<[f64; 4]>,
    /// The controller's command before saturation (V).
    pub volts: Option<[f64; 4]>,
    /// The controller's reference lengths (m).
    pub reference: Option<[f64; 4]>,
    /// The logging side's own forward kinematics of q, `x, z, theta, psi`.
    pub x_lab: Option<[f64; 4]>,
    /// Motion-capture pose, same convention.
    pub x_mocap: Option<[f64; 4]>,
    /// Gravity compensation the controller used (N).
    pub q_grav: Option<[f64; 4]>,
}

/// Ticks of one uninterrupted stretch, `ticks[n]` at `t0 + n t_s`.
#[derive(Debug, Clone)]
pub struct Segment {
    pub t0: f64,
    pub ticks: Vec<Tick>,
}

/// Counts of what the reader found and set aside.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReadCounts {
    /// Position lines read.
    pub lines: usize,
    /// Ticks inside a segment with no position line (a 20 ms step).
    pub missing_ticks: usize,
    /// Ticks without a command line (or a non-finite one).
    pub missing_command: usize,
    /// Stream lines with a non-finite value, dropped.
    pub non_finite: usize,
    /// Gaps longer than the segment limit (the run is split there).
    pub gaps: usize,
}

#[derive(Debug, Clone)]
pub struct DriveLog {
    /// Where it came from (folder or CSV file).
    pub path: PathBuf,
    /// Short name for tables (the folder's or file's name).
    pub name: String,
    /// Day of the run (`YYYY-MM-DD`), for leave-one-day-out validation.
    pub day: String,
    pub controller: ControllerLaw,
    pub drive: DriveConstants,
    pub encoders: Encoders,
    pub segments: Vec<Segment>,
    pub counts: ReadCounts,
}

impl DriveLog {
    pub fn tick_count(&self) -> usize {
        self.segments.iter().map(|s| s.ticks.len()).sum()
    }
}

/// A gap between position lines longer than this splits the run (s).
pub const SEGMENT_GAP: f64 = 0.05;

/// Put time-stamped position samples on the tick grid: `n = round((t -
/// t_prev) / t_s)` steps from the previous line, a new segment after a gap
/// longer than [`SEGMENT_GAP`]. Returns, per sample, (segment, tick index).
/// Per sample (segment, tick); per segment (start time, ticks); gaps.
pub(crate) type Grid = (Vec<(usize, usize)>, Vec<(f64, usize)>, usize);

pub(crate) fn grid(times: &[f64], t_s: f64) -> Grid {
    let mut at = Vec::with_capacity(times.len());
    let mut segs: Vec<(f64, usize)> = Vec::new();
    let mut gaps = 0;
    for (k, &t) in times.iter().enumerate() {
        if k == 0 || t - times[k - 1] > SEGMENT_GAP {
            if k > 0 {
                gaps += 1;
            }
            segs.push((t, 1));
            at.push((segs.len() - 1, 0));
        } else {
            let steps = (((t - times[k - 1]) / t_s).round() as usize).max(1);
            let (s, n) = at[k - 1];
            at.push((s, n + steps));
            segs[s].1 = n + steps + 1;
        }
    }
    (at, segs, gaps)
}
