//! Quick rates in `diverse` (median of 5): world-only, controller-only (full), whole loop with
//! 1 and 100 robots. `cargo run --release -p sinar-bench --example rates`.

use conar::Variant;
use sinar_bench::{controller_only, load_env, record_frames, whole_loop, world_only};
use std::path::PathBuf;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let env = load_env(&dir, "diverse").unwrap();
    let frames = record_frames(&env, 20_000);
    let m = |f: &dyn Fn() -> f64| median((0..5).map(|_| f()).collect());
    println!(
        "world-only it/s:        {:.0}",
        m(&|| world_only(&env, 50_000))
    );
    println!(
        "controller (full) it/s: {:.0}",
        m(&|| controller_only(Variant::Full, &frames, 50_000))
    );
    println!(
        "loop x1 robot-it/s:     {:.0}",
        m(&|| whole_loop(&env, 1, 50_000))
    );
    println!(
        "loop x100 robot-it/s:   {:.0}",
        m(&|| whole_loop(&env, 100, 50_000))
    );
}
