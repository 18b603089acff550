//! The line under the simulation bar: what the app last did, or why it could not.
//!
//! A line of news goes after [`LINE_SECONDS`]; an error stays until it is dismissed (the ×
//! beside it) or the next thing asked for works. What a message is about (an object, a robot)
//! is highlighted in the world view while it shows.

/// How long a line of news stays, in seconds.
pub const LINE_SECONDS: f64 = 8.0;

/// An object or a robot a message is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subject {
    /// An object of the environment, by index.
    Object(usize),
    /// A robot (a start pose while editing), by index.
    Robot(usize),
}

/// What the app says to the user. An error is shown instead of the line, in red, until the
/// next success clears it or it is dismissed.
#[derive(Debug, Default)]
pub struct Status {
    /// The last thing done (a file saved, a controller connected, a robot stopped...).
    pub line: String,
    /// The last error, shown in red until the next success or until dismissed.
    pub error: Option<String>,
    /// What the message shown is about.
    pub subjects: Vec<Subject>,
    /// When the line appeared (the UI's clock, seconds); none until the next frame sees it.
    line_since: Option<f64>,
}

impl Status {
    /// Says `line`, leaving an error shown.
    pub fn say(&mut self, line: String) {
        self.say_about(line, Vec::new());
    }

    /// Says `line` about `subjects`.
    pub fn say_about(&mut self, line: String, subjects: Vec<Subject>) {
        self.line = line;
        self.line_since = None;
        if self.error.is_none() {
            self.subjects = subjects;
        }
    }

    /// Says `line` and clears the error: the thing asked for worked.
    pub fn done(&mut self, line: String) {
        self.error = None;
        self.say(line);
    }

    /// Says `error` in red, about nothing in particular.
    pub fn fail(&mut self, error: String) {
        self.fail_about(error, Vec::new());
    }

    /// An error about `subjects`.
    pub fn fail_about(&mut self, error: String, subjects: Vec<Subject>) {
        self.error = Some(error);
        self.subjects = subjects;
    }

    /// The × beside the message: the error goes, or else the line.
    pub fn dismiss(&mut self) {
        if self.error.take().is_none() {
            self.line.clear();
        }
        self.subjects.clear();
    }

    /// The frame's time `now` (seconds): a line shown for [`LINE_SECONDS`] goes.
    pub fn tick(&mut self, now: f64) {
        if self.line.is_empty() {
            return;
        }
        let since = *self.line_since.get_or_insert(now);
        if now - since >= LINE_SECONDS {
            self.line.clear();
            if self.error.is_none() {
                self.subjects.clear();
            }
        }
    }

    /// Whether anything is shown.
    pub fn is_empty(&self) -> bool {
        self.error.is_none() && self.line.is_empty()
    }

    /// The seconds until the line goes, if one is shown (to wake the UI then).
    pub fn line_left(&self, now: f64) -> Option<f64> {
        let since = self.line_since?;
        (!self.line.is_empty()).then(|| (LINE_SECONDS - (now - since)).max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_goes_after_a_while_and_an_error_stays_until_dismissed() {
        let mut s = Status::default();
        s.say("saved".into());
        s.tick(100.0);
        s.tick(100.0 + LINE_SECONDS - 0.5);
        assert_eq!(s.line, "saved");
        s.tick(100.0 + LINE_SECONDS);
        assert!(s.line.is_empty());
        s.fail_about("no".into(), vec![Subject::Object(2)]);
        s.tick(1e6);
        assert_eq!(s.error.as_deref(), Some("no"));
        assert_eq!(s.subjects, vec![Subject::Object(2)]);
        s.dismiss();
        assert!(s.is_empty() && s.subjects.is_empty());
    }
}
