//! `sinar gui --measure-fps`: how smoothly the view redraws while the world runs at full speed,
//! and where each frame's time goes.

/// The warm-up before `--measure-fps` starts counting (first frames compile shaders, upload
/// the font atlas...).
pub const MEASURE_WARMUP: f64 = 2.0;

/// Frames of a `--measure-fps` run.
#[derive(Default)]
pub struct Measurement {
    /// How long to count, after the warm-up, in seconds.
    pub seconds: f64,
    /// The intervals between frames, in seconds.
    pub intervals: Vec<f64>,
    /// The app's own work in each frame, in seconds.
    pub work: Vec<f64>,
    /// The world's stepping in each frame, in seconds.
    pub stepping: Vec<f64>,
    /// The iterations made while counting.
    pub iterations: u64,
    /// Whether the count is over.
    pub done: bool,
}

impl Measurement {
    /// A measurement counting for `seconds` after the warm-up.
    pub fn new(seconds: f64) -> Self {
        Self {
            seconds,
            ..Self::default()
        }
    }

    /// Counts one frame: `interval` since the last, `work` of it in the app, `stepping` of that
    /// in the world, `iterations` made.
    pub fn record(&mut self, interval: f64, work: f64, stepping: f64, iterations: u64) {
        self.intervals.push(interval);
        self.work.push(work);
        self.stepping.push(stepping);
        self.iterations += iterations;
    }

    /// The report `--measure-fps` prints.
    pub fn report(&self, window: egui::Vec2, environment: &str) -> String {
        if self.intervals.is_empty() {
            return "measure-fps: no frames while running".into();
        }
        let median = |v: &[f64]| percentile(v, 0.5) * 1e3;
        let p95 = |v: &[f64]| percentile(v, 0.95) * 1e3;
        let total: f64 = self.intervals.iter().sum();
        let ui: Vec<f64> = self
            .work
            .iter()
            .zip(&self.stepping)
            .map(|(w, s)| (w - s).max(0.0))
            .collect();
        let display: Vec<f64> = self
            .intervals
            .iter()
            .zip(&self.work)
            .map(|(i, w)| (i - w).max(0.0))
            .collect();
        format!(
            "measure-fps: {environment}, {:.0}x{:.0} window, full speed, {:.1} s after a {MEASURE_WARMUP:.0} s warm-up\n\
             redraws: {:.1}/s ({} frames; interval median {:.1} ms, p95 {:.1} ms, max {:.1} ms)\n\
             app work per frame: median {:.1} ms, p95 {:.1} ms = stepping the world median {:.1} ms + building the UI median {:.1} ms (p95 {:.1} ms)\n\
             outside the app (tessellation, rasterisation, present): median {:.1} ms, p95 {:.1} ms\n\
             world: {} iterations, {:.0}/s\n\
             load average: {}",
            window.x,
            window.y,
            total,
            self.intervals.len() as f64 / total.max(1e-9),
            self.intervals.len(),
            median(&self.intervals),
            p95(&self.intervals),
            percentile(&self.intervals, 1.0) * 1e3,
            median(&self.work),
            p95(&self.work),
            median(&self.stepping),
            median(&ui),
            p95(&ui),
            median(&display),
            p95(&display),
            self.iterations,
            self.iterations as f64 / total.max(1e-9),
            load_average(),
        )
    }
}

/// The `q` quantile of `v` (0 for none), the nearest sample.
pub fn percentile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

/// `/proc/loadavg`'s first three fields, or "unknown".
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}
