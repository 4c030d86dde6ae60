//! A progress bar on stderr for runs longer than a second (only on a terminal).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Progress {
    started: Instant,
    last_draw: Option<Instant>,
    enabled: bool,
    drawn: bool,
    span: (f64, f64),
}

impl Progress {
    pub fn new(start: f64, stop: f64) -> Progress {
        Progress {
            started: Instant::now(),
            last_draw: None,
            enabled: std::io::stderr().is_terminal(),
            drawn: false,
            span: (start, stop),
        }
    }

    pub fn update(&mut self, fraction: f64) {
        if !self.enabled || self.started.elapsed() < Duration::from_secs(1) {
            return;
        }
        if self
            .last_draw
            .is_some_and(|t| t.elapsed() < Duration::from_millis(100))
            && fraction < 1.0
        {
            return;
        }
        self.last_draw = Some(Instant::now());
        let width = 40;
        let filled = ((fraction.clamp(0.0, 1.0) * width as f64) as usize).min(width);
        let t = self.span.0 + fraction * (self.span.1 - self.span.0);
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = if fraction > 0.0 {
            elapsed * (1.0 - fraction) / fraction
        } else {
            0.0
        };
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r[{}{}] {:5.1}%  t = {t:.3} s  eta {eta:.0} s ",
            "#".repeat(filled),
            " ".repeat(width - filled),
            fraction * 100.0
        );
        let _ = err.flush();
        self.drawn = true;
    }

    /// Clears the bar line (before the summary is printed).
    pub fn finish(&mut self) {
        if self.drawn {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r{}\r", " ".repeat(80));
            let _ = err.flush();
            self.drawn = false;
        }
    }
}
