//! The progress bar of `sph run`: an [`indicatif`] bar behind the driver's
//! [`Progress`] callback.

use indicatif::{ProgressBar, ProgressStyle};
use sph_sim::{Progress, ProgressInfo};

/// A terminal progress bar over simulated time (hidden when `quiet`).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar for a run ending at `end` seconds of simulated time.
    pub fn new(end: f64, quiet: bool) -> Self {
        if quiet {
            return Bar(ProgressBar::hidden());
        }
        let b = ProgressBar::new((end * 1000.0).ceil() as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} t = {msg} (ETA {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Bar(b)
    }
}

impl Progress for Bar {
    fn update(&mut self, p: &ProgressInfo) {
        self.0.set_position((p.t * 1000.0) as u64);
        let excluded = match p.excluded {
            0 => String::new(),
            n => format!(", {n} excluded"),
        };
        self.0.set_message(format!(
            "{:.4} s of {} s, step {}, {:.0} steps/s, dt {:.2e} s{excluded}",
            p.t, p.end, p.steps, p.steps_per_s, p.dt
        ));
    }

    fn finish(&mut self) {
        self.0.finish_and_clear();
    }
}
