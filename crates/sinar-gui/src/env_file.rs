//! Writing an environment into the text of its file (`toml_edit`): the file's comments, layout
//! and the keys it spells out stay; a value that changed is rewritten in place; a key new to the
//! file is written only where it differs from its default; objects and start poses that did not
//! change keep their tables as they were, comments included.
//!
//! What is written is read back and compared with the environment: should the edited text not
//! give the same environment, the canonical text (`Environment::to_toml_string`) is written
//! instead, so a save never changes the world it saves.

use sinar_world::{Environment, ObjectClass, ObjectDef, RobotParams, StartPose};
use std::path::Path;
use toml_edit::{ArrayOfTables, DocumentMut, Item, TableLike};

/// The text to write: `env` in the layout of `source` (the file's text as read), or in the
/// defaults-free layout of a new file without one.
pub struct Written {
    /// The file's new text.
    pub text: String,
    /// False where the edited text would not read back as `env` and the canonical text was
    /// used instead.
    pub kept_layout: bool,
}

/// `env` written into `source`, for the file at `target` (whose name is the environment's
/// name where the file gives none).
pub fn write_into(source: Option<&str>, env: &Environment, target: &Path) -> Written {
    let canonical = env.to_toml_string();
    let edited = edit(source, env, &canonical, target);
    match edited {
        Some(text) if reads_back_as(&text, env, target) => Written {
            text,
            kept_layout: true,
        },
        _ => Written {
            text: canonical,
            kept_layout: false,
        },
    }
}

/// Whether `text`, read as the file at `target`, is `env`.
pub fn reads_back_as(text: &str, env: &Environment, target: &Path) -> bool {
    Environment::from_toml_str(text, &target.display().to_string())
        .is_ok_and(|e| e.to_toml_string() == env.to_toml_string())
}

fn edit(source: Option<&str>, env: &Environment, canonical: &str, target: &Path) -> Option<String> {
    // The canonical text read with `toml_edit`, for its order of keys.
    let full: DocumentMut = canonical.parse().ok()?;
    let mut doc: DocumentMut = match source {
        Some(text) => text.parse().ok()?,
        None => DocumentMut::new(),
    };
    let mut defaults = file_defaults()?;
    if let Some(stem) = target.file_stem() {
        defaults.insert("name".into(), stem.to_string_lossy().into_owned().into());
    }
    merge(
        doc.as_table_mut(),
        full.as_table(),
        &defaults,
        &["start", "object"],
        true,
    );
    let start_default = toml::Table::from_iter([("heading_deg".to_string(), 0.0.into())]);
    merge_entries(
        &mut doc,
        "start",
        &entries(&full, "start"),
        |i, t| start_of(t).is_some_and(|s| env.start_poses().get(i) == Some(&s)),
        |_| start_default.clone(),
    );
    merge_entries(
        &mut doc,
        "object",
        &entries(&full, "object"),
        |i, t| object_of(t).is_some_and(|o| env.objects().get(i) == Some(&o)),
        |i| {
            object_defaults(
                env.objects()
                    .get(i)
                    .map_or(ObjectClass::Repulsive, |o| o.class),
            )
        },
    );
    Some(doc.to_string())
}

/// The values a file may leave out at its top level and in `[robot]`.
fn file_defaults() -> Option<toml::Table> {
    let robot = toml::Value::try_from(RobotParams::default()).ok()?;
    Some(toml::Table::from_iter([
        ("walls".to_string(), true.into()),
        ("robot".to_string(), robot),
    ]))
}

/// What an object may leave out: its class (an obstacle) and its class's colour.
fn object_defaults(class: ObjectClass) -> toml::Table {
    let colour = match class {
        ObjectClass::Repulsive => "blue",
        ObjectClass::Attractive => "yellow",
    };
    let motion = toml::Table::from_iter([("bounce".to_string(), true.into())]);
    toml::Table::from_iter([
        ("class".to_string(), "repulsive".into()),
        ("colour".to_string(), colour.into()),
        ("motion".to_string(), motion.into()),
    ])
}

fn entries(full: &DocumentMut, key: &str) -> Vec<toml_edit::Table> {
    full.get(key)
        .and_then(Item::as_array_of_tables)
        .map(|a| a.iter().cloned().collect())
        .unwrap_or_default()
}

/// A start pose as the file's table gives it (heading 0 when left out).
fn start_of(t: &toml::Table) -> Option<StartPose> {
    let mut t = t.clone();
    t.entry("heading_deg").or_insert(0.0.into());
    toml::Value::Table(t).try_into().ok()
}

/// An object as the file's table gives it: the class's other names and the defaults of class
/// and colour resolved as the environment reader does.
fn object_of(t: &toml::Table) -> Option<ObjectDef> {
    let mut t = t.clone();
    let class = match t.get("class").map(|c| c.as_str()) {
        None => ObjectClass::Repulsive,
        Some(Some("repulsive" | "obstacle")) => ObjectClass::Repulsive,
        Some(Some("attractive" | "target")) => ObjectClass::Attractive,
        Some(_) => return None,
    };
    let class_value = toml::Value::try_from(class).ok()?;
    t.insert("class".into(), class_value);
    if !t.contains_key("colour") {
        let named = object_defaults(class).remove("colour")?;
        t.insert("colour".into(), named);
    }
    toml::Value::Table(t).try_into().ok()
}

/// Rewrites the array of tables `key` of `doc` to hold `wanted`, in order. An entry that did
/// not change keeps its table as it is (`unchanged(i, table)`: whether the file's `table` is
/// entry `i` as it is now), found at its own position first, so that a deletion or an insertion
/// does not move comments onto another entry. A changed entry is merged into the file's table
/// at its position; an entry new to the file gets a table of its own, without the keys
/// `defaults(i)` says it may leave out.
fn merge_entries(
    doc: &mut DocumentMut,
    key: &str,
    wanted: &[toml_edit::Table],
    unchanged: impl Fn(usize, &toml::Table) -> bool,
    defaults: impl Fn(usize) -> toml::Table,
) {
    let old: Vec<toml_edit::Table> = match doc.remove(key) {
        Some(Item::ArrayOfTables(a)) => a.into_iter().collect(),
        _ => Vec::new(),
    };
    let old_values: Vec<Option<toml::Table>> = old.iter().map(|t| table_value(t)).collect();
    let mut taken = vec![false; old.len()];
    let mut picked = vec![None; wanted.len()];
    for (i, pick) in picked.iter_mut().enumerate() {
        *pick = std::iter::once(i)
            .chain(0..old.len())
            .filter(|&j| j < old.len() && !taken[j])
            .find(|&j| old_values[j].as_ref().is_some_and(|v| unchanged(i, v)));
        if let Some(j) = *pick {
            taken[j] = true;
        }
    }
    // The tables keep the places in the file that the entries held, in the entries' new order
    // (the file is written in the order of these places).
    let mut places: Vec<isize> = old.iter().filter_map(toml_edit::Table::position).collect();
    places.sort_unstable();
    let mut places = places.into_iter();
    let mut old: Vec<Option<toml_edit::Table>> = old.into_iter().map(Some).collect();
    let mut out = ArrayOfTables::new();
    for (i, entry) in wanted.iter().enumerate() {
        let table = match picked[i] {
            Some(j) => old[j].take().expect("each table is picked once"),
            None => {
                let mut table = match old.get_mut(i) {
                    Some(slot) if !taken[i] => {
                        taken[i] = true;
                        slot.take().expect("not taken yet")
                    }
                    _ => toml_edit::Table::new(),
                };
                merge(&mut table, entry, &defaults(i), &[], false);
                table
            }
        };
        let mut table = table;
        if table.position().is_some() {
            table.set_position(places.next());
        }
        out.push(table);
    }
    if !out.is_empty() {
        doc.insert(key, Item::ArrayOfTables(out));
    }
}

/// Makes `target` hold what `full` holds: keys it has are kept where their values are the same
/// and rewritten in place (their comments kept) where not, keys `full` lacks are removed, and
/// keys it lacks are added, in `full`'s order, unless `defaults` gives them the same value.
/// `skip` are left alone. A table new to the file is a `[section]` at the `root`, an inline
/// table below it.
fn merge(
    target: &mut dyn TableLike,
    full: &dyn TableLike,
    defaults: &toml::Table,
    skip: &[&str],
    root: bool,
) {
    let empty = toml::Table::new();
    let sub_defaults = |k: &str| {
        defaults
            .get(k)
            .and_then(toml::Value::as_table)
            .unwrap_or(&empty)
    };
    let keys: Vec<String> = target.iter().map(|(k, _)| k.to_string()).collect();
    for k in keys.iter().filter(|k| !skip.contains(&k.as_str())) {
        let Some(want) = full.get(k) else {
            target.remove(k);
            continue;
        };
        let Some(item) = target.get_mut(k) else {
            continue;
        };
        match (want.as_table_like(), item.as_table_like_mut()) {
            (Some(sub), Some(inner)) => merge(inner, sub, sub_defaults(k), &[], false),
            _ => {
                if let Some(value) = item_value(want) {
                    set_value(item, &value);
                }
            }
        }
    }
    for (k, want) in full.iter() {
        if skip.contains(&k) || target.contains_key(k) {
            continue;
        }
        let Some(value) = item_value(want) else {
            continue;
        };
        if defaults.get(k).is_some_and(|d| same(d, &value)) {
            continue;
        }
        let item = match want.as_table_like() {
            Some(sub) => {
                let mut table = toml_edit::Table::new();
                merge(&mut table, sub, sub_defaults(k), &[], false);
                if table.is_empty() {
                    continue;
                }
                if root {
                    Item::Table(table)
                } else {
                    Item::Value(toml_edit::Value::InlineTable(table.into_inline_table()))
                }
            }
            None => Item::Value(to_edit(&value)),
        };
        target.insert(k, item);
    }
}

/// Sets `item` to `want` unless it already says the same; a value keeps its decor (the spaces
/// around it and a comment after it).
fn set_value(item: &mut Item, want: &toml::Value) {
    if item_value(item).is_some_and(|have| same(&have, want)) {
        return;
    }
    let mut value = to_edit(want);
    if let Some(old) = item.as_value() {
        *value.decor_mut() = old.decor().clone();
    }
    *item = Item::Value(value);
}

/// Whether two values mean the same (an integer is the float of the same number).
fn same(a: &toml::Value, b: &toml::Value) -> bool {
    use toml::Value::{Array, Float, Integer, Table};
    match (a, b) {
        (Integer(x), Float(y)) | (Float(y), Integer(x)) => *x as f64 == *y,
        (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b)),
        (Table(x), Table(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

/// A `toml_edit` item as a plain value (through its TOML text, which both crates agree on).
fn item_value(item: &Item) -> Option<toml::Value> {
    match item {
        Item::Value(v) => {
            let mut v = v.clone();
            v.decor_mut().clear();
            let t: toml::Table = toml::from_str(&format!("v = {v}")).ok()?;
            t.get("v").cloned()
        }
        Item::Table(t) => table_value(t).map(toml::Value::Table),
        Item::ArrayOfTables(a) => a
            .iter()
            .map(|t| table_value(t).map(toml::Value::Table))
            .collect::<Option<Vec<_>>>()
            .map(toml::Value::Array),
        Item::None => None,
    }
}

fn table_value(t: &dyn TableLike) -> Option<toml::Table> {
    t.iter()
        .map(|(k, item)| Some((k.to_string(), item_value(item)?)))
        .collect()
}

/// A plain value as a `toml_edit` one; whole floats are written as integers (`[12, 50]`, as
/// the repository's files are), which the environment reader takes for floats.
fn to_edit(v: &toml::Value) -> toml_edit::Value {
    match v {
        toml::Value::String(s) => s.as_str().into(),
        toml::Value::Integer(i) => (*i).into(),
        toml::Value::Float(f) if f.fract() == 0.0 && f.abs() < 1e15 => (*f as i64).into(),
        toml::Value::Float(f) => (*f).into(),
        toml::Value::Boolean(b) => (*b).into(),
        toml::Value::Datetime(d) => d.to_string().into(),
        toml::Value::Array(items) => toml_edit::Value::Array(items.iter().map(to_edit).collect()),
        toml::Value::Table(t) => {
            let mut inline = toml_edit::InlineTable::new();
            for (k, v) in t {
                inline.insert(k, to_edit(v));
            }
            toml_edit::Value::InlineTable(inline)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn environments() -> Vec<(std::path::PathBuf, String)> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments");
        let mut all: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p, text)
            })
            .collect();
        all.sort();
        assert!(all.len() >= 3);
        all
    }

    #[test]
    fn an_unchanged_environment_is_written_as_its_file_was() {
        for (path, text) in environments() {
            let env = Environment::load(&path).unwrap();
            let written = write_into(Some(&text), &env, &path);
            assert!(written.kept_layout, "{}", path.display());
            assert_eq!(written.text, text, "{}", path.display());
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// Edits of a repository environment (objects and robots moved, one deleted, one
        /// copied) are written into its text, which then reads back as the edited world.
        #[test]
        fn edits_are_written_into_the_file_and_read_back(
            file in 0usize..64,
            moves in proptest::collection::vec((0usize..64, -4i32..=4, -4i32..=4), 0..6),
            delete in proptest::option::of(0usize..64),
            copy in proptest::option::of(0usize..64),
        ) {
            let all = environments();
            let (path, text) = &all[file % all.len()];
            let mut env = Environment::load(path).unwrap();
            let n = env.objects().len();
            for &(k, dx, dy) in &moves {
                if n > 0 {
                    env.objects_mut()[k % n].shape.translate([dx as f64 * 0.5, dy as f64]);
                }
            }
            if let Some(k) = copy.filter(|_| n > 0) {
                let mut c = env.objects()[k % n].clone();
                c.name = None;
                env.objects_mut().push(c);
            }
            if let Some(k) = delete.filter(|_| n > 1) {
                env.objects_mut().remove(k % n);
            }
            // Not every edit is a valid world; those that are must be written faithfully.
            if env.check().is_ok() {
                let written = write_into(Some(text), &env, path);
                proptest::prop_assert!(written.kept_layout, "{}", path.display());
                proptest::prop_assert!(reads_back_as(&written.text, &env, path));
                let comments = |t: &str| t.lines().filter(|l| l.trim_start().starts_with('#')).count();
                if delete.is_none() {
                    proptest::prop_assert!(comments(&written.text) >= comments(text));
                }
            }
        }
    }

    #[test]
    fn a_moved_start_changes_only_its_values() {
        let text = "# a room\nsize = [100, 80] # wide\n\n[[start]]\nname = \"a\" # the one\nx = 10\ny = 20\n";
        let mut table: toml::Table = toml::from_str(text).unwrap();
        table["start"][0]["x"] = toml::Value::Float(12.5);
        let env = Environment::from_toml_str(&toml::to_string(&table).unwrap(), "t.toml").unwrap();
        let written = write_into(Some(text), &env, Path::new("t.toml"));
        assert_eq!(
            written.text,
            "# a room\nsize = [100, 80] # wide\n\n[[start]]\nname = \"a\" # the one\nx = 12.5\ny = 20\n"
        );
    }

    #[test]
    fn a_new_file_holds_only_what_differs_from_the_defaults() {
        let text = "name = \"n\"\nsize = [100, 80]\nwalls = true\n[robot]\nradius = 3\nrange = 40\n\
                    [[start]]\nname = \"a\"\nx = 10\ny = 20\nheading_deg = 0\n\
                    [[object]]\nshape = \"disc\"\ncentre = [50, 40]\nradius = 5\nclass = \"target\"\n\
                    colour = \"yellow\"\nmotion = { velocity = [0.5, 0], bounce = true }\n";
        let env = Environment::from_toml_str(text, "t").unwrap();
        let written = write_into(None, &env, Path::new("other.toml"));
        assert!(written.kept_layout);
        assert_eq!(
            written.text,
            "name = \"n\"\nsize = [100, 80]\n\n[robot]\nrange = 40\n\n[[start]]\nname = \"a\"\nx = 10\ny = 20\n\n\
             [[object]]\nshape = \"disc\"\ncentre = [50, 40]\nradius = 5\nclass = \"attractive\"\n\
             motion = { velocity = [0.5, 0] }\n"
        );
    }

    #[test]
    fn added_and_deleted_entries_leave_the_others_tables_alone() {
        let text = "size = [100, 80]\n\n[[start]]\nname = \"a\"\nx = 10\ny = 10\n\n\
                    # the first box\n[[object]]\nshape = \"disc\"\ncentre = [50, 40]\nradius = 5\n\n\
                    # the second box\n[[object]]\nshape = \"disc\" # round\ncentre = [80, 40]\nradius = 5\n";
        let mut env = Environment::from_toml_str(text, "t.toml").unwrap();
        let t = Path::new("t.toml");
        let first = env.objects_mut().remove(0);
        env.objects_mut().push(first);
        let written = write_into(Some(text), &env, t);
        assert!(written.kept_layout);
        let second = written.text.find("# the second box").unwrap();
        let first = written.text.find("# the first box").unwrap();
        assert!(second < first, "{}", written.text);
        assert!(written.text.contains("shape = \"disc\" # round"));
        env.objects_mut().remove(0);
        let written = write_into(Some(text), &env, t);
        assert!(!written.text.contains("second box"), "{}", written.text);
        assert!(reads_back_as(&written.text, &env, t));
    }
}
