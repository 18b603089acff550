//! A parameter of PI's columns: one value for every column, as the thesis's Θ(n) and ϕ(n), or
//! one per column, as the evolved reasoning control's genes.

/// Θ or ϕ as PI's reasoning reads them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PerColumn<'a> {
    /// One value for every column.
    All(f64),
    /// Column k's value at index k.
    Each(&'a [f64]),
}

impl PerColumn<'_> {
    /// Column `column`'s value.
    #[inline]
    pub fn at(self, column: usize) -> f64 {
        match self {
            PerColumn::All(value) => value,
            PerColumn::Each(values) => values[column],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_value_or_one_per_column() {
        assert_eq!(PerColumn::All(0.63).at(7), 0.63);
        assert_eq!(PerColumn::Each(&[0.1, 0.2, 0.3]).at(1), 0.2);
    }
}
