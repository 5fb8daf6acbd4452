//! All output goes through one [`Printer`], which also decides whether a progress bar draws.

use std::io::{IsTerminal, Write};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where and how much to print.
#[derive(Debug, Clone, Copy)]
pub struct Printer {
    quiet: bool,
}

impl Printer {
    /// A printer; `quiet` prints results only (no progress, no summary).
    pub const fn new(quiet: bool) -> Self {
        Self { quiet }
    }

    /// The command's output, on stdout. A closed pipe (`auv scenarios | head -1`) ends the
    /// process successfully.
    pub fn out(self, text: &str) {
        let mut stdout = std::io::stdout().lock();
        if let Err(e) = stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
        {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("auv: error: cannot write to stdout: {e}");
            std::process::exit(2);
        }
    }

    /// A summary line on stdout, unless quiet.
    pub fn summary(self, text: &str) {
        if !self.quiet {
            self.out(text);
        }
    }

    /// A progress bar over `len` simulated milliseconds, on a terminal only and unless quiet.
    pub fn progress(self, len: u64) -> Option<ProgressBar> {
        if self.quiet || !std::io::stderr().is_terminal() {
            return None;
        }
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr_with_hz(10));
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} t = {msg} ({percent}%, eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Some(bar)
    }

    /// A progress bar counting `len` runs of `name`, on a terminal only and unless quiet.
    pub fn counter(self, len: u64, name: &str) -> Option<ProgressBar> {
        if self.quiet || !std::io::stderr().is_terminal() {
            return None;
        }
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr_with_hz(10));
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} runs of {msg} (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message(name.to_owned());
        Some(bar)
    }
}
