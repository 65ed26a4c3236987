//! A progress bar on a terminal; silent when stderr is piped or with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use tetherlyap_numerics::Observer;

/// An [`Observer`] that draws a bar on stderr.
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    /// A bar labelled `label`, hidden unless stderr is a terminal and `quiet` is false.
    pub fn new(label: &str, quiet: bool) -> Self {
        let bar = ProgressBar::new(1000);
        if quiet || !std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        } else {
            bar.set_style(
                ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% eta {eta}")
                    .expect("static template")
                    .progress_chars("=> "),
            );
            bar.set_message(label.to_string());
        }
        Self { bar }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Progress {
    fn progress(&mut self, done: f64, total: f64) {
        if total > 0.0 {
            self.bar.set_position((1000.0 * done / total) as u64);
        }
    }
}
