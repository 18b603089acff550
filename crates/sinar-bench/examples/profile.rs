//! A fixed workload for `valgrind --tool=callgrind` (instruction counts compare before/after
//! without timing noise): `profile [loop|world|controller] [iterations] [robots] [variant]` in
//! `diverse` (the variant of the `controller` workload; `full` by default).

use sensorimotor::Controller;
use sinar_bench::{load_env, loop_setup, run_loop, turning_pattern};
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("loop", |s| s.as_str());
    let n: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5000);
    let robots: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let env = load_env(&dir, "diverse").unwrap();
    let mut session = loop_setup(&env, robots);
    match what {
        "world" => {
            let commands = turning_pattern(1024);
            let world = session.world_mut();
            for i in 0..n as usize {
                world.step(std::slice::from_ref(&commands[i % commands.len()]));
            }
        }
        "controller" => {
            let frames = sinar_bench::record_frames(&env, 2000);
            let variant: conar::Variant = args
                .get(4)
                .map_or(Ok(conar::Variant::Full), |v| v.parse())
                .expect("a variant: original, punishment or full");
            let mut brain = conar::Conar::new(conar::ConarParams::for_variant(variant), 3).unwrap();
            let mut sink = 0.0;
            for i in 0..n as usize {
                sink += brain.step(&frames[i % frames.len()]).direction_deg;
            }
            println!("{sink}");
        }
        _ => run_loop(&mut session, n),
    }
    println!("{:?}", session.world().robots()[0].pose);
}
