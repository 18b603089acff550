//! Positions in a sweep file: byte offsets as `line:column`, TOML key paths as spans and back.
//!
//! Everything a sweep error needs to point into its file is here, on top of toml's spanned
//! document (`toml::de::DeTable`), as the `toml-locate` crate does for environment, script and
//! parameter-file errors.

use super::error::SweepError;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a path into a TOML document: a key, or a 0-based array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    Key(String),
    Index(usize),
}

impl Step {
    pub fn key(key: &str) -> Step {
        Step::Key(key.to_string())
    }

    /// The steps of a dotted key path (`repulsion.beta`).
    pub fn keys(dotted: &str) -> impl Iterator<Item = Step> + '_ {
        dotted.split('.').map(Step::key)
    }
}

/// A field's name as people count: `condition[2].controller.repulsion` (indices from 1, as the
/// `[[condition]]` blocks are counted).
pub fn field_name(steps: &[Step]) -> String {
    let mut name = String::new();
    for step in steps {
        match step {
            Step::Key(key) if name.is_empty() => name.push_str(key),
            Step::Key(key) => {
                name.push('.');
                name.push_str(key);
            }
            Step::Index(index) => name.push_str(&format!("[{}]", index + 1)),
        }
    }
    name
}

/// A sweep file's text, for errors that point into it.
pub struct Located<'a> {
    file: &'a Path,
    text: &'a str,
    document: Option<Spanned<DeTable<'a>>>,
}

impl<'a> Located<'a> {
    pub fn new(file: &'a Path, text: &'a str) -> Self {
        Self {
            file,
            text,
            document: DeTable::parse(text).ok(),
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, column)
    }

    /// An error at a byte span.
    pub fn error_at(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> SweepError {
        let (line, column) = self.line_column(span.start);
        SweepError::Invalid {
            file: PathBuf::from(self.file),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }

    /// An error about the field at `steps`, placed at its key (or at the nearest enclosing field
    /// that is written in the file, e.g. for a missing one).
    pub fn error(&self, steps: &[Step], message: impl Into<String>) -> SweepError {
        self.error_at(self.span_of(steps), field_name(steps), message)
    }

    /// The span of the key (or array item) at `steps`, or of the deepest part of the path found.
    pub fn span_of(&self, steps: &[Step]) -> Range<usize> {
        let Some(document) = &self.document else {
            return 0..0;
        };
        let mut span = 0..0;
        let mut table: Option<&DeTable> = Some(document.get_ref());
        let mut array: Option<&[Spanned<DeValue>]> = None;
        for step in steps {
            let value = match (step, table, array) {
                (Step::Key(key), Some(t), _) => t.get_key_value(key.as_str()).map(|(k, v)| {
                    span = k.span();
                    v
                }),
                (Step::Index(i), _, Some(items)) => items.get(*i).inspect(|v| {
                    span = v.span();
                }),
                _ => None,
            };
            let Some(value) = value else { break };
            (table, array) = inside(value);
        }
        span
    }

    /// The path of the deepest field whose key or value contains `offset`. Every branch is
    /// searched: the span toml gives an array of tables' item covers its `[[header]]` only.
    pub fn steps_at(&self, offset: usize) -> Vec<Step> {
        let mut steps = Vec::new();
        if let Some(document) = &self.document {
            search(Some(document.get_ref()), None, offset, &mut steps);
        }
        steps
    }

    /// A toml deserialisation error of the whole file, with the field it is about: for "missing
    /// field `x`" the table it is missing from (where toml points) plus `x`.
    pub fn toml_error(&self, error: &toml::de::Error) -> SweepError {
        let span = error.span().unwrap_or(0..0);
        let message = error.message().trim().to_string();
        let mut steps = self.steps_at(span.start);
        if let Some(missing) = message
            .strip_prefix("missing field `")
            .and_then(|rest| rest.split('`').next())
        {
            steps.push(Step::Key(missing.to_string()));
        }
        let field = if steps.is_empty() {
            "(top level)".to_string()
        } else {
            field_name(&steps)
        };
        self.error_at(span, field, message)
    }
}

/// A step into a table or array, the key's span (none for an array item) and the value.
type Child<'v, 'i> = (Step, Option<Range<usize>>, &'v Spanned<DeValue<'i>>);

/// Depth first: pushes onto `steps` the path to the deepest key or value containing `offset`.
fn search(
    table: Option<&DeTable>,
    array: Option<&[Spanned<DeValue>]>,
    offset: usize,
    steps: &mut Vec<Step>,
) -> bool {
    let children: Vec<Child> = match (table, array) {
        (Some(t), _) => t
            .iter()
            .map(|(k, v)| (Step::Key(k.get_ref().to_string()), Some(k.span()), v))
            .collect(),
        (_, Some(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| (Step::Index(i), None, v))
            .collect(),
        _ => Vec::new(),
    };
    for (step, key_span, value) in children {
        steps.push(step);
        let (inner_table, inner_array) = inside(value);
        if search(inner_table, inner_array, offset, steps)
            || key_span.is_some_and(|k| contains(k, offset))
            || contains(value.span(), offset)
        {
            return true;
        }
        steps.pop();
    }
    false
}

/// The table or array a value is, to walk into.
fn inside<'v, 'i>(
    value: &'v Spanned<DeValue<'i>>,
) -> (Option<&'v DeTable<'i>>, Option<&'v [Spanned<DeValue<'i>>]>) {
    match value.get_ref() {
        DeValue::Table(t) => (Some(t), None),
        DeValue::Array(a) => (None, Some(&a[..])),
        _ => (None, None),
    }
}

fn contains(span: Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}
