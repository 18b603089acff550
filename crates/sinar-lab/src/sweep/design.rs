//! The sweep file: parsing, checking, and expanding it into conditions.
//!
//! A condition is a named set of [`Settings`]: controller overrides, environment files
//! substituted, and overrides merged into every environment. Listed conditions
//! (`[[condition]]`) are taken as written; factorial axes (`[[axis]]`) give the cross product of
//! their levels. Every error names the file, line, column and field, and controller overrides
//! are checked by the controller's own parameter parser before anything runs.

use super::error::SweepError;
use conar::{ConarParams, ParamError};
use serde::{Deserialize, Serialize};
use sinar_script::script::Script;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml_locate::{Indices, LocatedError, Locator, Step};

/// How listed conditions and the factorial axes' conditions are put together.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// The listed conditions, then the factorial ones.
    #[default]
    Append,
    /// Every listed condition with every factorial combination laid over it.
    Cross,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    name: Spanned<String>,
    #[serde(default)]
    description: String,
    scripts: Spanned<Vec<Spanned<String>>>,
    replicates: Option<Spanned<i64>>,
    baseline: Option<Spanned<String>>,
    #[serde(default)]
    combine: Combine,
    #[serde(default, rename = "condition")]
    conditions: Vec<RawSettings>,
    #[serde(default, rename = "axis")]
    axes: Vec<RawAxis>,
}

/// A listed condition, or a factorial level written as a table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSettings {
    name: String,
    #[serde(default)]
    controller: toml::Table,
    #[serde(default)]
    environments: BTreeMap<String, String>,
    #[serde(default)]
    environment: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    name: String,
    param: Option<String>,
    levels: Vec<toml::Value>,
}

/// An environment file put in place of another.
#[derive(Clone, Debug, PartialEq)]
pub struct Substitute {
    /// As written in the sweep file (relative to it).
    pub written: String,
    /// The file, resolved against the sweep file's folder.
    pub path: PathBuf,
}

/// What a condition changes in the scripts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Settings {
    /// Controller parameter overrides (the keys of docs/model.md). They win over the script's
    /// `[controller]` and over its phases' `[phase.controller]`.
    pub controller: toml::Table,
    /// Environment files replaced, keyed by the phase's `environment` as the script writes it.
    pub environments: BTreeMap<String, Substitute>,
    /// Overrides merged into every environment file the condition uses (e.g. `robot.range`).
    pub environment: toml::Table,
}

impl Settings {
    /// These settings with `other`'s laid over them.
    fn then(&self, other: &Settings) -> Settings {
        let mut merged = self.clone();
        merge_overrides(&mut merged.controller, &other.controller);
        merged.environments.extend(other.environments.clone());
        merge_overrides(&mut merged.environment, &other.environment);
        merged
    }

    /// Whether the settings change nothing.
    pub fn is_empty(&self) -> bool {
        self.controller.is_empty() && self.environments.is_empty() && self.environment.is_empty()
    }

    /// One line for people: `controller repulsion.beta = 1.1; environment robot.range = 30; ...`.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if !self.controller.is_empty() {
            parts.push(format!(
                "controller {}",
                flatten(&self.controller).join(", ")
            ));
        }
        for (written, substitute) in &self.environments {
            parts.push(format!("{written} replaced by {}", substitute.written));
        }
        if !self.environment.is_empty() {
            parts.push(format!(
                "environment {}",
                flatten(&self.environment).join(", ")
            ));
        }
        parts.join("; ")
    }
}

/// Merges override tables: nested tables merge key by key, except a tagged one (with a `kind`,
/// e.g. a learning rate), which replaces the old value whole as the controller's parser does;
/// other values replace.
pub fn merge_overrides(base: &mut toml::Table, overlay: &toml::Table) {
    for (key, value) in overlay {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(old)), toml::Value::Table(new))
                if !new.contains_key("kind") =>
            {
                merge_overrides(old, new)
            }
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

/// `a.b = 1.1` for every leaf of a table, in key order.
pub fn flatten(table: &toml::Table) -> Vec<String> {
    let mut lines = Vec::new();
    for (key, value) in table {
        match value {
            toml::Value::Table(inner) => {
                lines.extend(flatten(inner).into_iter().map(|l| format!("{key}.{l}")))
            }
            other => lines.push(format!("{key} = {other}")),
        }
    }
    lines
}

/// One condition of the expanded design.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Its directory name: a listed name, `axis=level,...` for a factorial one, or both joined
    /// by `,` when crossed.
    pub name: String,
    /// The listed condition it comes from, if any.
    pub listed: Option<String>,
    /// (axis, level) for every axis, in axis order; empty for a listed condition alone.
    pub levels: Vec<(String, String)>,
    /// What the condition changes in the scripts: its listed settings with its levels' laid
    /// over them.
    pub settings: Settings,
    /// The parts of the sweep file it comes from, for errors found later.
    origin: Vec<Vec<Step>>,
}

/// One experiment script of a sweep.
#[derive(Clone, Debug)]
pub struct SweepScript {
    /// As written in the sweep file (relative to it).
    pub written: String,
    /// The file, resolved against the sweep file's folder.
    pub path: PathBuf,
    /// The file's text, which materialising edits.
    pub text: String,
    /// The script as loaded, before any condition's changes.
    pub script: Script,
}

/// A checked sweep file, its conditions expanded.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The sweep file.
    pub source: PathBuf,
    /// The sweep's name and output directory.
    pub name: String,
    /// One line for people, printed at the top of the report.
    pub description: String,
    /// The experiment scripts every condition runs, in the file's order.
    pub scripts: Vec<SweepScript>,
    /// Replicates of every script, if the sweep overrides them.
    pub replicates: Option<usize>,
    /// The condition the others are tested against.
    pub baseline: String,
    /// Axis names, in order (one `results.csv` column each).
    pub axes: Vec<String>,
    /// Every condition of the expanded design, the baseline among them.
    pub conditions: Vec<Condition>,
    /// Whether `results.csv` has a `listed` column (listed conditions and axes both present).
    pub listed_column: bool,
    text: String,
}

/// `results.csv`'s columns besides the axes; axis names must differ from them.
pub const FIXED_COLUMNS: [&str; 10] = [
    "sweep",
    "condition",
    "listed",
    "script",
    "table",
    "phase",
    "replicate",
    "run",
    "metric",
    "value",
];

/// Files of a sweep's output directory that a condition's directory must not shadow.
pub const OUTPUT_FILES: [&str; 3] = ["design.json", "results.csv", "sweep.md"];

/// The folder of a condition's directory that holds its environment files.
pub const ENVIRONMENTS_DIR: &str = "environments";

/// Letters, digits, `-`, `_`, `.` (no leading dot), and for conditions also `=`, `,` and `+`.
fn is_safe(name: &str, extra: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c) || extra.contains(c))
}

const CONDITION_EXTRA: &str = "=,+";

/// A level's value as a name: strings as they are, other values as TOML writes them, with
/// characters a directory name should not have replaced by `_` (`[0, 0.07]` → `0_0.07`).
pub fn level_name(value: &toml::Value) -> String {
    let text = match value {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    let mut name = String::new();
    for c in text.chars() {
        let keep = c.is_ascii_alphanumeric() || "-_.+".contains(c);
        if keep {
            name.push(c);
        } else if !name.ends_with('_') {
            name.push('_');
        }
    }
    let name = name.trim_matches('_').trim_start_matches('.').to_string();
    if name.is_empty() { "_".into() } else { name }
}

/// A table holding `value` at a dotted path.
fn nest(dotted: &str, value: toml::Value) -> toml::Table {
    let mut keys: Vec<&str> = dotted.split('.').collect();
    let last = keys.pop().expect("split gives one key at least");
    let mut table = toml::Table::new();
    table.insert(last.to_string(), value);
    for key in keys.into_iter().rev() {
        let mut outer = toml::Table::new();
        outer.insert(key.to_string(), toml::Value::Table(table));
        table = outer;
    }
    table
}

/// Prefix of an axis `param` that addresses the environment rather than the controller.
const ENVIRONMENT_PARAM: &str = "environment.";

impl Sweep {
    /// Reads, checks and expands the sweep file at `path`.
    pub fn load(path: &Path) -> Result<Sweep, SweepError> {
        let text = toml_locate::read_text(path).map_err(super::error::io_error(path))?;
        Sweep::from_str(&text, path)
    }

    /// Parses sweep text; `source` names it in errors and anchors the relative paths in it.
    pub fn from_str(text: &str, source: &Path) -> Result<Sweep, SweepError> {
        let file = source.display().to_string();
        let at = Locator::new(text, Indices::FromOne).in_file(&file);
        let raw: RawSweep = toml::from_str(text).map_err(|e| at.toml_error(&e))?;
        let dir = source.parent().unwrap_or(Path::new("."));
        let name = read_name(&at, &raw.name)?;
        let scripts = load_scripts(&at, dir, &raw.scripts)?;
        let replicates = read_replicates(&at, raw.replicates.as_ref())?;
        let parts = Parts {
            at: &at,
            dir,
            scripts: &scripts,
        };
        let listed = raw
            .conditions
            .into_iter()
            .enumerate()
            .map(|(i, c)| parts.listed(i, c))
            .collect::<Result<Vec<_>, _>>()?;
        let (axes, factorial) = parts.factorial(raw.axes)?;
        let conditions = combine_conditions(&at, &listed, &axes, factorial, raw.combine)?;
        check_names(&at, &conditions, &scripts)?;
        let baseline = read_baseline(&at, raw.baseline.as_ref(), &conditions)?;
        Ok(Sweep {
            source: source.to_path_buf(),
            name,
            description: raw.description,
            scripts,
            replicates,
            baseline,
            listed_column: !listed.is_empty() && !axes.is_empty(),
            axes,
            conditions,
            text: text.to_string(),
        })
    }

    /// An error about a condition found after loading (when its scripts are materialised or
    /// checked), placed at the first part of the sweep file it comes from.
    pub fn condition_error(&self, condition: &Condition, message: impl Into<String>) -> SweepError {
        let file = self.source.display().to_string();
        let at = Locator::new(&self.text, Indices::FromOne).in_file(&file);
        let first = condition.origin.first().cloned().unwrap_or_default();
        let field = condition
            .origin
            .iter()
            .map(|steps| at.name(steps))
            .collect::<Vec<_>>()
            .join(" + ");
        at.error_at(at.span_of(&first), field, message)
    }

    /// What `design.json` records: everything the reports need besides the runs.
    pub fn record(&self) -> DesignRecord {
        DesignRecord {
            sweep: self.name.clone(),
            description: self.description.clone(),
            baseline: self.baseline.clone(),
            axes: self.axes.clone(),
            listed_column: self.listed_column,
            scripts: self
                .scripts
                .iter()
                .map(|s| ScriptRecord {
                    name: s.script.name.clone(),
                    source: s.written.clone(),
                })
                .collect(),
            conditions: self
                .conditions
                .iter()
                .map(|c| ConditionRecord {
                    name: c.name.clone(),
                    listed: c.listed.clone(),
                    levels: c.levels.clone(),
                    settings: c.settings.describe(),
                })
                .collect(),
        }
    }
}

impl Condition {
    /// This factorial combination with one more axis's level.
    fn with(&self, axis: &str, level: &Level) -> Condition {
        let part = format!("{axis}={}", level.name);
        let mut origin = self.origin.clone();
        origin.push(level.origin.clone());
        let mut levels = self.levels.clone();
        levels.push((axis.to_string(), level.name.clone()));
        Condition {
            name: if self.name.is_empty() {
                part
            } else {
                format!("{},{part}", self.name)
            },
            listed: None,
            levels,
            settings: self.settings.then(&level.settings),
            origin,
        }
    }

    /// This listed condition with a factorial combination laid over it.
    fn crossed_with(&self, factorial: &Condition) -> Condition {
        Condition {
            name: format!("{},{}", self.name, factorial.name),
            listed: Some(self.name.clone()),
            levels: factorial.levels.clone(),
            settings: self.settings.then(&factorial.settings),
            origin: self
                .origin
                .iter()
                .chain(&factorial.origin)
                .cloned()
                .collect(),
        }
    }
}

/// One level of an axis.
struct Level {
    name: String,
    settings: Settings,
    origin: Vec<Step>,
}

/// What parsing the parts of a sweep file needs.
struct Parts<'a> {
    at: &'a Locator<'a>,
    dir: &'a Path,
    scripts: &'a [SweepScript],
}

impl Parts<'_> {
    fn listed(&self, index: usize, raw: RawSettings) -> Result<Condition, SweepError> {
        let origin = vec![Step::key("condition"), Step::Element(index)];
        if !is_safe(&raw.name, CONDITION_EXTRA) {
            return Err(self.bad_name(&origin, &raw.name, "`-`, `_`, `.`, `=`, `,` or `+`"));
        }
        Ok(Condition {
            name: raw.name.clone(),
            listed: Some(raw.name.clone()),
            levels: Vec::new(),
            settings: self.settings(&origin, raw)?,
            origin: vec![origin],
        })
    }

    fn bad_name(&self, origin: &[Step], name: &str, allowed: &str) -> SweepError {
        let mut steps = origin.to_vec();
        steps.push(Step::key("name"));
        self.at.error(
            &steps,
            format!("`{name}` must be letters, digits, {allowed} (it names a directory)"),
        )
    }

    fn settings(&self, origin: &[Step], raw: RawSettings) -> Result<Settings, SweepError> {
        let within = |key: &str| {
            let mut steps = origin.to_vec();
            steps.push(Step::key(key));
            steps
        };
        self.check_controller(&raw.controller, &within("controller"))?;
        let used: Vec<&str> = self
            .scripts
            .iter()
            .flat_map(|s| s.script.phases.iter().map(|p| p.environment.as_str()))
            .collect();
        let mut environments = BTreeMap::new();
        for (written, replacement) in raw.environments {
            let mut steps = within("environments");
            steps.push(Step::key(&written));
            if !used.contains(&written.as_str()) {
                let mut names = used.clone();
                names.sort();
                names.dedup();
                return Err(self.at.error(
                    &steps,
                    format!(
                        "no phase of the scripts uses `{written}` (they use {})",
                        names.join(", ")
                    ),
                ));
            }
            let path = self.dir.join(&replacement);
            if !path.is_file() {
                return Err(self
                    .at
                    .error(&steps, format!("no such file: {}", path.display())));
            }
            environments.insert(
                written,
                Substitute {
                    written: replacement,
                    path,
                },
            );
        }
        Ok(Settings {
            controller: raw.controller,
            environments,
            environment: raw.environment,
        })
    }

    /// Unknown parameters and wrong types, by the controller's own parser. Values are checked
    /// once combined with each script (a value may be valid only with the script's others).
    fn check_controller(&self, table: &toml::Table, at: &[Step]) -> Result<(), SweepError> {
        match ConarParams::default().with_overrides(table, "", "") {
            Err(ParamError::Field(LocatedError { field, message, .. })) => {
                let mut steps = at.to_vec();
                steps.extend(Step::keys(&field));
                Err(self.at.error(&steps, message))
            }
            _ => Ok(()),
        }
    }

    /// The `[[axis]]` blocks' names, and every combination of their levels, the first axis
    /// varying slowest; one unnamed combination of no levels when there are no axes.
    fn factorial(&self, raw: Vec<RawAxis>) -> Result<(Vec<String>, Vec<Condition>), SweepError> {
        let mut axes = Vec::new();
        let mut factorial = vec![Condition {
            name: String::new(),
            listed: None,
            levels: Vec::new(),
            settings: Settings::default(),
            origin: Vec::new(),
        }];
        for (a, axis) in raw.into_iter().enumerate() {
            let (axis_name, levels) = self.axis(a, axis, &axes)?;
            let axis_name_ref = &axis_name;
            factorial = factorial
                .iter()
                .flat_map(|combination| {
                    levels
                        .iter()
                        .map(move |l| combination.with(axis_name_ref, l))
                })
                .collect();
            axes.push(axis_name);
        }
        Ok((axes, factorial))
    }

    fn axis(
        &self,
        index: usize,
        raw: RawAxis,
        earlier: &[String],
    ) -> Result<(String, Vec<Level>), SweepError> {
        let steps = |rest: &[Step]| {
            let mut s = vec![Step::key("axis"), Step::Element(index)];
            s.extend_from_slice(rest);
            s
        };
        let name = raw.name;
        if !is_safe(&name, "") || FIXED_COLUMNS.contains(&name.as_str()) || earlier.contains(&name)
        {
            return Err(self.at.error(
                &steps(&[Step::key("name")]),
                format!(
                    "`{name}` must be letters, digits, `-`, `_` or `.`, used once, and none of {} (it names a column of results.csv)",
                    FIXED_COLUMNS.join(", ")
                ),
            ));
        }
        if raw.levels.is_empty() {
            return Err(self
                .at
                .error(&steps(&[Step::key("levels")]), "list at least one level"));
        }
        let mut levels: Vec<Level> = Vec::new();
        for (l, value) in raw.levels.into_iter().enumerate() {
            let origin = steps(&[Step::key("levels"), Step::Element(l)]);
            let level = match (value, &raw.param) {
                (toml::Value::Table(table), None) => self.table_level(&origin, table)?,
                (toml::Value::Table(_), Some(_)) => {
                    return Err(self.at.error(
                        &origin,
                        "a level is either a value of `param` or a table of settings (then leave `param` out)",
                    ));
                }
                (value, Some(param)) => self.value_level(&steps, &origin, param, value)?,
                (_, None) => {
                    return Err(self.at.error(
                        &origin,
                        "a value level needs the axis's `param` (e.g. param = \"repulsion.beta\"); or write the level as a table { name = ..., controller = { ... } }",
                    ));
                }
            };
            if levels.iter().any(|earlier| earlier.name == level.name) {
                return Err(self
                    .at
                    .error(&origin, format!("level `{}` is listed twice", level.name)));
            }
            levels.push(level);
        }
        Ok((name, levels))
    }

    fn table_level(&self, origin: &[Step], table: toml::Table) -> Result<Level, SweepError> {
        let raw: RawSettings =
            toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    let message = e.message().trim().to_string();
                    let mut steps = origin.to_vec();
                    if let Some(field) = message
                        .strip_prefix("unknown field `")
                        .and_then(|rest| rest.split('`').next())
                    {
                        steps.push(Step::key(field));
                    }
                    self.at.error::<SweepError>(&steps, message)
                })?;
        if !is_safe(&raw.name, "+") {
            return Err(self.bad_name(origin, &raw.name, "`-`, `_`, `.` or `+`"));
        }
        Ok(Level {
            name: raw.name.clone(),
            settings: self.settings(origin, raw)?,
            origin: origin.to_vec(),
        })
    }

    fn value_level(
        &self,
        axis: &dyn Fn(&[Step]) -> Vec<Step>,
        origin: &[Step],
        param: &str,
        value: toml::Value,
    ) -> Result<Level, SweepError> {
        let name = level_name(&value);
        let settings = match param.strip_prefix(ENVIRONMENT_PARAM) {
            Some(path) => Settings {
                environment: nest(path, value),
                ..Settings::default()
            },
            None => {
                let controller = nest(param, value);
                if let Err(ParamError::Field(LocatedError { field, message, .. })) =
                    ConarParams::default().with_overrides(&controller, "", "")
                {
                    // An unknown parameter is the `param`'s fault, a wrong type the level's.
                    let (steps, message) = if message.starts_with("unknown parameter") {
                        (axis(&[Step::key("param")]), format!("`{field}`: {message}"))
                    } else {
                        (origin.to_vec(), message)
                    };
                    return Err(self.at.error(&steps, message));
                }
                Settings {
                    controller,
                    ..Settings::default()
                }
            }
        };
        Ok(Level {
            name,
            settings,
            origin: origin.to_vec(),
        })
    }
}

/// The sweep's name, refused unless it is safe as the output directory's name.
fn read_name(at: &Locator, name: &Spanned<String>) -> Result<String, SweepError> {
    let value = name.get_ref().clone();
    if !is_safe(&value, "") {
        return Err(at.error_at(
            name.span(),
            "name",
            format!(
                "`{value}` must be letters, digits, `-`, `_` or `.` (it names the output directory)"
            ),
        ));
    }
    Ok(value)
}

/// The replicates of every script when the sweep overrides them (at least 1); `None` leaves
/// each script its own.
fn read_replicates(
    at: &Locator,
    replicates: Option<&Spanned<i64>>,
) -> Result<Option<usize>, SweepError> {
    match replicates {
        Some(n) if *n.get_ref() < 1 => Err(at.error_at(
            n.span(),
            "replicates",
            format!("must be at least 1, found {}", n.get_ref()),
        )),
        Some(n) => Ok(Some(*n.get_ref() as usize)),
        None => Ok(None),
    }
}

/// The sweep's conditions: the `listed` ones, the `factorial` ones over `axes`, or both,
/// appended or crossed as `combine` says; refused when there are none at all.
fn combine_conditions(
    at: &Locator,
    listed: &[Condition],
    axes: &[String],
    factorial: Vec<Condition>,
    combine: Combine,
) -> Result<Vec<Condition>, SweepError> {
    Ok(match (listed.is_empty(), axes.is_empty(), combine) {
        (true, true, _) => {
            return Err(at.error_at(
                0..0,
                "condition",
                "a sweep needs at least one [[condition]] or [[axis]]",
            ));
        }
        (false, true, _) => listed.to_vec(),
        (true, false, _) => factorial,
        (false, false, Combine::Append) => listed.iter().cloned().chain(factorial).collect(),
        (false, false, Combine::Cross) => listed
            .iter()
            .flat_map(|l| factorial.iter().map(move |f| l.crossed_with(f)))
            .collect(),
    })
}

/// The condition the others are tested against: the one `baseline` names, or the first.
fn read_baseline(
    at: &Locator,
    baseline: Option<&Spanned<String>>,
    conditions: &[Condition],
) -> Result<String, SweepError> {
    match baseline {
        None => Ok(conditions[0].name.clone()),
        Some(b) if conditions.iter().any(|c| &c.name == b.get_ref()) => Ok(b.get_ref().clone()),
        Some(b) => Err(at.error_at(
            b.span(),
            "baseline",
            format!(
                "no condition is named `{}` (the first are: {})",
                b.get_ref(),
                first_names(conditions)
            ),
        )),
    }
}

fn load_scripts(
    at: &Locator,
    dir: &Path,
    written: &Spanned<Vec<Spanned<String>>>,
) -> Result<Vec<SweepScript>, SweepError> {
    if written.get_ref().is_empty() {
        return Err(at.error_at(
            written.span(),
            "scripts",
            "list at least one experiment script",
        ));
    }
    let mut scripts: Vec<SweepScript> = Vec::new();
    for (i, entry) in written.get_ref().iter().enumerate() {
        let field = format!("scripts[{}]", i + 1);
        let path = dir.join(entry.get_ref());
        let text = toml_locate::read_text(&path).map_err(|e| {
            at.error_at::<SweepError>(entry.span(), &field, format!("{}: {e}", path.display()))
        })?;
        let script = Script::from_str(&text, &path)?;
        if scripts.iter().any(|s| s.script.name == script.name) {
            return Err(at.error_at(
                entry.span(),
                &field,
                format!(
                    "a second script named `{}` (script names name directories)",
                    script.name
                ),
            ));
        }
        if script.name == ENVIRONMENTS_DIR {
            return Err(at.error_at(
                entry.span(),
                &field,
                format!("a script may not be named `{ENVIRONMENTS_DIR}` (a condition's environment files go there)"),
            ));
        }
        scripts.push(SweepScript {
            written: entry.get_ref().clone(),
            path,
            text,
            script,
        });
    }
    Ok(scripts)
}

fn check_names(
    at: &Locator,
    conditions: &[Condition],
    scripts: &[SweepScript],
) -> Result<(), SweepError> {
    let plots: Vec<String> = scripts
        .iter()
        .map(|s| sinar_analysis::box_plot::file_name(&s.script.name))
        .collect();
    for (i, c) in conditions.iter().enumerate() {
        let clash = if conditions[..i].iter().any(|e| e.name == c.name) {
            Some(format!("a second condition is named `{}`", c.name))
        } else if OUTPUT_FILES.contains(&c.name.as_str()) || plots.contains(&c.name) {
            Some(format!("`{}` is the name of an output file", c.name))
        } else {
            None
        };
        if let Some(message) = clash {
            let first = c.origin.first().cloned().unwrap_or_default();
            let field = c
                .origin
                .iter()
                .map(|s| at.name(s))
                .collect::<Vec<_>>()
                .join(" + ");
            return Err(at.error_at(at.span_of(&first), field, message));
        }
    }
    Ok(())
}

fn first_names(conditions: &[Condition]) -> String {
    let mut names: Vec<String> = conditions
        .iter()
        .take(8)
        .map(|c| format!("`{}`", c.name))
        .collect();
    if conditions.len() > 8 {
        names.push("...".into());
    }
    names.join(", ")
}

/// `design.json`: the expanded design as the reports and `sinar merge` read it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignRecord {
    /// The sweep's name.
    pub sweep: String,
    /// The sweep's description.
    pub description: String,
    /// The baseline condition's name.
    pub baseline: String,
    /// Axis names, in order.
    pub axes: Vec<String>,
    /// Whether `results.csv` has a `listed` column.
    pub listed_column: bool,
    /// The sweep's scripts, in order.
    pub scripts: Vec<ScriptRecord>,
    /// The expanded design's conditions, in order.
    pub conditions: Vec<ConditionRecord>,
}

/// A script of the design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScriptRecord {
    /// The script's `name`: its file `<condition>/<name>.toml` and run directory `<condition>/<name>/`.
    pub name: String,
    /// As the sweep file writes it.
    pub source: String,
}

/// A condition of the design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionRecord {
    /// The condition's directory name.
    pub name: String,
    /// The listed condition it comes from, if any.
    pub listed: Option<String>,
    /// (axis, level), in axis order.
    pub levels: Vec<(String, String)>,
    /// [`Settings::describe`].
    pub settings: String,
}

impl DesignRecord {
    /// The design as `design.json` holds it: pretty JSON ending in a newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("a design serialises");
        text.push('\n');
        text
    }

    /// Reads a sweep's `design.json`.
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let text = std::fs::read_to_string(path).map_err(super::error::io_error(path))?;
        serde_json::from_str(&text).map_err(|e| {
            SweepError::Mismatch(format!(
                "{}:{}:{}: not a sweep's design.json: {e}",
                path.display(),
                e.line(),
                e.column()
            ))
        })
    }
}
