#![allow(dead_code)]

use sinar_world::{Environment, Pose};
use std::path::PathBuf;

pub fn environments_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../environments")
}

pub fn bundled() -> Vec<(String, Environment)> {
    let mut out = Vec::new();
    let mut paths: Vec<_> = std::fs::read_dir(environments_dir())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    for p in paths {
        let env = Environment::load(&p).unwrap_or_else(|e| panic!("{e}"));
        out.push((p.file_stem().unwrap().to_string_lossy().into_owned(), env));
    }
    out
}

pub fn load(name: &str) -> Environment {
    Environment::load(environments_dir().join(format!("{name}.toml"))).unwrap()
}

pub fn all_start_poses(env: &Environment) -> Vec<Pose> {
    env.start_poses().iter().map(|s| s.pose()).collect()
}

#[path = "../../src/test_rng.rs"]
mod test_rng;
#[allow(unused_imports)] // Not every test binary draws numbers.
pub use test_rng::Xs;
