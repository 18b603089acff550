//! The line under the simulation bar: what the app last did, or why it could not.

/// What the app says to the user. An error is shown instead of the line, in red, until the
/// next success clears it.
#[derive(Debug, Default)]
pub struct Status {
    /// The last thing done (a file saved, a controller connected, a robot stopped...).
    pub line: String,
    pub error: Option<String>,
}

impl Status {
    /// Says `line`, leaving an error shown.
    pub fn say(&mut self, line: String) {
        self.line = line;
    }

    /// Says `line` and clears the error: the thing asked for worked.
    pub fn done(&mut self, line: String) {
        self.line = line;
        self.error = None;
    }

    pub fn fail(&mut self, error: String) {
        self.error = Some(error);
    }
}
