//! The frames themselves: how long they take and how often they come (the redraw rate in the
//! status bar, `--frame-stats`, `--measure-fps`), and the timed exit with its screenshot
//! (`--exit-after`, `--screenshot`).

use crate::measure::{MEASURE_WARMUP, Measurement, percentile};
use crate::options::Options;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Duration;
use web_time::Instant;

/// Frames kept for the redraw rate shown.
const RECENT: usize = 120;

/// `--frame-stats` tells a gesture's frames at its end, or after this many of them.
const MOVING_TOLD: usize = 30;

/// `--frame-stats` says each time the run passes a multiple of this many iterations.
const PROGRESS_EVERY: u64 = 250_000;

/// Frame timing, to check that the view stays smooth.
#[derive(Default)]
pub struct FrameStats {
    last: Option<Instant>,
    /// Intervals between frames, seconds.
    pub intervals: VecDeque<f64>,
    /// Time spent in one frame's update (stepping + building the UI), seconds.
    pub work: VecDeque<f64>,
    /// All intervals while the simulation was running (for `--frame-stats`).
    pub running_intervals: Vec<f64>,
    /// The work of each of those frames, seconds.
    pub running_work: Vec<f64>,
    /// The iterations made while running.
    pub iterations_running: u64,
    /// Frames of the view moving (`FrameWork::view_moving`): each one's time from its start
    /// to the next frame's, and its work, seconds (for `--frame-stats`).
    pub moving_frames: Vec<f64>,
    /// The work of each of those frames, seconds.
    pub moving_work: Vec<f64>,
    /// When each of them began, seconds since the app started.
    pub moving_at: Vec<f64>,
    /// The work and start of the last frame, if the view was moving in it: its time is known
    /// when the next one begins.
    moving_pending: Option<(f64, f64)>,
    /// Moving frames already told (`unreported_moving`).
    moving_reported: usize,
}

impl FrameStats {
    /// Redraws per second over the kept intervals.
    pub fn fps(&self) -> f64 {
        let n = self.intervals.len();
        if n == 0 {
            return 0.0;
        }
        n as f64 / self.intervals.iter().sum::<f64>().max(1e-9)
    }

    /// A one-line summary of the frames while running: count, mean fps, percentiles.
    pub fn summary(&self) -> String {
        summarise(
            &self.running_intervals,
            &self.running_work,
            self.iterations_running,
        )
    }

    /// The frames in which the view moved, one by one: none, or a line of their times.
    pub fn moving_summary(&self) -> Option<String> {
        summarise_moving(&self.moving_frames, &self.moving_work, &self.moving_at)
    }

    /// [`Self::moving_summary`] of the frames not told yet by this.
    fn unreported_moving(&mut self) -> Option<String> {
        let from = self.moving_reported;
        self.moving_reported = self.moving_frames.len();
        summarise_moving(
            &self.moving_frames[from..],
            &self.moving_work[from..],
            &self.moving_at[from..],
        )
    }
}

/// `frames` (each one's time, start to next start) and their `work`, in milliseconds: the
/// count, the median and the slowest, then every frame with the second it began `at`.
pub fn summarise_moving(frames: &[f64], work: &[f64], at: &[f64]) -> Option<String> {
    if frames.is_empty() {
        return None;
    }
    let ms = |v: &[f64], q: f64| percentile(v, q) * 1000.0;
    let each: Vec<String> = (frames.iter().zip(at))
        .map(|(t, at)| format!("{:.1}@{at:.1}s", t * 1e3))
        .collect();
    Some(format!(
        "{} frames: frame time median {:.1} ms, max {:.1} ms; app work median {:.1} ms, max {:.1} ms; each (ms@start): {}",
        frames.len(),
        ms(frames, 0.5),
        ms(frames, 1.0),
        ms(work, 0.5),
        ms(work, 1.0),
        each.join(" "),
    ))
}

/// The `--frame-stats` line of the frames while running: redraws per second, the intervals'
/// and the work's percentiles, and the world's iterations per second.
pub fn summarise(intervals: &[f64], work: &[f64], iterations: u64) -> String {
    if intervals.is_empty() {
        return "no frames while running".into();
    }
    let ms = |v: &[f64], q: f64| percentile(v, q) * 1000.0;
    let total: f64 = intervals.iter().sum();
    format!(
        "{} frames in {:.1} s while running: {:.1} redraws/s; frame interval median {:.1} ms, p95 {:.1} ms, max {:.1} ms; update work median {:.1} ms, p95 {:.1} ms; {} iterations ({:.0}/s)",
        intervals.len(),
        total,
        intervals.len() as f64 / total.max(1e-9),
        ms(intervals, 0.5),
        ms(intervals, 0.95),
        ms(intervals, 1.0),
        ms(work, 0.5),
        ms(work, 0.95),
        iterations,
        iterations as f64 / total.max(1e-9),
    )
}

/// What a frame did, told to the clock at its end.
pub struct FrameWork {
    /// Iterations the world made.
    pub iterations: u64,
    /// Whether the world ran all through the frame.
    pub running: bool,
    /// Whether the view moved: the zoom changed, or the trail layer is being drawn anew at the
    /// view's new scale (the frames a wheel notch costs).
    pub view_moving: bool,
    /// Of the frame's work, the time spent stepping the world.
    pub stepping: Duration,
}

/// Times the frames, and closes the window when the command line said so.
pub struct FrameClock {
    /// The frames' times.
    pub stats: FrameStats,
    /// `--measure-fps` in progress.
    pub measurement: Option<Measurement>,
    started_at: Instant,
    frame_started: Instant,
    /// The interval before the current frame, seconds.
    interval: f64,
    exit_after: Option<f64>,
    screenshot: Option<PathBuf>,
    screenshot_requested: bool,
    print_stats_on_exit: bool,
    /// `--frame-stats`: the run has just passed another `PROGRESS_EVERY` iterations.
    progress: Option<String>,
}

impl FrameClock {
    /// The clock of a new app, with the command line's exit, screenshot and statistics options.
    pub fn new(options: &Options) -> Self {
        let now = Instant::now();
        Self {
            stats: FrameStats::default(),
            measurement: options.measure_fps.map(Measurement::new),
            started_at: now,
            frame_started: now,
            interval: 0.0,
            exit_after: options.exit_after,
            screenshot: options.screenshot.clone(),
            screenshot_requested: false,
            print_stats_on_exit: options.frame_stats,
            progress: None,
        }
    }

    /// A frame begins: the time since the last one began, in seconds (a 60th of a second for
    /// the first).
    pub fn begin(&mut self) -> f64 {
        let now = Instant::now();
        self.frame_started = now;
        let dt = self
            .stats
            .last
            .map_or(1.0 / 60.0, |l| (now - l).as_secs_f64());
        self.stats.last = Some(now);
        if self.stats.intervals.len() >= RECENT {
            self.stats.intervals.pop_front();
        }
        self.stats.intervals.push_back(dt);
        if let Some((work, at)) = self.stats.moving_pending.take() {
            self.stats.moving_frames.push(dt);
            self.stats.moving_work.push(work);
            self.stats.moving_at.push(at);
        }
        self.interval = dt;
        dt
    }

    /// The frame's work is done: counts it, and measures or closes as asked.
    pub fn end(&mut self, ctx: &egui::Context, frame: FrameWork, environment: &str) {
        let work = self.frame_started.elapsed().as_secs_f64();
        if self.stats.work.len() >= RECENT {
            self.stats.work.pop_front();
        }
        self.stats.work.push_back(work);
        if frame.running {
            // Every frame's times only for `--frame-stats`: a day-long session keeps none.
            if self.print_stats_on_exit {
                self.stats.running_intervals.push(self.interval);
                self.stats.running_work.push(work);
            }
            let before = self.stats.iterations_running;
            self.stats.iterations_running += frame.iterations;
            let passed = self.stats.iterations_running / PROGRESS_EVERY;
            if self.print_stats_on_exit && passed > before / PROGRESS_EVERY {
                let t = self.started_at.elapsed().as_secs_f64();
                self.progress = Some(format!(
                    "{} iterations run at {t:.1} s",
                    passed * PROGRESS_EVERY
                ));
            }
        }
        if frame.view_moving && self.print_stats_on_exit {
            let at = (self.frame_started - self.started_at).as_secs_f64();
            self.stats.moving_pending = Some((work, at));
        }
        // A gesture's frames as soon as it ends (or every `MOVING_TOLD` frames of a long one),
        // for a script that then closes the app.
        let unreported = self.stats.moving_frames.len() - self.stats.moving_reported;
        if self.print_stats_on_exit
            && (!frame.view_moving || unreported >= MOVING_TOLD)
            && let Some(gesture) = self.stats.unreported_moving()
        {
            eprintln!("frame stats: the view moved, {gesture}");
        }
        self.measure(ctx, &frame, work, environment);
        self.exit_when_due(ctx);
    }

    /// `--frame-stats`: "2000000 iterations run at 95.1 s", once each time the run passes
    /// another 250,000 (for a script waiting for a long run, `scripts/measure_zoom.sh`).
    pub fn take_progress(&mut self) -> Option<String> {
        self.progress.take()
    }

    /// The app's work in the last frame, milliseconds.
    pub fn last_work_ms(&self) -> f64 {
        self.stats.work.back().copied().unwrap_or(0.0) * 1000.0
    }

    /// `--measure-fps`: counts frames after the warm-up, then prints the report and closes.
    fn measure(&mut self, ctx: &egui::Context, frame: &FrameWork, work: f64, environment: &str) {
        let Some(m) = &mut self.measurement else {
            return;
        };
        ctx.request_repaint();
        if m.done {
            return;
        }
        let t = self.started_at.elapsed().as_secs_f64();
        if frame.running && t > MEASURE_WARMUP {
            let stepping = frame.stepping.as_secs_f64();
            m.record(self.interval, work, stepping, frame.iterations);
        }
        if t > MEASURE_WARMUP + m.seconds {
            m.done = true;
            let window = ctx.content_rect().size();
            println!("{}", m.report(window, environment));
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// `--exit-after`: closes the window once the time is up, with `--screenshot` saving it
    /// first.
    fn exit_when_due(&mut self, ctx: &egui::Context) {
        let Some(t) = self.exit_after else {
            return;
        };
        if self.started_at.elapsed().as_secs_f64() > t {
            match self.screenshot.clone() {
                Some(path) if !self.screenshot_requested => {
                    self.screenshot_requested = true;
                    save_and_close(ctx, path);
                }
                Some(_) => {}
                None => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            }
        }
        ctx.request_repaint();
    }

    /// `--frame-stats`: what the frames were like, printed when the window closes.
    pub fn print_on_exit(&self, trails: &str) {
        if self.print_stats_on_exit {
            eprintln!("frame stats: {}", self.stats.summary());
            eprintln!("trails: {trails}");
            if let Some(moving) = self.stats.moving_summary() {
                eprintln!("zoom frames (zoom changed, or the trail layer redrawn): {moving}");
            }
            eprintln!(
                "last {} frames: {:.1} redraws/s",
                self.stats.intervals.len(),
                self.stats.fps()
            );
        }
    }
}

/// Asks for a screenshot of the window, saves it at `path` and closes the window.
fn save_and_close(ctx: &egui::Context, path: PathBuf) {
    let window = ctx.clone();
    ctx.request_screenshot(move |image| {
        if let Err(e) = save_png(&image, &path) {
            eprintln!("error: {e}");
        } else {
            eprintln!("screenshot saved to {}", path.display());
        }
        window.send_viewport_cmd(egui::ViewportCommand::Close);
        window.request_repaint();
    });
}

/// Writes a screenshot as PNG.
pub fn save_png(image: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = image.size;
    let data: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let size = tiny_skia::IntSize::from_wh(w as u32, h as u32).ok_or("empty screenshot")?;
    let pixmap = tiny_skia::Pixmap::from_vec(data, size).ok_or("bad screenshot size")?;
    let png = pixmap.encode_png().map_err(|e| e.to_string())?;
    std::fs::write(path, png).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn work(view_moving: bool) -> FrameWork {
        FrameWork {
            iterations: 0,
            running: true,
            view_moving,
            stepping: Duration::ZERO,
        }
    }

    fn frame_stats() -> Options {
        Options {
            frame_stats: true,
            ..Options::default()
        }
    }

    #[test]
    fn without_frame_stats_no_frame_is_kept() {
        let ctx = egui::Context::default();
        let mut clock = FrameClock::new(&Options::default());
        for moving in [false, true, true, false] {
            clock.begin();
            clock.end(&ctx, work(moving), "test");
        }
        clock.begin();
        assert!(clock.stats.running_intervals.is_empty());
        assert!(clock.stats.running_work.is_empty());
        assert!(clock.stats.moving_frames.is_empty());
        // The recent intervals behind the fps figure are kept all the same.
        assert_eq!(clock.stats.intervals.len(), 5);
    }

    #[test]
    fn a_frame_of_the_view_moving_is_timed_to_the_next_frames_start() {
        let ctx = egui::Context::default();
        let mut clock = FrameClock::new(&frame_stats());
        // One gesture of three frames, still going (a gesture that ends is told at once).
        for moving in [false, true, true, true] {
            clock.begin();
            clock.end(&ctx, work(moving), "test");
        }
        // The last moving frame's time is known only when another frame begins.
        assert_eq!(clock.stats.moving_frames.len(), 2);
        clock.begin();
        assert_eq!(clock.stats.moving_frames.len(), 3);
        assert_eq!(clock.stats.moving_work.len(), 3);
        assert!(
            clock
                .stats
                .unreported_moving()
                .unwrap()
                .starts_with("3 frames")
        );
        assert_eq!(clock.stats.unreported_moving(), None, "told once");
    }

    #[test]
    fn the_zoom_frames_are_listed_one_by_one() {
        assert_eq!(summarise_moving(&[], &[], &[]), None);
        let frames = [0.020, 0.030, 0.061];
        let line = summarise_moving(&frames, &[0.002, 0.004, 0.009], &[95.0, 95.02, 95.4]);
        assert_eq!(
            line.unwrap(),
            "3 frames: frame time median 30.0 ms, max 61.0 ms; app work median 4.0 ms, max 9.0 ms; each (ms@start): 20.0@95.0s 30.0@95.0s 61.0@95.4s"
        );
    }
}
