//! The sweep's progress bar: on stderr, only when stderr is a terminal and the sweep has
//! already taken long enough for a bar to help.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A sweep running this long gets a bar.
const SHOW_AFTER: Duration = Duration::from_millis(500);

/// How often (in rows) the clock is read before the bar exists.
const CHECK_EVERY: usize = 64;

/// A progress bar that appears only for long sweeps on a terminal.
pub struct Progress {
    total: usize,
    start: Instant,
    enabled: bool,
    bar: Option<ProgressBar>,
}

impl Progress {
    /// Progress over `total` rows; `suppressed` (--no-progress) or a non-terminal stderr
    /// means never a bar.
    pub fn new(total: usize, suppressed: bool) -> Self {
        Progress {
            total,
            start: Instant::now(),
            enabled: !suppressed && std::io::stderr().is_terminal(),
            bar: None,
        }
    }

    /// `done` rows are finished.
    pub fn tick(&mut self, done: usize) {
        if let Some(bar) = &self.bar {
            bar.set_position(done as u64);
            return;
        }
        if self.enabled
            && done % CHECK_EVERY == 0
            && done < self.total
            && self.start.elapsed() >= SHOW_AFTER
        {
            let bar = ProgressBar::with_draw_target(
                Some(self.total as u64),
                ProgressDrawTarget::stderr(),
            );
            let style =
                ProgressStyle::with_template("{bar:40} {pos}/{len} grid points, {eta} left")
                    .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_position(done as u64);
            self.bar = Some(bar);
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
