//! `cargo bench -p sinar-bench`: the whole loop (world + `full` controller) per environment and
//! robot count, and one world step, with divan.

use conar::{Conar, ConarParams, Variant};
use sinar_bench::{load_env, loop_setup, run_loop, turning_pattern};
use sinar_world::{Environment, World};
use std::path::PathBuf;

fn env(name: &str) -> Environment {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    load_env(&dir, name).unwrap()
}

fn main() {
    divan::main();
}

/// One world step, 1 robot, 67 noisy rays.
#[divan::bench(args = ["simple", "diverse", "maze"])]
fn world_step(bencher: divan::Bencher, name: &str) {
    let env = env(name);
    let mut w = World::new(&env, &[env.start_poses()[0].pose()], 1).unwrap();
    let commands = turning_pattern(1024);
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        w.step(std::slice::from_ref(&commands[i % commands.len()]));
    });
}

/// One controller step on a frame of `diverse`.
#[divan::bench(args = ["original", "punishment", "full"])]
fn controller_step(bencher: divan::Bencher, variant: &str) {
    let variant: Variant = variant.parse().unwrap();
    let frames = sinar_bench::record_frames(&env("diverse"), 4096);
    let mut brain = Conar::new(ConarParams::for_variant(variant), 3).unwrap();
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        sensorimotor::Controller::step(&mut brain, &frames[i % frames.len()])
    });
}

/// One iteration of the whole loop with `robots` robots in `diverse` (divide by the robot count
/// for the cost per robot-iteration).
#[divan::bench(args = [1, 10, 100])]
fn loop_iteration(bencher: divan::Bencher, robots: usize) {
    let mut session = loop_setup(&env("diverse"), robots);
    bencher.bench_local(|| run_loop(&mut session, 1));
}
