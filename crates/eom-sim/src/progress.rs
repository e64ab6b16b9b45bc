//! Progress on stderr for a run longer than a second: one line, rewritten
//! in place at most twice a second, and blanked when the run ends (or when
//! the progress is dropped), so that nothing of it stays on the terminal
//! and an error that follows starts at the line's beginning.

use std::io::Write;
use std::time::{Duration, Instant};

/// Quiet for the first second, so that short runs print nothing.
const QUIET_FOR: Duration = Duration::from_secs(1);
/// The least time between two reports.
const EVERY: Duration = Duration::from_millis(500);

/// The progress line of one run.
pub struct Progress {
    enabled: bool,
    started: Instant,
    quiet_for: Duration,
    every: Duration,
    last: Option<Instant>,
    /// The length of the line shown, to blank what a shorter one leaves.
    width: usize,
    out: Box<dyn Write>,
}

impl Progress {
    /// Starts the clock; `enabled: false` never prints.
    pub fn new(enabled: bool) -> Progress {
        Progress {
            enabled,
            started: Instant::now(),
            quiet_for: QUIET_FOR,
            every: EVERY,
            last: None,
            width: 0,
            out: Box::new(std::io::stderr()),
        }
    }

    /// Shows `line()` in place of the previous report, once the run is past
    /// its first second and half a second after the last report.
    pub fn report(&mut self, line: impl FnOnce() -> String) {
        // `is_none_or` is newer than the crates' MSRV (1.80).
        let due = !matches!(self.last, Some(last) if last.elapsed() < self.every);
        if self.enabled && due && self.started.elapsed() >= self.quiet_for {
            let line = line();
            let length = line.chars().count();
            let blank = " ".repeat(self.width.saturating_sub(length));
            // Progress is best effort: a closed stderr must not stop the run.
            let _ = write!(self.out, "\r{line}{blank}");
            let _ = self.out.flush();
            self.width = length;
            self.last = Some(Instant::now());
        }
    }

    /// Blanks the line and returns to its start, if a report was shown.
    pub fn finish(&mut self) {
        if self.last.take().is_some() {
            let _ = write!(self.out, "\r{}\r", " ".repeat(self.width));
            let _ = self.out.flush();
            self.width = 0;
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    /// A sink the test can read after the progress is gone.
    #[derive(Clone, Default)]
    struct Shared(Rc<RefCell<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
            self.0.borrow_mut().extend_from_slice(bytes);
            Ok(bytes.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn progress(enabled: bool, quiet_for: Duration, sink: &Shared) -> Progress {
        Progress {
            quiet_for,
            every: Duration::ZERO,
            out: Box::new(sink.clone()),
            ..Progress::new(enabled)
        }
    }

    fn text(sink: &Shared) -> String {
        String::from_utf8(sink.0.borrow().clone()).unwrap()
    }

    #[test]
    fn reports_rewrite_one_line_blanking_what_a_shorter_one_leaves() {
        let sink = Shared::default();
        let mut p = progress(true, Duration::ZERO, &sink);
        p.report(|| "writing: row 10 of 20".into());
        p.report(|| "plotting".into());
        drop(p);
        assert_eq!(
            text(&sink),
            format!(
                "\rwriting: row 10 of 20\rplotting{}\r{}\r",
                " ".repeat(13),
                " ".repeat(8)
            )
        );
    }

    #[test]
    fn a_short_run_or_a_disabled_one_prints_nothing() {
        let sink = Shared::default();
        let mut quiet = progress(true, Duration::from_secs(3600), &sink);
        quiet.report(|| panic!("not asked for a line in the first second"));
        quiet.finish();
        drop(quiet);
        let mut off = progress(false, Duration::ZERO, &sink);
        off.report(|| "simulating".into());
        drop(off);
        assert_eq!(text(&sink), "");
    }
}
