//! Draws rooms of every bundled family, prints each family's acceptance rate and time per room,
//! and writes a contact sheet per family: `cargo run --release -p sinar-rooms --example sheets
//! -- OUT_DIR [COUNT] [SEED]` (the sheets of docs/rooms/ are `docs/rooms 12 1`).

use sinar_rooms::{Family, contact_sheet};
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "rooms-sheets".into()));
    let count: usize = args.next().map_or(Ok(12), |s| s.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |s| s.parse())?;
    for name in Family::names() {
        let family = Family::bundled(name).ok_or("bundled family")?;
        let t = Instant::now();
        let rooms = (0..count)
            .map(|i| family.generate(seed, i))
            .collect::<Result<Vec<_>, _>>()?;
        let per_room = t.elapsed().as_secs_f64() / count as f64;
        let draws: usize = rooms.iter().map(|r| r.attempts).sum();
        println!(
            "{name:9} {count} rooms, {draws} draws, acceptance {:.0}%, {:.1} ms per room",
            100.0 * count as f64 / draws as f64,
            per_room * 1e3
        );
        contact_sheet(&rooms, 4, &dir.join(format!("{name}-sheet.png")))?;
    }
    Ok(())
}
