//! The progress bar of long commands (`sweep`, `plan`): on stderr, only when stderr is a
//! terminal and the work has already taken long enough for a bar to help (0.5 s; the
//! environment variable `GRASPSTAB_PROGRESS_AFTER_MS` sets another delay, for tests).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Work running this long gets a bar (unless `GRASPSTAB_PROGRESS_AFTER_MS` says otherwise).
const SHOW_AFTER: Duration = Duration::from_millis(500);

fn show_after() -> Duration {
    std::env::var("GRASPSTAB_PROGRESS_AFTER_MS")
        .ok()
        .and_then(|ms| ms.parse().ok())
        .map_or(SHOW_AFTER, Duration::from_millis)
}

/// A progress bar that appears only for long work on a terminal. It may be ticked from
/// several threads at once (the planner's hook runs on its worker threads).
pub struct Progress {
    total: usize,
    /// What is counted, plural ("grid points", "candidates").
    what: &'static str,
    start: Instant,
    show_after: Duration,
    enabled: bool,
    /// The most work reported done so far (ticks from different threads may arrive out
    /// of order; the bar never moves back).
    done: AtomicUsize,
    bar: OnceLock<ProgressBar>,
}

impl Progress {
    /// Progress over `total` items called `what`; `suppressed` (--no-progress) or a
    /// non-terminal stderr means never a bar.
    pub fn new(total: usize, what: &'static str, suppressed: bool) -> Self {
        Progress {
            total,
            what,
            start: Instant::now(),
            show_after: show_after(),
            enabled: !suppressed && std::io::stderr().is_terminal(),
            done: AtomicUsize::new(0),
            bar: OnceLock::new(),
        }
    }

    /// `done` items are finished.
    pub fn tick(&self, done: usize) {
        if !self.enabled {
            return;
        }
        let done = self.done.fetch_max(done, Ordering::Relaxed).max(done);
        if let Some(bar) = self.bar.get() {
            bar.set_position(done as u64);
            return;
        }
        if done < self.total && self.start.elapsed() >= self.show_after {
            let bar = self.bar.get_or_init(|| {
                let bar = ProgressBar::with_draw_target(
                    Some(self.total as u64),
                    ProgressDrawTarget::stderr(),
                );
                let template = format!("{{bar:40}} {{pos}}/{{len}} {}, {{eta}} left", self.what);
                let style = ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar());
                bar.set_style(style);
                bar
            });
            bar.set_position(done as u64);
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = self.bar.get() {
            bar.finish_and_clear();
        }
    }
}
