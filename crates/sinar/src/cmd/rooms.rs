//! `sinar rooms FAMILY --count N --seed S -o DIR [--family-file F.toml] [--sheet PNG]`: draws
//! rooms of one family (the ranges one lost figure's description allows, `rooms/FAMILY.toml`),
//! writes each as an environment file and a contact sheet of them all.

use anyhow::Context;
use sinar_rooms::{Family, contact_sheet, write_rooms};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Family: rich, corridor, simple, maze, dynamic or multi (the bundled ranges), or the name
    /// to give the rooms of --family-file.
    pub family: String,
    /// How many rooms (indices 0..N).
    #[arg(long, default_value_t = 10)]
    pub count: usize,
    /// Seed: with the family and the index it fixes each room, byte for byte.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output directory for the rooms' files (NAME.toml, e.g. rich-s1-007.toml).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Family file to read the ranges from instead of the bundled one.
    #[arg(long)]
    pub family_file: Option<PathBuf>,
    /// Contact sheet PNG (default DIR/sheet.png).
    #[arg(long)]
    pub sheet: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let family = match &args.family_file {
        Some(path) => {
            let f = Family::load(path)?;
            if f.name() != args.family {
                anyhow::bail!(
                    "{} holds the family {:?}, not {:?}",
                    path.display(),
                    f.name(),
                    args.family
                );
            }
            f
        }
        None => Family::bundled(&args.family).with_context(|| {
            format!(
                "unknown family {:?}: use one of {}",
                args.family,
                Family::names().join(", ")
            )
        })?,
    };
    let paths = write_rooms(&family, args.seed, args.count, &args.output)?;
    let rooms = (0..args.count)
        .map(|i| family.generate(args.seed, i))
        .collect::<Result<Vec<_>, _>>()?;
    let sheet = args.sheet.unwrap_or_else(|| args.output.join("sheet.png"));
    contact_sheet(&rooms, 4, &sheet)?;
    let mut out = std::io::stdout();
    for p in &paths {
        writeln!(out, "{}", p.display())?;
    }
    writeln!(out, "{}", sheet.display())?;
    Ok(())
}
