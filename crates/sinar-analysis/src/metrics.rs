//! Run events and the thesis's metrics (docs/experiments.md, "How metrics are counted").
//!
//! A [`sinar_session::Session`] turns what the world and the controllers report into
//! [`RunEvent`]s; this module writes and reads them (`events.csv`), writes trajectories
//! (`trajectory.csv`) and counts, per phase, exactly what the thesis's tables count.
//!
//! Iterations are numbered over the whole run, 1-based and across phases: a run of a
//! 150,000-iteration training phase and a test phase numbers the test's iterations
//! 150,001..=300,000. A [`PhaseSpan`] says which iterations belong to which phase.

use serde::{Deserialize, Serialize};
use sinar_script::{MetricConfig, PhaseSpan};
use sinar_session::{EventKind, RunEvent};
use std::collections::BTreeMap;
use std::io::{self, BufRead, Write};

/// Header of `events.csv`.
pub const EVENTS_HEADER: &str = "iteration,robot,kind,x,y";

/// Why `events.csv` could not be read.
#[derive(Debug, thiserror::Error)]
pub enum EventsError {
    /// The file could not be read.
    #[error("{source_name}: {source}")]
    Io {
        /// The file or stream read.
        source_name: String,
        /// The error of the read.
        #[source]
        source: io::Error,
    },
    /// A line is not the header or an event of `events.csv`.
    #[error("{source_name}:{line}: {message}")]
    Parse {
        /// The file or stream read.
        source_name: String,
        /// The line, from 1.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
}

/// Writes `events.csv`. Positions get 3 decimals (a thousandth of a distance unit, far below the
/// robot's radius of 3), which keeps the files small and byte-identical across platforms.
pub fn write_events_csv<W: Write>(mut out: W, events: &[RunEvent]) -> io::Result<()> {
    writeln!(out, "{EVENTS_HEADER}")?;
    for e in events {
        writeln!(
            out,
            "{},{},{},{:.3},{:.3}",
            e.iteration, e.robot, e.kind, e.x, e.y
        )?;
    }
    out.flush()
}

/// Reads `events.csv`; `source_name` (usually the path) is used in error messages.
pub fn read_events_csv<R: BufRead>(
    input: R,
    source_name: &str,
) -> Result<Vec<RunEvent>, EventsError> {
    let parse_error = |line: usize, message: String| EventsError::Parse {
        source_name: source_name.to_string(),
        line,
        message,
    };
    let mut events = Vec::new();
    for (index, line) in input.lines().enumerate() {
        let line_number = index + 1;
        let line = line.map_err(|source| EventsError::Io {
            source_name: source_name.to_string(),
            source,
        })?;
        let line = line.trim_end_matches('\r');
        if line_number == 1 {
            if line.trim() != EVENTS_HEADER {
                return Err(parse_error(
                    1,
                    format!("expected header `{EVENTS_HEADER}`, found `{line}`"),
                ));
            }
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 5 {
            return Err(parse_error(
                line_number,
                format!("expected 5 fields, found {}", fields.len()),
            ));
        }
        let number = |i: usize, name: &str| -> Result<f64, EventsError> {
            fields[i].parse::<f64>().map_err(|_| {
                parse_error(
                    line_number,
                    format!("field `{name}`: `{}` is not a number", fields[i]),
                )
            })
        };
        events.push(RunEvent {
            iteration: fields[0].parse().map_err(|_| {
                parse_error(
                    line_number,
                    format!("field `iteration`: `{}` is not a whole number", fields[0]),
                )
            })?,
            robot: fields[1].parse().map_err(|_| {
                parse_error(
                    line_number,
                    format!("field `robot`: `{}` is not a whole number", fields[1]),
                )
            })?,
            kind: fields[2]
                .parse()
                .map_err(|m: String| parse_error(line_number, format!("field `kind`: {m}")))?,
            x: number(3, "x")?,
            y: number(4, "y")?,
        });
    }
    Ok(events)
}

/// Writes `events.csv` at `path` atomically.
pub fn write_events_file(path: &std::path::Path, events: &[RunEvent]) -> io::Result<()> {
    let mut file = atomic_file::AtomicFile::create(path)?;
    write_events_csv(&mut file, events)?;
    file.commit()
}

/// Reads `events.csv` at `path`.
pub fn read_events_file(path: &std::path::Path) -> Result<Vec<RunEvent>, EventsError> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| EventsError::Io {
        source_name: name.clone(),
        source,
    })?;
    read_events_csv(io::BufReader::new(file), &name)
}

/// Header of `trajectory.csv`.
pub const TRAJECTORY_HEADER: &str = "iteration,robot,x,y,heading_deg";

/// Streams `trajectory.csv`, keeping every `stride`-th iteration (and iteration 0, the start).
#[derive(Debug)]
pub struct TrajectoryWriter<W: Write> {
    out: W,
    stride: u64,
}

impl<W: Write> TrajectoryWriter<W> {
    /// Writes the header. A stride of 0 is treated as 1.
    pub fn new(mut out: W, stride: u64) -> io::Result<Self> {
        writeln!(out, "{TRAJECTORY_HEADER}")?;
        Ok(Self {
            out,
            stride: stride.max(1),
        })
    }

    /// Whether `iteration` is kept.
    pub fn keeps(&self, iteration: u64) -> bool {
        iteration.is_multiple_of(self.stride)
    }

    /// Records one robot's pose; iterations the stride skips are ignored.
    pub fn record(
        &mut self,
        iteration: u64,
        robot: usize,
        x: f64,
        y: f64,
        heading_deg: f64,
    ) -> io::Result<()> {
        if self.keeps(iteration) {
            writeln!(
                self.out,
                "{iteration},{robot},{x:.3},{y:.3},{heading_deg:.2}"
            )?;
        }
        Ok(())
    }

    /// Flushes and hands back the writer (e.g. an [`atomic_file::AtomicFile`] to commit).
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// What the thesis's tables count, for one robot or summed over robots, in one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Iterations with a repulsive or rear contact ("No. Collisions").
    pub collisions: u64,
    /// Runs of collision iterations less than `episode_gap` apart, each counted once.
    pub collision_episodes: u64,
    /// Of the collisions, those behind the robot.
    pub rear_contacts: u64,
    /// Touches of targets (Tables 5.1/5.2's "captures*").
    pub attractive_contacts: u64,
    /// Targets removed after enough touches.
    pub captures: u64,
    /// Monotonies the controllers detected.
    pub monotonies: u64,
    /// Collisions in the final `tail_fraction` of the phase.
    pub tail_collisions: u64,
    /// Captures in the final `tail_fraction` of the phase.
    pub tail_captures: u64,
}

impl Counts {
    /// No collision in the final part of the phase: the thesis's "the blue curve stabilizes"
    /// (ch. 4.7), made a count.
    pub fn collisions_stabilised(&self) -> bool {
        self.tail_collisions == 0
    }

    /// At least one capture in the final part of the phase: "the yellow curve goes up" (ch. 4.7).
    pub fn captures_continued(&self) -> bool {
        self.tail_captures > 0
    }

    fn add(&mut self, other: &Counts) {
        self.collisions += other.collisions;
        self.collision_episodes += other.collision_episodes;
        self.rear_contacts += other.rear_contacts;
        self.attractive_contacts += other.attractive_contacts;
        self.captures += other.captures;
        self.monotonies += other.monotonies;
        self.tail_collisions += other.tail_collisions;
        self.tail_captures += other.tail_captures;
    }
}

/// Counts of one phase of one run: the total over its robots and each robot's own.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseMetrics {
    /// The phase's name.
    pub phase: String,
    /// The phase's first iteration, counted run-wide from 1.
    pub first_iteration: u64,
    /// The phase's last iteration (inclusive).
    pub last_iteration: u64,
    /// Summed over robots (Tables 6.6/6.7 report totals).
    pub total: Counts,
    /// Indexed by robot; robots without any event still get a (zero) entry up to `robots`.
    pub per_robot: Vec<Counts>,
    /// No robot collided in the phase's final `tail_fraction`.
    pub collisions_stabilised: bool,
    /// Some target was captured in the phase's final `tail_fraction`.
    pub captures_continued: bool,
    /// The controllers' run diagnostics over the phase, by name (in-process CONAR only; see
    /// `probe::phase_diagnostics` and docs/experiments.md).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub diagnostics: BTreeMap<String, f64>,
}

impl PhaseMetrics {
    /// Counts the events of `span` for robots `0..robots` (more if events name higher robots).
    ///
    /// Collisions are counted per robot per iteration: two collision events of one robot in the
    /// same iteration (which the world should not produce) count once. Other kinds count every
    /// event. The run's stabilisation flags look at the totals: in a multi-robot phase,
    /// "stabilised" means no robot collided in the tail.
    pub fn from_events(
        events: &[RunEvent],
        span: &PhaseSpan,
        robots: usize,
        config: &MetricConfig,
    ) -> Self {
        let tail_start = span.tail_start(config.tail_fraction);
        let mut collision_iterations: BTreeMap<usize, Vec<(u64, EventKind)>> = BTreeMap::new();
        let robot_count = events
            .iter()
            .filter(|e| span.contains(e.iteration))
            .map(|e| e.robot + 1)
            .max()
            .unwrap_or(0)
            .max(robots);
        let mut per_robot = vec![Counts::default(); robot_count];
        for e in events.iter().filter(|e| span.contains(e.iteration)) {
            let counts = &mut per_robot[e.robot];
            let in_tail = e.iteration >= tail_start;
            match e.kind {
                EventKind::Repulsive | EventKind::Rear => {
                    collision_iterations
                        .entry(e.robot)
                        .or_default()
                        .push((e.iteration, e.kind));
                }
                EventKind::Attractive => counts.attractive_contacts += 1,
                EventKind::Capture => {
                    counts.captures += 1;
                    counts.tail_captures += u64::from(in_tail);
                }
                EventKind::Monotony => counts.monotonies += 1,
            }
        }
        for (robot, mut hits) in collision_iterations {
            // Sort by iteration, rear after repulsive, and keep one collision per iteration.
            hits.sort();
            hits.dedup_by_key(|h| h.0);
            let counts = &mut per_robot[robot];
            let mut previous: Option<u64> = None;
            for (iteration, kind) in hits {
                counts.collisions += 1;
                counts.rear_contacts += u64::from(kind == EventKind::Rear);
                counts.tail_collisions += u64::from(iteration >= tail_start);
                if previous.is_none_or(|p| iteration - p >= config.episode_gap) {
                    counts.collision_episodes += 1;
                }
                previous = Some(iteration);
            }
        }
        let mut total = Counts::default();
        for c in &per_robot {
            total.add(c);
        }
        Self {
            phase: span.name.clone(),
            first_iteration: span.first,
            last_iteration: span.last,
            collisions_stabilised: total.collisions_stabilised(),
            captures_continued: total.captures_continued(),
            total,
            per_robot,
            diagnostics: BTreeMap::new(),
        }
    }
}

/// Counts every phase of a run.
pub fn run_metrics(
    events: &[RunEvent],
    spans: &[PhaseSpan],
    robots: usize,
    config: &MetricConfig,
) -> Vec<PhaseMetrics> {
    spans
        .iter()
        .map(|span| PhaseMetrics::from_events(events, span, robots, config))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(iteration: u64, robot: usize, kind: EventKind) -> RunEvent {
        RunEvent {
            iteration,
            robot,
            kind,
            x: iteration as f64 / 10.0,
            y: -1.25,
        }
    }

    fn span(first: u64, last: u64) -> PhaseSpan {
        PhaseSpan {
            name: "p".into(),
            first,
            last,
        }
    }

    #[test]
    fn counts_one_phase_by_hand() {
        use EventKind::*;
        // Phase 1..=100, tail = last 20 iterations = 81..=100.
        let events = vec![
            ev(10, 0, Repulsive),
            ev(11, 0, Repulsive),
            ev(13, 0, Rear),      // gap 2 < 4: same episode
            ev(17, 0, Repulsive), // gap 4: new episode
            ev(17, 0, Repulsive), // same iteration: not a second collision
            ev(30, 0, Attractive),
            ev(31, 0, Attractive),
            ev(31, 0, Capture),
            ev(50, 0, Monotony),
            ev(81, 0, Capture), // first tail iteration
            ev(90, 0, Repulsive),
        ];
        let m = PhaseMetrics::from_events(&events, &span(1, 100), 1, &MetricConfig::default());
        let c = m.total;
        assert_eq!(c.collisions, 5);
        assert_eq!(c.collision_episodes, 3);
        assert_eq!(c.rear_contacts, 1);
        assert_eq!(c.attractive_contacts, 2);
        assert_eq!(c.captures, 2);
        assert_eq!(c.monotonies, 1);
        assert_eq!(c.tail_collisions, 1);
        assert_eq!(c.tail_captures, 1);
        assert!(!m.collisions_stabilised);
        assert!(m.captures_continued);
        assert_eq!(m.per_robot, vec![c]);
    }

    #[test]
    fn a_repulsive_and_a_rear_contact_in_one_iteration_are_one_collision() {
        use EventKind::*;
        // The world logs a blocked robot once per iteration, but a sensed and a rear contact
        // of the same iteration must still be one collision, whatever their kinds: counted
        // twice, they would inflate Tables 6.6/6.7. Robot 1's events are listed out of order
        // so that sorting, not the log's order, brings the pair together.
        let events = vec![
            ev(20, 1, Rear),
            ev(10, 0, Repulsive),
            ev(10, 0, Rear),
            ev(20, 1, Repulsive),
            ev(30, 1, Rear),
        ];
        let m = PhaseMetrics::from_events(&events, &span(1, 100), 2, &MetricConfig::default());
        // Robot 0: iteration 10 once; the repulsive contact sorts first and is the one kept,
        // so no rear contact is counted.
        assert_eq!(m.per_robot[0].collisions, 1);
        assert_eq!(m.per_robot[0].rear_contacts, 0);
        assert_eq!(m.per_robot[0].collision_episodes, 1);
        // Robot 1: iterations 20 (repulsive kept) and 30 (rear): two collisions, one rear,
        // two episodes (gap 10 >= 4).
        assert_eq!(m.per_robot[1].collisions, 2);
        assert_eq!(m.per_robot[1].rear_contacts, 1);
        assert_eq!(m.per_robot[1].collision_episodes, 2);
        assert_eq!(m.total.collisions, 3);
        assert_eq!(m.total.rear_contacts, 1);
    }

    #[test]
    fn episode_gap_and_tail_are_parameters() {
        use EventKind::*;
        let events = vec![
            ev(10, 0, Repulsive),
            ev(17, 0, Repulsive),
            ev(60, 0, Capture),
        ];
        let config = MetricConfig {
            episode_gap: 8,
            tail_fraction: 0.5,
        };
        let m = PhaseMetrics::from_events(&events, &span(1, 100), 1, &config);
        assert_eq!(m.total.collision_episodes, 1);
        assert!(m.collisions_stabilised); // tail = 51..=100
        assert!(m.captures_continued);
        let m = PhaseMetrics::from_events(&events, &span(1, 100), 1, &MetricConfig::default());
        assert_eq!(m.total.collision_episodes, 2);
        assert!(!m.captures_continued);
    }

    #[test]
    fn phases_and_robots_are_separated() {
        use EventKind::*;
        let spans = PhaseSpan::sequence([("train", 100), ("test", 50)]);
        assert_eq!(
            spans[0],
            PhaseSpan {
                name: "train".into(),
                ..span(1, 100)
            }
        );
        assert_eq!((spans[1].first, spans[1].last), (101, 150));
        assert_eq!(spans[1].tail_start(0.2), 141);
        let events = vec![
            ev(100, 0, Repulsive),
            ev(101, 0, Repulsive), // test phase: episodes restart per phase
            ev(102, 1, Repulsive), // robot 1: its own episode
            ev(103, 0, Repulsive),
            ev(145, 1, Capture),
        ];
        let m = run_metrics(&events, &spans, 2, &MetricConfig::default());
        assert_eq!(m[0].total.collisions, 1);
        assert_eq!(m[1].total.collisions, 3);
        assert_eq!(m[1].total.collision_episodes, 2);
        assert_eq!(m[1].per_robot[0].collisions, 2);
        assert_eq!(m[1].per_robot[1].captures, 1);
        assert!(m[1].captures_continued);
        assert!(m[1].collisions_stabilised);
        // Robots with no events still appear.
        let m = PhaseMetrics::from_events(&[], &spans[0], 4, &MetricConfig::default());
        assert_eq!(m.per_robot.len(), 4);
        assert!(m.collisions_stabilised && !m.captures_continued);
    }

    #[test]
    fn events_of_robots_beyond_the_count_given_get_their_own_entries() {
        use EventKind::*;
        // `robots` is 1, but the events name robot 2: the phase has robots 0..=2, so three
        // entries (2 + 1), robot 1's all zero. An event outside the span (iteration 101 of
        // 1..=100) names robot 4 and is not counted, nor does it add robots.
        let events = vec![ev(5, 2, Capture), ev(6, 0, Monotony), ev(101, 4, Capture)];
        let m = PhaseMetrics::from_events(&events, &span(1, 100), 1, &MetricConfig::default());
        assert_eq!(m.per_robot.len(), 3);
        assert_eq!(m.per_robot[2].captures, 1);
        assert_eq!(m.per_robot[1], Counts::default());
        assert_eq!(m.per_robot[0].monotonies, 1);
        assert_eq!(m.total.captures, 1);
    }

    #[test]
    fn events_csv_round_trips() {
        let events: Vec<RunEvent> = EventKind::ALL
            .iter()
            .enumerate()
            .map(|(i, &k)| ev(i as u64 * 7 + 1, i % 2, k))
            .collect();
        let mut bytes = Vec::new();
        write_events_csv(&mut bytes, &events).unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.starts_with("iteration,robot,kind,x,y\n1,0,repulsive,0.100,-1.250\n"));
        assert!(text.contains("29,0,rear,2.900,-1.250\n"));
        let back = read_events_csv(bytes.as_slice(), "events.csv").unwrap();
        assert_eq!(back, events);
    }

    #[test]
    fn events_csv_errors_name_line_and_field() {
        let text = "iteration,robot,kind,x,y\n1,0,repulsive,1,2\n2,0,bump,1,2\n";
        let err = read_events_csv(text.as_bytes(), "run/events.csv")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("run/events.csv:3: field `kind`: unknown event kind `bump`"),
            "{err}"
        );
        let err = read_events_csv("iteration,robot,kind,x,y\n1,0,rear,x,2\n".as_bytes(), "e")
            .unwrap_err()
            .to_string();
        assert_eq!(err, "e:2: field `x`: `x` is not a number");
        let err = read_events_csv("a,b\n".as_bytes(), "e")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("e:1: expected header"));
    }

    #[test]
    fn event_files_round_trip_atomically() {
        let dir = crate::test_dir::scratch_dir("events-file");
        let path = dir.join("run-000/events.csv");
        let events = vec![ev(3, 0, EventKind::Rear), ev(4, 1, EventKind::Monotony)];
        write_events_file(&path, &events).unwrap();
        assert_eq!(read_events_file(&path).unwrap(), events);
        assert!(matches!(
            read_events_file(&dir.join("none.csv")),
            Err(EventsError::Io { .. })
        ));
        // A trajectory streamed into an atomic file appears only on commit.
        let traj = dir.join("run-000/trajectory.csv");
        let mut writer =
            TrajectoryWriter::new(atomic_file::AtomicFile::create(&traj).unwrap(), 2).unwrap();
        writer.record(2, 0, 1.0, 1.0, 0.0).unwrap();
        let file = writer.finish().unwrap();
        assert!(!traj.exists());
        file.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&traj).unwrap().lines().count(), 2);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn trajectory_keeps_every_kth_iteration() {
        let mut writer = TrajectoryWriter::new(Vec::new(), 10).unwrap();
        for iteration in 0..=25 {
            writer.record(iteration, 0, 1.0, 2.5, 90.0).unwrap();
        }
        let text = String::from_utf8(writer.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            "iteration,robot,x,y,heading_deg\n0,0,1.000,2.500,90.00\n10,0,1.000,2.500,90.00\n20,0,1.000,2.500,90.00\n"
        );
    }
}
