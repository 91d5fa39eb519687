//! Every example in every `--help` text runs, from the repository root, and
//! succeeds; examples use only files that exist, no shell pipes or
//! redirections, and write nothing into the repository.

use std::collections::BTreeSet;
use std::path::PathBuf;

use crate::cli::bin;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn help(path: &[&str]) -> String {
    let mut args: Vec<&str> = path.to_vec();
    args.push("--help");
    let out = bin().current_dir(root()).args(&args).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{args:?}");
    String::from_utf8(out.stdout).unwrap()
}

/// The names listed under `Commands:` (without `help`).
fn subcommands(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if line.starts_with("Commands:") {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            if line.starts_with("   ") {
                // A wrapped description.
                continue;
            }
            let name = line.split_whitespace().next().unwrap_or("");
            if !name.is_empty() && name != "help" {
                out.push(name.to_string());
            }
        }
    }
    out
}

/// The lines after an `Example:` or `Examples:` heading, up to the next
/// blank line.
fn examples(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let l = line.trim();
        if l == "Examples:" || l == "Example:" {
            inside = true;
        } else if l.is_empty() {
            inside = false;
        } else if inside {
            assert!(
                l.starts_with("persys-plan "),
                "not a command in an examples block: {l}"
            );
            out.push(l.to_string());
        }
    }
    out
}

fn repo_listing() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for entry in std::fs::read_dir(root()).unwrap() {
        out.insert(entry.unwrap().file_name().to_string_lossy().to_string());
    }
    out
}

#[test]
fn every_help_example_runs() {
    let mut pages: Vec<Vec<String>> = vec![vec![]];
    let top = help(&[]);
    for sub in subcommands(&top) {
        let text = help(&[sub.as_str()]);
        for family in subcommands(&text) {
            pages.push(vec![sub.clone(), family]);
        }
        pages.push(vec![sub]);
    }
    assert!(pages.len() >= 13, "help pages found: {pages:?}");
    let before = repo_listing();
    let mut ran = 0;
    for page in &pages {
        let refs: Vec<&str> = page.iter().map(String::as_str).collect();
        for ex in examples(&help(&refs)) {
            for bad in ["|", ">", "<", "$", "`"] {
                assert!(!ex.contains(bad), "{page:?}: example uses `{bad}`: {ex}");
            }
            let words: Vec<&str> = ex.split_whitespace().skip(1).collect();
            for w in &words {
                if w.contains('/') && !w.starts_with("/tmp/") {
                    assert!(
                        root().join(w).exists(),
                        "{page:?}: `{w}` does not exist: {ex}"
                    );
                }
            }
            let out = bin().current_dir(root()).args(&words).output().unwrap();
            assert_eq!(
                out.status.code(),
                Some(0),
                "{page:?}: `{ex}` failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
    }
    assert!(ran >= 25, "only {ran} examples ran");
    assert_eq!(
        repo_listing(),
        before,
        "an example wrote into the repository"
    );
}

#[test]
fn report_help_offers_only_what_report_accepts() {
    let text = help(&["report"]);
    for refused in ["--pareto", "--budget", "--no-validate", "--report"] {
        assert!(!text.contains(refused), "report --help offers {refused}");
    }
    assert!(text.contains("--target-kappa") && text.contains("--out"));
}

/// `line` with every decimal figure of seconds (`0.015 s`) as `_ s`: the
/// times of a run are its own.
fn times_blanked(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut number = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_digit() || (c == '.' && !number.is_empty()) {
            number.push(c);
            if chars
                .peek()
                .is_some_and(|n| n.is_ascii_digit() || *n == '.')
            {
                continue;
            }
            let rest: String = chars.clone().take(2).collect();
            let seconds = number.contains('.') && rest == " s";
            out.push_str(if seconds { "_" } else { &number });
            number.clear();
        } else {
            out.push(c);
        }
    }
    out
}

/// The README's worked example is what the tool prints for its command:
/// every line shown appears in the output in the same order (a line
/// ending in `...` as the start of one, `...` alone standing for lines
/// left out), with the times blanked.
#[test]
fn the_readmes_worked_example_is_what_the_tool_prints() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = readme
        .split("## A worked example")
        .nth(1)
        .expect("README.md has a worked example");
    let block = section
        .split("```text\n")
        .nth(1)
        .and_then(|b| b.split("\n```").next())
        .expect("the worked example is a text block");
    let mut lines = block.lines();
    let command = lines.next().unwrap();
    let args: Vec<&str> = command
        .strip_prefix("$ persys-plan ")
        .expect("the example starts with the command")
        .split_whitespace()
        .collect();
    let out = bin().current_dir(root()).args(&args).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{args:?}");
    let printed: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(times_blanked)
        .collect();
    let mut at = 0;
    for shown in lines.filter(|l| l.trim() != "...") {
        let shown = times_blanked(shown);
        let found = printed[at..]
            .iter()
            .position(|p| match shown.strip_suffix("...") {
                Some(start) => p.starts_with(start),
                None => *p == shown,
            });
        match found {
            Some(i) => at += i + 1,
            None => panic!(
                "README.md shows `{shown}`, which `{command}` does not print after line {at}:\n{}",
                printed.join("\n")
            ),
        }
    }
}

#[test]
fn seconds_are_blanked_and_other_figures_kept() {
    assert_eq!(
        times_blanked("1 round, 1 cut, 0.015 s (MILP 0.012 s, kappa 2)"),
        "1 round, 1 cut, _ s (MILP _ s, kappa 2)"
    );
    assert_eq!(
        times_blanked("offset 0 s, cost 52.5"),
        "offset 0 s, cost 52.5"
    );
}
