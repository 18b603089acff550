//! Parameter files: a TOML document that names a variant and overrides any parameter.
//!
//! ```toml
//! variant = "full"          # original | punishment | full (default full)
//! readings = "study"        # study | printed (default study): the reading set of the base values
//! columns = 22
//! [monotony]
//! lambda_initial = 8000
//! [reasoning_control]
//! psi_bar_fraction = 0.10
//! ```
//!
//! Overrides are laid over the chosen variant's values, so a file only lists what it changes.
//! An unknown key, a value of the wrong type or a syntax error is reported with the file, the
//! line and column, and the key path (located on `toml`'s own spans by `toml-locate`).

use crate::params::{ConarParams, Readings, Variant};
use toml::Value;
use toml_locate::{Indices, LocatedError, Locator};

/// A parameter file that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The text is not TOML (or not a table).
    #[error(transparent)]
    Syntax(LocatedError),
    /// A key that is no parameter, or a value of the wrong type. Line and column are 0 when the
    /// overrides did not come from a text.
    #[error(transparent)]
    Field(LocatedError),
    /// The parameters read are refused by [`ConarParams::validate`], or could not be merged.
    #[error("{source_name}: {message}")]
    Invalid {
        /// The file or text the parameters came from.
        source_name: String,
        /// What is wrong with them.
        message: String,
    },
    /// The parameter file could not be read.
    #[error("{path}: {error}")]
    Io {
        /// The parameter file.
        path: String,
        /// The error of the read.
        error: std::io::Error,
    },
}

impl ConarParams {
    /// Reads a parameter file from disk; see [`ConarParams::from_toml_str`].
    pub fn load(path: &std::path::Path) -> Result<Self, ParamError> {
        let text = toml_locate::read_text(path).map_err(|error| ParamError::Io {
            path: path.display().to_string(),
            error,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses a parameter file: `variant` (default `full`) and `readings` (default `study`) pick
    /// the base values, every other key overrides one of them. `source_name` is used in error
    /// messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, ParamError> {
        let overrides: toml::Table =
            toml::from_str(text).map_err(|e| syntax(e, text, source_name))?;
        let named = |key: &str| -> Result<Option<&str>, ParamError> {
            match overrides.get(key) {
                None => Ok(None),
                Some(Value::String(name)) => Ok(Some(name)),
                Some(other) => {
                    let message = format!("expected a string, found {}", other.type_str());
                    Err(field_error(text, source_name, &[key], message))
                }
            }
        };
        let variant: Variant = match named("variant")? {
            None => Variant::Full,
            Some(name) => name
                .parse()
                .map_err(|message| field_error(text, source_name, &["variant"], message))?,
        };
        let readings: Readings = match named("readings")? {
            None => Readings::default(),
            Some(name) => name
                .parse()
                .map_err(|message| field_error(text, source_name, &["readings"], message))?,
        };
        Self::with_readings(variant, readings)
            .with_overrides(&overrides, text, source_name)
            .map(|mut p| {
                p.variant = variant;
                p.readings = readings;
                p
            })
    }

    /// Lays a table of overrides over these parameters. `text` and `source_name` locate errors;
    /// pass `""` for text when the table did not come from a file.
    pub fn with_overrides(
        &self,
        overrides: &toml::Table,
        text: &str,
        source_name: &str,
    ) -> Result<Self, ParamError> {
        let mut base = Value::try_from(self).map_err(|e| ParamError::Invalid {
            source_name: source_name.into(),
            message: e.to_string(),
        })?;
        let Value::Table(table) = &mut base else {
            unreachable!("parameters serialise to a table")
        };
        let mut path = Vec::new();
        merge(table, overrides, &mut path).map_err(|(path, message)| {
            let keys: Vec<&str> = path.iter().map(String::as_str).collect();
            field_error(text, source_name, &keys, message)
        })?;
        let params: ConarParams =
            base.try_into()
                .map_err(|e: toml::de::Error| ParamError::Invalid {
                    source_name: source_name.into(),
                    message: e.to_string(),
                })?;
        params.validate().map_err(|message| ParamError::Invalid {
            source_name: source_name.into(),
            message,
        })?;
        Ok(params)
    }
}

type MergeError = (Vec<String>, String);

/// Keys a file may write for a parameter whose serialised name is spelt otherwise: the thesis's
/// `color` for the `colour` table (the serde aliases of [`ConarParams`], which `merge` matches
/// by name and so must know too).
const KEY_ALIASES: &[(&str, &str)] = &[("color", "colour")];

/// The parameter a written key names.
fn canonical(key: &str) -> &str {
    KEY_ALIASES
        .iter()
        .find(|(alias, _)| *alias == key)
        .map_or(key, |(_, name)| name)
}

/// Replaces every leaf of `base` named in `overrides`, refusing unknown keys and type changes.
/// Errors name keys as written, so that they can be located in the text.
fn merge(
    base: &mut toml::Table,
    overrides: &toml::Table,
    path: &mut Vec<String>,
) -> Result<(), MergeError> {
    for (written, new) in overrides {
        path.push(written.clone());
        let key = canonical(written);
        if key != written && overrides.contains_key(key) {
            return Err((
                path.clone(),
                format!("`{written}` and `{key}` are the same parameters: write one of them"),
            ));
        }
        let Some(old) = base.get_mut(key) else {
            let known: Vec<&str> = base.keys().map(String::as_str).collect();
            return Err((
                path.clone(),
                format!("unknown parameter (expected one of: {})", known.join(", ")),
            ));
        };
        match (old, new) {
            (Value::Table(old_table), Value::Table(new_table)) => {
                // A tagged enum (e.g. a learning rate) is replaced whole when its tag changes.
                if new_table.contains_key("kind") {
                    *base.get_mut(key).expect("present") = new.clone();
                } else {
                    merge(old_table, new_table, path)?;
                }
            }
            (old, new) if same_kind(old, new) => *old = coerce(old, new),
            (old, new) => {
                return Err((
                    path.clone(),
                    format!("expected {}, found {}", old.type_str(), new.type_str()),
                ));
            }
        }
        path.pop();
    }
    Ok(())
}

fn same_kind(old: &Value, new: &Value) -> bool {
    matches!(
        (old, new),
        (Value::Float(_), Value::Float(_) | Value::Integer(_))
            | (Value::Integer(_), Value::Integer(_))
            | (Value::Boolean(_), Value::Boolean(_))
            | (Value::String(_), Value::String(_))
            | (Value::Array(_), Value::Array(_))
    )
}

/// Integers are accepted where a float is expected (`lambda_initial = 8000`).
fn coerce(old: &Value, new: &Value) -> Value {
    match (old, new) {
        (Value::Float(_), Value::Integer(i)) => Value::Float(*i as f64),
        (Value::Array(_), Value::Array(items)) => Value::Array(
            items
                .iter()
                .map(|v| match v {
                    Value::Integer(i) => Value::Float(*i as f64),
                    other => other.clone(),
                })
                .collect(),
        ),
        _ => new.clone(),
    }
}

fn syntax(error: toml::de::Error, text: &str, source_name: &str) -> ParamError {
    ParamError::Syntax(
        Locator::new(text, Indices::FromZero)
            .in_file(source_name)
            .toml_error(&error),
    )
}

/// An error about the parameter at `keys`, at the line and column where `text` writes it (or
/// its deepest written table; 0 and 0 when it writes neither).
fn field_error(text: &str, source_name: &str, keys: &[&str], message: String) -> ParamError {
    let locator = Locator::new(text, Indices::FromZero);
    let (line, column) = locator
        .key_span(keys)
        .map_or((0, 0), |span| locator.line_column(span.start));
    ParamError::Field(LocatedError {
        file: source_name.into(),
        line,
        column,
        field: keys.join("."),
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_apply_over_the_named_variant() {
        let text = "variant = \"punishment\"\ncolumns = 20\n[monotony]\nlambda_initial = 8000\n";
        let p = ConarParams::from_toml_str(text, "p.toml").unwrap();
        assert_eq!(p.variant, Variant::Punishment);
        assert_eq!(p.columns, 20);
        assert_eq!(p.monotony.lambda_initial, 8000.0);
        assert!(!p.reasoning_control.enabled);
        assert_eq!(p.repulsion.beta, 1.01);
    }

    /// A file on disk reads as its text does; a missing one is an error naming its path.
    #[test]
    fn a_file_loads_as_its_text_and_a_missing_one_is_named() {
        let dir = std::env::temp_dir().join(format!("conar-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.toml");
        std::fs::write(&path, "variant = \"punishment\"\ncolumns = 20\n").unwrap();
        let p = ConarParams::load(&path).unwrap();
        assert_eq!((p.variant, p.columns), (Variant::Punishment, 20));
        let missing = dir.join("missing.toml");
        let error = ConarParams::load(&missing).unwrap_err();
        assert!(matches!(error, ParamError::Io { .. }), "{error}");
        assert!(error.to_string().contains("missing.toml"), "{error}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn readings_pick_the_base_set_and_bad_names_are_refused() {
        let p = ConarParams::from_toml_str("readings = \"printed\"\nvariant = \"punishment\"", "p")
            .unwrap();
        assert_eq!(p, ConarParams::printed(Variant::Punishment));
        let p = ConarParams::from_toml_str("", "p").unwrap();
        assert_eq!(p.readings, Readings::Study);
        let err = ConarParams::from_toml_str("\nreadings = \"literal\"", "p.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("p.toml:2:") && err.contains("unknown reading set"),
            "{err}"
        );
    }

    #[test]
    fn empty_file_is_the_full_variant() {
        assert_eq!(
            ConarParams::from_toml_str("", "p").unwrap(),
            ConarParams::full()
        );
    }

    #[test]
    fn unknown_key_names_file_line_and_field() {
        let text = "variant = \"full\"\n\n[monotony]\nlamda_initial = 8000\n";
        let err = ConarParams::from_toml_str(text, "exp/p.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("exp/p.toml:4:1: field `monotony.lamda_initial`"),
            "{err}"
        );
        assert!(err.contains("unknown parameter"), "{err}");
    }

    #[test]
    fn wrong_type_names_file_line_and_field() {
        let text = "[reasoning_control]\nenabled = \"yes\"\n";
        let err = ConarParams::from_toml_str(text, "p.toml")
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            "p.toml:2:1: field `reasoning_control.enabled`: expected boolean, found string"
        );
    }

    #[test]
    fn syntax_errors_have_a_position() {
        let err = ConarParams::from_toml_str("columns = = 3", "p.toml").unwrap_err();
        assert!(
            matches!(err, ParamError::Syntax(LocatedError { line: 1, .. })),
            "{err}"
        );
        assert!(err.to_string().starts_with("p.toml:1:"), "{err}");
        assert!(err.to_string().contains("field `columns`"), "{err}");
    }

    #[test]
    fn bad_variant_and_invalid_values_are_refused() {
        let err = ConarParams::from_toml_str("variant = \"fast\"", "p")
            .unwrap_err()
            .to_string();
        assert!(err.contains("unknown variant"), "{err}");
        let err = ConarParams::from_toml_str("columns = 0", "p")
            .unwrap_err()
            .to_string();
        assert!(err.contains("columns must be at least 1"), "{err}");
    }

    #[test]
    fn tagged_learning_rates_can_be_switched() {
        let text = "[colour.learning_rate]\nkind = \"fixed\"\nrate = 0.4\n";
        let p = ConarParams::from_toml_str(text, "p").unwrap();
        assert_eq!(
            p.colour.learning_rate,
            crate::params::LearningRate::Fixed { rate: 0.4 }
        );
    }

    #[test]
    fn the_thesis_spelling_color_names_the_colour_table() {
        let text = "[color]\nacceptance_distance = \"after_update\"\nweight_init = [0, 0.5]\n";
        let p = ConarParams::from_toml_str(text, "p").unwrap();
        assert_eq!(
            p.colour.acceptance_distance,
            crate::params::AcceptanceDistance::AfterUpdate
        );
        assert_eq!(p.colour.weight_init, [0.0, 0.5]);
        let err = ConarParams::from_toml_str("[color]\nweight_int = [0, 1]\n", "p.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("p.toml:2:1: field `color.weight_int`: unknown parameter"),
            "{err}"
        );
    }

    #[test]
    fn both_spellings_of_one_table_are_refused() {
        let text = "[color]\nweight_init = [0, 0.5]\n[colour]\nweight_init = [0, 0.2]\n";
        let err = ConarParams::from_toml_str(text, "p.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`color` and `colour` are the same parameters"),
            "{err}"
        );
    }
}
