//! Rooms drawn from the thesis's text.
//!
//! The thesis's figures are lost: each experiment ran in one room that survives only as a few
//! words (fig. 3.8: "several attractive and repulsive objects distributed over the inner
//! area", "narrow passages"; ch. 6.4: a maze "composed of particular places and passages"...).
//! The hand-drawn rooms of `environments/` are one reading each; a result that holds only there
//! says little. A [`Family`] holds the ranges one figure's description allows (a file of
//! `rooms/`, each range commented with the words it rests on, or marked a guess), and
//! [`Family::generate`] draws rooms from them, each checked valid (it parses as an environment
//! file) and playable ([`check_playable`]: free starts, no trap narrower than the robot, every
//! target reachable from every start).
//!
//! A room depends only on the family file, the seed and the index: a ChaCha8 stream seeded
//! from a fixed mix of the three, from which every draw, rejected or not, is taken in order.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod draw;
mod error;
mod families;
mod playable;
mod room;
mod sheet;
mod spec;

pub use error::RoomsError;
pub use playable::{Gap, Playability, Rules, Unplayable, check_playable, gaps};
pub use room::GeneratedRoom;
pub use sheet::contact_sheet;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use sinar_world::{Environment, ObjectDef, StartPose};
use spec::Spec;
use std::path::{Path, PathBuf};

const BUNDLED: [(&str, &str); 6] = [
    ("rich", include_str!("../../../rooms/rich.toml")),
    ("corridor", include_str!("../../../rooms/corridor.toml")),
    ("simple", include_str!("../../../rooms/simple.toml")),
    ("maze", include_str!("../../../rooms/maze.toml")),
    ("dynamic", include_str!("../../../rooms/dynamic.toml")),
    ("multi", include_str!("../../../rooms/multi.toml")),
];

const NAMES: [&str; 6] = ["rich", "corridor", "simple", "maze", "dynamic", "multi"];

/// The ranges of one figure's rooms, from a family file.
#[derive(Clone, Debug)]
pub struct Family {
    name: String,
    source: String,
    spec: Spec,
}

impl Family {
    /// The bundled family file `rooms/NAME.toml`.
    pub fn bundled(name: &str) -> Option<Family> {
        let (n, text) = BUNDLED.iter().find(|(n, _)| *n == name)?;
        let source = format!("rooms/{n}.toml");
        // The bundled files are tested to parse.
        Family::from_toml_str(text, &source).ok()
    }

    /// The bundled families' names.
    pub fn names() -> &'static [&'static str] {
        &NAMES
    }

    /// A family file from disk.
    pub fn load(path: &Path) -> Result<Family, RoomsError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| RoomsError::Io {
            path: source.clone(),
            message: format!("cannot read the family file: {e}"),
        })?;
        Family::from_toml_str(&text, &source)
    }

    /// A family file's text; `source_name` names it in errors and in the rooms' headers.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Family, RoomsError> {
        let spec = spec::parse(text, source_name)?;
        Ok(Family {
            name: spec.kind().to_string(),
            source: source_name.to_string(),
            spec,
        })
    }

    /// The family's name (its file's `family` key).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the family's ranges come from (`rooms/rich.toml` for a bundled one).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Room `index` of `seed`: drawn again from the same stream until it is valid and
    /// playable, at most `attempts` times (the family file's), then an error naming the last
    /// reason of refusal.
    pub fn generate(&self, seed: u64, index: usize) -> Result<GeneratedRoom, RoomsError> {
        let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(&self.name, seed, index));
        let name = format!("{}-s{seed}-{index:03}", self.name);
        let common = self.spec.common();
        let attempts = common.attempts();
        let mut last = String::new();
        let debug = std::env::var_os("SINAR_ROOMS_DEBUG").is_some();
        for attempt in 1..=attempts {
            if debug && attempt > 1 {
                eprintln!("{name}: draw {} refused: {last}", attempt - 1);
            }
            let drawn = match &self.spec {
                Spec::Rich(s) => families::rich(s, &mut rng),
                Spec::Corridor(s) => families::corridor(s, &mut rng),
                Spec::Simple(s) => families::simple(s, &mut rng),
                Spec::Maze(s) => families::maze(s, &mut rng),
                Spec::Dynamic(s) => families::dynamic(s, &mut rng),
                Spec::Multi(s) => families::multi(s, &mut rng),
            };
            let draft = match drawn {
                Ok(d) => d,
                Err(why) => {
                    last = why;
                    continue;
                }
            };
            let toml = self.write(&name, seed, index, &draft);
            let env = match Environment::from_toml_str(&toml, &format!("{name}.toml")) {
                Ok(env) => env,
                Err(e) => {
                    last = e.to_string();
                    continue;
                }
            };
            let rules = Rules {
                min_passage: common.min_passage(),
                start_clearance: common.start_clearance(),
                ..Rules::for_radius(env.robot_params().radius)
            };
            match check_playable(&env, &rules) {
                Ok(p) => {
                    if let Some((n, max)) = draft.narrow {
                        let have = p.narrow_passages(max);
                        if have < n {
                            last = format!(
                                "{have} narrow passages (gaps of {} to {max}), {n} wanted",
                                rules.min_passage
                            );
                            continue;
                        }
                    }
                    return Ok(GeneratedRoom {
                        name,
                        toml,
                        environment: env,
                        attempts: attempt,
                    });
                }
                Err(e) => last = e.to_string(),
            }
        }
        Err(RoomsError::Exhausted {
            family: self.name.clone(),
            seed,
            index,
            attempts,
            last,
        })
    }

    /// The room's file: a header, then the environment without a `[robot]` table, so that the
    /// reading set a run chooses gives the robot's range and noise, as for the hand-drawn rooms.
    fn write(&self, name: &str, seed: u64, index: usize, d: &families::Draft) -> String {
        #[derive(Serialize)]
        struct FileOut<'a> {
            name: &'a str,
            description: &'a str,
            size: [f64; 2],
            start: &'a [StartPose],
            object: &'a [ObjectDef],
        }
        let body = toml::to_string(&FileOut {
            name,
            description: &d.description,
            size: d.size,
            start: &d.starts,
            object: &d.objects,
        })
        .unwrap_or_else(|e| format!("# cannot serialise: {e}\n"));
        format!(
            "# A room drawn from the thesis's text: family {:?} ({}), seed {seed}, index {index}.\n\
             # Ranges from {}; regenerate with `sinar rooms {} --seed {seed} --count {}`.\n\n{body}",
            self.name,
            figure_of(&self.name),
            self.source,
            self.name,
            index + 1
        )
    }
}

/// The figure and sections a family stands for.
fn figure_of(family: &str) -> &'static str {
    match family {
        "rich" => "fig. 3.8, ch. 5.3 and 6.3",
        "corridor" => "fig. 3.6-3.7, ch. 4 and 6.3",
        "simple" => "ch. 6.2",
        "maze" => "ch. 6.4, fig. 6.5-6.6",
        "dynamic" => "ch. 6.5, fig. 6.7-6.8",
        _ => "ch. 6.6, fig. 6.9-6.10",
    }
}

/// The seed of a room's stream: a SplitMix64 mix of the family's name (FNV-1a), the seed and
/// the index, so that neighbouring seeds and indices give unrelated streams.
fn stream_seed(family: &str, seed: u64, index: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in family.bytes() {
        h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    mix(mix(mix(h) ^ seed) ^ index as u64)
}

/// The family whose rooms stand in for a bundled environment file.
pub fn family_for_environment(file_name: &str) -> Option<&'static str> {
    let base = Path::new(file_name).file_name()?.to_str()?;
    match base {
        "diverse-inner.toml" | "diverse.toml" => Some("rich"),
        "corridor.toml" => Some("corridor"),
        "simple.toml" => Some("simple"),
        "maze.toml" => Some("maze"),
        "dynamic.toml" => Some("dynamic"),
        "multi.toml" => Some("multi"),
        _ => None,
    }
}

/// Draws rooms 0..count and writes each to `dir/NAME.toml` (atomically); returns their paths.
pub fn write_rooms(
    family: &Family,
    seed: u64,
    count: usize,
    dir: &Path,
) -> Result<Vec<PathBuf>, RoomsError> {
    (0..count)
        .map(|i| write_room(&family.generate(seed, i)?, dir))
        .collect()
}

/// Writes a drawn room to `dir/NAME.toml` (atomically); returns its path.
pub fn write_room(room: &GeneratedRoom, dir: &Path) -> Result<PathBuf, RoomsError> {
    let path = dir.join(format!("{}.toml", room.name));
    atomic_file::write_atomic(&path, room.toml.as_bytes()).map_err(|e| RoomsError::Io {
        path: path.display().to_string(),
        message: format!("cannot write the room: {e}"),
    })?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_family_parses() {
        for (name, text) in BUNDLED {
            let f = Family::from_toml_str(text, name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(f.name(), name);
            assert!(Family::bundled(name).is_some());
        }
        assert_eq!(Family::names().len(), BUNDLED.len());
        assert!(Family::bundled("cave").is_none());
    }

    #[test]
    fn a_misspelt_range_is_refused_at_its_line() {
        let text = BUNDLED[0].1.replace("\nwidth =", "\nwidht =");
        let e = Family::from_toml_str(&text, "rich.toml").unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("rich.toml:"), "{msg}");
        assert!(msg.contains("widht"), "{msg}");
        let text = BUNDLED[0].1.replace("min_passage = ", "min_passage = 5 # ");
        let e = Family::from_toml_str(&text, "rich.toml").unwrap_err();
        assert!(e.to_string().contains("field `min_passage`"), "{e}");
    }

    #[test]
    fn environments_map_to_families() {
        assert_eq!(family_for_environment("diverse-inner.toml"), Some("rich"));
        assert_eq!(
            family_for_environment("environments/diverse.toml"),
            Some("rich")
        );
        assert_eq!(family_for_environment("maze.toml"), Some("maze"));
        assert_eq!(family_for_environment("other.toml"), None);
    }

    #[test]
    fn stream_seeds_differ_by_family_seed_and_index() {
        let a = stream_seed("rich", 1, 0);
        assert_ne!(a, stream_seed("rich", 2, 0));
        assert_ne!(a, stream_seed("rich", 1, 1));
        assert_ne!(a, stream_seed("maze", 1, 0));
    }
}
