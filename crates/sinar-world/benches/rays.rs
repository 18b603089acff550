//! `cargo bench -p sinar-world`: one world step and one ray cast, with divan.

use sinar_world::{Environment, MotorCommand, Pose, World};
use std::path::PathBuf;

fn main() {
    divan::main();
}

fn env(name: &str) -> Environment {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../environments")
        .join(format!("{name}.toml"));
    Environment::load(path).unwrap()
}

/// A fixed turning pattern (a small xorshift, no controller).
fn commands() -> Vec<MotorCommand> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    (0..1024)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            MotorCommand::turn((s >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0)
        })
        .collect()
}

/// One step: 1 robot, 67 noisy rays, motion and contacts.
#[divan::bench(args = ["simple", "diverse", "maze"])]
fn step(bencher: divan::Bencher, name: &str) {
    let env = env(name);
    let mut w = World::new(&env, &[env.start_poses()[0].pose()], 1).unwrap();
    let commands = commands();
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        w.step(std::slice::from_ref(&commands[i % commands.len()]));
    });
}

/// One grid ray cast of range 53 (radius + range) from the start pose, sweeping the angle.
#[divan::bench(args = ["simple", "diverse", "maze"])]
fn cast_ray(bencher: divan::Bencher, name: &str) {
    let env = env(name);
    let p: Pose = env.start_poses()[0].pose();
    let w = World::new(&env, &[p], 1).unwrap();
    let mut a = 0.0f64;
    bencher.bench_local(|| {
        a += 2.7;
        w.cast_ray(p.position(), a, 53.0, Some(0))
    });
}
