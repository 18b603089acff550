//! `sinar validate ENV [--json]`

use sinar_world::palette::name_of_hue;
use sinar_world::{ObjectClass, Shape, World};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Environment file (TOML).
    pub env: PathBuf,
    /// Print the resolved world as JSON (objects as world-coordinate polygons or discs).
    #[arg(long)]
    pub json: bool,
}

fn shape_json(shape: &Shape) -> serde_json::Value {
    match shape {
        Shape::Polygon { vertices } => serde_json::json!({
            "kind": "polygon",
            "vertices": vertices.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
        }),
        Shape::Disc { centre, radius } => serde_json::json!({
            "kind": "disc",
            "centre": [centre.x, centre.y],
            "radius": radius,
        }),
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let env = super::load_environment(&args.env)?;
    // Every start pose must also be usable on its own by the world.
    for s in env.start_poses() {
        World::new(&env, &[s.pose()], 0)
            .map_err(|e| anyhow::anyhow!("{}: start pose {:?}: {e}", args.env.display(), s.name))?;
    }
    let targets = env
        .objects()
        .iter()
        .filter(|o| o.class == ObjectClass::Attractive)
        .count();
    if !args.json {
        let [w, h] = env.size();
        writeln!(
            std::io::stdout(),
            "{}: ok: {:?}, {w} x {h}, {} ({}), {} ({})",
            args.env.display(),
            env.name(),
            super::count(env.objects().len(), "object"),
            super::count(targets, "target"),
            super::count(env.start_poses().len(), "start pose"),
            env.start_poses()
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        return Ok(());
    }
    let objects: Vec<serde_json::Value> = env
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let hue = o.hue();
            serde_json::json!({
                "index": i,
                "name": o.name,
                "class": o.class,
                "hue": hue,
                "colour": name_of_hue(hue),
                "touches_to_capture": o.touches_to_capture,
                "motion": o.motion,
                "shape": shape_json(&o.shape.to_shape()),
            })
        })
        .collect();
    let walls: Vec<serde_json::Value> = env
        .wall_shapes()
        .iter()
        .zip(sinar_world::WALL_NAMES)
        .map(|(s, name)| serde_json::json!({ "name": name, "class": "repulsive", "hue": 240.0, "shape": shape_json(s) }))
        .collect();
    let out = serde_json::json!({
        "source": args.env.display().to_string(),
        "name": env.name(),
        "description": env.description(),
        "size": env.size(),
        "walls": walls,
        "objects": objects,
        "robot": env.robot_params(),
        "sensor_angles_deg": env.robot_params().sensor_angles_deg(),
        "start": env.start_poses(),
    });
    writeln!(std::io::stdout(), "{}", serde_json::to_string_pretty(&out)?)?;
    Ok(())
}
