//! What every command shares: exit codes, the error type, stdout that
//! tolerates a closed pipe, loading through the analysis layer, progress
//! bars.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use persys_plan::analysis::{AnalysisError, Loaded, LoadedSpec, Progress};
use persys_plan::error::InputError;
use persys_plan::plan::PlanError;
use persys_plan::spec::Window;

use super::args::{InputArgs, WindowArgs};

/// Exit code for a negative answer (target unreachable, time limit,
/// ambiguous identification, over budget).
pub(crate) const EXIT_NEGATIVE: u8 = 1;
/// Exit code for invalid input or usage.
pub(crate) const EXIT_INPUT: u8 = 2;
/// Exit code for internal or solver failures.
pub(crate) const EXIT_INTERNAL: u8 = 3;

/// A failure of a command, mapped to an exit code.
#[derive(Debug)]
pub(crate) enum CliError {
    /// Bad input (exit 2).
    Input(InputError),
    /// Internal or solver failure (exit 3).
    Internal(String),
}

impl From<InputError> for CliError {
    fn from(e: InputError) -> Self {
        CliError::Input(e)
    }
}

impl From<PlanError> for CliError {
    fn from(e: PlanError) -> Self {
        match e {
            PlanError::Input(i) => CliError::Input(i),
            other => CliError::Internal(other.to_string()),
        }
    }
}

impl From<AnalysisError> for CliError {
    fn from(e: AnalysisError) -> Self {
        match e {
            AnalysisError::Input(i) => CliError::Input(i),
            AnalysisError::Plan(p) => p.into(),
            AnalysisError::Identify(i) => {
                CliError::Input(InputError::whole("syndrome", i.to_string()).with_hint(
                    "give one outcome per test instance of this graph, in its edge order",
                ))
            }
            other => CliError::Internal(other.to_string()),
        }
    }
}

/// Set once stdout has been closed by the reader: nothing more is written.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Set once anything has gone to stdout: an error document after it would
/// make the output two documents, so the error goes to stderr then.
static STDOUT_WRITTEN: AtomicBool = AtomicBool::new(false);

/// Whether the command has written to stdout.
pub(crate) fn wrote_stdout() -> bool {
    STDOUT_WRITTEN.load(Ordering::Relaxed)
}

/// Runs `write` on stdout, once anything is to be written: a closed pipe
/// (the reader exited, as `head` does) is not an error, so output stops
/// and the command finishes with the exit code it would have had; any
/// other failure is internal. Nothing is written once the pipe is closed.
fn to_stdout(
    write: impl FnOnce(std::io::StdoutLock<'static>) -> Result<(), WriteFailure>,
) -> Result<(), CliError> {
    STDOUT_WRITTEN.store(true, Ordering::Relaxed);
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    match write(std::io::stdout().lock()) {
        Ok(()) => Ok(()),
        Err(WriteFailure::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(WriteFailure::Io(e)) => Err(CliError::Internal(format!("cannot write to stdout: {e}"))),
        Err(WriteFailure::Serialise(e)) => {
            Err(CliError::Internal(format!("cannot serialise JSON: {e}")))
        }
    }
}

/// Writes `text` to stdout; a closed pipe ends the output quietly
/// ([`to_stdout`]).
pub(crate) fn out(text: &str) -> Result<(), CliError> {
    to_stdout(|mut stdout| {
        stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
            .map_err(WriteFailure::Io)
    })
}

/// A writer seen as a `fmt::Write`, for renderers that lay text out as
/// they go; the I/O error behind a failed write (a `fmt::Error` carries
/// none) is kept.
pub(crate) struct TextOut<W: Write> {
    out: W,
    error: Option<std::io::Error>,
}

impl<W: Write> std::fmt::Write for TextOut<W> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.out.write_all(s.as_bytes()).map_err(|e| {
            self.error = Some(e);
            std::fmt::Error
        })
    }
}

/// What `render` lays out, written to `w` through a buffer as it is laid
/// out, flushed.
fn write_text<W: Write>(
    w: W,
    render: impl FnOnce(&mut TextOut<std::io::BufWriter<W>>) -> std::fmt::Result,
) -> std::io::Result<()> {
    let mut t = TextOut {
        out: std::io::BufWriter::with_capacity(1 << 16, w),
        error: None,
    };
    let rendered = render(&mut t);
    match (rendered, t.error.take()) {
        (_, Some(e)) => Err(e),
        (Ok(()), None) => t.out.flush(),
        (Err(_), None) => Err(std::io::Error::other(
            "a renderer failed without a write error",
        )),
    }
}

/// Writes what `render` lays out to stdout as it is laid out (the edge
/// list of a million-execution window is 346 MB of text, never held
/// whole). A closed pipe ends the output as [`out`] does.
pub(crate) fn out_with(
    render: impl FnOnce(
        &mut TextOut<std::io::BufWriter<std::io::StdoutLock<'static>>>,
    ) -> std::fmt::Result,
) -> Result<(), CliError> {
    to_stdout(|stdout| write_text(stdout, render).map_err(WriteFailure::Io))
}

/// Prints one JSON document (pretty, newline-terminated), written to
/// stdout as it is serialised: the local kappa of a million-execution
/// window is 127 MB of text, which is never held whole. A closed pipe ends
/// the output as [`out`] does.
pub(crate) fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    to_stdout(|stdout| write_json(stdout, value, true))
}

/// Why output could not be written.
#[derive(Debug)]
enum WriteFailure {
    /// The writer failed.
    Io(std::io::Error),
    /// The value could not be serialised.
    Serialise(serde_json::Error),
}

/// `value` as JSON (pretty or compact) and a newline on `w`, through a
/// buffer, flushed: written as it is serialised, never held whole.
fn write_json<T: serde::Serialize>(
    w: impl Write,
    value: &T,
    pretty: bool,
) -> Result<(), WriteFailure> {
    let mut w = std::io::BufWriter::with_capacity(1 << 16, w);
    let serialised = if pretty {
        serde_json::to_writer_pretty(&mut w, value)
    } else {
        serde_json::to_writer(&mut w, value)
    };
    serialised.map_err(|e| match e.io_error_kind() {
        Some(kind) => WriteFailure::Io(std::io::Error::new(kind, e)),
        None => WriteFailure::Serialise(e),
    })?;
    w.write_all(b"\n")
        .and_then(|()| w.flush())
        .map_err(WriteFailure::Io)
}

/// Writes one JSON document to a file, compact (certificates of large
/// windows stay small) and newline-terminated. The document is written as
/// it is serialised, never held whole in memory (a local certificate of a
/// 100,000-execution window is 133 MB of text); a regular file left
/// unfinished by an error is removed, so no truncated certificate stays
/// behind.
pub(crate) fn write_json_file<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), CliError> {
    let write_err = |e: String| CliError::Input(InputError::write(&path.display().to_string(), e));
    let file = std::fs::File::create(path).map_err(|e| write_err(e.to_string()))?;
    // The file is closed when `write_json` returns, before any removal.
    let written = write_json(file, value, false).map_err(|e| match e {
        WriteFailure::Io(e) => write_err(e.to_string()),
        WriteFailure::Serialise(e) => CliError::Internal(format!("cannot serialise JSON: {e}")),
    });
    // Only a regular file is removed (never `/dev/stdout` or another
    // link); the error above is the one to report, so a file that cannot
    // be removed either is left as it is.
    let regular = std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file());
    if written.is_err() && regular {
        let _ = std::fs::remove_file(path);
    }
    written
}

/// The window override the flags ask for, if any.
pub(crate) fn window(w: &WindowArgs) -> Option<Window> {
    match (w.steps, w.window_s) {
        (Some(n), _) => Some(Window::Steps(n)),
        (None, Some(s)) => Some(Window::Seconds(s)),
        (None, None) => None,
    }
}

/// Loads a spec file through the analysis layer.
pub(crate) fn load_spec(
    path: &Path,
    w: &WindowArgs,
    limits: persys_plan::limits::Limits,
) -> Result<LoadedSpec, CliError> {
    let loaded = with_fault_model(Loaded::spec_file(path, window(w), limits)?.into(), w)?
        .into_spec("a spec command")?;
    warn(&loaded);
    Ok(loaded)
}

/// Applies `--fault-model`, if given.
fn with_fault_model(loaded: Loaded, w: &WindowArgs) -> Result<Loaded, CliError> {
    use persys_plan::spec::{FaultKind, FaultModel};
    Ok(match w.fault_model {
        None => loaded,
        Some(FaultModel::Execution) => loaded.with_fault(FaultKind::Intermittent)?,
        // The parser offers no `mixed`: an override sets every module.
        Some(FaultModel::Module | FaultModel::Mixed) => loaded.with_fault(FaultKind::Persistent)?,
    })
}

/// Prints a loaded spec's warnings on stderr.
pub(crate) fn warn(loaded: &Loaded) {
    for w in loaded.warnings() {
        eprintln!("warning: {w}");
    }
}

/// Loads a spec or an edge list, printing the spec's warnings on stderr.
pub(crate) fn load(input: &InputArgs) -> Result<Loaded, CliError> {
    let loaded = load_silent(input)?;
    warn(&loaded);
    Ok(loaded)
}

/// Loads a spec or an edge list without printing warnings (for `check`,
/// which lists them in its own output).
pub(crate) fn load_silent(input: &InputArgs) -> Result<Loaded, CliError> {
    let limits = input.limits.limits();
    if let Some(path) = &input.graph {
        if window(&input.window).is_some() {
            return Err(InputError::whole(
                "command line",
                "--steps and --window-s apply to specs, not to --graph edge lists",
            )
            .into());
        }
        return with_fault_model(Loaded::edge_list_file(path, limits)?, &input.window);
    }
    let Some(path) = &input.spec else {
        return Err(InputError::whole("command line", "no spec given")
            .with_hint("pass a spec file, e.g. specs/apollo-obstacles.yaml")
            .into());
    };
    with_fault_model(
        Loaded::spec_file(path, window(&input.window), limits)?.into(),
        &input.window,
    )
}

/// Parses `A..B`, `A..=B` or `N` (meaning `min..N`), inclusive, with
/// `min <= A <= B`.
pub(crate) fn parse_range(s: &str, flag: &str, min: u64) -> Result<(u64, u64), CliError> {
    let bad = || {
        CliError::from(
            InputError::whole(flag, format!("`{s}` is not a range")).with_hint(format!(
                "write A..B with whole numbers {min} <= A <= B, e.g. {min}..5"
            )),
        )
    };
    let (a, b) = match s.split_once("..") {
        Some((a, b)) => {
            let b = b.strip_prefix('=').unwrap_or(b);
            (
                a.trim().parse::<u64>().map_err(|_| bad())?,
                b.trim().parse::<u64>().map_err(|_| bad())?,
            )
        }
        None => (min.max(1), s.trim().parse::<u64>().map_err(|_| bad())?),
    };
    if a < min || a > b {
        return Err(bad());
    }
    Ok((a, b))
}

/// A progress bar on stderr, hidden when stderr is not a terminal or the
/// user asked for quiet; [`Bar::report`] adapts the analysis layer's
/// progress callback.
pub(crate) struct Bar(indicatif::ProgressBar);

impl Bar {
    pub(crate) fn new(quiet: bool) -> Bar {
        if quiet || !std::io::stderr().is_terminal() {
            return Bar(indicatif::ProgressBar::hidden());
        }
        let b = indicatif::ProgressBar::new(0);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({eta})")
        {
            b.set_style(style);
        }
        Bar(b)
    }

    /// One progress report: a bar of `total` units, or a spinner when the
    /// total is unknown (0).
    pub(crate) fn report(&self, p: Progress<'_>) {
        if p.total == 0 && p.done > 0 {
            return self.spin(p.step, p.done);
        }
        if self.0.length() != Some(p.total) {
            self.0.set_length(p.total);
        }
        self.0.set_message(p.step.to_string());
        self.0.set_position(p.done);
    }

    /// A spinner for work of unknown length (`done` steps so far).
    pub(crate) fn spin(&self, step: &str, done: u64) {
        if self.0.length() != Some(0) {
            self.0.set_length(0);
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            {
                self.0.set_style(style);
            }
        }
        self.0.set_message(format!("{step}: {done}"));
        self.0.tick();
    }

    pub(crate) fn finish(&self) {
        self.0.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use crate::cli::common::{write_json, write_json_file, write_text, CliError, WriteFailure};

    /// A document whose serialisation fails after more than a buffer's
    /// worth of it has reached the file.
    struct FailsMidway;

    impl serde::Serialize for FailsMidway {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            use serde::ser::{Error, SerializeSeq};
            let mut seq = s.serialize_seq(None)?;
            seq.serialize_element(&"x".repeat(100_000))?;
            Err(S::Error::custom("refused midway"))
        }
    }

    #[test]
    fn a_document_that_fails_midway_leaves_no_file_behind() {
        let p =
            std::env::temp_dir().join(format!("persys-plan-midway-{}.json", std::process::id()));
        let e = write_json_file(&p, &FailsMidway).unwrap_err();
        assert!(
            matches!(e, CliError::Internal(ref m) if m.contains("refused midway")),
            "{e:?}"
        );
        assert!(
            !p.exists(),
            "a truncated document stayed at {}",
            p.display()
        );
        write_json_file(&p, &[1, 2]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "[1,2]\n");
        std::fs::remove_file(&p).unwrap();
    }

    /// A document printed as it is serialised is the pretty text and a
    /// newline, byte for byte, past the buffer's size too.
    #[test]
    fn a_printed_document_is_the_pretty_text_and_a_newline() {
        let value = serde_json::json!({
            "nodes": (0..20_000).map(|i| serde_json::json!({"id": i, "name": format!("m{i}@0")})).collect::<Vec<_>>(),
            "kappa": 2,
        });
        let mut bytes = Vec::new();
        write_json(&mut bytes, &value, true).unwrap();
        let mut text = serde_json::to_string_pretty(&value).unwrap();
        text.push('\n');
        assert!(text.len() > 1 << 16);
        assert_eq!(String::from_utf8(bytes).unwrap(), text);
    }

    /// Text laid out into a writer is the text the renderer gives a
    /// string, byte for byte, past the buffer's size; a closed reader's
    /// error comes back as its own.
    #[test]
    fn text_laid_out_into_a_writer_is_the_rendered_string() {
        let render = |w: &mut dyn std::fmt::Write| -> std::fmt::Result {
            for i in 0..20_000 {
                writeln!(w, "m{i}@0 m{}@1  # é", i + 1)?;
            }
            Ok(())
        };
        let mut text = String::new();
        render(&mut text).unwrap();
        assert!(text.len() > 1 << 16);
        let mut bytes = Vec::new();
        write_text(&mut bytes, |w| render(w)).unwrap();
        assert_eq!(String::from_utf8(bytes).unwrap(), text);
        let e = write_text(Closed, |w| render(w)).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe);
        let e = write_text(Vec::new(), |_| Err(std::fmt::Error)).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::Other);
    }

    /// A writer whose reader has closed its end.
    struct Closed;

    impl std::io::Write for Closed {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::ErrorKind::BrokenPipe.into())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Err(std::io::ErrorKind::BrokenPipe.into())
        }
    }

    /// A reader that closed its end is told apart from a document that
    /// cannot be serialised: the first ends the output quietly, the
    /// second is an internal error.
    #[test]
    fn a_closed_reader_is_told_apart_from_a_failing_document() {
        let big = "x".repeat(100_000);
        assert!(matches!(
            write_json(Closed, &big, true),
            Err(WriteFailure::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe
        ));
        assert!(matches!(
            write_json(Closed, &1, true),
            Err(WriteFailure::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe
        ));
        assert!(matches!(
            write_json(Vec::new(), &FailsMidway, true),
            Err(WriteFailure::Serialise(_))
        ));
    }
}
