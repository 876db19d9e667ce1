//! What goes wrong, by what the user should do about it: bad input (exit
//! code 2), a run that failed (1), an interrupt (130).

/// Bad input: the message says what and where; exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct BadInput {
    /// What was wrong and where, as the command prints it.
    pub message: String,
    /// The dotted key at fault, where one is (`kernel.h_over_dx`).
    pub key: Option<String>,
}

impl BadInput {
    /// Bad input not tied to a key of the scenario.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: None,
        }
    }

    /// Bad input at the dotted `key` of the scenario.
    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: Some(key.into()),
        }
    }
}

/// A run that started and failed; exit code 1.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RunFailed(pub String);

/// Ctrl-C (or a scheduler's SIGTERM): exit code 130, as a shell reports
/// SIGINT.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// The exit code of an error: 2 for bad input, 130 for an interrupt, 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err.downcast_ref::<BadInput>().is_some() {
        2
    } else if err.downcast_ref::<Interrupted>().is_some() {
        130
    } else {
        1
    }
}
