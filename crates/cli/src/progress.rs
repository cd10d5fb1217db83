//! Progress of long work on a terminal (stderr), silent when stderr is not a terminal.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Throttled one-line progress on stderr.
pub struct Progress {
    enabled: bool,
    start: Instant,
    last: Instant,
    shown: bool,
}

impl Progress {
    /// Progress that shows only on a terminal, and only for work that takes over half a second.
    pub fn new() -> Self {
        let now = Instant::now();
        Self { enabled: std::io::stderr().is_terminal(), start: now, last: now, shown: false }
    }

    /// Reports `fraction` (0..=1) of the task `what`.
    pub fn update(&mut self, what: &str, fraction: f64) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        if now - self.start < Duration::from_millis(500) || now - self.last < Duration::from_millis(100) {
            return;
        }
        self.last = now;
        self.shown = true;
        eprint!("\r\x1b[2K{what}: {:5.1}%", 100.0 * fraction.clamp(0.0, 1.0));
        let _ = std::io::stderr().flush();
    }

    /// Clears the line if anything was shown.
    pub fn finish(&mut self) {
        if self.shown {
            eprint!("\r\x1b[2K");
            self.shown = false;
        }
    }
}
