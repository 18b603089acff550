//! `sinar sense ENV --pose X,Y,THETA_DEG [--robot N] [--seed S] [--no-noise] [--json]`

use anyhow::{Context, bail};
use sinar_world::{ObjectRef, Pose, World};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Environment file (TOML).
    pub env: PathBuf,
    /// Pose as X,Y,HEADING_DEG (world coordinates, heading counter-clockwise from +x).
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    pub pose: Option<Pose>,
    /// Use start pose N of the file (by index) when --pose is absent.
    #[arg(long, default_value_t = 0)]
    pub robot: usize,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Exact readings: no distance noise.
    #[arg(long)]
    pub no_noise: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn parse_pose(text: &str) -> Result<Pose, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected X,Y,THETA_DEG, got {text:?}"));
    }
    let mut v = [0.0; 3];
    for (slot, part) in v.iter_mut().zip(&parts) {
        *slot = part
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("{part:?} is not a finite number"))?;
    }
    Ok(Pose::new(v[0], v[1], v[2]))
}

fn describe(env: &sinar_world::Environment, what: ObjectRef) -> String {
    match what {
        ObjectRef::Object(i) => match env.objects().get(i).and_then(|o| o.name.as_deref()) {
            Some(name) => format!("object[{i}] ({name})"),
            None => format!("object[{i}]"),
        },
        other => other.to_string(),
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut env = super::load_environment(&args.env)?;
    if args.no_noise {
        env.robot_params_mut().noise_sigma = 0.0;
    }
    let pose = match args.pose {
        Some(p) => p,
        None => match env.start_poses().get(args.robot) {
            Some(s) => s.pose(),
            None => bail!(
                "{} has {}; there is no start pose {}",
                args.env.display(),
                super::count(env.start_poses().len(), "start pose"),
                args.robot
            ),
        },
    };
    let mut world = World::new(&env, &[pose], args.seed)
        .with_context(|| format!("cannot place the robot in {}", args.env.display()))?;
    world.observe();
    let report = world.ray_report(0)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        let rays: Vec<serde_json::Value> = report
            .iter()
            .map(|r| {
                serde_json::json!({
                    "index": r.index,
                    "angle_deg": r.angle_deg,
                    "world_angle_deg": r.world_angle_deg,
                    "range": r.range,
                    "object": r.object.map(|o| describe(&env, o)),
                    "hue": r.hue,
                    "distance": r.distance_reading,
                    "colour": r.colour_reading,
                })
            })
            .collect();
        let json = serde_json::json!({
            "environment": args.env.display().to_string(),
            "pose": pose,
            "seed": args.seed,
            "noise_sigma": env.robot_params().noise_sigma,
            "radius": env.robot_params().radius,
            "range": env.robot_params().range,
            "rays": rays,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    } else {
        writeln!(
            out,
            "{} at ({}, {}) heading {}°, noise sigma {}, seed {}",
            env.name(),
            pose.x,
            pose.y,
            pose.heading_deg,
            env.robot_params().noise_sigma,
            args.seed
        )?;
        writeln!(
            out,
            "{:>4} {:>8} {:>10} {:>8} {:>7}  hit",
            "ray", "angle", "range", "dist", "colour"
        )?;
        for r in &report {
            writeln!(
                out,
                "{:>4} {:>8.2} {:>10} {:>8.4} {:>7.4}  {}",
                r.index,
                r.angle_deg,
                r.range.map_or("none".to_string(), |d| format!("{d:.4}")),
                r.distance_reading,
                r.colour_reading,
                r.object.map_or("-".to_string(), |o| describe(&env, o)),
            )?;
        }
    }
    Ok(())
}
