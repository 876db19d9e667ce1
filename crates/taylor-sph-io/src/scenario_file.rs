//! Reading a scenario file: TOML into the library's typed scenario of its
//! dimension ([`AnyScenario`]), with every error placed at its file, line
//! and key.

use crate::BadInput;
use std::ops::Range;
use std::path::Path;
use taylor_sph::scenario::ScenarioDoc;
use taylor_sph::{AnyScenario, InputError};

/// A scenario read from a file, with its text kept to place later errors.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    /// The file as messages name it.
    pub path: String,
    /// Its text (with any overrides).
    pub text: String,
    /// The scenario, of the dimension the file gives.
    pub scenario: AnyScenario,
}

/// The name that messages show for the scenario file at `path`, and its text.
pub fn read_text(path: &Path) -> Result<(String, String), BadInput> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput::new(format!("{shown}: cannot read the scenario file: {e}")))?;
    Ok((shown, text))
}

/// `text` read into the typed scenario of its dimension; a malformed file,
/// an unknown, missing or mistyped key, or a key of another dimension is a
/// [`BadInput`] naming the line, as in the file named `shown`.
fn typed(shown: &str, text: &str) -> Result<AnyScenario, BadInput> {
    let doc = toml::from_str::<ScenarioDoc>(text).map_err(|e| parse_error(shown, text, &e))?;
    AnyScenario::try_from(doc).map_err(|e| place(shown, text, &e))
}

impl ScenarioFile {
    /// Reads and parses `path`.
    pub fn read(path: &Path) -> Result<Self, BadInput> {
        let (shown, text) = read_text(path)?;
        Self::parse(shown, text)
    }

    /// Parses the scenario `text`, its errors placed as in the file named `shown`.
    pub fn parse(shown: String, text: String) -> Result<Self, BadInput> {
        let scenario = typed(&shown, &text)?;
        Ok(Self {
            path: shown,
            text,
            scenario,
        })
    }

    /// A scenario built in code, given a text (TOML, in the one form of every
    /// dimension) so that overrides apply.
    pub fn from_scenario(path: &str, scenario: &AnyScenario) -> Result<Self, BadInput> {
        let doc = taylor_sph::with_dimension!(scenario, s => ScenarioDoc::from(s));
        let text = toml::to_string(&doc).map_err(|e| {
            BadInput::new(format!("{path}: cannot write the scenario as TOML: {e}"))
        })?;
        Ok(Self {
            path: path.to_string(),
            text,
            scenario: scenario.clone(),
        })
    }

    /// A copy with further overrides.
    pub fn clone_with_overrides(&self, overrides: &[String]) -> Result<Self, BadInput> {
        self.clone().with_overrides(overrides)
    }

    /// Applies `key=value` overrides (dotted keys) to the text and parses again.
    pub fn with_overrides(mut self, overrides: &[String]) -> Result<Self, BadInput> {
        if overrides.is_empty() {
            return Ok(self);
        }
        let mut doc: toml_edit::DocumentMut = self
            .text
            .parse()
            .map_err(|e| BadInput::new(format!("{}: {e}", self.path)))?;
        for o in overrides {
            set(&mut doc, o)?;
        }
        let text = doc.to_string();
        let shown = format!("{} with --set", self.path);
        let scenario = toml::from_str::<ScenarioDoc>(&text)
            .map_err(|e| {
                // The key, not the line: the text with the overrides is not the file.
                let message = e.message().trim_end();
                match e.span().and_then(|s| key_at(&text, s.start, message)) {
                    Some(key) => BadInput::at(key.clone(), format!("{shown}: `{key}`: {message}")),
                    None => BadInput::new(format!("{shown}: {message}")),
                }
            })
            .and_then(|doc| {
                AnyScenario::try_from(doc)
                    .map_err(|e| BadInput::at(e.key(), format!("{shown}: {e}")))
            })?;
        self.text = text;
        self.scenario = scenario;
        Ok(self)
    }

    /// A validation error of the library, placed at its key's line.
    pub fn place(&self, err: &InputError) -> BadInput {
        place(&self.path, &self.text, err)
    }
}

/// Sets the dotted key of the override `o` (`key=value`; a bare word is a
/// string) in `doc`.
fn set(doc: &mut toml_edit::DocumentMut, o: &str) -> Result<(), BadInput> {
    let (key, value) = o.split_once('=').ok_or_else(|| {
        BadInput::new(format!(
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
            .ok_or_else(|| BadInput::new(format!("--set {o}: `{part}` is not a table")))?;
    }
    let last = parts[parts.len() - 1];
    item.as_table_like_mut()
        .ok_or_else(|| BadInput::new(format!("--set {o}: cannot set `{key}`")))?
        .insert(last, toml_edit::Item::Value(value));
    Ok(())
}

/// A validation error of the library, placed at its key's line of `text`.
fn place(shown: &str, text: &str, err: &InputError) -> BadInput {
    let place = span_of_key(text, err.key())
        .map(|s| format!(":{}", line_col(text, s.start)))
        .unwrap_or_default();
    BadInput::at(err.key(), format!("{shown}{place}: {err}"))
}

/// A scenario that does not parse: the file, line and column, the dotted key
/// at fault where it can be found, and the parser's message.
fn parse_error(shown: &str, text: &str, e: &toml::de::Error) -> BadInput {
    let message = e.message().trim_end();
    let Some(span) = e.span() else {
        return BadInput::new(format!("{shown}: {message}"));
    };
    match key_at(text, span.start, message) {
        Some(key) => {
            // The key's own line where the file spells it out.
            let at = span_of_key(text, &key)
                .filter(|s| s.start >= span.start)
                .map_or(span.start, |s| s.start);
            let at = line_col(text, at);
            BadInput::at(key.clone(), format!("{shown}:{at}: `{key}`: {message}"))
        }
        None => BadInput::new(format!("{shown}:{}: {message}", line_col(text, span.start))),
    }
}

/// The dotted key of the entry of `text` at byte `offset`: the deepest value
/// whose span holds it, or the key of a table whose header does, refined by
/// the entry of that table that holds the value `message` quotes (`invalid
/// type: string "fifty"`, ``unknown variant `sliding` ``), or that it names as
/// missing or unknown.
fn key_at(text: &str, offset: usize, message: &str) -> Option<String> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let mut path = Vec::new();
    let found = descend(doc.as_table(), offset, &mut path);
    let table = match found {
        Found::Value => return Some(path.join(".")),
        Found::Table(table) => table,
        Found::Nothing => doc.as_table(),
    };
    let named = |marker: &str| {
        let (_, rest) = message.split_once(marker)?;
        Some(rest.split('`').next()?.to_string())
    };
    if let Some(field) = named("missing field `").or_else(|| named("unknown field `")) {
        path.push(field);
    } else if let Some(quoted) = quoted(message) {
        path.extend(find_value(table, &quoted)?);
    }
    (!path.is_empty()).then(|| path.join("."))
}

/// What [`descend`] found at an offset.
enum Found<'a> {
    /// A value, whose key is the path.
    Value,
    /// The header of a table, whose key is the path.
    Table(&'a dyn toml_edit::TableLike),
    Nothing,
}

/// Walks `table` down to the entry at `offset`, pushing the keys of the way.
fn descend<'a>(
    table: &'a dyn toml_edit::TableLike,
    offset: usize,
    path: &mut Vec<String>,
) -> Found<'a> {
    let holds = |span: Option<Range<usize>>| span.is_some_and(|s| s.contains(&offset));
    for (key, item) in table.iter() {
        path.push(key.to_string());
        let at_key = table
            .get_key_value(key)
            .is_some_and(|(k, _)| holds(k.span()));
        let found = match item {
            _ if at_key => Found::Value,
            toml_edit::Item::Value(value) => descend_value(value, offset, path),
            toml_edit::Item::Table(inner) if holds(inner.span()) => Found::Table(inner),
            toml_edit::Item::Table(inner) => descend(inner, offset, path),
            toml_edit::Item::ArrayOfTables(tables) => {
                let mut found = Found::Nothing;
                for (i, inner) in tables.iter().enumerate() {
                    path.last_mut()
                        .expect("the key")
                        .push_str(&format!("[{i}]"));
                    found = if holds(inner.span()) {
                        Found::Table(inner)
                    } else {
                        descend(inner, offset, path)
                    };
                    if !matches!(found, Found::Nothing) {
                        break;
                    }
                    let key = path.last_mut().expect("the key");
                    key.truncate(key.rfind('[').unwrap_or(key.len()));
                }
                found
            }
            toml_edit::Item::None => Found::Nothing,
        };
        if !matches!(found, Found::Nothing) {
            return found;
        }
        path.pop();
    }
    Found::Nothing
}

/// [`descend`] into a value: an inline table or an array, or the value itself.
fn descend_value<'a>(
    value: &'a toml_edit::Value,
    offset: usize,
    path: &mut Vec<String>,
) -> Found<'a> {
    let holds = |span: Option<Range<usize>>| span.is_some_and(|s| s.contains(&offset));
    if !holds(value.span()) {
        return Found::Nothing;
    }
    match value {
        toml_edit::Value::InlineTable(inner) => match descend(inner, offset, path) {
            Found::Nothing => Found::Table(inner),
            found => found,
        },
        toml_edit::Value::Array(array) => {
            for (i, element) in array.iter().enumerate() {
                if holds(element.span()) {
                    path.last_mut()
                        .expect("the key")
                        .push_str(&format!("[{i}]"));
                    return descend_value(element, offset, path);
                }
            }
            Found::Value
        }
        _ => Found::Value,
    }
}

/// The value a parser's message quotes: `"fifty"` of `invalid type: string
/// "fifty"`, `sliding` of ``unknown variant `sliding` ``.
fn quoted(message: &str) -> Option<String> {
    if let Some((_, rest)) = message.split_once("string \"") {
        return Some(rest.split('"').next()?.to_string());
    }
    let (_, rest) = message.split_once("unknown variant `")?;
    Some(rest.split('`').next()?.to_string())
}

/// The keys, from `table` down, of the first string value equal to `wanted`.
fn find_value(table: &dyn toml_edit::TableLike, wanted: &str) -> Option<Vec<String>> {
    for (key, item) in table.iter() {
        let found = match item {
            toml_edit::Item::Value(toml_edit::Value::String(s)) if s.value() == wanted => {
                Some(Vec::new())
            }
            toml_edit::Item::Value(toml_edit::Value::InlineTable(inner)) => {
                find_value(inner, wanted)
            }
            toml_edit::Item::Table(inner) => find_value(inner, wanted),
            _ => None,
        };
        if let Some(mut rest) = found {
            rest.insert(0, key.to_string());
            return Some(rest);
        }
    }
    None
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

#[cfg(test)]
mod fuzz {
    //! The scenario reader in process under mutated and random input: every
    //! shipped scenario with bytes changed, cut, lines repeated or random text
    //! inserted, and random bytes, read as the commands read a file (parse, place
    //! the error at its line and key, validate, check the memory; nothing is
    //! built). Nothing may panic. `TSPH_FUZZ_CASES` sets the cases (default
    //! 256) for a longer run by hand (docs/reliability.md).
    use super::*;
    use proptest::prelude::*;
    use taylor_sph::scenario::Stability;

    fn cases() -> u32 {
        std::env::var("TSPH_FUZZ_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(256)
    }

    fn shipped() -> Vec<String> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        names.sort();
        names
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    }

    /// `text` read as a command reads a scenario file: a message or a plan.
    fn read(text: &str) -> String {
        let memory = 24.0 * 2f64.powi(30);
        let file = match ScenarioFile::parse("fuzz.toml".into(), text.to_string()) {
            Ok(file) => file,
            Err(e) => return e.message,
        };
        let planned = taylor_sph::with_dimension!(&file.scenario, s => s
            .plan(Stability::Enforce)
            .and_then(|plan| s.check_memory(&plan, memory, 1).map(|_| plan)));
        match planned {
            Ok(plan) => format!("{} steps", plan.steps),
            Err(e) => file.place(&e).message,
        }
    }

    /// One change to a text, at fractions of its length.
    #[derive(Debug, Clone)]
    enum Change {
        Byte(f64, u8),
        Cut(f64, f64),
        RepeatLine(f64),
        Insert(f64, String),
    }

    fn change() -> impl Strategy<Value = Change> {
        prop_oneof![
            (0.0..1.0f64, any::<u8>()).prop_map(|(at, b)| Change::Byte(at, b)),
            (0.0..1.0f64, 0.0..0.2f64).prop_map(|(at, len)| Change::Cut(at, len)),
            (0.0..1.0f64).prop_map(Change::RepeatLine),
            (0.0..1.0f64, "[ -~\n]{0,12}").prop_map(|(at, s)| Change::Insert(at, s)),
        ]
    }

    fn apply(text: &str, change: &Change) -> Vec<u8> {
        let mut bytes = text.as_bytes().to_vec();
        let at = |f: f64, len: usize| ((len as f64) * f) as usize;
        if text.is_empty() {
            return bytes;
        }
        match change {
            Change::Byte(f, b) => {
                let i = at(*f, bytes.len()).min(bytes.len() - 1);
                bytes[i] = *b;
            }
            Change::Cut(f, len) => {
                let i = at(*f, bytes.len());
                let j = (i + at(*len, bytes.len())).min(bytes.len());
                bytes.drain(i..j);
            }
            Change::RepeatLine(f) => {
                let lines: Vec<&str> = text.lines().collect();
                let k = at(*f, lines.len()).min(lines.len() - 1);
                let mut out = lines[..=k].join("\n");
                out.push('\n');
                out.push_str(&lines[k..].join("\n"));
                bytes = out.into_bytes();
            }
            Change::Insert(f, s) => {
                let i = at(*f, bytes.len());
                bytes.splice(i..i, s.bytes());
            }
        }
        bytes
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        #[test]
        fn mutated_scenarios_are_read_without_panicking(
            which in 0usize..64,
            changes in proptest::collection::vec(change(), 1..4),
        ) {
            let texts = shipped();
            let mut text = texts[which % texts.len()].clone();
            for c in &changes {
                // A change that breaks UTF-8 is a file the reader refuses before TOML.
                text = String::from_utf8_lossy(&apply(&text, c)).into_owned();
            }
            prop_assert!(!read(&text).is_empty());
        }

        #[test]
        fn random_text_is_read_without_panicking(text in "[ -~\n]{0,200}") {
            prop_assert!(!read(&text).is_empty());
        }
    }
}
