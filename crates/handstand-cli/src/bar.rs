//! Progress bars on the terminal (indicatif) for the application layer's long work.

use handstand_app::progress::{Progress, Steps};
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Mutex;

/// A progress bar per task, drawn on stderr; none when quiet.
pub struct Bar {
    quiet: bool,
    bar: Mutex<Option<ProgressBar>>,
}

impl Bar {
    pub fn new(quiet: bool) -> Self {
        Bar {
            quiet,
            bar: Mutex::new(None),
        }
    }

    fn with(&self, f: impl FnOnce(&ProgressBar)) {
        if let Some(b) = self.bar.lock().ok().as_deref().and_then(Option::as_ref) {
            f(b);
        }
    }
}

impl Progress for Bar {
    fn begin(&self, steps: Steps, len: u64) {
        if self.quiet {
            return;
        }
        let template = match steps {
            Steps::Frames => "{bar:40} {pos}/{len} frames {per_sec} {elapsed} (eta {eta})",
            Steps::Trials => "{bar:40} {pos}/{len} trials {elapsed}",
        };
        let bar = ProgressBar::new(len);
        bar.set_style(
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        if let Ok(mut slot) = self.bar.lock() {
            *slot = Some(bar);
        }
    }

    fn reached(&self, done: u64) {
        self.with(|b| {
            if b.length().is_some_and(|l| done > l) {
                b.set_length(done);
            }
            b.set_position(done);
        });
    }

    fn end(&self) {
        if let Ok(mut slot) = self.bar.lock() {
            if let Some(b) = slot.take() {
                b.finish_and_clear();
            }
        }
    }
}
