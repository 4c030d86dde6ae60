//! The robot's sensors: incremental encoders on the actuators, the optical
//! motion-capture system (OptiTrack, 120 Hz) and the six-axis F/T sensor at
//! O_m. Each is switchable; the noise is seeded so runs repeat exactly.

use robot::{Joints, Pose, Vector4};

use crate::drive::ENCODER_RESOLUTION;
use crate::error::PlantError;
use prng::Xoshiro256StarStar as Rng;

/// F/T resolution of the paper's FTN-Delta sensor for (Fx, Fz, My, Mz): N, N, N m, N m.
pub const FT_RESOLUTION: [f64; 4] = [0.065, 0.125, 0.004, 0.004];

/// Sensor settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorParams {
    /// Master switch of every Gaussian noise source (quantisation stays).
    pub noise_enabled: bool,
    pub noise_seed: u64,
    /// Round the encoder readings to whole counts.
    pub encoder_quantization: bool,
    /// Metres per count.
    pub encoder_resolution: [f64; 4],
    /// Motion capture frame rate, Hz.
    pub mocap_rate: f64,
    /// Delay from a frame's exposure to its arrival, s.
    pub mocap_latency: f64,
    /// Standard deviation of x_c, z_c (m) and of theta_c, psi_c (rad).
    pub mocap_noise_position: f64,
    pub mocap_noise_angle: f64,
    /// Round the F/T readings to the sensor's resolution.
    pub ft_quantization: bool,
    pub ft_resolution: [f64; 4],
    /// Standard deviation of each F/T component (N, N, N m, N m).
    pub ft_noise: [f64; 4],
    /// Bias (tare) the F/T sensor on the limb's wrench at the start of the
    /// first step, as the Net F/T "bias" command does with the resting foot
    /// on the plate.
    pub ft_tare: bool,
}

impl Default for SensorParams {
    fn default() -> Self {
        SensorParams {
            noise_enabled: true,
            noise_seed: 1,
            encoder_quantization: true,
            encoder_resolution: ENCODER_RESOLUTION,
            mocap_rate: 120.0,
            // One frame period: the Flex 13's exposure-to-host latency at 120 Hz.
            mocap_latency: 0.0083,
            mocap_noise_position: 1e-4,
            mocap_noise_angle: 0.05_f64.to_radians(),
            ft_quantization: true,
            ft_resolution: FT_RESOLUTION,
            // About one resolution step of noise on each axis.
            ft_noise: [0.065, 0.125, 0.004, 0.004],
            ft_tare: true,
        }
    }
}

impl SensorParams {
    /// Ideal sensors: no noise, no quantisation, no latency, no tare; the
    /// motion capture still samples at its rate.
    pub fn perfect() -> SensorParams {
        SensorParams {
            noise_enabled: false,
            encoder_quantization: false,
            mocap_latency: 0.0,
            ft_quantization: false,
            ft_tare: false,
            ..SensorParams::default()
        }
    }

    #[allow(clippy::needless_range_loop)]
    pub fn validate(&self) -> Result<(), PlantError> {
        let bad = |name: &str, value: f64, reason: &'static str| {
            Err(PlantError::InvalidParameter {
                name: name.into(),
                value,
                reason,
            })
        };
        for (i, r) in self.encoder_resolution.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return bad(
                    &format!("encoder_resolution{}", i + 1),
                    *r,
                    "must be finite and > 0",
                );
            }
        }
        if !(self.mocap_rate.is_finite() && self.mocap_rate > 0.0) {
            return bad("mocap_rate", self.mocap_rate, "must be finite and > 0");
        }
        if !(self.mocap_latency.is_finite() && self.mocap_latency >= 0.0) {
            return bad(
                "mocap_latency",
                self.mocap_latency,
                "must be finite and >= 0",
            );
        }
        if self.mocap_latency * self.mocap_rate > (MOCAP_QUEUE - 2) as f64 {
            return bad(
                "mocap_latency",
                self.mocap_latency,
                "more frames in flight than the 64-frame queue holds",
            );
        }
        for (name, v) in [
            ("mocap_noise_position", self.mocap_noise_position),
            ("mocap_noise_angle", self.mocap_noise_angle),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and >= 0");
            }
        }
        const FT: [&str; 4] = robot::WRENCH_AXES;
        for i in 0..4 {
            if !(self.ft_resolution[i].is_finite() && self.ft_resolution[i] > 0.0) {
                return bad(
                    &format!("ft_resolution_{}", FT[i]),
                    self.ft_resolution[i],
                    "must be finite and > 0",
                );
            }
            if !(self.ft_noise[i].is_finite() && self.ft_noise[i] >= 0.0) {
                return bad(
                    &format!("ft_noise_{}", FT[i]),
                    self.ft_noise[i],
                    "must be finite and >= 0",
                );
            }
        }
        Ok(())
    }
}

/// Round `v` to the nearest multiple of `step`.
#[inline]
pub fn quantize(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// Incremental encoders, homed so count 0 is length 0.
#[derive(Debug, Clone)]
pub struct Encoders {
    quantization: bool,
    resolution: [f64; 4],
}

impl Encoders {
    pub fn new(p: &SensorParams) -> Encoders {
        Encoders {
            quantization: p.encoder_quantization,
            resolution: p.encoder_resolution,
        }
    }

    pub fn read(&self, q: &Joints) -> Joints {
        if !self.quantization {
            return *q;
        }
        let mut out = *q;
        for i in 0..4 {
            out[i] = quantize(q[i], self.resolution[i]);
        }
        out
    }
}

/// Frames the motion capture can have in flight.
pub const MOCAP_QUEUE: usize = 64;

/// Motion capture: a frame of the true pose at every `k / rate`, with
/// Gaussian noise, delivered `latency` later; the output holds the latest
/// delivered frame. Until the first frame arrives it shows the start pose
/// (the system ran before the simulation and saw the robot at rest there).
#[derive(Debug, Clone)]
pub struct MotionCapture {
    rate: f64,
    latency: f64,
    noise: Option<(f64, f64)>,
    rng: Rng,
    next_frame: u64,
    queue: [(f64, Pose); MOCAP_QUEUE],
    head: usize,
    len: usize,
    output: Pose,
    /// Exposure time of the frame on the output (NaN before the first).
    output_time: f64,
}

/// What a step may change of a [`MotionCapture`], to undo a failed step
/// without copying the frame queue: frames are only appended behind `len`
/// (the queue never overflows after `validate()`) and popped at `head`.
#[derive(Debug, Clone)]
pub struct MocapMark {
    rng: Rng,
    next_frame: u64,
    head: usize,
    len: usize,
    output: Pose,
    output_time: f64,
}

/// Everything a [`MotionCapture`] carries from one step to the next
/// besides its settings, to save and restore it mid-run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MocapMemory {
    /// The noise generator's state (see `Xoshiro256StarStar::state`).
    pub rng: ([u64; 4], Option<f64>),
    pub next_frame: u64,
    /// Frames in flight: `(exposure time, pose)`, a ring of `queue.len()`
    /// slots from `head`, `len` of them used.
    pub queue: [(f64, Pose); MOCAP_QUEUE],
    pub head: usize,
    pub len: usize,
    pub output: Pose,
    pub output_time: f64,
}

impl MotionCapture {
    /// What the motion capture carries from step to step (see [`MocapMemory`]).
    pub fn memory(&self) -> MocapMemory {
        MocapMemory {
            rng: self.rng.state(),
            next_frame: self.next_frame,
            queue: self.queue,
            head: self.head,
            len: self.len,
            output: self.output,
            output_time: self.output_time,
        }
    }

    /// Continue from `m`; a `head` or `len` beyond the queue is refused.
    pub fn restore_memory(&mut self, m: &MocapMemory) -> Result<(), PlantError> {
        for (name, v) in [("mocap head", m.head), ("mocap len", m.len)] {
            if v >= MOCAP_QUEUE + usize::from(name == "mocap len") {
                return Err(PlantError::InvalidParameter {
                    name: name.into(),
                    value: v as f64,
                    reason: "beyond the 64-frame queue",
                });
            }
        }
        let (s, spare) = m.rng;
        self.rng = Rng::from_state(s, spare);
        self.next_frame = m.next_frame;
        self.queue = m.queue;
        self.head = m.head;
        self.len = m.len;
        self.output = m.output;
        self.output_time = m.output_time;
        Ok(())
    }

    /// Remember the present state (see [`MocapMark`]).
    pub fn mark(&self) -> MocapMark {
        MocapMark {
            rng: self.rng.clone(),
            next_frame: self.next_frame,
            head: self.head,
            len: self.len,
            output: self.output,
            output_time: self.output_time,
        }
    }

    /// Return to a state remembered by [`MotionCapture::mark`] in the same step.
    pub fn restore(&mut self, m: MocapMark) {
        self.rng = m.rng;
        self.next_frame = m.next_frame;
        self.head = m.head;
        self.len = m.len;
        self.output = m.output;
        self.output_time = m.output_time;
    }

    pub fn new(p: &SensorParams, start: &Pose) -> MotionCapture {
        MotionCapture {
            rate: p.mocap_rate,
            latency: p.mocap_latency,
            noise: p
                .noise_enabled
                .then_some((p.mocap_noise_position, p.mocap_noise_angle)),
            rng: Rng::new(p.noise_seed ^ 0x6d6f_6361_7000_0001),
            next_frame: 0,
            queue: [(0.0, Pose::zeros()); MOCAP_QUEUE],
            head: 0,
            len: 0,
            output: *start,
            output_time: f64::NAN,
        }
    }

    /// Time of the next exposure, s.
    #[inline]
    pub fn next_exposure(&self) -> f64 {
        self.next_frame as f64 / self.rate
    }

    /// Record the exposures in (t0, t1] (t0 included for the very first),
    /// the pose interpolated linearly between the step's end states.
    pub fn expose(&mut self, t0: f64, x0: &Pose, t1: f64, x1: &Pose) {
        const EPS: f64 = 1e-12;
        loop {
            let te = self.next_exposure();
            if te > t1 + EPS {
                break;
            }
            let a = if t1 > t0 {
                ((te - t0) / (t1 - t0)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let mut x = x0 + (x1 - x0) * a;
            if let Some((sp, sa)) = self.noise {
                x[0] += sp * self.rng.gaussian();
                x[1] += sp * self.rng.gaussian();
                x[2] += sa * self.rng.gaussian();
                x[3] += sa * self.rng.gaussian();
            }
            if self.len == MOCAP_QUEUE {
                // Cannot happen after validate(); drop the oldest rather than panic.
                self.head = (self.head + 1) % MOCAP_QUEUE;
                self.len -= 1;
            }
            self.queue[(self.head + self.len) % MOCAP_QUEUE] = (te, x);
            self.len += 1;
            self.next_frame += 1;
        }
    }

    /// Move every frame that has arrived by `t` to the output.
    pub fn deliver(&mut self, t: f64) {
        const EPS: f64 = 1e-12;
        while self.len > 0 {
            let (te, x) = self.queue[self.head];
            if te + self.latency > t + EPS {
                break;
            }
            self.output = x;
            self.output_time = te;
            self.head = (self.head + 1) % MOCAP_QUEUE;
            self.len -= 1;
        }
    }

    pub fn output(&self) -> Pose {
        self.output
    }

    /// Exposure time of the frame on the output; NaN while it is the start pose.
    pub fn output_time(&self) -> f64 {
        self.output_time
    }
}

/// The F/T sensor: reads `F_c = -F_ext` (the wrench on the limb) plus noise,
/// minus its bias, quantised.
#[derive(Debug, Clone)]
pub struct ForceTorque {
    quantization: bool,
    resolution: [f64; 4],
    noise: Option<[f64; 4]>,
    tare: bool,
    bias: Option<Vector4<f64>>,
    rng: Rng,
}

/// Everything a [`ForceTorque`] sensor carries from one step to the next
/// besides its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceTorqueMemory {
    /// The tare bias, `None` until taken.
    pub bias: Option<Vector4<f64>>,
    pub rng: ([u64; 4], Option<f64>),
}

impl ForceTorque {
    /// What the sensor carries from step to step (see [`ForceTorqueMemory`]).
    pub fn memory(&self) -> ForceTorqueMemory {
        ForceTorqueMemory {
            bias: self.bias,
            rng: self.rng.state(),
        }
    }

    /// Continue from `m`.
    pub fn restore_memory(&mut self, m: &ForceTorqueMemory) {
        self.bias = m.bias;
        let (s, spare) = m.rng;
        self.rng = Rng::from_state(s, spare);
    }

    pub fn new(p: &SensorParams) -> ForceTorque {
        ForceTorque {
            quantization: p.ft_quantization,
            resolution: p.ft_resolution,
            noise: p.noise_enabled.then_some(p.ft_noise),
            tare: p.ft_tare,
            bias: None,
            rng: Rng::new(p.noise_seed ^ 0x6674_0000_0000_0002),
        }
    }

    /// The bias subtracted from every reading (zero until tared).
    pub fn bias(&self) -> Vector4<f64> {
        self.bias.unwrap_or_else(Vector4::zeros)
    }

    /// Whether the sensor waits for its tare (bias) reading.
    pub fn tare_pending(&self) -> bool {
        self.tare && self.bias.is_none()
    }

    /// Bias the sensor on the wrench `f_ext` now (one raw reading, noise included).
    pub fn tare(&mut self, f_ext: &Vector4<f64>) {
        let raw = self.raw(f_ext);
        self.bias = Some(raw);
    }

    fn raw(&mut self, f_ext: &Vector4<f64>) -> Vector4<f64> {
        let mut raw = -f_ext;
        if let Some(sd) = self.noise {
            for i in 0..4 {
                raw[i] += sd[i] * self.rng.gaussian();
            }
        }
        raw
    }

    /// One reading of the limb's wrench `f_ext` (the wrench it applies to the
    /// platform). While a tare is pending the sensor counts as already
    /// biased on the present load: it reads its noise only.
    pub fn read(&mut self, f_ext: &Vector4<f64>) -> Vector4<f64> {
        let raw = if self.tare_pending() {
            self.raw(&Vector4::zeros())
        } else {
            self.raw(f_ext)
        };
        let mut out = raw - self.bias();
        if self.quantization {
            for i in 0..4 {
                out[i] = quantize(out[i], self.resolution[i]);
            }
        }
        out
    }
}
