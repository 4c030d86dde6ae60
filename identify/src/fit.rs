//! The per-actuator drive law and its robust fit.
//!
//! `F - F_rigid = m q'' + b q' + F_c s + F_0` on sliding samples, with
//! `F_rigid = J^-T (M X'' + C X' + dV/dX)` from the robot model at the FK
//! pose, `s` the filtered sign of q'. A relative-encoder log (pose unknown)
//! instead gets its own lumped inertia column and a piecewise-linear
//! function of its own length (hat functions every [`HAT_SPACING`] m) in
//! place of `F_rigid + F_0`: with only that actuator moving, gravity is a
//! function of its length alone, so strokes in both directions at the same
//! length separate Coulomb (which flips with the direction) from gravity
//! (which does not), and the model's gravity is never used for it.
//!
//! Huber IRLS (k = 1.345 MAD-scaled), then a stratified block bootstrap
//! (blocks of [`BLOCK_TICKS`] consecutive ticks resampled within each log,
//! the converged Huber weights held) for the intervals.

use nalgebra::{DMatrix, DVector};
use prng::SplitMix64 as Rng;

use crate::prepare::{Prepared, Row};

/// Hat-function spacing of the relative logs' gravity term (m).
pub const HAT_SPACING: f64 = 0.02;
/// Bootstrap block length (ticks): 1 s, well beyond the filtered residuals' correlation.
pub const BLOCK_TICKS: u32 = 100;
const HUBER_K: f64 = 1.345;
/// The method's own systematic error, added to both ends of every interval:
/// on noise-free logs of the plant (tests/known_truth.rs) the estimates are
/// off the truth by up to 1.3 % (Coulomb) and 2.4 % (viscous) of their
/// value, from the sampled-data pairing of force and kinematics and the
/// plant's first-order stick-slip step, which no resampling sees.
pub const SYSTEMATIC_RELATIVE: f64 = 0.03;
/// And a floor for values near zero, as a fraction of the argued default.
pub const SYSTEMATIC_FLOOR: f64 = 0.002;

/// Shared columns: reflected mass, viscous, Coulomb, offset.
const MASS: usize = 0;
const VISCOUS: usize = 1;
const COULOMB: usize = 2;
const OFFSET: usize = 3;
/// Number of shared coefficients.
pub const SHARED: usize = 4;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    pub bootstrap: usize,
    pub seed: u64,
    /// Sliding samples needed in each direction for Coulomb and viscous.
    pub min_per_direction: usize,
    /// Starts from standstill needed for the breakaway force.
    pub min_starts: usize,
    /// An interval wider than this fraction of max(|value|, the argued
    /// default) means the data do not determine the parameter.
    pub max_relative_width: f64,
}

impl Default for FitSettings {
    fn default() -> FitSettings {
        FitSettings {
            bootstrap: 300,
            seed: 11,
            min_per_direction: 100,
            min_starts: 8,
            max_relative_width: 0.5,
        }
    }
}

/// One parameter: the value only where the data determine it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Estimate {
    pub value: Option<f64>,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub identified: bool,
    /// Why not identified, or what to know about it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl Estimate {
    pub fn none(note: impl Into<String>) -> Estimate {
        Estimate {
            value: None,
            low: None,
            high: None,
            identified: false,
            note: Some(note.into()),
        }
    }

    /// Judge a point estimate with its interval against `scale` (the argued default).
    fn judge(
        est: f64,
        low: f64,
        high: f64,
        scale: f64,
        fs: &FitSettings,
        nonneg: bool,
        support: Result<(), String>,
    ) -> Estimate {
        let mut e = Estimate {
            value: None,
            low: Some(low),
            high: Some(high),
            identified: false,
            note: None,
        };
        if let Err(why) = support {
            e.note = Some(why);
            return e;
        }
        let width = high - low;
        if !(width.is_finite() && est.is_finite()) {
            e.note = Some("the fit is not determined (singular in the bootstrap)".into());
            return e;
        }
        if width > fs.max_relative_width * est.abs().max(scale) {
            e.note = Some(format!(
                "interval {low:.4}..{high:.4} wider than {:.0} % of max(|value|, default {scale:.4})",
                100.0 * fs.max_relative_width
            ));
            return e;
        }
        if nonneg && high < -SYSTEMATIC_FLOOR * scale {
            e.note = Some(format!(
                "negative ({est:.4}, interval {low:.4}..{high:.4}): the drive law does not fit these data"
            ));
            return e;
        }
        e.value = Some(est);
        e.identified = true;
        e
    }
}

/// The argued defaults, the scale a parameter's interval is judged against.
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    pub coulomb: f64,
    pub viscous: f64,
    pub mass: f64,
}

impl Scales {
    pub fn defaults(i: usize) -> Scales {
        let d = plant::Drives::real_robot([0.0; 4], [1.0; 4]).drive[i];
        Scales {
            coulomb: d.coulomb,
            viscous: d.damping,
            mass: d.mass,
        }
    }
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ActuatorFit {
    pub name: String,
    pub coulomb_n: Estimate,
    pub viscous_n_s_per_m: Estimate,
    pub breakaway_n: Estimate,
    pub reflected_mass_kg: Estimate,
    pub offset_n: Estimate,
    /// Sliding samples used, in each direction.
    pub samples: usize,
    pub samples_extending: usize,
    pub samples_retracting: usize,
    pub starts: usize,
    /// Logs contributing (absolute and relative encoders).
    pub logs_absolute: usize,
    pub logs_relative: usize,
    /// Robust residual scale (N).
    pub residual_scale_n: Option<f64>,
}

/// Columns of one actuator's design and how to read the fitted gravity of
/// each relative log.
struct Design {
    p: usize,
    /// Per prepared log: (first column, knot origin) of its relative block.
    relative: Vec<Option<(usize, f64, usize)>>,
    has_absolute: bool,
}

fn hat(q: f64, origin: f64, knots: usize, out: &mut [f64]) {
    let u = ((q - origin) / HAT_SPACING).clamp(0.0, (knots - 1) as f64);
    let j = (u.floor() as usize).min(knots - 2);
    let w = u - j as f64;
    out[j] += 1.0 - w;
    out[j + 1] += w;
}

impl Design {
    fn new(logs: &[&Prepared], i: usize) -> Design {
        let mut p = SHARED;
        let mut relative = Vec::new();
        let mut has_absolute = false;
        for lg in logs {
            let rows = &lg.actuators[i].rows;
            if lg.relative && !rows.is_empty() {
                let lo = rows.iter().map(|r| r.q).fold(f64::INFINITY, f64::min);
                let hi = rows.iter().map(|r| r.q).fold(f64::NEG_INFINITY, f64::max);
                let knots = (((hi - lo) / HAT_SPACING).ceil() as usize + 1).max(2);
                relative.push(Some((p, lo, knots)));
                p += 1 + knots;
            } else {
                has_absolute |= !rows.is_empty();
                relative.push(None);
            }
        }
        Design {
            p,
            relative,
            has_absolute,
        }
    }

    fn row(&self, log: usize, r: &Row, x: &mut [f64]) -> f64 {
        x.iter_mut().for_each(|v| *v = 0.0);
        x[VISCOUS] = r.v;
        x[COULOMB] = r.s;
        match self.relative[log] {
            None => {
                x[MASS] = r.a;
                x[OFFSET] = 1.0;
                r.force - r.rigid
            }
            Some((c, origin, knots)) => {
                x[c] = r.a;
                hat(r.q, origin, knots, &mut x[c + 1..c + 1 + knots]);
                r.force
            }
        }
    }

    /// Fitted gravity + offset of relative log `log` at length q.
    fn relative_gravity(&self, log: usize, beta: &[f64], q: f64) -> Option<f64> {
        let (c, origin, knots) = self.relative[log]?;
        let mut h = vec![0.0; knots];
        hat(q, origin, knots, &mut h);
        Some(h.iter().zip(&beta[c + 1..]).map(|(a, b)| a * b).sum())
    }
}

/// Weighted normal equations of a set of rows.
#[derive(Clone)]
struct Normal {
    a: DMatrix<f64>,
    b: DVector<f64>,
}

impl Normal {
    fn zeros(p: usize) -> Normal {
        Normal {
            a: DMatrix::zeros(p, p),
            b: DVector::zeros(p),
        }
    }
    fn add(&mut self, x: &[f64], y: f64, w: f64) {
        let p = x.len();
        for j in 0..p {
            if x[j] == 0.0 {
                continue;
            }
            let wx = w * x[j];
            self.b[j] += wx * y;
            for k in j..p {
                self.a[(j, k)] += wx * x[k];
            }
        }
    }
    fn add_normal(&mut self, o: &Normal) {
        self.a += &o.a;
        self.b += &o.b;
    }
    /// Solve with the unused columns pinned to zero (a tiny ridge keeps
    /// empty columns, such as a relative log's basis outside its stroke, at 0).
    fn solve(&self) -> Option<DVector<f64>> {
        let p = self.b.len();
        let mut a = self.a.clone();
        for j in 0..p {
            for k in 0..j {
                a[(j, k)] = a[(k, j)];
            }
        }
        let tr: f64 = (0..p).map(|j| a[(j, j)]).sum::<f64>().max(1e-300);
        for j in 0..p {
            a[(j, j)] += 1e-12 * tr / p as f64;
        }
        let x = a.cholesky()?.solve(&self.b);
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = p * (sorted.len() - 1) as f64;
    let (i, w) = (x.floor() as usize, x - x.floor());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] * (1.0 - w) + sorted[j] * w
}

/// Result of the robust regression of one actuator.
pub struct Regression {
    design: Design,
    /// Unscaled coefficients.
    pub beta: Vec<f64>,
    /// Bootstrap replicates of the shared coefficients (failed ones left out).
    pub replicates: Vec<[f64; SHARED]>,
    pub failed_replicates: usize,
    pub scale: f64,
}

impl Regression {
    /// Shared coefficient `j` of the fit: mass, viscous, Coulomb, offset.
    pub fn shared(&self) -> [f64; SHARED] {
        [self.beta[0], self.beta[1], self.beta[2], self.beta[3]]
    }

    /// Predicted force minus the rigid body's share of an absolute log's row.
    pub fn predict_absolute(&self, r: &Row) -> f64 {
        self.beta[MASS] * r.a
            + self.beta[VISCOUS] * r.v
            + self.beta[COULOMB] * r.s
            + self.beta[OFFSET]
    }
}

/// Robust fit of actuator `i` over `logs`.
pub fn regress(logs: &[&Prepared], i: usize, fs: &FitSettings) -> Option<Regression> {
    let design = Design::new(logs, i);
    let p = design.p;
    let n: usize = logs.iter().map(|l| l.actuators[i].rows.len()).sum();
    if n < 2 * p {
        return None;
    }
    let mut xs = vec![0.0; n * p];
    let mut ys = vec![0.0; n];
    let mut block = Vec::with_capacity(n);
    let mut k = 0;
    for (li, lg) in logs.iter().enumerate() {
        for r in &lg.actuators[i].rows {
            ys[k] = design.row(li, r, &mut xs[k * p..(k + 1) * p]);
            block.push((li, r.seg, r.n / BLOCK_TICKS));
            k += 1;
        }
    }
    // Column scales so that the normal matrix is well conditioned.
    let mut col = vec![0.0; p];
    for r in 0..n {
        for j in 0..p {
            col[j] += xs[r * p + j] * xs[r * p + j];
        }
    }
    for c in col.iter_mut() {
        *c = if *c > 0.0 {
            (*c / n as f64).sqrt()
        } else {
            1.0
        };
    }
    for r in 0..n {
        for j in 0..p {
            xs[r * p + j] /= col[j];
        }
    }
    let solve_w = |w: &[f64]| {
        let mut ne = Normal::zeros(p);
        for r in 0..n {
            ne.add(&xs[r * p..(r + 1) * p], ys[r], w[r]);
        }
        ne.solve()
    };
    let mut w = vec![1.0; n];
    let mut beta = solve_w(&w)?;
    let mut scale = 0.0;
    for _ in 0..50 {
        let mut res: Vec<f64> = (0..n)
            .map(|r| ys[r] - (0..p).map(|j| xs[r * p + j] * beta[j]).sum::<f64>())
            .collect();
        let mut abs: Vec<f64> = res.iter().map(|v| v.abs()).collect();
        scale = 1.4826 * median(&mut abs);
        if scale <= 0.0 {
            break;
        }
        for (wr, rr) in w.iter_mut().zip(res.iter_mut()) {
            let u = rr.abs() / (HUBER_K * scale);
            *wr = if u <= 1.0 { 1.0 } else { 1.0 / u };
        }
        let next = solve_w(&w)?;
        let change = (&next - &beta).amax() / beta.amax().max(1e-12);
        beta = next;
        if change < 1e-9 {
            break;
        }
    }
    // Blocks' normal equations with the converged weights.
    let mut keys: Vec<(usize, u32, u32)> = block.clone();
    keys.sort_unstable();
    keys.dedup();
    let mut blocks = vec![Normal::zeros(p); keys.len()];
    for r in 0..n {
        let b = keys.binary_search(&block[r]).expect("block key");
        blocks[b].add(&xs[r * p..(r + 1) * p], ys[r], w[r]);
    }
    let mut per_log: Vec<Vec<usize>> = vec![Vec::new(); logs.len()];
    for (b, key) in keys.iter().enumerate() {
        per_log[key.0].push(b);
    }
    let mut rng = Rng::new(fs.seed ^ (i as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let mut replicates = Vec::with_capacity(fs.bootstrap);
    let mut failed = 0;
    for _ in 0..fs.bootstrap {
        let mut ne = Normal::zeros(p);
        for list in &per_log {
            for _ in 0..list.len() {
                let pick = list[(rng.next_u64() % list.len() as u64) as usize];
                ne.add_normal(&blocks[pick]);
            }
        }
        match ne.solve() {
            Some(b) => {
                replicates.push([b[0] / col[0], b[1] / col[1], b[2] / col[2], b[3] / col[3]])
            }
            None => failed += 1,
        }
    }
    let beta: Vec<f64> = (0..p).map(|j| beta[j] / col[j]).collect();
    Some(Regression {
        design,
        beta,
        replicates,
        failed_replicates: failed,
        scale,
    })
}

/// Fit actuator `i` over `logs`: the drive law, then the breakaway force
/// from the starts.
///
/// `sensitivity` holds the shared coefficients (mass, viscous, Coulomb,
/// offset) of the same fit on differently filtered samples: each interval is
/// widened to include them, so it covers the method's own systematic error
/// (the filter's), not only the sampling spread the bootstrap sees.
pub fn fit_actuator(
    logs: &[&Prepared],
    i: usize,
    fs: &FitSettings,
    sensitivity: &[[f64; SHARED]],
) -> (ActuatorFit, Option<Regression>) {
    let sc = Scales::defaults(i);
    let rows: Vec<&Row> = logs.iter().flat_map(|l| &l.actuators[i].rows).collect();
    let ext = rows.iter().filter(|r| r.v > 0.0).count();
    let ret = rows.len() - ext;
    let logs_rel = logs
        .iter()
        .filter(|l| l.relative && !l.actuators[i].rows.is_empty())
        .count();
    let logs_abs = logs
        .iter()
        .filter(|l| !l.relative && !l.actuators[i].rows.is_empty())
        .count();
    let mut fit = ActuatorFit {
        name: crate::ACTUATOR_NAMES[i].into(),
        coulomb_n: Estimate::none("no fit"),
        viscous_n_s_per_m: Estimate::none("no fit"),
        breakaway_n: Estimate::none("no fit"),
        reflected_mass_kg: Estimate::none("no fit"),
        offset_n: Estimate::none("no fit"),
        samples: rows.len(),
        samples_extending: ext,
        samples_retracting: ret,
        starts: 0,
        logs_absolute: logs_abs,
        logs_relative: logs_rel,
        residual_scale_n: None,
    };
    let Some(reg) = regress(logs, i, fs) else {
        let why = format!("too few sliding samples ({})", rows.len());
        fit.coulomb_n = Estimate::none(why.clone());
        fit.viscous_n_s_per_m = Estimate::none(why.clone());
        fit.breakaway_n = Estimate::none(why.clone());
        fit.reflected_mass_kg = Estimate::none(why.clone());
        fit.offset_n = Estimate::none(why);
        return (fit, None);
    };
    fit.residual_scale_n = Some(reg.scale);
    let mut sorted: [Vec<f64>; SHARED] = Default::default();
    for r in &reg.replicates {
        for j in 0..SHARED {
            sorted[j].push(r[j]);
        }
    }
    for s in sorted.iter_mut() {
        s.sort_by(|a, b| a.total_cmp(b));
    }
    let beta0 = reg.shared();
    let scale_of = [sc.mass, sc.viscous, sc.coulomb, sc.coulomb];
    let failed_share = reg.failed_replicates as f64 / fs.bootstrap.max(1) as f64;
    let ci = |j: usize| {
        if failed_share > 0.05 {
            (f64::NAN, f64::NAN)
        } else {
            let (mut lo, mut hi) = (percentile(&sorted[j], 0.025), percentile(&sorted[j], 0.975));
            for s in sensitivity {
                lo = lo.min(s[j]);
                hi = hi.max(s[j]);
            }
            let sys = SYSTEMATIC_RELATIVE * beta0[j].abs() + SYSTEMATIC_FLOOR * scale_of[j];
            (lo - sys, hi + sys)
        }
    };
    let both_ways = if ext >= fs.min_per_direction && ret >= fs.min_per_direction {
        Ok(())
    } else {
        Err(format!(
            "too few sliding samples in each direction ({ext} extending, {ret} retracting; {} needed)",
            fs.min_per_direction
        ))
    };
    let beta = reg.shared();
    let (lo, hi) = ci(COULOMB);
    fit.coulomb_n = Estimate::judge(
        beta[COULOMB],
        lo,
        hi,
        sc.coulomb,
        fs,
        true,
        both_ways.clone(),
    );
    let (lo, hi) = ci(VISCOUS);
    fit.viscous_n_s_per_m = Estimate::judge(
        beta[VISCOUS],
        lo,
        hi,
        sc.viscous,
        fs,
        true,
        both_ways.clone(),
    );
    let absolute = if reg.design.has_absolute {
        both_ways.clone()
    } else {
        Err("only relative-encoder logs: the rigid body's share and the offset are unknown without the pose".into())
    };
    let (lo, hi) = ci(MASS);
    fit.reflected_mass_kg =
        Estimate::judge(beta[MASS], lo, hi, sc.mass, fs, true, absolute.clone());
    let (lo, hi) = ci(OFFSET);
    fit.offset_n = Estimate::judge(beta[OFFSET], lo, hi, sc.coulomb, fs, false, absolute);

    // Breakaway: what it took to start, net of the rigid body (or a relative
    // log's fitted gravity) and the offset.
    let mut nets = Vec::new();
    for (li, lg) in logs.iter().enumerate() {
        for s in &lg.actuators[i].starts {
            let net = if lg.relative {
                match reg.design.relative_gravity(li, &reg.beta, s.q) {
                    Some(g) => s.dir * (s.force - g),
                    None => continue,
                }
            } else {
                s.net - s.dir * beta[OFFSET]
            };
            if net.is_finite() {
                nets.push(net);
            }
        }
    }
    fit.starts = nets.len();
    if nets.len() < fs.min_starts {
        fit.breakaway_n = Estimate::none(format!(
            "{} starts from standstill, {} needed",
            nets.len(),
            fs.min_starts
        ));
    } else {
        let est = median(&mut nets.clone());
        let mut rng = Rng::new(fs.seed.wrapping_add(1000 + i as u64));
        let mut meds: Vec<f64> = (0..fs.bootstrap)
            .map(|_| {
                let mut s: Vec<f64> = (0..nets.len())
                    .map(|_| nets[(rng.next_u64() % nets.len() as u64) as usize])
                    .collect();
                median(&mut s)
            })
            .collect();
        meds.sort_by(|a, b| a.total_cmp(b));
        let (lo, hi) = (percentile(&meds, 0.025), percentile(&meds, 0.975));
        fit.breakaway_n = Estimate::judge(est, lo, hi, sc.coulomb, fs, true, Ok(()));
    }
    (fit, Some(reg))
}
