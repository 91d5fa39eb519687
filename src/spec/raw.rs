//! Stage one of spec parsing: span-carrying serde types, then validation.

use std::collections::HashMap;

use serde::Deserialize;
use serde_saphyr::Spanned;

use super::{Direction, FaultKind, Instances, Module, ModuleId, Spec, TestKind, TestSpec, Window};
use crate::error::{did_you_mean, InputError};
use crate::naming::clip;

/// Largest accepted rate. Above this a "rate" is almost certainly a typo
/// (ms for Hz); the node limit would stop it anyway, with a worse message.
const MAX_RATE_HZ: f64 = 1.0e6;

/// A number for an error message: short even for 1e300.
fn num(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e9 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSpec {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    window: Option<Spanned<RawWindow>>,
    #[serde(default)]
    monitor: Option<Spanned<RawMonitor>>,
    #[serde(default)]
    fault_probability: Option<Spanned<f64>>,
    modules: Spanned<Vec<Spanned<RawModule>>>,
    #[serde(default)]
    tests: Option<Spanned<Vec<Spanned<RawTest>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWindow {
    #[serde(default)]
    steps: Option<Spanned<f64>>,
    #[serde(default)]
    seconds: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMonitor {
    #[serde(default)]
    rate_hz: Option<Spanned<f64>>,
    #[serde(default)]
    phase_s: Option<Spanned<f64>>,
    #[serde(default)]
    reaction_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModule {
    name: Spanned<String>,
    #[serde(default)]
    fault: Option<Spanned<String>>,
    #[serde(default)]
    rate_hz: Option<Spanned<f64>>,
    #[serde(default)]
    phase_s: Option<Spanned<f64>>,
    #[serde(default)]
    fault_probability: Option<Spanned<f64>>,
    #[serde(default)]
    ftti_s: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTest {
    name: Spanned<String>,
    #[serde(default)]
    tester: Option<Spanned<String>>,
    #[serde(default)]
    tested: Option<Spanned<String>>,
    #[serde(default)]
    between: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    lag: Option<Spanned<f64>>,
    #[serde(default)]
    cost: Option<Spanned<f64>>,
    #[serde(default)]
    required: Option<bool>,
    #[serde(default)]
    kind: Option<Spanned<String>>,
    #[serde(default)]
    instances: Option<Spanned<String>>,
}

fn at<T>(origin: &str, s: &Spanned<T>, msg: impl Into<String>) -> InputError {
    InputError::invalid_at(
        origin,
        s.referenced.line() as usize,
        s.referenced.column() as usize,
        msg,
    )
}

pub(super) fn parse(text: &str, origin: &str) -> Result<RawSpec, InputError> {
    serde_saphyr::from_str::<RawSpec>(text).map_err(|err| {
        let plain = err.without_snippet().to_string();
        // The plain message repeats the location; keep the first line only,
        // since we print the location ourselves.
        let first = plain.lines().next().unwrap_or("invalid YAML");
        // serde-saphyr's advice names its Rust API, which users cannot set.
        let first = first
            .split(", set DuplicateKeyPolicy")
            .next()
            .unwrap_or(first);
        let message = match first.rfind(" at line ") {
            Some(p) if p > 0 => first[..p].to_string(),
            _ => first.to_string(),
        };
        // Name the field the value belongs to, and what it takes.
        let field = err
            .location()
            .and_then(|loc| field_at(text, loc.line() as usize, loc.column() as usize));
        let found = err
            .location()
            .and_then(|loc| found_at(text, loc.line() as usize, loc.column() as usize));
        // A value of the wrong type (not a key the entry does not take).
        let type_error = (plain.contains("expected") || plain.contains("invalid"))
            && !plain.contains("unknown field")
            && !plain.contains("missing field")
            && !plain.contains("duplicate");
        let message = match (field.as_deref(), found) {
            (Some(f), Some(found)) if type_error => {
                match expected_of(f) {
                    Some(want) => format!("`{f}` must be {want}, found {found}"),
                    None => format!("`{f}`: {message}"),
                }
            }
            (Some(f), None) if type_error => {
                match expected_of(f) {
                    Some(want) => format!("`{f}` must be {want} ({message})"),
                    None => format!("`{f}`: {message}"),
                }
            }
            _ => message,
        };
        let mut e = match err.location() {
            Some(loc) if loc.line() > 0 => {
                InputError::at(origin, loc.line() as usize, loc.column() as usize, message)
            }
            _ => InputError::whole(origin, message),
        };
        let hint = if plain.contains("duplicate mapping key") {
            "each key may appear once in an entry; remove the repeated one"
        } else if plain.contains("unknown field") {
            "remove the field or fix its spelling; the fields each entry accepts are listed in docs/spec.md"
        } else if plain.contains("missing field") {
            "add the field; docs/spec.md shows a complete example spec"
        } else {
            "check the YAML syntax and the value's type against docs/spec.md"
        };
        e = e.with_hint(hint);
        e
    })
}

/// The monitor's rate and phase: a positive rate written as a short
/// decimal (so that its period is exact) and a phase in `[0, 1 / rate)`.
/// The error's message names the field; the caller locates it.
pub(super) fn check_monitor(rate: f64, phase: Option<f64>, origin: &str) -> Result<(), InputError> {
    if !(rate.is_finite() && rate > 0.0 && rate <= MAX_RATE_HZ) {
        return Err(InputError::whole(
            origin,
            format!(
                "`monitor.rate_hz` must be a number in (0, {MAX_RATE_HZ}], not {}",
                num(rate)
            ),
        ));
    }
    if crate::unroll::windows::decimal_fraction(rate).is_none() {
        return Err(InputError::whole(
            origin,
            format!(
                "`monitor.rate_hz` {} has more than 12 decimals, so its period is not exact",
                num(rate)
            ),
        )
        .with_hint("write the rate as a short decimal, e.g. 29.97"));
    }
    if let Some(p) = phase {
        if !(p.is_finite() && p >= 0.0 && p < 1.0 / rate) {
            return Err(InputError::whole(
                origin,
                format!(
                    "`monitor.phase_s` must be in [0, {}) s (one monitor period), not {}",
                    1.0 / rate,
                    num(p)
                ),
            )
            .with_hint("the phase repeats every period: give it modulo 1 / rate_hz, or leave it out to have persys-plan report the best phase"));
        }
    }
    Ok(())
}

/// What a fault probability means, for error hints.
const PROBABILITY_HINT: &str = "a probability in [0, 1): per execution for an intermittent module, for a persistent one the probability that it is faulty during a window";

/// A fault probability: finite, in `[0, 1)`; the reason in words otherwise.
fn check_probability(p: f64) -> Result<f64, String> {
    if p.is_finite() && (0.0..1.0).contains(&p) {
        Ok(p)
    } else {
        Err(format!("must be a number in [0, 1), not {}", num(p)))
    }
}

/// The key whose value starts at `line`, `column` (1-based) of `text`:
/// the identifier before the last `:` that precedes the column on that
/// line, or on the line before for a value on its own line.
fn field_at(text: &str, line: usize, column: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let upto: String = l.chars().take(column.saturating_sub(1)).collect();
    let colon = upto.rfind(':')?;
    let key: String = upto[..colon]
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!key.is_empty()).then_some(key)
}

/// What kind of YAML value starts at `line`, `column` (1-based), in
/// words, for type errors: a list, a mapping, text or a number.
fn found_at(text: &str, line: usize, column: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let rest: String = l.chars().skip(column.saturating_sub(1)).collect();
    let value = rest.trim_start();
    Some(match value.chars().next()? {
        '[' => "a list".into(),
        '{' => "a mapping".into(),
        '"' | '\'' => {
            let q = value.chars().next()?;
            let inner: String = value
                .chars()
                .skip(1)
                .take_while(|&c| c != q)
                .take(40)
                .collect();
            format!("the text `{inner}`")
        }
        _ => {
            let word: String = value
                .chars()
                .take_while(|c| !matches!(c, ',' | '}' | ']' | '#'))
                .take(40)
                .collect();
            let word = word.trim();
            if word.is_empty() {
                return None;
            }
            match word.parse::<f64>() {
                Ok(v) if v.is_finite() => format!("the number {word}"),
                Ok(_) => format!("{word}, beyond the largest number (about 1.8e308)"),
                Err(_) => format!("`{word}`"),
            }
        }
    })
}

/// What a field takes, in words, for type errors.
fn expected_of(field: &str) -> Option<&'static str> {
    Some(match field {
        "rate_hz" | "phase_s" | "cost" | "lag" | "steps" | "seconds" | "ftti_s"
        | "fault_probability" | "reaction_s" => "a number",
        "name" | "tester" | "tested" | "kind" | "instances" | "fault" | "description" => "a string",
        "between" => "a list of two module names, e.g. `[camera, radar]`",
        "required" => "`true` or `false`",
        _ => return None,
    })
}

pub(super) fn check_window(w: Window, origin: &str) -> Result<(), InputError> {
    match w {
        Window::Steps(0) => {
            Err(InputError::whole(origin, "the window has 0 steps")
                .with_hint("use at least 1 step"))
        }
        Window::Seconds(s) if !(s.is_finite() && s > 0.0) => Err(InputError::whole(
            origin,
            format!("the window must be a positive, finite number of seconds, not {s}"),
        )),
        _ => Ok(()),
    }
}

/// Why module names are restricted, for the hint.
const MODULE_NAME_HINT: &str =
    "node names are `module@k` and appear in edge-list and syndrome files";
/// Why test names are restricted, for the hint.
const TEST_NAME_HINT: &str =
    "test names are passed to `--exclude` and `--require` and appear in design files; use `-` or `_` instead of spaces";

/// A module or test name under the one naming rule of [`crate::naming`]
/// (`why`: what the names are used for, in the hint).
fn check_name(
    origin: &str,
    s: &Spanned<String>,
    what: &str,
    why: &str,
) -> Result<String, InputError> {
    let name = s.value.trim();
    if name.is_empty() {
        return Err(at(origin, s, format!("the {what} name is empty")));
    }
    if let Some(problem) = crate::naming::name_problem(name, false) {
        return Err(at(
            origin,
            s,
            format!("the {what} name `{}` is not valid: {problem}", clip(name)),
        )
        .with_hint(format!("{why}; {}", crate::naming::NAME_HINT)));
    }
    Ok(name.to_string())
}

pub(super) fn validate(raw: RawSpec, origin: &str) -> Result<Spec, InputError> {
    let name = check_spec_name(origin, &raw.name)?;
    if raw.modules.value.is_empty() {
        return Err(
            at(origin, &raw.modules, "the spec lists no modules").with_hint(
                "add at least one entry under `modules:`, e.g. `- { name: lidar, rate_hz: 10 }`",
            ),
        );
    }
    let mut modules = Vec::with_capacity(raw.modules.value.len());
    let mut module_index: HashMap<String, ModuleId> = HashMap::new();
    for m in &raw.modules.value {
        let module = check_module(origin, &m.value)?;
        if module_index.contains_key(&module.name) {
            return Err(at(
                origin,
                &m.value.name,
                format!("a second module is named `{}`", module.name),
            )
            .with_hint("module names must be unique"));
        }
        module_index.insert(module.name.clone(), ModuleId(modules.len() as u32));
        modules.push(module);
    }
    let rated = modules.iter().any(|m| m.rate_hz.is_some());
    let window = check_spec_window(origin, raw.window.as_ref(), rated)?;
    let default_probability = match &raw.fault_probability {
        None => None,
        Some(p) => Some(check_probability(p.value).map_err(|why| {
            at(origin, p, format!("`fault_probability` {why}")).with_hint(PROBABILITY_HINT)
        })?),
    };
    if let Some(p) = default_probability {
        for m in &mut modules {
            m.fault_probability.get_or_insert(p);
        }
    }
    let (monitor, reaction_s) = check_monitor_block(origin, raw.monitor.as_ref())?;
    let mut tests: Vec<TestSpec> = Vec::new();
    let mut test_names: HashMap<String, ()> = HashMap::new();
    let raw_tests = raw.tests.map(|t| t.value).unwrap_or_default();
    for t in &raw_tests {
        let test = check_test(origin, &t.value, &modules, &module_index)?;
        if test_names.insert(test.name.clone(), ()).is_some() {
            return Err(at(
                origin,
                &t.value.name,
                format!("a second test is named `{}`", test.name),
            )
            .with_hint("test names must be unique"));
        }
        tests.push(test);
    }
    if tests.len() > u16::MAX as usize {
        return Err(InputError::limit(
            origin,
            "candidate tests",
            tests.len() as u128,
            u16::MAX as u128,
            crate::error::Raise::Advice("split the spec into parts"),
        ));
    }
    Ok(Spec {
        name,
        description: raw.description,
        window,
        monitor,
        reaction_s,
        modules,
        tests,
    })
}

/// The spec's own name: not empty, not longer than names may be.
fn check_spec_name(origin: &str, raw: &Spanned<String>) -> Result<String, InputError> {
    let name = raw.value.trim().to_string();
    if name.is_empty() {
        return Err(at(origin, raw, "the spec's `name` is empty"));
    }
    let chars = name.chars().count();
    if chars > crate::naming::MAX_NAME_CHARS {
        return Err(at(
            origin,
            raw,
            format!(
                "the spec's `name` has {chars} characters; at most {} are allowed",
                crate::naming::MAX_NAME_CHARS
            ),
        )
        .with_hint("put longer text in `description`"));
    }
    Ok(name)
}

/// One module: its name, rate, phase, fault kind and probability, FTTI.
fn check_module(origin: &str, m: &RawModule) -> Result<Module, InputError> {
    let mname = check_name(origin, &m.name, "module", MODULE_NAME_HINT)?;
    let rate = match &m.rate_hz {
        None => None,
        Some(r) => {
            let v = r.value;
            if !v.is_finite() || v <= 0.0 {
                return Err(at(
                    origin,
                    r,
                    format!(
                        "module `{mname}`: `rate_hz` must be a positive, finite number, not {}",
                        num(v)
                    ),
                )
                .with_hint("omit `rate_hz` for a static module that runs once"));
            }
            if v > MAX_RATE_HZ {
                return Err(at(
                    origin,
                    r,
                    format!(
                        "module `{mname}`: `rate_hz` {} exceeds the supported {MAX_RATE_HZ} Hz",
                        num(v)
                    ),
                )
                .with_hint("rates are in Hz; a 10 ms period is `rate_hz: 100`"));
            }
            Some(v)
        }
    };
    let phase = match (&m.phase_s, rate) {
        (None, _) => 0.0,
        (Some(p), None) => {
            return Err(at(
                origin,
                p,
                format!("module `{mname}` has `phase_s` but no `rate_hz`"),
            )
            .with_hint("a static module runs once; remove `phase_s` or add `rate_hz`"))
        }
        (Some(p), Some(r)) => {
            let v = p.value;
            if !v.is_finite() || v < 0.0 || v >= 1.0 / r {
                return Err(at(
                    origin,
                    p,
                    format!(
                        "module `{mname}`: `phase_s` must be in [0, {}) (one period), not {}",
                        1.0 / r,
                        num(v)
                    ),
                )
                .with_hint(
                    "the phase is the time of the first execution within the first period",
                ));
            }
            v
        }
    };
    let fault = match &m.fault {
        None => FaultKind::Intermittent,
        Some(f) => match f.value.as_str() {
            "intermittent" => FaultKind::Intermittent,
            "persistent" => FaultKind::Persistent,
            other => {
                return Err(at(
                    origin,
                    f,
                    format!(
                        "module `{mname}`: `fault` must be `persistent` or `intermittent`, not `{}`",
                        clip(other)
                    ),
                )
                .with_hint("persistent: all its executions in the window fail together; intermittent (default): each on its own"))
            }
        },
    };
    let fault_probability = match &m.fault_probability {
        None => None,
        Some(p) => Some(check_probability(p.value).map_err(|why| {
            at(
                origin,
                p,
                format!("module `{mname}`: `fault_probability` {why}"),
            )
            .with_hint(PROBABILITY_HINT)
        })?),
    };
    let ftti_s = match &m.ftti_s {
        None => None,
        Some(f) if f.value.is_finite() && f.value > 0.0 => Some(f.value),
        Some(f) => {
            return Err(at(
                origin,
                f,
                format!(
                    "module `{mname}`: `ftti_s` must be a positive number of seconds, not {}",
                    num(f.value)
                ),
            )
            .with_hint(
                "the fault-tolerant time interval of the hazards this module's faults lead to",
            ))
        }
    };
    Ok(Module {
        ftti_s,
        name: mname,
        rate_hz: rate,
        phase_s: phase,
        fault,
        fault_probability,
        line: m.name.referenced.line() as usize,
    })
}

/// The `window` block (required once a module has a rate).
fn check_spec_window(
    origin: &str,
    raw: Option<&Spanned<RawWindow>>,
    rated: bool,
) -> Result<Window, InputError> {
    Ok(match raw {
    None if rated => {
        return Err(InputError::whole(origin, "the spec has rated modules but no `window`")
            .with_hint("add `window: { steps: 2 }` (periods of the slowest module) or `window: { seconds: 0.5 }`"))
    }
    None => Window::Steps(1),
    Some(w) => match (&w.value.steps, &w.value.seconds) {
        (Some(_), Some(_)) | (None, None) => {
            return Err(at(origin, w, "`window` needs exactly one of `steps` or `seconds`")
                .with_hint("e.g. `window: { steps: 2 }`"))
        }
        (Some(s), None) => {
            let v = s.value;
            if !v.is_finite() || v < 1.0 || v.fract() != 0.0 {
                return Err(at(
                    origin,
                    s,
                    format!("`window.steps` must be a whole number >= 1, not {}", num(v)),
                ));
            }
            if v > u64::MAX as f64 / 2.0 {
                return Err(at(origin, s, format!("`window.steps` {} is too large", num(v))));
            }
            Window::Steps(v as u64)
        }
        (None, Some(s)) => {
            let v = s.value;
            check_window(Window::Seconds(v), origin).map_err(|e| {
                e.located(s.referenced.line() as usize, s.referenced.column() as usize)
            })?;
            Window::Seconds(v)
        }
    },
})
}

/// The `monitor` block: its schedule, and the reaction time (which may
/// stand alone).
fn check_monitor_block(
    origin: &str,
    raw: Option<&Spanned<RawMonitor>>,
) -> Result<(Option<super::Monitor>, Option<f64>), InputError> {
    let locate = |e: InputError, s: &serde_saphyr::Location| {
        e.located(s.line() as usize, s.column() as usize)
    };
    let reaction_s = match raw.and_then(|m| m.value.reaction_s.as_ref()) {
        None => None,
        Some(r) if r.value.is_finite() && r.value >= 0.0 => Some(r.value),
        Some(r) => {
            return Err(at(
                origin,
                r,
                format!(
                    "`monitor.reaction_s` must be a non-negative number of seconds, not {}",
                    num(r.value)
                ),
            )
            .with_hint("the time the system needs to react after the monitor decides"))
        }
    };
    let monitor = match raw {
        None => None,
        Some(m) => match (&m.value.rate_hz, &m.value.phase_s) {
            (None, None) => None,
            (None, Some(p)) => {
                return Err(
                    at(origin, p, "`monitor.phase_s` needs `monitor.rate_hz`").with_hint(
                        "the phase is the first evaluation's time within the monitor's period",
                    ),
                )
            }
            (Some(rate), phase) => {
                check_monitor(rate.value, None, origin).map_err(|e| locate(e, &rate.referenced))?;
                if let Some(p) = phase {
                    check_monitor(rate.value, Some(p.value), origin)
                        .map_err(|e| locate(e, &p.referenced))?;
                }
                Some(super::Monitor {
                    rate_hz: rate.value,
                    phase_s: phase.as_ref().map(|p| p.value),
                })
            }
        },
    };
    Ok((monitor, reaction_s))
}

/// One candidate test, its modules resolved against `module_index`.
fn check_test(
    origin: &str,
    t: &RawTest,
    modules: &[Module],
    module_index: &HashMap<String, ModuleId>,
) -> Result<TestSpec, InputError> {
    let tname = check_name(origin, &t.name, "test", TEST_NAME_HINT)?;
    let lag = match &t.lag {
        None => 0,
        Some(l) => {
            let v = l.value;
            if !v.is_finite() || v < 0.0 || v.fract() != 0.0 || v > 1.0e15 {
                return Err(at(
                    origin,
                    l,
                    format!("test `{tname}`: `lag` must be a whole number >= 0, not {}", num(v)),
                )
                .with_hint("0 pairs same-time executions; k >= 1 pairs with the tester's execution k steps earlier"));
            }
            v as u64
        }
    };
    let direction = check_direction(origin, t, &tname, module_index)?;
    let (p, q) = match direction {
        Direction::OneWay { tester, tested } => (tester, tested),
        Direction::Symmetric { a, b } => (a, b),
    };
    if p == q && lag == 0 {
        return Err(at(
            origin,
            &t.name,
            format!(
                "test `{tname}`: module `{}` tests itself with lag 0",
                modules[p.0 as usize].name
            ),
        )
        .with_hint("a module can check itself only against an earlier execution: add `lag: 1`"));
    }
    if lag > 0 {
        for id in [p, q] {
            let m = &modules[id.0 as usize];
            if m.rate_hz.is_none() {
                return Err(at(
                    origin,
                    &t.name,
                    format!(
                        "test `{tname}` has lag {lag} but module `{}` is static (runs once)",
                        m.name
                    ),
                )
                .with_hint(
                    "lags count earlier executions; give the module a `rate_hz` or use lag 0",
                ));
            }
        }
    }
    let cost = match &t.cost {
        None => 1.0,
        Some(c) => {
            let v = c.value;
            if !v.is_finite() || v < 0.0 {
                return Err(at(
                    origin,
                    c,
                    format!(
                        "test `{tname}`: `cost` must be a non-negative, finite number, not {}",
                        num(v)
                    ),
                ));
            }
            if v > 1.0e12 {
                return Err(at(
                    origin,
                    c,
                    format!("test `{tname}`: `cost` {} is too large", num(v)),
                )
                .with_hint("costs above 1e12 lose precision in the MILP; rescale them"));
            }
            v
        }
    };
    let kind = match &t.kind {
        None => None,
        Some(k) => Some(parse_kind(origin, k, &tname)?),
    };
    let instances = match &t.instances {
        None => Instances::Tested,
        Some(i) => match i.value.as_str() {
            "tested" => Instances::Tested,
            "tester" => Instances::Tester,
            other => {
                return Err(at(
                    origin,
                    i,
                    format!(
                        "test `{tname}`: `instances` must be `tested` or `tester`, not `{}`",
                        clip(other)
                    ),
                )
                .with_hint("tested (default): one instance per tested execution, paired with the tester's latest at or before it; tester: one per tester execution, checking the tested module's latest at or before it"))
            }
        },
    };
    Ok(TestSpec {
        name: tname,
        direction,
        lag,
        cost,
        required: t.required.unwrap_or(false),
        kind,
        instances,
        line: t.name.referenced.line() as usize,
    })
}

/// Who tests whom: `tester` and `tested`, or `between` (never both), with
/// the modules resolved.
fn check_direction(
    origin: &str,
    t: &RawTest,
    tname: &str,
    module_index: &HashMap<String, ModuleId>,
) -> Result<Direction, InputError> {
    let resolve = |s: &Spanned<String>, test: &str| -> Result<ModuleId, InputError> {
        let key = s.value.trim();
        module_index.get(key).copied().ok_or_else(|| {
            let e = at(
                origin,
                s,
                format!("unknown module `{}` in test `{test}`", clip(key)),
            );
            match did_you_mean(key, module_index.keys().map(String::as_str)) {
                Some(m) => e.with_hint(format!("did you mean `{m}`?")),
                None => e.with_hint(format!("the modules are: {}", modules_list(module_index))),
            }
        })
    };
    Ok(match (&t.tester, &t.tested, &t.between) {
        (Some(a), Some(b), None) => Direction::OneWay {
            tester: resolve(a, tname)?,
            tested: resolve(b, tname)?,
        },
        (None, None, Some(list)) => {
            if list.value.len() != 2 {
                return Err(at(
                    origin,
                    list,
                    format!(
                        "test `{tname}`: `between` needs exactly two modules, found {}",
                        list.value.len()
                    ),
                )
                .with_hint("write `between: [A, B]`"));
            }
            Direction::Symmetric {
                a: resolve(&list.value[0], tname)?,
                b: resolve(&list.value[1], tname)?,
            }
        }
        (tester, tested, between) => {
            let given: Vec<&str> = [
                tester.as_ref().map(|_| "`tester`"),
                tested.as_ref().map(|_| "`tested`"),
                between.as_ref().map(|_| "`between`"),
            ]
            .into_iter()
            .flatten()
            .collect();
            let message = match (between.is_some(), given.len()) {
                (_, 0) => format!("test `{tname}` names no modules: it needs `tester` and `tested`, or `between`"),
                (true, _) => format!(
                    "test `{tname}` has both `between` and {}: a test is one-directional or symmetric, not both",
                    given[..given.len() - 1].join(" and ")
                ),
                (false, _) => format!(
                    "test `{tname}` has {} but not {}: a one-directional test needs both",
                    given[0],
                    if tester.is_some() { "`tested`" } else { "`tester`" }
                ),
            };
            return Err(at(origin, &t.name, message).with_hint("one-directional: `tester: fusion, tested: lidar`; symmetric: `between: [lidar, radar]` (docs/spec.md, Tests)"));
        }
    })
}

fn parse_kind(origin: &str, k: &Spanned<String>, test: &str) -> Result<TestKind, InputError> {
    let key = k.value.trim();
    TestKind::ALL
        .into_iter()
        .find(|kind| kind.as_str() == key)
        .ok_or_else(|| {
            let names: Vec<&str> = TestKind::ALL.iter().map(|k| k.as_str()).collect();
            let e = at(
                origin,
                k,
                format!("test `{test}`: unknown kind `{}`", clip(key)),
            );
            match did_you_mean(key, names.iter().copied()) {
                Some(s) => e.with_hint(format!("did you mean `{s}`?")),
                None => e.with_hint(format!("the kinds are: {}", names.join(", "))),
            }
        })
}

fn modules_list(index: &HashMap<String, ModuleId>) -> String {
    let mut names: Vec<(&ModuleId, &String)> = index.iter().map(|(k, v)| (v, k)).collect();
    names.sort();
    let shown: Vec<&str> = names.iter().take(12).map(|(_, n)| n.as_str()).collect();
    let more = if names.len() > 12 { ", …" } else { "" };
    format!("{}{more}", shown.join(", "))
}
