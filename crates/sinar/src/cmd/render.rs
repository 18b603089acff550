//! `sinar render ENV -o out.png`

use anyhow::Context;
use sinar_render::{RenderOptions, render_environment};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Environment file (TOML).
    pub env: PathBuf,
    /// Output PNG.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels per world unit.
    #[arg(long, default_value_t = 3.0)]
    pub scale: f64,
    /// Leave out the robots at the start poses.
    #[arg(long)]
    pub no_robots: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let env = super::load_environment(&args.env)?;
    let options = RenderOptions {
        pixels_per_unit: args.scale,
        ..RenderOptions::default()
    };
    let scene = if args.no_robots {
        let mut scene = sinar_render::Scene::for_environment(&env, options)?;
        scene.draw_environment(&env);
        scene
    } else {
        render_environment(&env, options)?
    };
    if let Some(dir) = args.output.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    // The error names the file already.
    scene.save_png(&args.output)?;
    writeln!(std::io::stdout(), "wrote {}", args.output.display())?;
    Ok(())
}
