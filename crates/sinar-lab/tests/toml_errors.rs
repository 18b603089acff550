//! The five TOML readers (environments, experiment scripts, controller parameter files, sweeps,
//! room families) on bad input: arbitrary bytes and mutated copies of the repository's own files
//! (multi-byte UTF-8 characters among the edits) give an error value that names the file, the
//! line, the column and the field, and never a panic.

use conar::{ConarParams, ParamError};
use proptest::prelude::*;
use sinar_lab::sweep::{Sweep, SweepError};
use sinar_rooms::{Family, RoomsError};
use sinar_script::script::{Script, ScriptError};
use sinar_world::{Environment, EnvironmentError};
use std::path::{Path, PathBuf};
use toml_locate::LocatedError;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The repository's environment, experiment, sweep and room-family files, and a parameter file
/// with every key, each set with its reader.
fn originals() -> Vec<(Vec<String>, (&'static str, Reader))> {
    let read_dir = |dir: &str| -> Vec<String> {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        paths.sort();
        paths
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    };
    let params = vec![
        toml::to_string(&ConarParams::full()).unwrap(),
        "variant = \"punishment\"\ncolumns = 20\n[monotony]\nlambda_initial = 8000\n".to_string(),
    ];
    vec![
        (read_dir("environments"), READERS[0]),
        (read_dir("experiments"), READERS[1]),
        (params, READERS[2]),
        (read_dir("sweeps"), READERS[3]),
        (read_dir("rooms"), READERS[4]),
    ]
}

/// Where an error says it is: `Some((line, column, field))` for content errors.
type Place = Option<(usize, usize, String)>;

fn environment(text: &str) -> Result<(), (String, Place)> {
    match Environment::from_toml_str(text, "env.toml") {
        Ok(_) => Ok(()),
        Err(e) => Err(match &e {
            EnvironmentError::Invalid(LocatedError {
                line,
                column,
                field,
                ..
            }) => (e.to_string(), Some((*line, *column, field.clone()))),
            EnvironmentError::Io { .. } => (e.to_string(), None),
        }),
    }
}

fn script(text: &str) -> Result<(), (String, Place)> {
    match Script::from_str(text, Path::new("env.toml")) {
        Ok(_) => Ok(()),
        Err(e) => Err(match &e {
            ScriptError::Invalid(LocatedError {
                line,
                column,
                field,
                ..
            }) => (e.to_string(), Some((*line, *column, field.clone()))),
            _ => (e.to_string(), None),
        }),
    }
}

fn params(text: &str) -> Result<(), (String, Place)> {
    match ConarParams::from_toml_str(text, "env.toml") {
        Ok(_) => Ok(()),
        Err(e) => Err(match &e {
            ParamError::Syntax(LocatedError {
                line,
                column,
                field,
                ..
            })
            | ParamError::Field(LocatedError {
                line,
                column,
                field,
                ..
            }) => (e.to_string(), Some((*line, *column, field.clone()))),
            _ => (e.to_string(), None),
        }),
    }
}

fn sweep(text: &str) -> Result<(), (String, Place)> {
    // Placed in the repository's `sweeps/`, so that the scripts it names are found.
    match Sweep::from_str(text, &repo().join("sweeps/env.toml")) {
        Ok(_) => Ok(()),
        Err(e) => Err(match &e {
            SweepError::Invalid(LocatedError {
                line,
                column,
                field,
                ..
            }) => (
                e.to_string()
                    .replace(&repo().join("sweeps/").display().to_string(), ""),
                Some((*line, *column, field.clone())),
            ),
            // An error of another file (a script the sweep names): that file's reader's, above.
            _ => return Ok(()),
        }),
    }
}

fn rooms(text: &str) -> Result<(), (String, Place)> {
    match Family::from_toml_str(text, "env.toml") {
        Ok(_) => Ok(()),
        Err(e) => Err(match &e {
            RoomsError::Spec(LocatedError {
                line,
                column,
                field,
                ..
            }) => (e.to_string(), Some((*line, *column, field.clone()))),
            _ => (e.to_string(), None),
        }),
    }
}

type Reader = fn(&str) -> Result<(), (String, Place)>;
const READERS: [(&str, Reader); 5] = [
    ("environment", environment),
    ("script", script),
    ("parameters", params),
    ("sweep", sweep),
    ("room family", rooms),
];

/// An error's place lies in the text, and its message names the file and that place.
fn check_place(text: &str, message: &str, place: &Place) -> Result<(), TestCaseError> {
    prop_assert!(message.starts_with("env.toml"), "{message}");
    if let Some((line, column, field)) = place {
        let lines = text.split('\n').count();
        prop_assert!(
            (1..=lines).contains(line),
            "line {line} of {lines}: {message}"
        );
        prop_assert!(*column >= 1, "{message}");
        prop_assert!(!field.is_empty(), "{message}");
        let head = format!("env.toml:{line}:{column}: field `{field}`: ");
        prop_assert!(message.starts_with(&head), "{message}");
    }
    Ok(())
}

/// Text that TOML treats specially, and characters of more than one byte.
fn piece() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "é", "ü", "日本", "🦀", "\"", "'", "[", "]", "[[", "{", "}", "=", ",", ".", "#", "\n",
        "\\", "-", "1", "x", " ", "\t", "\u{0}", "\r", "é=,[}",
    ])
    .prop_map(str::to_string)
}

/// `text` with `edits` applied: each (position, delete, insert) removes up to `delete`
/// characters at the character nearest `position` and puts `insert` there.
fn mutate(text: &str, edits: &[(usize, usize, String)]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for (position, delete, insert) in edits {
        let at = position % (chars.len() + 1);
        let end = (at + delete).min(chars.len());
        chars.splice(at..end, insert.chars());
    }
    chars.into_iter().collect()
}

/// Numbers a mutation puts in place of one in a file: huge, tiny, negative, zero, not a number,
/// infinite, and integers at the edge of 64 bits.
const EXTREMES: [&str; 18] = [
    "1e308",
    "-1e308",
    "1e15",
    "-1e15",
    "1e-300",
    "-1e-300",
    "5e-324",
    "0",
    "-0.0",
    "-1",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "9223372036854775807",
    "-9223372036854775808",
    "1.7976931348623157e308",
];

/// The byte ranges of the numbers in `text` (digits, with a sign, a fraction and an exponent).
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if !starts {
            i += 1;
            continue;
        }
        let from = if i > 0 && bytes[i - 1] == b'-' {
            i - 1
        } else {
            i
        };
        let mut j = i;
        while j < bytes.len()
            && (bytes[j].is_ascii_digit()
                || bytes[j] == b'.'
                || bytes[j] == b'e'
                || bytes[j] == b'_'
                || (matches!(bytes[j], b'-' | b'+') && bytes[j - 1] == b'e'))
        {
            j += 1;
        }
        found.push(from..j);
        i = j;
    }
    found
}

/// An environment that validates can be built into a world, stepped and drawn: validation's
/// bounds are what the world and the pictures handle.
fn usable(text: &str) -> Result<(), TestCaseError> {
    let Ok(env) = Environment::from_toml_str(text, "env.toml") else {
        return Ok(());
    };
    let pose = env.start_poses()[0].pose();
    let mut world = sinar_world::World::new(&env, &[pose], 1)
        .map_err(|e| TestCaseError::fail(format!("a valid environment makes no world: {e}")))?;
    for _ in 0..5 {
        world.step(&[sensorimotor::MotorCommand::turn(5.0)]);
    }
    sinar_render::Scene::for_world(&world, sinar_render::RenderOptions::default())
        .map_err(|e| TestCaseError::fail(format!("a valid environment cannot be drawn: {e}")))?;
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// One number of a repository file replaced by an extreme one: an error that names its
    /// place, or a file that is still valid and then usable; never a panic.
    #[test]
    fn extreme_numbers_are_refused_or_usable(
        which in any::<prop::sample::Index>(),
        at in any::<prop::sample::Index>(),
        value in prop::sample::select(EXTREMES.to_vec()),
    ) {
        let sets = originals();
        for (texts, (name, read)) in sets {
            let original: &String = which.get(&texts);
            let spots = numbers(original);
            if spots.is_empty() {
                continue;
            }
            let spot = spots[at.index(spots.len())].clone();
            let text = format!("{}{value}{}", &original[..spot.start], &original[spot.end..]);
            match read(&text) {
                Err((message, place)) => check_place(&text, &message, &place)
                    .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?,
                Ok(()) if name == "environment" => usable(&text)?,
                Ok(()) => {}
            }
        }
    }

    /// Any bytes, read as the loaders read files (not UTF-8: an error naming the file) and as
    /// text: an error value or a valid file, never a panic.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let dir = std::env::temp_dir().join(format!("sinar-toml-errors-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("env.toml");
        std::fs::write(&path, &bytes).unwrap();
        let utf8 = std::str::from_utf8(&bytes).is_ok();
        let loaded = [
            Environment::load(&path).err().map(|e| e.to_string()),
            Script::load(&path).err().map(|e| e.to_string()),
            ConarParams::load(&path).err().map(|e| e.to_string()),
        ];
        for message in loaded.iter().flatten() {
            prop_assert!(message.contains(&path.display().to_string()), "{message}");
        }
        if !utf8 {
            prop_assert!(loaded.iter().all(Option::is_some));
        }
        let text = String::from_utf8_lossy(&bytes);
        for (name, read) in READERS {
            if let Err((message, place)) = read(&text) {
                check_place(&text, &message, &place).map_err(|e| {
                    TestCaseError::fail(format!("{name}: {e}"))
                })?;
            }
        }
    }

    /// A repository file with a few random edits: an error that names its place, or a file
    /// that is still valid; never a panic.
    #[test]
    fn mutated_files_never_panic(
        which in any::<prop::sample::Index>(),
        edits in prop::collection::vec((any::<usize>(), 0usize..4, piece()), 1..5),
    ) {
        let sets = originals();
        for (texts, (name, read)) in sets {
            let text = mutate(which.get::<String>(&texts), &edits);
            if let Err((message, place)) = read(&text) {
                check_place(&text, &message, &place)
                    .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
            }
        }
    }

    /// Junk in front of any line of a repository file: always an error, on that line.
    #[test]
    fn junk_before_a_line_is_an_error_on_that_line(
        which in any::<prop::sample::Index>(),
        line in any::<prop::sample::Index>(),
    ) {
        let sets = originals();
        for (texts, (name, read)) in sets {
            let original: &String = which.get(&texts);
            let mut lines: Vec<&str> = original.split('\n').collect();
            let at = line.index(lines.len());
            let junk = format!("é=,[}}{}", lines[at]);
            lines[at] = &junk;
            let text = lines.join("\n");
            let Err((message, place)) = read(&text) else {
                return Err(TestCaseError::fail(format!("{name}: accepted junk on line {}", at + 1)));
            };
            check_place(&text, &message, &place)
                .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
            prop_assert_eq!(place.map(|p| p.0), Some(at + 1), "{}: {}", name, message);
        }
    }
}
