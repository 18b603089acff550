//! The scaling curves of docs/performance.md alone (`sinar bench --scaling` also runs them).

use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments");
    let s = sinar_bench::scaling(&dir, 30_000, 3).unwrap();
    println!("{}", serde_json::to_string_pretty(&s).unwrap());
}
