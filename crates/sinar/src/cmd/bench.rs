//! `sinar bench`: how fast the world and the controller run on this machine (docs/performance.md).
//! The measuring code lives in the `sinar-bench` crate; this is the command line around it.

use anyhow::{Context, Result, anyhow};
use sinar_bench::{Budget, table};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A few thousand iterations per figure, so CI can check the command quickly (the numbers
    /// then mean little).
    #[arg(long)]
    pub smoke: bool,
    /// Also write the figures as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Where `simple.toml`, `diverse.toml` and `maze.toml` are (default: the bundled folder).
    #[arg(long)]
    pub environments: Option<PathBuf>,
    /// Also measure the scaling curves (edges, rays, robots) of docs/performance.md.
    #[arg(long)]
    pub scaling: bool,
}

pub fn run(args: Args) -> Result<()> {
    let dir = args
        .environments
        .clone()
        .unwrap_or_else(super::run::default_environments);
    let budget = if args.smoke {
        Budget::smoke()
    } else {
        Budget::full()
    };
    let report = sinar_bench::run(&dir, budget, args.smoke).map_err(|e| anyhow!(e))?;
    write!(std::io::stdout(), "{}", table(&report))?;
    let scaling = if args.scaling {
        let iterations = if args.smoke { 500 } else { 50_000 };
        let s = sinar_bench::scaling(&dir, iterations, budget.repeats).map_err(|e| anyhow!(e))?;
        for (name, curve) in [
            ("edges", &s.edges),
            ("rays", &s.rays),
            ("robots", &s.robots),
        ] {
            let points: Vec<String> = curve
                .iter()
                .map(|p| format!("{}: {:.0} ns", p.x, p.ns_per_robot_iteration))
                .collect();
            writeln!(
                std::io::stdout(),
                "scaling by {name}: {}",
                points.join(", ")
            )?;
        }
        Some(s)
    } else {
        None
    };
    if let Some(path) = &args.json {
        let mut value = serde_json::to_value(&report)?;
        if let Some(s) = scaling {
            value["scaling"] = serde_json::to_value(s)?;
        }
        std::fs::write(path, serde_json::to_string_pretty(&value)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}
