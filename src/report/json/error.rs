//! The error document (`--json` on a command that fails): what went
//! wrong, where, and the exit code, so a script need not parse stderr.

use schemars::JsonSchema;
use serde::Serialize;

use super::ids;
use crate::error::{Front, InputError, Setting};

/// An error as a document (`persys-plan/error/1`).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ErrorJson {
    /// `persys-plan/error/1`.
    pub schema: &'static str,
    /// What is wrong and what was expected.
    pub message: String,
    /// The input or setting it concerns (a file as given, a flag), if any.
    pub origin: Option<String>,
    /// 1-based line in the input, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// The spec field or setting (as the front end spells it), when the
    /// error names one.
    pub field: Option<String>,
    /// How to fix it, when there is something useful to say.
    pub hint: Option<String>,
    /// The process exit code (2 input or usage, 3 internal).
    pub exit_code: u8,
}

/// An input error as `front` shows it, with its exit code.
pub fn input_error_json(e: &InputError, front: Front, exit_code: u8) -> ErrorJson {
    let spell = |text: &str| match front {
        Front::Library => text.to_string(),
        Front::Cli => Setting::ALL.iter().fold(text.to_string(), |t, s| {
            t.replace(&format!("`{}` = ", s.field()), &format!("{} ", s.flag()))
                .replace(&format!("`{}`", s.field()), s.flag())
        }),
    };
    let setting = Setting::ALL.iter().find(|s| s.field() == e.origin);
    let spelled_setting = |s: &Setting| match front {
        Front::Library => s.field().to_string(),
        Front::Cli => s.flag().to_string(),
    };
    let field = e.field().map(|f| {
        Setting::ALL
            .iter()
            .find(|s| s.field() == f)
            .map_or(f.to_string(), spelled_setting)
    });
    let mut message = spell(&e.message);
    if let Some(snippet) = &e.snippet {
        message = format!("{message}\n{snippet}");
    }
    ErrorJson {
        schema: ids::ERROR,
        message,
        origin: Some(setting.map_or_else(|| spell(&e.origin), spelled_setting)),
        line: e.line,
        column: e.column,
        field,
        hint: e.hint.as_deref().map(spell),
        exit_code,
    }
}

/// An error without a location (a usage error, an internal failure).
pub fn plain_error_json(message: &str, hint: Option<&str>, exit_code: u8) -> ErrorJson {
    ErrorJson {
        schema: ids::ERROR,
        message: message.to_string(),
        origin: None,
        line: None,
        column: None,
        field: None,
        hint: hint.map(str::to_string),
        exit_code,
    }
}
