//! Rate-limited logging: a peer that sends nothing but rejected messages must not be able to
//! fill the log (one such peer once wrote 56 MB of stderr in 5 s). Each source (a connection,
//! the accept loop) may log [`BURST`] lines per [`WINDOW`]; further lines are counted, and the
//! count is logged in their place when the next window opens or the source goes away.

use crate::Logger;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Lines one source may log per [`WINDOW`].
pub const BURST: u32 = 10;
/// The rate limit's window.
pub const WINDOW: Duration = Duration::from_secs(1);

/// One source's log lines, each prefixed, within the rate limit.
pub(crate) struct LogLimiter {
    log: Logger,
    prefix: String,
    window_start: Option<Instant>,
    in_window: u32,
    suppressed: u64,
}

impl LogLimiter {
    pub(crate) fn new(log: Logger, prefix: String) -> Self {
        Self {
            log,
            prefix,
            window_start: None,
            in_window: 0,
            suppressed: 0,
        }
    }

    /// Logs `line` unless this source already logged [`BURST`] lines in the current window.
    pub(crate) fn line(&mut self, line: &str) {
        let now = Instant::now();
        if self
            .window_start
            .is_none_or(|start| now.duration_since(start) >= WINDOW)
        {
            self.flush();
            self.window_start = Some(now);
            self.in_window = 0;
        }
        if self.in_window < BURST {
            self.in_window += 1;
            self.emit(line);
        } else {
            self.suppressed += 1;
        }
    }

    /// Logs `line` whatever the rate (faults and other lines that happen once per source),
    /// after the count of lines suppressed so far.
    pub(crate) fn always(&mut self, line: &str) {
        self.flush();
        self.emit(line);
    }

    /// Logs how many lines were suppressed, if any.
    pub(crate) fn flush(&mut self) {
        if self.suppressed > 0 {
            let n = std::mem::take(&mut self.suppressed);
            let s = if n == 1 { "" } else { "s" };
            self.emit(&format!(
                "{n} more log line{s} suppressed (more than {BURST} per {} ms)",
                WINDOW.as_millis()
            ));
        }
    }

    fn emit(&self, line: &str) {
        (self.log)(&format!("{}{line}", self.prefix));
    }
}

impl Drop for LogLimiter {
    fn drop(&mut self) {
        self.flush();
    }
}

/// A [`Logger`] whose lines, from however many threads, share one rate limit.
pub(crate) fn shared_limited(log: Logger) -> Logger {
    let limiter = Mutex::new(LogLimiter::new(log, String::new()));
    Arc::new(move |line: &str| limiter.lock().unwrap_or_else(|e| e.into_inner()).line(line))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collecting() -> (Logger, Arc<Mutex<Vec<String>>>) {
        let lines = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&lines);
        let log: Logger = Arc::new(move |l: &str| sink.lock().unwrap().push(l.to_string()));
        (log, lines)
    }

    #[test]
    fn a_flood_is_cut_to_the_burst_and_the_rest_counted() {
        let (log, lines) = collecting();
        let mut limiter = LogLimiter::new(log, "peer: ".into());
        for i in 0..10_000 {
            limiter.line(&format!("bad message {i}"));
        }
        limiter.always("fault");
        drop(limiter);
        let lines = lines.lock().unwrap();
        // Unless the loop straddled a window boundary, exactly the burst got through.
        assert!(lines.len() <= 2 * BURST as usize + 4, "{lines:?}");
        assert_eq!(lines[0], "peer: bad message 0");
        let counted: u64 = lines
            .iter()
            .filter_map(|l| l.strip_prefix("peer: "))
            .filter_map(|l| l.split(' ').next()?.parse::<u64>().ok())
            .sum();
        let shown = lines.iter().filter(|l| l.contains("bad message")).count() as u64;
        assert_eq!(counted + shown, 10_000, "{lines:?}");
        assert_eq!(lines.last().unwrap(), "peer: fault");
    }

    #[test]
    fn the_count_is_logged_when_the_source_goes_away() {
        let (log, lines) = collecting();
        let mut limiter = LogLimiter::new(log, String::new());
        for _ in 0..BURST + 3 {
            limiter.line("x");
        }
        drop(limiter);
        let lines = lines.lock().unwrap();
        assert!(
            lines
                .last()
                .unwrap()
                .starts_with("3 more log lines suppressed")
        );
    }
}
