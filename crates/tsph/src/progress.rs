//! Progress on stderr and Ctrl-C: a bar that appears once work has taken about a
//! second (never when stderr is not a terminal, or with --quiet), and an
//! interrupt flag that the running loops poll.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;
use std::time::{Duration, Instant};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static HANDLER: Once = Once::new();

/// Installs the Ctrl-C handler once: it only raises a flag, so that files being
/// written are finished and runs stop between steps.
pub fn catch_interrupts() {
    HANDLER.call_once(|| {
        // Without a handler Ctrl-C still stops the process, before anything is
        // renamed into place: there is nothing better to do if it fails.
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// How long work runs before the bar appears.
const DELAY: Duration = Duration::from_secs(1);

/// A progress bar shown only for work longer than about a second.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    quiet: bool,
    shown: bool,
}

impl Progress {
    /// A bar of `len` units labelled `what` (e.g. "steps", "runs").
    pub fn new(len: u64, what: &str, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        let template =
            format!("{{elapsed_precise}} [{{wide_bar}}] {{pos}}/{{len}} {what} ({{eta}} left)");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style.progress_chars("=> "));
        }
        Self {
            bar,
            start: Instant::now(),
            quiet,
            shown: false,
        }
    }

    /// Sets the position; reveals the bar once the work has lasted `DELAY`.
    pub fn set(&mut self, pos: u64) {
        if !self.shown && !self.quiet && self.start.elapsed() >= DELAY {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(pos);
    }

    /// Advances by one unit (for work finished out of order, e.g. parallel runs).
    pub fn inc(&mut self) {
        let pos = self.bar.position() + 1;
        self.set(pos);
    }

    /// Removes the bar from the terminal.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
