//! Where a byte offset of a TOML text lies, as people name it: the line, the column and the
//! dotted path of the field (`object[2].radius`, `robot.rays`, `motion.velocity`).
//!
//! The path comes from `toml`'s own parse of the document ([`toml::de::DeTable`], whose keys
//! and values carry their byte spans), not from scanning the text, so it is right for any UTF-8
//! text. A text that does not parse is read with the parser's recovery, so a syntax error is
//! still placed in the field around it. The document is parsed only when a field is asked for,
//! so a file that loads without errors pays nothing.
//!
//! ```
//! use toml_locate::{Indices, Locator};
//! let text = "[[start]]\nx = 1\n[[start]]\nx = \"two\"\n";
//! let locator = Locator::new(text, Indices::FromZero);
//! let offset = text.find("\"two\"").unwrap();
//! assert_eq!(locator.line_column(offset), (4, 5));
//! assert_eq!(locator.field_at(offset), "start[1].x");
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;

pub use error::LocatedError;
use std::cell::OnceCell;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The path of [`Locator::field_at`] when an offset lies outside every field and table.
pub const TOP_LEVEL: &str = "(top level)";

/// How the elements of an array of tables are counted in a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Indices {
    /// `object[0]` is the first `[[object]]`.
    FromZero,
    /// `phase[1]` is the first `[[phase]]`, as a person counts the blocks.
    FromOne,
}

/// One step of a field's path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// A key of a table.
    Key(String),
    /// An element of an array, from 0 (spelt from 0 or 1 by the locator's [`Indices`]).
    Element(usize),
}

impl Step {
    /// The step to key `key`.
    pub fn key(key: &str) -> Step {
        Step::Key(key.to_string())
    }

    /// The steps of a dotted key path (`repulsion.beta`).
    pub fn keys(dotted: &str) -> impl Iterator<Item = Step> + '_ {
        dotted.split('.').map(Step::key)
    }
}

/// A key or table of the document with its spans.
#[derive(Clone, Debug)]
struct Field {
    path: Vec<Step>,
    /// The key's span; for an element of an array of tables, the element's.
    key: Range<usize>,
    value: Range<usize>,
    /// A table written with a header (`[robot]`, `[[object]]`): the keys below the header
    /// belong to it up to the next one.
    header: bool,
}

/// Turns byte offsets of one text into lines, columns and field paths, and makes the
/// [`LocatedError`]s of the file the text was read from.
pub struct Locator<'a> {
    text: &'a str,
    indices: Indices,
    /// The name errors give the text (a file's path as shown).
    file: &'a str,
    document: OnceCell<Spanned<DeTable<'a>>>,
    fields: OnceCell<Vec<Field>>,
}

impl<'a> Locator<'a> {
    /// A locator of `text`, its arrays' elements counted as `indices` says.
    pub fn new(text: &'a str, indices: Indices) -> Locator<'a> {
        Locator {
            text,
            indices,
            file: "",
            document: OnceCell::new(),
            fields: OnceCell::new(),
        }
    }

    /// The same locator, its errors naming the text `file`.
    pub fn in_file(mut self, file: &'a str) -> Locator<'a> {
        self.file = file;
        self
    }

    /// The text located in.
    pub fn text(&self) -> &'a str {
        self.text
    }

    /// An error at byte `span.start` about `field`.
    pub fn error_at<E: From<LocatedError>>(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> E {
        let (line, column) = self.line_column(span.start);
        E::from(LocatedError {
            file: self.file.to_string(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        })
    }

    /// An error about the field at `path`, placed at its key (or at the deepest part of the path
    /// the text writes, e.g. for a missing field).
    pub fn error<E: From<LocatedError>>(&self, path: &[Step], message: impl Into<String>) -> E {
        self.error_at(self.span_of(path), self.name(path), message)
    }

    /// A `toml` error of the whole text, placed where it points and naming the field it is
    /// about ([`Locator::field_of_error`]); `?` turns it into the reader's error.
    pub fn toml_error(&self, error: &toml::de::Error) -> LocatedError {
        let span = error.span().unwrap_or(0..0);
        self.error_at(span, self.field_of_error(error), error.message().trim())
    }

    /// The span of the key (or array element) at `path`, or of the deepest part of the path the
    /// text writes; `0..0` if it writes not even the first.
    pub fn span_of(&self, path: &[Step]) -> Range<usize> {
        let mut span = 0..0;
        let mut table: Option<&DeTable> = Some(self.document().get_ref());
        let mut array: Option<&[Spanned<DeValue>]> = None;
        for step in path {
            let next = match (step, table, array) {
                (Step::Key(key), Some(t), _) => t.get_key_value(key.as_str()).map(|(k, v)| {
                    span = k.span();
                    v
                }),
                (Step::Element(i), _, Some(items)) => items.get(*i).inspect(|v| {
                    span = v.span();
                }),
                _ => None,
            };
            let Some(next) = next else { break };
            (table, array) = match next.get_ref() {
                DeValue::Table(t) => (Some(t), None),
                DeValue::Array(a) => (None, Some(&a[..])),
                _ => (None, None),
            };
        }
        span
    }

    fn document(&self) -> &Spanned<DeTable<'a>> {
        self.document
            .get_or_init(|| DeTable::parse_recoverable(self.text).0)
    }

    /// The 1-based line and column (in characters) of byte `offset`; an offset past the end is
    /// the end, one inside a character is that character.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..floor_char_boundary(self.text, offset)];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, column)
    }

    /// The dotted path of the field at byte `offset`: the innermost key or array-of-tables
    /// element whose key or value covers it; else the last key written before it on its line
    /// (`columns = = 3`: the parser gives that key no value); else the table whose header comes
    /// last before it; else [`TOP_LEVEL`]. Elements of arrays of plain values are not indexed
    /// (the path names the field, `size`, not `size[1]`).
    pub fn field_at(&self, offset: usize) -> String {
        let field = self
            .field_covering(offset)
            .or_else(|| self.key_before_on_line(offset))
            .or_else(|| self.header_before(offset));
        match field {
            Some(field) => self.name(&field.path),
            None => TOP_LEVEL.to_string(),
        }
    }

    /// The field a `toml` error is about: for "missing field `x`", `x` in the table the error
    /// points at (the document when it points nowhere); otherwise [`Locator::field_at`] the
    /// start of its span.
    pub fn field_of_error(&self, error: &toml::de::Error) -> String {
        let span = error.span().unwrap_or(0..0);
        let Some(missing) = missing_field(error.message()) else {
            return self
                .broken_header_at(span.start)
                .unwrap_or_else(|| self.field_at(span.start));
        };
        let table = self
            .fields()
            .iter()
            .filter(|f| f.value == span)
            .max_by_key(|f| f.path.len());
        match table {
            Some(table) => format!("{}.{missing}", self.name(&table.path)),
            None if span.is_empty() && span.start == 0 => missing.to_string(),
            None => match self.field_at(span.start).as_str() {
                TOP_LEVEL => missing.to_string(),
                table => format!("{table}.{missing}"),
            },
        }
    }

    /// The table a header line names when the error is on that line (`[room` without its
    /// `]`): the parser cannot place such a line, and the keys around it are not what is wrong.
    fn broken_header_at(&self, offset: usize) -> Option<String> {
        let offset = floor_char_boundary(self.text, offset);
        let start = self.text[..offset].rfind('\n').map_or(0, |i| i + 1);
        let end = self.text[offset..]
            .find('\n')
            .map_or(self.text.len(), |i| offset + i);
        let line = self.text[start..end].trim();
        let name = line.strip_prefix('[')?.trim_start_matches('[');
        let name = name.split([']', '#']).next().unwrap_or("").trim();
        (!name.is_empty()).then(|| name.to_string())
    }

    /// The span of the key at `keys` (`["monotony", "lambda_initial"]`), or of the deepest of
    /// its leading keys that the text writes; `None` if it writes not even the first.
    pub fn key_span(&self, keys: &[&str]) -> Option<Range<usize>> {
        (1..=keys.len()).rev().find_map(|n| {
            let path: Vec<Step> = keys[..n].iter().map(|k| Step::Key(k.to_string())).collect();
            self.fields()
                .iter()
                .filter(|f| f.path == path)
                .map(|f| f.key.clone())
                .min_by_key(|span| span.start)
        })
    }

    /// The span of the `n`th (from 0) element of the array of tables `key` at the top level
    /// (its `[[key]]` header).
    pub fn element_span(&self, key: &str, n: usize) -> Option<Range<usize>> {
        let path = [Step::Key(key.to_string()), Step::Element(n)];
        self.fields()
            .iter()
            .find(|f| f.path == path)
            .map(|f| f.value.clone())
    }

    fn fields(&self) -> &[Field] {
        self.fields.get_or_init(|| {
            let mut fields = Vec::new();
            collect(
                self.text,
                self.document().get_ref(),
                &mut Vec::new(),
                &mut fields,
            );
            fields
        })
    }

    /// The deepest field whose key or value covers `offset`; of equally deep ones, the shortest.
    fn field_covering(&self, offset: usize) -> Option<&Field> {
        let covers = |span: &Range<usize>| {
            span.contains(&offset) || (span.is_empty() && span.start == offset)
        };
        self.fields()
            .iter()
            .filter(|f| covers(&f.key) || covers(&f.value))
            .min_by_key(|f| {
                let width = if covers(&f.key) {
                    f.key.len()
                } else {
                    f.value.len()
                };
                (usize::MAX - f.path.len(), width)
            })
    }

    fn key_before_on_line(&self, offset: usize) -> Option<&Field> {
        let offset = floor_char_boundary(self.text, offset);
        self.fields()
            .iter()
            .filter(|f| {
                f.key.end <= offset
                    && self
                        .text
                        .get(f.key.end..offset)
                        .is_some_and(|between| !between.contains('\n'))
            })
            .max_by_key(|f| (f.key.start, f.path.len()))
    }

    fn header_before(&self, offset: usize) -> Option<&Field> {
        self.fields()
            .iter()
            .filter(|f| f.header && f.value.start <= offset)
            .max_by_key(|f| (f.value.start, f.path.len()))
    }

    /// `path` as people name the field: `condition[2].controller.repulsion`.
    pub fn name(&self, path: &[Step]) -> String {
        let base = match self.indices {
            Indices::FromZero => 0,
            Indices::FromOne => 1,
        };
        let mut out = String::new();
        for step in path {
            match step {
                Step::Key(key) => {
                    if !out.is_empty() {
                        out.push('.');
                    }
                    out.push_str(&spell_key(key));
                }
                Step::Element(i) => out.push_str(&format!("[{}]", i + base)),
            }
        }
        out
    }
}

/// Every key of `table` (at `path`) and below, with the elements of arrays of tables.
fn collect(text: &str, table: &DeTable<'_>, path: &mut Vec<Step>, out: &mut Vec<Field>) {
    for (key, value) in table.iter() {
        path.push(Step::Key(key.get_ref().to_string()));
        let is_header =
            |span: &Range<usize>| text.get(span.clone()).is_some_and(|s| s.starts_with('['));
        match value.get_ref() {
            DeValue::Table(inner) => {
                out.push(Field {
                    path: path.clone(),
                    key: key.span(),
                    value: value.span(),
                    header: is_header(&value.span()),
                });
                collect(text, inner, path, out);
            }
            DeValue::Array(items) => {
                out.push(Field {
                    path: path.clone(),
                    key: key.span(),
                    value: value.span(),
                    header: false,
                });
                for (i, item) in items.iter().enumerate() {
                    if let DeValue::Table(inner) = item.get_ref() {
                        path.push(Step::Element(i));
                        out.push(Field {
                            path: path.clone(),
                            key: item.span(),
                            value: item.span(),
                            header: is_header(&item.span()),
                        });
                        collect(text, inner, path, out);
                        path.pop();
                    }
                }
            }
            _ => out.push(Field {
                path: path.clone(),
                key: key.span(),
                value: value.span(),
                header: false,
            }),
        }
        path.pop();
    }
}

/// A key as a path shows it: quoted when it is empty or holds what would make the path
/// ambiguous (dots, brackets, quotes, spaces, control characters).
fn spell_key(key: &str) -> std::borrow::Cow<'_, str> {
    let plain = !key.is_empty()
        && !key
            .chars()
            .any(|c| c.is_whitespace() || c.is_control() || ".[]\"'`".contains(c));
    if plain {
        key.into()
    } else {
        format!("{key:?}").into()
    }
}

/// `x` of a message "missing field `x`".
fn missing_field(message: &str) -> Option<&str> {
    let rest = &message[message.find("missing field `")? + "missing field `".len()..];
    rest.split('`').next()
}

fn floor_char_boundary(text: &str, offset: usize) -> usize {
    let mut i = offset.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Reads a text file. A file that is not UTF-8 is an error ([`std::io::ErrorKind::InvalidData`])
/// that names the line and column of its first invalid byte, as a TOML error names its place.
pub fn read_text(path: &std::path::Path) -> std::io::Result<String> {
    String::from_utf8(std::fs::read(path)?).map_err(|e| {
        let bytes = e.as_bytes();
        let at = e.utf8_error().valid_up_to();
        let before = &bytes[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        // `before` is valid UTF-8 up to `at`: the column counts its characters.
        let column = String::from_utf8_lossy(&before[line_start..])
            .chars()
            .count()
            + 1;
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "line {line}, column {column}: not UTF-8 text (byte 0x{:02x})",
                bytes[at]
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_file_that_is_not_utf8_is_an_error_at_its_line_and_column() {
        let path = std::env::temp_dir().join(format!("toml-locate-utf8-{}", std::process::id()));
        std::fs::write(&path, b"a = 1\nb = \"\xc3\xa9\xff\"\n").unwrap();
        let error = super::read_text(&path).unwrap_err();
        assert_eq!(error.kind(), std::io::ErrorKind::InvalidData);
        assert_eq!(
            error.to_string(),
            "line 2, column 7: not UTF-8 text (byte 0xff)"
        );
        std::fs::write(&path, "a = \"\u{e9}\"\n").unwrap();
        assert_eq!(super::read_text(&path).unwrap(), "a = \"\u{e9}\"\n");
        std::fs::remove_file(&path).unwrap();
    }

    use super::*;
    use proptest::prelude::*;

    const DOC: &str = "size = [100, \"x\"]\n\
                       [[start]]\nname = \"a\"\n\
                       [[start]]\nname = \"b\"\n\n# a comment\n\
                       [robot]\nrays = 2.5\nmotion = { velocity = [0, 1], bouncy = true }\n\
                       a.b.c = 3\n";

    fn at(needle: &str, indices: Indices) -> String {
        let offset = DOC.find(needle).unwrap_or_else(|| panic!("{needle}"));
        Locator::new(DOC, indices).field_at(offset)
    }

    #[test]
    fn fields_are_named_by_their_path() {
        assert_eq!(at("\"x\"", Indices::FromZero), "size");
        assert_eq!(at("size", Indices::FromZero), "size");
        assert_eq!(at("\"b\"", Indices::FromZero), "start[1].name");
        assert_eq!(at("\"b\"", Indices::FromOne), "start[2].name");
        assert_eq!(at("2.5", Indices::FromZero), "robot.rays");
        assert_eq!(at("bouncy", Indices::FromZero), "robot.motion.bouncy");
        assert_eq!(at("[0, 1]", Indices::FromZero), "robot.motion.velocity");
        assert_eq!(at("c = 3", Indices::FromZero), "robot.a.b.c");
        assert_eq!(at("[robot]", Indices::FromZero), "robot");
        let text = "\"a.b\" = 1\n\"\" = 2\n";
        let locator = Locator::new(text, Indices::FromZero);
        assert_eq!(locator.field_at(0), "\"a.b\"");
        assert_eq!(locator.field_at(text.find("= 2").unwrap()), "\"\"");
    }

    #[test]
    fn a_broken_header_names_its_table_not_a_key_nearby() {
        for (text, expected) in [
            ("name = \"b\"\n[room\nwidth = 100\nheight = 60\n", "room"),
            ("[[object\nx = 1\n", "object"),
            ("[robot] x\nrange = 3\n", "robot"),
        ] {
            let error = toml::from_str::<toml::Table>(text).unwrap_err();
            let locator = Locator::new(text, Indices::FromZero);
            assert_eq!(
                locator.field_of_error(&error),
                expected,
                "{text:?}: {error}"
            );
        }
    }

    #[test]
    fn a_key_without_a_value_is_found_on_its_line() {
        let text = "columns = = 3\n";
        let error = toml::from_str::<toml::Table>(text).unwrap_err();
        let locator = Locator::new(text, Indices::FromZero);
        assert_eq!(locator.field_of_error(&error), "columns");
        let text = "[t]\nk = {a = 1, b = }\n";
        let error = toml::from_str::<toml::Table>(text).unwrap_err();
        assert_eq!(
            Locator::new(text, Indices::FromZero).field_of_error(&error),
            "t.k.b"
        );
    }

    #[test]
    fn between_fields_the_table_above_counts() {
        assert_eq!(at("# a comment", Indices::FromZero), "start[1]");
        let locator = Locator::new("\n\nx = 1\n", Indices::FromZero);
        assert_eq!(locator.field_at(0), TOP_LEVEL);
    }

    #[test]
    fn lines_and_columns_count_characters() {
        let text = "é = 1\nnamé = \"ü\"\n";
        let locator = Locator::new(text, Indices::FromZero);
        assert_eq!(locator.line_column(0), (1, 1));
        assert_eq!(locator.line_column(text.find('"').unwrap()), (2, 8));
        // Inside a character: that character; past the end: the end.
        assert_eq!(locator.line_column(1), (1, 1));
        assert_eq!(locator.line_column(1000), (3, 1));
    }

    #[test]
    fn syntax_errors_are_placed_in_their_field() {
        let text = "size = [1, 2]\né=,[}\n[[start]]\nname = \"a\"\n";
        let error = toml::from_str::<toml::Table>(text).unwrap_err();
        let locator = Locator::new(text, Indices::FromZero);
        assert_eq!(locator.field_of_error(&error), "é");
        assert_eq!(locator.line_column(error.span().unwrap().start).0, 2);
    }

    #[test]
    fn missing_fields_are_named_in_their_table() {
        #[derive(serde::Deserialize)]
        #[allow(dead_code)]
        struct File {
            size: f64,
            start: Vec<Start>,
        }
        #[derive(serde::Deserialize)]
        #[allow(dead_code)]
        struct Start {
            name: String,
            x: f64,
        }
        let field = |text: &str| {
            let Err(error) = toml::from_str::<File>(text) else {
                panic!("accepted {text}");
            };
            let locator = Locator::new(text, Indices::FromZero);
            let line = locator.line_column(error.span().unwrap_or(0..0).start).0;
            (line, locator.field_of_error(&error))
        };
        let two = "size = 1\n[[start]]\nname = \"a\"\nx = 1\n[[start]]\nname = \"b\"\n";
        assert_eq!(field(two), (5, "start[1].x".to_string()));
        assert_eq!(
            field("[[start]]\nname = \"a\"\nx = 1\n"),
            (1, "size".to_string())
        );
    }

    #[test]
    fn key_spans_find_the_deepest_written_prefix() {
        let text = "variant = \"full\"\n\n[monotony]\nlamda_initial = 8000\n";
        let locator = Locator::new(text, Indices::FromZero);
        let line = |keys: &[&str]| {
            locator
                .key_span(keys)
                .map(|s| locator.line_column(s.start).0)
        };
        assert_eq!(line(&["monotony", "lamda_initial"]), Some(4));
        assert_eq!(line(&["monotony", "absent"]), Some(3));
        assert_eq!(line(&["variant"]), Some(1));
        assert_eq!(line(&["absent"]), None);
        let text = "[[phase]]\nx = 1\n[[phase]]\nx = 2\n";
        let locator = Locator::new(text, Indices::FromOne);
        assert_eq!(locator.element_span("phase", 1).map(|s| s.start), Some(16));
        assert_eq!(locator.element_span("phase", 2), None);
    }

    proptest! {
        /// Any text and any offset: an answer, never a panic.
        #[test]
        fn any_text_and_offset_is_located(text in "\\PC{0,200}", offset in 0usize..260) {
            let locator = Locator::new(&text, Indices::FromOne);
            let (line, column) = locator.line_column(offset);
            prop_assert!(line >= 1 && column >= 1);
            let _ = locator.field_at(offset);
            let _ = locator.key_span(&["a", "b"]);
            if let Err(e) = toml::from_str::<toml::Table>(&text) {
                let _ = locator.field_of_error(&e);
            }
        }
    }
}
