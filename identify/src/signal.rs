//! Zero-phase low-pass filtering and differentiation of the tick series.
//!
//! Force and lengths go through the same linear filter, so a linear drive
//! law between them holds between the filtered signals too; velocity and
//! acceleration are central differences of the filtered lengths.

/// Second-order Butterworth low-pass (bilinear transform), one pass.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    fn butterworth(cutoff_hz: f64, rate_hz: f64) -> Biquad {
        let k = (std::f64::consts::PI * cutoff_hz / rate_hz).tan();
        let s2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + s2 * k + k * k);
        let b0 = k * k * norm;
        Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - s2 * k + k * k) * norm],
        }
    }

    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        // Start in the steady state of the first value (unit DC gain).
        let (mut x1, mut x2, mut y1, mut y2) = (x0, x0, x0, x0);
        for v in x.iter_mut() {
            let y =
                self.b[0] * *v + self.b[1] * x1 + self.b[2] * x2 - self.a[0] * y1 - self.a[1] * y2;
            x2 = x1;
            x1 = *v;
            y2 = y1;
            y1 = y;
            *v = y;
        }
    }
}

/// Forward-backward second-order Butterworth (zero phase, fourth-order
/// magnitude), the ends padded by odd reflection so they do not ring.
pub fn filtfilt(x: &[f64], cutoff_hz: f64, rate_hz: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return x.to_vec();
    }
    let f = Biquad::butterworth(cutoff_hz, rate_hz);
    let pad = (3.0 * rate_hz / cutoff_hz).ceil() as usize;
    let pad = pad.min(n - 1);
    let mut y = Vec::with_capacity(n + 2 * pad);
    for i in (1..=pad).rev() {
        y.push(2.0 * x[0] - x[i]);
    }
    y.extend_from_slice(x);
    for i in 1..=pad {
        y.push(2.0 * x[n - 1] - x[n - 1 - i]);
    }
    f.run(&mut y);
    y.reverse();
    f.run(&mut y);
    y.reverse();
    y[pad..pad + n].to_vec()
}

/// Central first and second differences (one-sided at the ends).
pub fn derivatives(x: &[f64], h: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    if n < 3 {
        return (v, a);
    }
    for k in 1..n - 1 {
        v[k] = (x[k + 1] - x[k - 1]) / (2.0 * h);
        a[k] = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (h * h);
    }
    v[0] = (x[1] - x[0]) / h;
    v[n - 1] = (x[n - 1] - x[n - 2]) / h;
    a[0] = a[1];
    a[n - 1] = a[n - 2];
    (v, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_slow_signals_blocks_fast_ones_without_lag() {
        let rate = 100.0;
        let slow: Vec<f64> = (0..2000).map(|k| (k as f64 / rate * 0.5).sin()).collect();
        let fast: Vec<f64> = (0..2000)
            .map(|k| (k as f64 / rate * 2.0 * std::f64::consts::PI * 30.0).sin())
            .collect();
        let fs = filtfilt(&slow, 5.0, rate);
        let ff = filtfilt(&fast, 5.0, rate);
        let err = fs
            .iter()
            .zip(&slow)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-3, "slow signal changed by {err}");
        let amp = ff[200..1800].iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(amp < 0.01, "30 Hz left at {amp}");
    }

    #[test]
    fn differences_of_a_parabola_are_exact() {
        let x: Vec<f64> = (0..10)
            .map(|k| 0.5 * 3.0 * (k as f64 * 0.01).powi(2))
            .collect();
        let (v, a) = derivatives(&x, 0.01);
        assert!((v[5] - 3.0 * 0.05).abs() < 1e-12);
        assert!((a[5] - 3.0).abs() < 1e-9);
    }
}
