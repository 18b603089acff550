//! Materialising a condition: concrete experiment scripts and environment files, written next
//! to the runs, so that each condition is reproducible by itself (`sinar run` on a materialised
//! script gives the same runs).
//!
//! The scripts' and environments' own text is edited with `toml_edit`, so their comments and
//! layout survive: the condition's controller overrides are merged into `[controller]` (and win
//! over a phase's own `[phase.controller]` where both set a parameter), each phase's
//! `environment` points at the condition's copy in `environments/`, and `replicates` and the
//! phases' `iterations` are the ones run. Seeds are never touched.

use super::design::{Condition, ENVIRONMENTS_DIR, Sweep, SweepScript, flatten};
use super::error::SweepError;
use std::path::{Path, PathBuf};
use toml_edit::{DocumentMut, Item, TableLike};

/// What the command line changes in every script.
#[derive(Clone, Debug, Default)]
pub struct Lengths {
    /// Replicates of every script (`--replicates`), over the sweep's own `replicates`.
    pub replicates: Option<usize>,
    /// Multiplies every phase's iterations (`--scale`), at least 1 each.
    pub scale: Option<f64>,
}

/// One file of a materialised condition: its path relative to the sweep's directory, and text.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// The file's path, relative to the sweep's directory.
    pub path: PathBuf,
    /// The file's text.
    pub text: String,
}

/// Where a condition's script is written, relative to the sweep's directory.
pub fn script_path(condition: &str, script: &str) -> PathBuf {
    Path::new(condition).join(format!("{script}.toml"))
}

/// The files of one condition: `<condition>/<script>.toml` for every script, and the
/// environment files they use in `<condition>/environments/`.
pub fn materialise(
    sweep: &Sweep,
    condition: &Condition,
    environments_dir: &Path,
    lengths: &Lengths,
) -> Result<Vec<File>, SweepError> {
    let mut environments: Vec<File> = Vec::new();
    let mut scripts = Vec::new();
    for entry in &sweep.scripts {
        let mut phase_files = Vec::new();
        for (index, phase) in entry.script.phases.iter().enumerate() {
            let (source, origin) = match condition.settings.environments.get(&phase.environment) {
                Some(substitute) => (
                    substitute.path.clone(),
                    format!("{} (in place of {})", substitute.written, phase.environment),
                ),
                None => (
                    entry.script.resolve_environment(index, environments_dir)?,
                    phase.environment.clone(),
                ),
            };
            let text = toml_locate::read_text(&source).map_err(super::error::io_error(&source))?;
            let text = environment_text(sweep, condition, &origin, &text)?;
            let name = source.file_name().map_or("environment.toml".into(), |n| {
                n.to_string_lossy().into_owned()
            });
            phase_files.push(place(&mut environments, &condition.name, &name, text));
        }
        let replicates = lengths
            .replicates
            .or(sweep.replicates)
            .unwrap_or(entry.script.replicates);
        scripts.push(File {
            path: script_path(&condition.name, &entry.script.name),
            text: script_text(
                sweep,
                condition,
                entry,
                &phase_files,
                replicates,
                lengths.scale,
            )
            .map_err(|message| sweep.condition_error(condition, message))?,
        });
    }
    scripts.extend(environments);
    Ok(scripts)
}

/// Adds an environment file to the condition's folder (once per distinct text; a second file
/// of the same name gets `-2`, `-3`, ...) and returns its path relative to the scripts.
fn place(files: &mut Vec<File>, condition: &str, name: &str, text: String) -> String {
    let folder = Path::new(condition).join(ENVIRONMENTS_DIR);
    let (stem, extension) = name.rsplit_once('.').unwrap_or((name, "toml"));
    for n in 1.. {
        let candidate = if n == 1 {
            name.to_string()
        } else {
            format!("{stem}-{n}.{extension}")
        };
        let path = folder.join(&candidate);
        match files.iter().find(|f| f.path == path) {
            Some(f) if f.text == text => return format!("{ENVIRONMENTS_DIR}/{candidate}"),
            Some(_) => continue,
            None => {
                files.push(File { path, text });
                return format!("{ENVIRONMENTS_DIR}/{candidate}");
            }
        }
    }
    unreachable!("some suffix is free")
}

/// An environment's text with the condition's environment overrides merged in (unchanged
/// without overrides, so the copy is the file itself).
fn environment_text(
    sweep: &Sweep,
    condition: &Condition,
    origin: &str,
    text: &str,
) -> Result<String, SweepError> {
    let overrides = &condition.settings.environment;
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| {
        sweep.condition_error(condition, format!("{origin}: {}", e.message()))
    })?;
    merge_into(doc.as_table_mut(), overrides);
    Ok(format!(
        "# Materialised by `sinar sweep`: sweep `{}`, condition `{}`: {origin} with\n# {}\n{doc}",
        sweep.name,
        condition.name,
        flatten(overrides).join(", ")
    ))
}

/// A script's text for a condition: its own text with the condition's settings and the
/// lengths run.
fn script_text(
    sweep: &Sweep,
    condition: &Condition,
    entry: &SweepScript,
    environments: &[String],
    replicates: usize,
    scale: Option<f64>,
) -> Result<String, String> {
    let mut doc: DocumentMut = entry
        .text
        .parse()
        .map_err(|e: toml_edit::TomlError| e.message().to_string())?;
    set_value(
        doc.as_table_mut(),
        "replicates",
        toml_edit::Value::from(replicates as i64),
    );
    let controller = &condition.settings.controller;
    let phases = doc
        .get_mut("phase")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or("the script has no [[phase]]")?;
    for (index, phase) in phases.iter_mut().enumerate() {
        set_value(phase, "environment", environments[index].as_str().into());
        if let Some(f) = scale {
            let iterations = entry.script.phases[index].iterations;
            let scaled = ((iterations as f64 * f).round() as u64).max(1);
            set_value(phase, "iterations", toml_edit::Value::from(scaled as i64));
        }
        if let Some(own) = phase
            .get_mut("controller")
            .and_then(Item::as_table_like_mut)
        {
            overwrite_present(own, controller);
        }
    }
    if !controller.is_empty() {
        match doc.get_mut("controller").and_then(Item::as_table_like_mut) {
            Some(table) => merge_into(table, controller),
            None => {
                doc.as_table_mut().insert(
                    "controller",
                    Item::Value(to_edit(&toml::Value::Table(controller.clone()))),
                );
            }
        }
    }
    let settings = condition.settings.describe();
    Ok(format!(
        "# Materialised by `sinar sweep`: sweep `{}`, condition `{}`: {}{}.\n# `sinar run` on this file gives the condition's runs.\n{doc}",
        sweep.name,
        condition.name,
        entry.written,
        if settings.is_empty() {
            " as it is".to_string()
        } else {
            format!(" with {settings}")
        }
    ))
}

/// A toml value as a `toml_edit` one (through its TOML text, which both crates agree on).
fn to_edit(value: &toml::Value) -> toml_edit::Value {
    let text = match value {
        toml::Value::Table(table) => inline(table),
        other => other.to_string(),
    };
    text.parse().expect("toml writes values toml_edit reads")
}

/// A table as one inline table's text.
fn inline(table: &toml::Table) -> String {
    let entries: Vec<String> = table
        .iter()
        .map(|(key, value)| {
            let key = toml_edit::Key::new(key.as_str()).to_string();
            let value = match value {
                toml::Value::Table(inner) => inline(inner),
                other => other.to_string(),
            };
            format!("{} = {value}", key.trim())
        })
        .collect();
    format!("{{ {} }}", entries.join(", "))
}

/// Replaces a value, keeping the comments around it.
fn set_value(table: &mut dyn TableLike, key: &str, value: toml_edit::Value) {
    match table.get_mut(key).and_then(Item::as_value_mut) {
        Some(old) => {
            let decor = old.decor().clone();
            *old = value;
            *old.decor_mut() = decor;
        }
        None => {
            table.insert(key, Item::Value(value));
        }
    }
}

/// Merges overrides into a document's table: tables merge key by key (a tagged one, with a
/// `kind`, replaces whole, as the controller's parser does), other values replace.
fn merge_into(table: &mut dyn TableLike, overrides: &toml::Table) {
    for (key, value) in overrides {
        if let toml::Value::Table(inner) = value
            && !inner.contains_key("kind")
            && let Some(existing) = table.get_mut(key).and_then(Item::as_table_like_mut)
        {
            merge_into(existing, inner);
        } else {
            set_value(table, key, to_edit(value));
        }
    }
}

/// Sets, in a phase's own controller table, the overrides it also sets, so the condition wins.
fn overwrite_present(table: &mut dyn TableLike, overrides: &toml::Table) {
    for (key, value) in overrides {
        if !table.contains_key(key) {
            continue;
        }
        if let toml::Value::Table(inner) = value
            && !inner.contains_key("kind")
            && let Some(existing) = table.get_mut(key).and_then(Item::as_table_like_mut)
        {
            overwrite_present(existing, inner);
        } else {
            set_value(table, key, to_edit(value));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edited(text: &str, overrides: &str) -> String {
        let mut doc: DocumentMut = text.parse().unwrap();
        let overrides: toml::Table = toml::from_str(overrides).unwrap();
        merge_into(doc.as_table_mut(), &overrides);
        doc.to_string()
    }

    #[test]
    fn merging_keeps_comments_and_layout() {
        let text = "# a room\nsize = [10, 10] # metres\n\n[robot]\n# how far it sees\nrange = 50\nrays = 67\n";
        let out = edited(text, "robot = { range = 30 }");
        assert_eq!(
            out,
            "# a room\nsize = [10, 10] # metres\n\n[robot]\n# how far it sees\nrange = 30\nrays = 67\n"
        );
        // A table the file lacks is added.
        let out = edited(
            "size = [10, 10]\n",
            "robot = { range = 30, noise_sigma = 0 }",
        );
        let back: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(back["robot"]["range"].as_integer(), Some(30));
        assert_eq!(back["robot"]["noise_sigma"].as_integer(), Some(0));
    }

    #[test]
    fn tagged_tables_replace_whole() {
        let text =
            "[controller.colour]\nlearning_rate = { kind = \"decay\", from = 0.5, to = 0.1 }\n";
        let out = edited(
            text,
            "controller = { colour = { learning_rate = { kind = \"constant\", value = 0.2 } } }",
        );
        let back: toml::Table = toml::from_str(&out).unwrap();
        let rate = back["controller"]["colour"]["learning_rate"]
            .as_table()
            .unwrap();
        assert_eq!(rate.len(), 2, "{out}");
        assert_eq!(rate["kind"].as_str(), Some("constant"));
    }

    #[test]
    fn phase_tables_are_overwritten_only_where_they_set_a_key() {
        let mut doc: DocumentMut = "[monotony]\nlambda_initial = 8000 # ch. 6\n"
            .parse()
            .unwrap();
        let overrides: toml::Table =
            toml::from_str("monotony = { lambda_initial = 100 }\nrepulsion = { beta = 1.1 }")
                .unwrap();
        overwrite_present(doc.as_table_mut(), &overrides);
        assert_eq!(
            doc.to_string(),
            "[monotony]\nlambda_initial = 100 # ch. 6\n"
        );
    }

    #[test]
    fn environments_are_placed_once_per_text() {
        let mut files = Vec::new();
        assert_eq!(
            place(&mut files, "c", "room.toml", "a".into()),
            "environments/room.toml"
        );
        assert_eq!(
            place(&mut files, "c", "room.toml", "a".into()),
            "environments/room.toml"
        );
        assert_eq!(
            place(&mut files, "c", "room.toml", "b".into()),
            "environments/room-2.toml"
        );
        assert_eq!(files.len(), 2);
        assert_eq!(files[1].path, Path::new("c/environments/room-2.toml"));
    }
}
