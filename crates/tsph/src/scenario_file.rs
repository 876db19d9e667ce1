//! Reading a scenario file: TOML into the library's typed [`Scenario`], with
//! every error placed at its file, line and key.

use crate::cli::{BadInput, ScenarioArgs};
use std::ops::Range;
use std::path::Path;
use taylor_sph::{InputError, Scenario, Simulation};

/// A scenario read from a file, with its text kept to place later errors.
pub struct ScenarioFile {
    pub path: String,
    pub text: String,
    pub scenario: Scenario,
}

impl ScenarioFile {
    /// Reads and parses `path`; a malformed file, an unknown, missing or
    /// mistyped key is a [`BadInput`] naming the line.
    pub fn read(path: &Path) -> Result<Self, BadInput> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| BadInput(format!("{shown}: cannot read the scenario file: {e}")))?;
        let scenario = toml::from_str::<Scenario>(&text).map_err(|e| {
            let place = e
                .span()
                .map(|s| format!(":{}", line_col(&text, s.start)))
                .unwrap_or_default();
            BadInput(format!("{shown}{place}: {}", e.message().trim_end()))
        })?;
        Ok(Self {
            path: shown,
            text,
            scenario,
        })
    }

    /// Reads the scenario of `args`, applies its overrides and builds the
    /// simulation, with every check.
    pub fn load(args: &ScenarioArgs) -> Result<(Self, Simulation<1>), BadInput> {
        let file = Self::read(&args.scenario)?.with_overrides(&args.overrides)?;
        let checks = crate::runner::checks(crate::runner::stability(args.allow_unstable), 1);
        let sim = crate::runner::build(&file, &checks)?;
        Ok((file, sim))
    }

    /// A scenario built in code, given a text (TOML) so that overrides apply.
    pub fn from_scenario(path: &str, scenario: &Scenario) -> Result<Self, BadInput> {
        let text = toml::to_string(scenario)
            .map_err(|e| BadInput(format!("{path}: cannot write the scenario as TOML: {e}")))?;
        Ok(Self {
            path: path.to_string(),
            text,
            scenario: scenario.clone(),
        })
    }

    /// A copy with further overrides.
    pub fn clone_with_overrides(&self, overrides: &[String]) -> Result<Self, BadInput> {
        Self {
            path: self.path.clone(),
            text: self.text.clone(),
            scenario: self.scenario.clone(),
        }
        .with_overrides(overrides)
    }

    /// Applies `key=value` overrides (dotted keys) to the text and parses again.
    pub fn with_overrides(mut self, overrides: &[String]) -> Result<Self, BadInput> {
        if overrides.is_empty() {
            return Ok(self);
        }
        let mut doc: toml_edit::DocumentMut = self
            .text
            .parse()
            .map_err(|e| BadInput(format!("{}: {e}", self.path)))?;
        for o in overrides {
            let (key, value) = o.split_once('=').ok_or_else(|| {
                BadInput(format!(
                    "--set {o}: write key=value, e.g. --set kernel.h_over_dx=0.8"
                ))
            })?;
            let value: toml_edit::Value = value.trim().parse().or_else(|_| {
                // A bare word is taken as a string: --set left.type=free
                Ok::<_, BadInput>(toml_edit::Value::from(value.trim()))
            })?;
            let parts: Vec<&str> = key.trim().split('.').collect();
            let mut item = doc.as_item_mut();
            for part in &parts[..parts.len() - 1] {
                item = item
                    .as_table_like_mut()
                    .and_then(|t| {
                        if t.get(part).is_none() {
                            t.insert(part, toml_edit::table());
                        }
                        t.get_mut(part)
                    })
                    .ok_or_else(|| BadInput(format!("--set {o}: `{part}` is not a table")))?;
            }
            let last = parts[parts.len() - 1];
            item.as_table_like_mut()
                .ok_or_else(|| BadInput(format!("--set {o}: cannot set `{key}`")))?
                .insert(last, toml_edit::Item::Value(value));
        }
        let text = doc.to_string();
        let scenario = toml::from_str::<Scenario>(&text).map_err(|e| {
            BadInput(format!(
                "{} with --set: {}",
                self.path,
                e.message().trim_end()
            ))
        })?;
        self.text = text;
        self.scenario = scenario;
        Ok(self)
    }

    /// A validation error of the library, placed at its key's line.
    pub fn place(&self, err: &InputError) -> BadInput {
        let place = span_of_key(&self.text, err.key())
            .map(|s| format!(":{}", line_col(&self.text, s.start)))
            .unwrap_or_default();
        BadInput(format!("{}{place}: {err}", self.path))
    }
}

/// "line L, column C" of a byte offset.
fn line_col(text: &str, offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("{line}:{col}")
}

/// The span of a dotted key such as `initial[1].to` or `left.history.times[2]`:
/// the deepest part of it that the file spells out.
fn span_of_key(text: &str, key: &str) -> Option<Range<usize>> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let mut item = doc.as_item();
    let mut span = None;
    for part in key.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let Some(next) = item.get(name) else { break };
        item = next;
        span = item.span().or(span);
        if let Some(i) = index {
            let Some(next) = item.get(i) else { break };
            item = next;
            span = item.span().or(span);
        }
    }
    span
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_reach_into_arrays_of_tables_and_inline_tables() {
        let text = "[bar]\nlength = 1.0\n\n[[initial]]\nfrom = 0\n\n[[initial]]\nfrom = 1\nto = 2\n\n[left]\ntype = \"velocity\"\nhistory = { shape = \"table\", times = [0, 1, 0.5], values = [0, 1, 2] }\n";
        let line = |key: &str| line_col(text, span_of_key(text, key).unwrap().start);
        assert_eq!(line("bar.length"), "2:10");
        assert_eq!(line("initial[1].to"), "9:6");
        assert!(line("left.history.times[2]").starts_with("13:"));
        assert!(line("bar.missing").starts_with("1:") || line("bar.missing").starts_with("2:"));
    }
}
