//! Located input errors shared by every reader (spec, edge list, syndrome).
//!
//! Bad input is the user's to fix, so an [`InputError`] always names the
//! input, the line and column when they are known, what was expected, and,
//! where one helps, a hint. The library never prints: the CLI renders these
//! with [`std::fmt::Display`] and maps them to exit code 2.

use std::fmt;

/// What kind of problem an [`InputError`] reports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InputErrorKind {
    /// The file could not be read.
    Io,
    /// The text is not well-formed (YAML syntax, tokens, encoding).
    Syntax,
    /// Well-formed, but the content breaks a rule of the format.
    Invalid,
    /// The input would exceed an explicit size limit.
    Limit {
        /// What is counted (nodes, edges, bytes, ...).
        what: &'static str,
        /// The number the input asks for.
        requested: u128,
        /// The limit in force.
        limit: u128,
        /// The setting that raises the limit, if any.
        setting: Option<Setting>,
    },
}

/// A setting a user can change, which errors name. The library and
/// Python spell it by its field (`max_nodes`), the command line by its
/// flag (`--max-nodes`): [`InputError::render`] spells it for each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// Nodes an input may unroll into.
    MaxNodes,
    /// Edges an input may unroll into.
    MaxEdges,
    /// Windows one answer may cover.
    MaxWindows,
    /// The MILP solver's time limit, in seconds.
    TimeLimit,
    /// Nodes the identification search may visit.
    MaxSearchNodes,
    /// Fault sets an exhaustive simulation may enumerate.
    MaxFaultSets,
    /// Random trials of a simulation or a rate estimate.
    Trials,
    /// Syndromes the design's validation draws.
    ValidateTrials,
    /// The window lengths a sweep covers.
    SweepSteps,
    /// The fault counts a simulation covers.
    Faults,
    /// The bound `T` on the faults an identification considers.
    MaxFaults,
    /// Tests a plan may not select.
    Exclude,
    /// Tests a plan must select.
    Require,
    /// The MILP solver.
    Solver,
    /// Planning for the decision deadlines.
    MaxDelay,
    /// The kappa engine.
    Method,
    /// The identification algorithm.
    Algorithm,
    /// The chance that an outcome is missing.
    Missing,
    /// Enumerating every fault set.
    AllFaultSets,
    /// The start of one window of the running schedule.
    Offset,
    /// Which windows an answer covers.
    Alignment,
    /// The fault granularity override.
    FaultModel,
    /// The largest total test cost accepted.
    Budget,
    /// The kappa a plan must reach.
    TargetKappa,
    /// The rate per hour a plan must meet.
    TargetRate,
}

impl Setting {
    /// Every setting, for the front ends' spelling tables.
    pub const ALL: [Setting; 25] = [
        Setting::MaxNodes,
        Setting::MaxEdges,
        Setting::MaxWindows,
        Setting::TimeLimit,
        Setting::MaxSearchNodes,
        Setting::MaxFaultSets,
        Setting::Trials,
        Setting::ValidateTrials,
        Setting::SweepSteps,
        Setting::Faults,
        Setting::MaxFaults,
        Setting::Exclude,
        Setting::Require,
        Setting::Solver,
        Setting::MaxDelay,
        Setting::Method,
        Setting::Algorithm,
        Setting::Missing,
        Setting::AllFaultSets,
        Setting::Offset,
        Setting::Alignment,
        Setting::FaultModel,
        Setting::Budget,
        Setting::TargetKappa,
        Setting::TargetRate,
    ];

    /// The field's name in the library's settings and in Python.
    pub fn field(self) -> &'static str {
        match self {
            Setting::MaxNodes => "max_nodes",
            Setting::MaxEdges => "max_edges",
            Setting::MaxWindows => "max_windows",
            Setting::TimeLimit => "time_limit",
            Setting::MaxSearchNodes => "max_search_nodes",
            Setting::MaxFaultSets => "max_fault_sets",
            Setting::Trials => "trials",
            Setting::ValidateTrials => "validate_trials",
            Setting::SweepSteps => "sweep_steps",
            Setting::Faults => "faults",
            Setting::MaxFaults => "max_faults",
            Setting::Exclude => "exclude",
            Setting::Require => "require",
            Setting::Solver => "solver",
            Setting::MaxDelay => "max_delay",
            Setting::Method => "method",
            Setting::Algorithm => "algorithm",
            Setting::Missing => "missing",
            Setting::AllFaultSets => "all_fault_sets",
            Setting::Offset => "offset",
            Setting::Alignment => "alignment",
            Setting::FaultModel => "fault_model",
            Setting::Budget => "budget",
            Setting::TargetKappa => "target_kappa",
            Setting::TargetRate => "target_rate",
        }
    }

    /// The command line's flag.
    pub fn flag(self) -> &'static str {
        match self {
            Setting::MaxNodes => "--max-nodes",
            Setting::MaxEdges => "--max-edges",
            Setting::MaxWindows => "--max-windows",
            Setting::TimeLimit => "--time-limit",
            Setting::MaxSearchNodes => "--max-search-nodes",
            Setting::MaxFaultSets => "--max-fault-sets",
            Setting::Trials => "--trials",
            Setting::ValidateTrials => "--validate-trials",
            Setting::SweepSteps => "--sweep-steps",
            Setting::Faults => "--faults",
            Setting::MaxFaults => "--max-faults",
            Setting::Exclude => "--exclude",
            Setting::Require => "--require",
            Setting::Solver => "--solver",
            Setting::MaxDelay => "--max-delay",
            Setting::Method => "--method",
            Setting::Algorithm => "--algorithm",
            Setting::Missing => "--missing",
            Setting::AllFaultSets => "--all-fault-sets",
            Setting::Offset => "--offset",
            Setting::Alignment => "--alignment",
            Setting::FaultModel => "--fault-model",
            Setting::Budget => "--budget",
            Setting::TargetKappa => "--target-kappa",
            Setting::TargetRate => "--target-rate",
        }
    }

    /// The setting as `front` spells it in a sentence.
    pub fn spelled(self, front: Front) -> String {
        match front {
            Front::Library => format!("`{}`", self.field()),
            Front::Cli => self.flag().to_string(),
        }
    }
}

/// The fields of a spec (docs/spec.md), as error messages name them.
const SPEC_FIELDS: &[&str] = &[
    "name",
    "description",
    "window",
    "steps",
    "seconds",
    "monitor",
    "rate_hz",
    "phase_s",
    "reaction_s",
    "fault_probability",
    "modules",
    "fault",
    "ftti_s",
    "tests",
    "tester",
    "tested",
    "between",
    "lag",
    "cost",
    "required",
    "kind",
    "instances",
    "window.steps",
    "window.seconds",
    "monitor.rate_hz",
    "monitor.phase_s",
    "monitor.reaction_s",
];

/// Who shows an error to the user, and so how settings are spelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Front {
    /// The library and Python: settings by their field names.
    Library,
    /// The command line: settings by their flags.
    Cli,
}

/// What raises an exceeded limit: a setting, or (for fixed limits) advice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Raise {
    /// The setting that raises it.
    By(Setting),
    /// A fixed limit: what to do instead.
    Advice(&'static str),
}

/// A problem with user input, located as precisely as the reader can.
///
/// Boxed so that `Result<T, InputError>` stays one pointer wide on the
/// happy path; the details are reachable through `Deref`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(Box<InputErrorDetail>);

impl std::ops::Deref for InputError {
    type Target = InputErrorDetail;
    fn deref(&self) -> &InputErrorDetail {
        &self.0
    }
}

/// The details of an [`InputError`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputErrorDetail {
    /// The input's name (usually the file path as given).
    pub origin: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// What is wrong and what was expected.
    pub message: String,
    /// How to fix it, when there is something useful to say.
    pub hint: Option<String>,
    /// The category, with structured data for limits.
    pub kind: InputErrorKind,
    /// A source excerpt pointing at the problem, when the parser gives one.
    pub snippet: Option<String>,
}

impl InputError {
    fn new(origin: &str, kind: InputErrorKind, message: String) -> Self {
        InputError(Box::new(InputErrorDetail {
            origin: origin.to_string(),
            line: None,
            column: None,
            message,
            hint: None,
            kind,
            snippet: None,
        }))
    }

    /// An error at a line and column.
    pub fn at(origin: &str, line: usize, column: usize, message: impl Into<String>) -> Self {
        let mut e = Self::new(origin, InputErrorKind::Syntax, message.into());
        e.0.line = Some(line);
        e.0.column = Some(column);
        e
    }

    /// A content error at a line and column (well-formed but invalid).
    pub fn invalid_at(
        origin: &str,
        line: usize,
        column: usize,
        message: impl Into<String>,
    ) -> Self {
        let mut e = Self::at(origin, line, column, message);
        e.0.kind = InputErrorKind::Invalid;
        e
    }

    /// An error about the input as a whole.
    pub fn whole(origin: &str, message: impl Into<String>) -> Self {
        Self::new(origin, InputErrorKind::Invalid, message.into())
    }

    /// The file could not be read.
    pub fn io(origin: &str, message: impl Into<String>) -> Self {
        Self::new(
            origin,
            InputErrorKind::Io,
            format!("cannot read the file: {}", message.into()),
        )
        .with_hint("check the path and the file's permissions")
    }

    /// A file or folder could not be written.
    pub fn write(origin: &str, message: impl Into<String>) -> Self {
        Self::new(
            origin,
            InputErrorKind::Io,
            format!("cannot write: {}", message.into()),
        )
        .with_hint("check the path, that its folder exists, and the permissions")
    }

    /// The file is larger than the readers accept.
    pub fn file_too_big(origin: &str, limit: u64) -> Self {
        Self::new(
            origin,
            InputErrorKind::Limit {
                what: "bytes",
                requested: limit as u128 + 1,
                limit: limit as u128,
                setting: None,
            },
            format!("the file is larger than the {limit}-byte input limit"),
        )
        .with_hint(
            "inputs this large are not specs or graphs a design review needs; split the system",
        )
    }

    /// An explicit size limit would be exceeded; `raise` says how to lift
    /// it.
    pub fn limit(
        origin: &str,
        what: &'static str,
        requested: u128,
        limit: u128,
        raise: Raise,
    ) -> Self {
        let (setting, hint) = match raise {
            Raise::By(s) => (
                Some(s),
                format!(
                    "raise the limit with `{}` = {requested}, or make the input smaller",
                    s.field()
                ),
            ),
            Raise::Advice(a) => (None, a.to_string()),
        };
        // A count saturated from a floating-point estimate is not a count.
        let needs = if requested == u128::MAX {
            "more than 10^38".to_string()
        } else {
            requested.to_string()
        };
        Self::new(
            origin,
            InputErrorKind::Limit {
                what,
                requested,
                limit,
                setting,
            },
            format!("the input needs {needs} {what}, more than the limit of {limit}"),
        )
        .with_hint(hint)
    }

    /// The error as `front` shows it: every setting named in the origin,
    /// message and hint (written `` `field` `` or `` `field` = value `` in
    /// the library) spelled as `front` spells it (`--flag` or
    /// `--flag value` on the command line).
    pub fn render(&self, front: Front) -> String {
        let text = self.to_string();
        if front == Front::Library {
            return text;
        }
        // A setting named as the origin is spelled like the settings in
        // the text.
        let mut text = match Setting::ALL.iter().find(|s| s.field() == self.origin) {
            Some(s) => format!("{}{}", s.flag(), &text[self.origin.len()..]),
            None => text,
        };
        for s in Setting::ALL {
            text = text.replace(&format!("`{}` = ", s.field()), &format!("{} ", s.flag()));
            text = text.replace(&format!("`{}`", s.field()), &s.spelled(front));
        }
        text
    }

    /// The spec field or setting the error concerns, when the message
    /// names one: a spec field written in backticks (`` `rate_hz` ``), or
    /// the setting the error's origin is.
    pub fn field(&self) -> Option<&'static str> {
        let mut parts = self.message.split('`');
        parts.next();
        let named = parts
            .step_by(2)
            .find_map(|word| SPEC_FIELDS.iter().copied().find(|f| *f == word));
        let limit = match self.kind {
            InputErrorKind::Limit {
                setting: Some(s), ..
            } => Some(s.field()),
            _ => None,
        };
        named.or(limit).or_else(|| {
            Setting::ALL
                .iter()
                .find(|s| s.field() == self.origin)
                .map(|s| s.field())
        })
    }

    /// Attaches a hint.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.0.hint = Some(hint.into());
        self
    }

    /// Sets the line and column if the error has none yet.
    pub fn located(mut self, line: usize, column: usize) -> Self {
        if self.0.line.is_none() {
            self.0.line = Some(line);
            self.0.column = Some(column);
        }
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": {}", self.message)?;
        if let Some(snippet) = &self.snippet {
            write!(f, "\n{snippet}")?;
        }
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for InputError {}

/// Levenshtein distance, for "did you mean" hints on names.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The closest candidate to `name`, if it is close enough to be a typo:
/// the least edit distance, ties broken by the longest common prefix (a
/// typo usually keeps the start of a name), then by name.
pub(crate) fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1) + 1;
    let prefix = |c: &str| {
        name.chars()
            .zip(c.chars())
            .take_while(|(a, b)| a == b)
            .count()
    };
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), std::cmp::Reverse(prefix(c)), c))
        .filter(|&(d, _, _)| d <= limit)
        .min()
        .map(|(_, _, c)| c)
}

/// The bytes as UTF-8, or an error at the line and column of the first
/// invalid byte.
pub(crate) fn decode_utf8<'a>(bytes: &'a [u8], origin: &str) -> Result<&'a str, InputError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = good.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
        let col = String::from_utf8_lossy(&good[start..]).chars().count() + 1;
        InputError::at(origin, line, col, "the file is not valid UTF-8")
            .with_hint("save the file as UTF-8 text")
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_tie_goes_to_the_name_that_keeps_the_start() {
        // Both are 3 edits away; the camera state keeps `road`.
        let names = ["radarState", "roadCameraState", "carState"];
        assert_eq!(
            crate::error::did_you_mean("roadCamState", names),
            Some("roadCameraState")
        );
        assert_eq!(
            crate::error::did_you_mean("carStat", names),
            Some("carState")
        );
        assert_eq!(crate::error::did_you_mean("zzzzzzzz", names), None);
    }
}
