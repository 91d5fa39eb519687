//! Settings chosen by name from a closed list (solver, algorithm,
//! adversary, method, alignment, fault model): one spelling table per
//! enum, one parser and one error message, shared by the command line and
//! Python.

/// An enum a user chooses by name.
pub trait Choice: Copy + PartialEq + Sized + 'static {
    /// The setting's field name, for messages (`solver`).
    const SETTING: &'static str;
    /// Every value a user may choose, in the order help lists them.
    const ALL: &'static [Self];
    /// The value's spelling (in documents, on the command line, in Python).
    fn spelling(self) -> &'static str;
    /// One line of help about the value.
    fn help(self) -> &'static str;
    /// The value spelled `s`.
    fn parse(s: &str) -> Result<Self, ChoiceError> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.spelling() == s)
            .ok_or_else(|| ChoiceError {
                setting: Self::SETTING,
                given: s.to_string(),
                allowed: Self::ALL.iter().map(|c| c.spelling()).collect(),
            })
    }
}

/// A name that is not one of a setting's choices.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChoiceError {
    /// The setting's field name.
    pub setting: &'static str,
    /// What was given.
    pub given: String,
    /// The choices.
    pub allowed: Vec<&'static str>,
}

impl std::fmt::Display for ChoiceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shown: String = self.given.chars().take(40).collect();
        let list: Vec<String> = self.allowed.iter().map(|a| format!("`{a}`")).collect();
        let choices = match list.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        };
        let what = self.setting.replace('_', " ");
        // Every setting's name starting with a vowel letter starts with a
        // vowel sound ("an algorithm", "an alignment").
        let article = if what.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        write!(f, "`{shown}` is not {article} {what}: choose {choices}")
    }
}

impl std::error::Error for ChoiceError {}

/// `FromStr` through [`Choice::parse`], for the enums below.
macro_rules! from_str_by_choice {
    ($($t:ty),*) => {$(
        impl std::str::FromStr for $t {
            type Err = ChoiceError;
            fn from_str(s: &str) -> Result<Self, ChoiceError> {
                <$t as Choice>::parse(s)
            }
        }
    )*};
}

from_str_by_choice!(
    crate::plan::SolverChoice,
    crate::analysis::Algorithm,
    crate::simulate::Adversary,
    crate::kappa::Method,
    crate::unroll::windows::Alignment,
    crate::spec::FaultModel
);

impl Choice for crate::plan::SolverChoice {
    const SETTING: &'static str = "solver";
    const ALL: &'static [Self] = &[Self::Highs, Self::Cbc];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Highs => "HiGHS (bundled)",
            Self::Cbc => "COIN-OR CBC (needs the `cbc` cargo feature)",
        }
    }
}

impl Choice for crate::analysis::Algorithm {
    const SETTING: &'static str = "algorithm";
    const ALL: &'static [Self] = &[Self::Search, Self::Matching];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Search => "branch and propagate: exact for any bound (default)",
            Self::Matching => {
                "the polynomial implied-fault / vertex-cover identifier (exact for at most kappa faults)"
            }
        }
    }
}

impl Choice for crate::simulate::Adversary {
    const SETTING: &'static str = "adversary";
    const ALL: &'static [Self] = &[Self::Random, Self::Pass, Self::Fail, Self::Worst];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Random => "faulty testers report random outcomes",
            Self::Pass => "faulty testers always report pass",
            Self::Fail => "faulty testers always report fail",
            Self::Worst => "the exact worst case: mimic an indistinguishable fault set",
        }
    }
}

impl Choice for crate::kappa::Method {
    const SETTING: &'static str = "method";
    const ALL: &'static [Self] = &[Self::Flow, Self::Hakimi, Self::Bounds];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Flow => "exact, polynomial (local augmenting flows)",
            Self::Hakimi => "exact, exponential reference (Hakimi-Amin conditions)",
            Self::Bounds => "certified interval only",
        }
    }
}

impl Choice for crate::unroll::windows::Alignment {
    const SETTING: &'static str = "alignment";
    const ALL: &'static [Self] = &[Self::Start, Self::Every, Self::Monitor];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Start => "the start-up window alone",
            Self::Every => "every distinct window over one hyperperiod",
            Self::Monitor => "the windows of the spec's monitor schedule",
        }
    }
}

/// The fault-model override: every module intermittent or persistent (a
/// spec may mix them, an override may not).
impl Choice for crate::spec::FaultModel {
    const SETTING: &'static str = "fault_model";
    const ALL: &'static [Self] = &[Self::Execution, Self::Module];
    fn spelling(self) -> &'static str {
        self.as_str()
    }
    fn help(self) -> &'static str {
        match self {
            Self::Execution => "every module intermittent: each execution fails on its own",
            Self::Module => "every module persistent: a module's executions fail together",
            Self::Mixed => "some of each",
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::choice::Choice;
    use crate::plan::SolverChoice;
    use crate::unroll::windows::Alignment;

    #[test]
    fn a_wrong_name_is_refused_with_the_choices_in_plain_words() {
        let e = Alignment::parse("all").unwrap_err().to_string();
        assert!(
            e.starts_with("`all` is not an alignment: choose `start`"),
            "{e}"
        );
        let e = SolverChoice::parse("cplex").unwrap_err().to_string();
        assert!(e.starts_with("`cplex` is not a solver: choose "), "{e}");
        let e = crate::spec::FaultModel::parse("x").unwrap_err().to_string();
        assert!(e.starts_with("`x` is not a fault model: "), "{e}");
    }
}
