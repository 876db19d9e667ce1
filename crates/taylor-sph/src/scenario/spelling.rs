//! How a scenario file spelled its keys, where it used one of the spellings
//! that read into the canonical form (a bar's `[bar]`, `[left]`, `[right]`
//! and intervals, an edge's `segment`): the checks name the canonical keys,
//! and a message names the key as the file wrote it.

use super::InputError;

/// Canonical dotted keys and the keys a file wrote for them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Spelling {
    written: Vec<(String, String)>,
}

impl Spelling {
    /// Notes that the file wrote `canonical` (a key and everything under it)
    /// as `written`.
    pub fn note(&mut self, canonical: impl Into<String>, written: impl Into<String>) {
        self.written.push((canonical.into(), written.into()));
    }

    /// The key as the file wrote it: the longest canonical prefix noted (a
    /// whole key part: followed by nothing, `.` or `[`) replaced by what the
    /// file wrote.
    pub fn key(&self, canonical: &str) -> String {
        let part_of = |prefix: &str| {
            canonical.strip_prefix(prefix).is_some_and(|rest| {
                rest.is_empty() || rest.starts_with('.') || rest.starts_with('[')
            })
        };
        self.written
            .iter()
            .filter(|(c, _)| part_of(c))
            .max_by_key(|(c, _)| c.len())
            .map_or_else(
                || canonical.to_string(),
                |(c, w)| format!("{w}{}", &canonical[c.len()..]),
            )
    }
}

impl InputError {
    /// The same error with its key as `spelling` writes it.
    pub fn spelled(mut self, spelling: &Spelling) -> Self {
        match &mut self {
            InputError::OutOfRange { key, .. }
            | InputError::Invalid { key, .. }
            | InputError::Unstable { key, .. }
            | InputError::StiffSource { key, .. } => *key = spelling.key(key),
            InputError::Operators { .. } => {}
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_takes_the_longest_spelling_noted_for_its_parts() {
        let mut s = Spelling::default();
        s.note("body.size[0]", "bar.length");
        s.note("body.particles", "bar.particles");
        s.note("boundary[0]", "left");
        s.note("boundary[0].vx", "left.history");
        assert_eq!(s.key("body.size[0]"), "bar.length");
        assert_eq!(s.key("body.particles[0]"), "bar.particles[0]");
        assert_eq!(s.key("boundary[0].vx.times[2]"), "left.history.times[2]");
        assert_eq!(s.key("boundary[0]"), "left");
        assert_eq!(s.key("boundary[01]"), "boundary[01]");
        assert_eq!(s.key("boundary[1].vx"), "boundary[1].vx");
        assert_eq!(s.key("time.end"), "time.end");
    }
}
