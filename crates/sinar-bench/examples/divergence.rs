//! What a hundred controllers stepped in turn cost beyond their instructions (docs/performance.md,
//! "Why 100 robots cost the controller more"): `divergence [mode] [iterations] [robots]`.
//!
//! Records the frames of every robot of a `robots`-robot loop in `diverse` (100 robots, 600
//! iterations by default), then steps fresh `full` controllers on them, all in turn as the loop
//! does, in three ways:
//! - `divergent`: controller i (the loop's seed) on robot i's frames, as in the real loop: every
//!   controller has its own state, so its own branch outcomes and its own scattered reads;
//! - `identical`: every controller with the same seed on robot 0's frames: the same memory
//!   footprint and the same number of controllers, but every one takes the same branches;
//! - `one`: a single controller on robot 0's frames, as many steps (the one-robot case).
//!
//! Each is timed five times, alternating, and the least time per controller step printed.
//! `divergence none` only records, for subtracting the setup from instruction counts
//! (`valgrind --tool=callgrind`).

use conar::{Conar, ConarParams, Variant};
use sensorimotor::{Controller, SensorFrame};
use sinar_bench::{load_env, loop_setup, run_loop};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let only = args.get(1).filter(|a| a.parse::<usize>().is_err()).cloned();
    let numbers: Vec<usize> = args.iter().skip(1).filter_map(|a| a.parse().ok()).collect();
    let iterations = numbers.first().copied().unwrap_or(600);
    let robots = numbers.get(1).copied().unwrap_or(100);
    let frames = record(robots, iterations);
    let modes: &[&str] = match only.as_deref() {
        Some("none") => return,
        Some(mode) => &[mode][..],
        None => &["divergent", "identical", "one"],
    };
    let mut best = vec![f64::INFINITY; modes.len()];
    for _ in 0..5 {
        for (mode, best) in modes.iter().zip(&mut best) {
            *best = best.min(time_per_step(mode, &frames));
        }
    }
    for (mode, ns) in modes.iter().zip(&best) {
        println!("{mode:>9}: {ns:6.0} ns per controller step");
    }
}

/// `frames[robot][iteration]` of the loop `sinar bench` times.
fn record(robots: usize, iterations: usize) -> Vec<Vec<SensorFrame>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let env = load_env(&dir, "diverse").expect("the bundled diverse environment");
    let mut session = loop_setup(&env, robots);
    let mut frames = vec![Vec::with_capacity(iterations); robots];
    for _ in 0..iterations {
        for (robot, frames) in frames.iter_mut().enumerate() {
            frames.push(session.world().frames()[robot].clone());
        }
        run_loop(&mut session, 1);
    }
    frames
}

fn controller(seed: u64) -> Conar {
    Conar::new(ConarParams::for_variant(Variant::Full), seed).expect("the thesis's parameters")
}

/// Nanoseconds per controller step of one round of `mode`.
fn time_per_step(mode: &str, frames: &[Vec<SensorFrame>]) -> f64 {
    let (robots, iterations) = (frames.len(), frames[0].len());
    // (controllers, which robot's frames each reads, rounds over the frames)
    let (mut brains, source, rounds): (Vec<Conar>, fn(usize) -> usize, usize) = match mode {
        "divergent" => (
            (0..robots).map(|i| controller(100 + i as u64)).collect(),
            |i| i,
            1,
        ),
        "identical" => ((0..robots).map(|_| controller(100)).collect(), |_| 0, 1),
        "one" => (vec![controller(100)], |_| 0, robots),
        _ => panic!("modes: divergent, identical, one, none"),
    };
    let streams: Vec<&[SensorFrame]> = (0..brains.len()).map(|i| &frames[source(i)][..]).collect();
    let mut sink = 0.0;
    let start = Instant::now();
    for _ in 0..rounds {
        for step in 0..iterations {
            for (brain, stream) in brains.iter_mut().zip(&streams) {
                sink += brain.step(&stream[step]).direction_deg;
            }
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    std::hint::black_box(sink);
    elapsed / (robots * iterations) as f64 * 1e9
}
