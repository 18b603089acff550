//! What made a run: `run-NNN/settings.json`, written with the run's files just before its
//! `summary.json`, and checked by `--resume` before a finished run is kept.
//!
//! A resumed experiment must be the experiment a clean run of the same invocation would give,
//! so a kept run must have been made with the same settings: the same program version, seed,
//! variant, readings, iterations per phase (and so `--iterations` and `--scale`), the same
//! script otherwise (its materialised form, hashed), the same environment files, and the same
//! replicate. Only the number of replicates may differ: a run does not depend on how many
//! others there are, so a resume may add replicates to an experiment.

use conar::{Readings, Variant};
use serde::{Deserialize, Serialize};
use sinar_script::script::Script;
use sinar_session::seeds::fnv1a64;
use std::path::Path;

/// The file name, in a run's directory.
pub const SETTINGS_FILE: &str = "settings.json";

/// The settings one run was made with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// The version of the program that made the run.
    pub version: String,
    /// The experiment's name.
    pub experiment: String,
    /// The replicate's index, from 0.
    pub replicate: usize,
    /// The experiment seed.
    pub seed: u64,
    /// The controller the script runs.
    pub variant: Variant,
    /// The reading set of the controllers and the worlds.
    pub readings: Readings,
    /// Iterations of each phase, in order: `(phase name, iterations)`.
    pub iterations: Vec<(String, u64)>,
    /// The factor applied to the script's iterations (`--scale`; 1 without).
    pub scale: f64,
    /// FNV-1a (hex) of the materialised script: every setting after the overrides, without
    /// what does not make a run (its file name, number of replicates, description, reference
    /// figures, and the environments' file names: their contents are [`Self::environments`]).
    pub script: String,
    /// FNV-1a (hex) of the phases' environment files, in phase order.
    pub environments: String,
}

/// This program's version, as [`RunSettings::version`] records it.
pub fn program_version() -> String {
    format!("sinar {}", env!("CARGO_PKG_VERSION"))
}

impl RunSettings {
    /// The settings replicate `replicate` of `script` is made with; `environments` are the
    /// bytes of the phases' environment files, in phase order.
    pub fn new(script: &Script, environments: &[Vec<u8>], replicate: usize) -> Self {
        let mut materialised = serde_json::to_value(script).expect("a script serialises");
        if let Some(fields) = materialised.as_object_mut() {
            // What does not make the run: where the script is, how many replicates it has, its
            // words and the thesis's figures; the environments count by their contents.
            for field in ["source", "replicates", "description", "reference"] {
                fields.remove(field);
            }
            for phase in fields
                .get_mut("phases")
                .and_then(|p| p.as_array_mut())
                .into_iter()
                .flatten()
            {
                if let Some(phase) = phase.as_object_mut() {
                    phase.remove("environment");
                }
            }
        }
        let mut files = Vec::new();
        for bytes in environments {
            files.extend_from_slice(&fnv1a64(bytes).to_le_bytes());
        }
        Self {
            version: program_version(),
            experiment: script.name.clone(),
            replicate,
            seed: script.seed,
            variant: script.variant,
            readings: script.readings,
            iterations: script
                .phases
                .iter()
                .map(|p| (p.name.clone(), p.iterations))
                .collect(),
            scale: script.scale,
            script: format!("{:016x}", fnv1a64(materialised.to_string().as_bytes())),
            environments: format!("{:016x}", fnv1a64(&files)),
        }
    }

    /// The settings as `settings.json` holds them: pretty JSON ending in a newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("settings serialise");
        text.push('\n');
        text
    }

    /// Reads a run's `settings.json`; the error names the file (and the line of a bad one).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| {
            format!(
                "{}:{}:{}: not a run's settings: {e}",
                path.display(),
                e.line(),
                e.column()
            )
        })
    }

    /// The first setting in which `self` (a kept run's) differs from `now` (this invocation's),
    /// said as "`<setting>: <kept> in the kept run, <now> now`".
    pub fn first_difference(&self, now: &RunSettings) -> Option<String> {
        let differs = |what: &str, kept: String, now: String| {
            (kept != now).then(|| format!("{what}: {kept} in the kept run, {now} now"))
        };
        let iterations = || {
            if self.iterations.len() != now.iterations.len() {
                return differs(
                    "phases",
                    self.iterations.len().to_string(),
                    now.iterations.len().to_string(),
                );
            }
            self.iterations.iter().zip(&now.iterations).find_map(
                |((kept_name, kept), (name, n))| {
                    if kept_name != name {
                        differs("phase name", format!("`{kept_name}`"), format!("`{name}`"))
                    } else {
                        differs(
                            &format!("iterations of phase `{name}`"),
                            kept.to_string(),
                            n.to_string(),
                        )
                    }
                },
            )
        };
        differs("version", self.version.clone(), now.version.clone())
            .or_else(|| {
                differs(
                    "experiment",
                    self.experiment.clone(),
                    now.experiment.clone(),
                )
            })
            .or_else(|| {
                differs(
                    "replicate",
                    self.replicate.to_string(),
                    now.replicate.to_string(),
                )
            })
            .or_else(|| differs("seed", self.seed.to_string(), now.seed.to_string()))
            .or_else(|| differs("variant", self.variant.to_string(), now.variant.to_string()))
            .or_else(|| {
                differs(
                    "readings",
                    format!("{:?}", self.readings),
                    format!("{:?}", now.readings),
                )
            })
            .or_else(iterations)
            .or_else(|| differs("scale", self.scale.to_string(), now.scale.to_string()))
            .or_else(|| {
                differs(
                    "the script's other settings (hash of the materialised script)",
                    self.script.clone(),
                    now.script.clone(),
                )
            })
            .or_else(|| {
                differs(
                    "the environment files (hash)",
                    self.environments.clone(),
                    now.environments.clone(),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    const SCRIPT: &str = r#"
name = "tiny"
seed = 7
replicates = 2
variant = "punishment"

[[phase]]
name = "learning"
environment = "corridor.toml"
iterations = 1000
start_poses = ["a"]
"#;

    fn script(text: &str) -> Script {
        Script::from_str(text, &PathBuf::from("x/tiny.toml")).unwrap()
    }

    fn settings(script: &Script) -> RunSettings {
        RunSettings::new(script, &[b"env".to_vec()], 1)
    }

    #[test]
    fn the_same_invocation_has_the_same_settings_whatever_the_replicates_or_file_name() {
        let a = script(SCRIPT);
        let b = Script::from_str(SCRIPT, &PathBuf::from("elsewhere/tiny.toml"))
            .unwrap()
            .with_replicates(9);
        assert_eq!(settings(&a).first_difference(&settings(&b)), None);
        let back: RunSettings = serde_json::from_str(&settings(&a).to_json()).unwrap();
        assert_eq!(back, settings(&a));
    }

    #[test]
    fn each_kind_of_difference_is_named_first() {
        let kept = settings(&script(SCRIPT));
        let cases = [
            (
                settings(&script(SCRIPT).scaled(0.1)),
                "iterations of phase `learning`: 1000 in the kept run, 100 now",
            ),
            (
                settings(&script(&SCRIPT.replace("seed = 7", "seed = 8"))),
                "seed: 7 in the kept run, 8 now",
            ),
            (
                settings(&script(&SCRIPT.replace("punishment", "full"))),
                "variant: punishment in the kept run, full now",
            ),
            (
                settings(&script(SCRIPT).with_iterations(1000).scaled(1.0 + 1e-12)),
                "scale: 1 in the kept run, 1.000000000001 now",
            ),
            (
                settings(&script(&SCRIPT.replace(
                    "variant = \"punishment\"",
                    "variant = \"punishment\"\ntrajectory_stride = 5",
                ))),
                "the script's other settings",
            ),
            (
                RunSettings::new(&script(SCRIPT), &[b"other".to_vec()], 1),
                "the environment files",
            ),
            (
                RunSettings::new(&script(SCRIPT), &[b"env".to_vec()], 0),
                "replicate: 1 in the kept run, 0 now",
            ),
        ];
        for (now, said) in cases {
            let difference = kept.first_difference(&now).expect("a difference");
            assert!(difference.starts_with(said), "{difference}");
        }
    }
}
