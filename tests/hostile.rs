//! Hostile inputs, on whichever build runs the tests (CI runs this module
//! on the debug build and again with the package's overflow checks and
//! debug assertions off, as in a release build, where arithmetic wraps
//! instead of panicking):
//!
//! * a structure-aware differential fuzz of certificate files: the tool's
//!   own certificates, mutated (numbers at the type limits, empty and
//!   repeated lists, names moved between nodes, fields swapped, keys
//!   repeated, text cut), checked by `verify` (both readers) and by the
//!   independent `tools/check_certificate.py`; the two must agree on every
//!   file, and a file `verify` accepts must claim the flow engine's kappa
//!   of its graph (and brute force's, on small graphs);
//! * the same for syndrome files with missing (`-`) outcomes: no panic,
//!   and every identification sound against enumeration;
//! * every numeric flag of every command at the type limits: exit 0, 1 or
//!   2 with a message, never a panic, an abort or a wrapped number.
//!
//! The fuzz runs a fixed number of cases by default; set
//! `PERSYS_PLAN_FUZZ_SECONDS` to run each for that long instead and
//! `PERSYS_PLAN_FUZZ_SEED` to start elsewhere. Inputs worth keeping go to
//! `tests/data/hostile/` (read back by `committed_hostile_files_agree`).

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::{Duration, Instant};

use persys_plan::graph::DiagGraph;
use persys_plan::identify::{identify, parse_syndrome, IdentStatus, IdentifySettings};
use persys_plan::kappa::brute::kappa_brute;
use persys_plan::kappa::certificate::{
    kappa_with_certificate, local_certificates, CertificateFile,
};
use persys_plan::kappa::kappa;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use crate::cli::bin;

const CHECKER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tools/check_certificate.py");
const HOSTILE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/hostile");

/// How long (or how many cases) one fuzz runs.
enum Budget {
    Cases(u64),
    Time(Duration),
}

fn budget(default_cases: u64) -> Budget {
    match std::env::var("PERSYS_PLAN_FUZZ_SECONDS") {
        Ok(s) => Budget::Time(Duration::from_secs(
            s.parse()
                .expect("PERSYS_PLAN_FUZZ_SECONDS is a number of seconds"),
        )),
        Err(_) => Budget::Cases(default_cases),
    }
}

fn seed() -> u64 {
    std::env::var("PERSYS_PLAN_FUZZ_SEED")
        .map(|s| s.parse().expect("PERSYS_PLAN_FUZZ_SEED is an integer"))
        .unwrap_or(1)
}

impl Budget {
    fn more(&self, start: Instant, done: u64) -> bool {
        match self {
            Budget::Cases(n) => done < *n,
            Budget::Time(d) => start.elapsed() < *d,
        }
    }
}

/// The independent checker, kept running: one file's bytes (hex) per line
/// in, its exit code and verdict per line out. It calls the checker's own
/// `verdict`, the function its command line runs.
struct PythonChecker {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl PythonChecker {
    fn start() -> Self {
        let tools = concat!(env!("CARGO_MANIFEST_DIR"), "/tools");
        let script = format!(
            "import sys\nsys.path.insert(0, {tools:?})\nimport check_certificate as c\n\
             for line in sys.stdin:\n    code, v = c.verdict(bytes.fromhex(line.strip()))\n    \
             print(code, v.replace('\\n', ' '), flush=True)\n"
        );
        let mut child = Command::new("python3")
            .args(["-c", &script])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("the differential fuzz needs python3 on PATH (the independent checker)");
        let input = child.stdin.take().unwrap();
        let output = BufReader::new(child.stdout.take().unwrap());
        PythonChecker {
            child,
            input,
            output,
        }
    }

    /// Exit code (0 valid, 1 invalid, 2 not a certificate) and verdict.
    fn check(&mut self, bytes: &[u8]) -> (u8, String) {
        let mut hex = String::with_capacity(bytes.len() * 2 + 1);
        for b in bytes {
            hex += &format!("{b:02x}");
        }
        hex.push('\n');
        self.input.write_all(hex.as_bytes()).unwrap();
        self.input.flush().unwrap();
        let mut line = String::new();
        self.output.read_line(&mut line).unwrap();
        let (code, verdict) = line.trim_end().split_once(' ').unwrap_or((line.trim(), ""));
        (
            code.parse().expect("the checker's exit code"),
            verdict.to_string(),
        )
    }
}

impl Drop for PythonChecker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// What the library's two readers say: `Some(kappa)` valid, `None` not.
/// Panics are caught and reported as a failure with the input.
fn rust_verdict(bytes: &[u8]) -> Result<Option<(usize, DiagGraph)>, String> {
    let streamed = std::panic::catch_unwind(|| match CertificateFile::verify_json(bytes) {
        Ok(Ok(v)) => Some((v.kappa, v.graph)),
        _ => None,
    })
    .map_err(|_| "verify_json panicked".to_string())?;
    let owned = std::panic::catch_unwind(|| {
        // A JSON text is UTF-8 throughout, ignored fields included.
        std::str::from_utf8(bytes)
            .ok()
            .and_then(|t| serde_json::from_str::<CertificateFile>(t).ok())
            .and_then(|f| f.verify().ok().map(|g| (f.kappa, g)))
    })
    .map_err(|_| "the owned reader panicked".to_string())?;
    let same = match (&streamed, &owned) {
        (Some((a, g)), Some((b, h))) => a == b && g.edges() == h.edges(),
        (None, None) => true,
        _ => false,
    };
    if !same {
        return Err(format!(
            "the streamed reader says {:?}, the owned reader {:?}",
            streamed.as_ref().map(|x| x.0),
            owned.as_ref().map(|x| x.0)
        ));
    }
    Ok(streamed)
}

/// A graph worth certifying: dense random ones (kappa 0 to 4), complete
/// graphs and Preparata's D_{1,t}, on up to 10 nodes.
fn graph_for(rng: &mut ChaCha8Rng) -> DiagGraph {
    match rng.random_range(0..6) {
        0 => persys_plan::gen::complete(rng.random_range(1..=8)),
        1 => {
            let n = rng.random_range(3..=10);
            persys_plan::gen::d1t(n, rng.random_range(1..n))
        }
        _ => persys_plan::gen::random_digraph(
            rng.random_range(1..=10),
            rng.random_range(0.3..1.0),
            rng.random(),
        ),
    }
}

/// Numbers at and around the type limits, and values of the wrong type.
fn hostile_number(rng: &mut ChaCha8Rng, k: u64, n: u64) -> Value {
    match rng.random_range(0..14) {
        0 => json!(u64::MAX),
        1 => json!(i64::MAX),
        2 => json!(1u64 << 63),
        3 => json!(u32::MAX),
        4 => json!(k.saturating_add(1)),
        5 => json!(k.saturating_sub(1)),
        6 => json!(n),
        7 => json!(n / 2),
        8 => json!(-1),
        9 => json!(1.5),
        10 => json!(k.to_string()),
        11 => json!(true),
        12 => Value::Null,
        _ => json!(0),
    }
}

fn names_of(doc: &Value) -> Vec<String> {
    doc["graph"]["nodes"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

/// The value at a path of keys and indices, if the document has one
/// (indexing with `[]` panics on a value of another shape).
fn at<'v>(doc: &'v mut Value, path: &[&dyn Step]) -> Option<&'v mut Value> {
    let mut cur = doc;
    for step in path {
        cur = step.get(cur)?;
    }
    Some(cur)
}

trait Step {
    fn get<'v>(&self, v: &'v mut Value) -> Option<&'v mut Value>;
}

impl Step for &str {
    fn get<'v>(&self, v: &'v mut Value) -> Option<&'v mut Value> {
        v.get_mut(*self)
    }
}

impl Step for usize {
    fn get<'v>(&self, v: &'v mut Value) -> Option<&'v mut Value> {
        v.get_mut(*self)
    }
}

/// Sets a top-level key, turning a document that is not an object into one.
fn set(doc: &mut Value, key: &str, value: Value) {
    if !doc.is_object() {
        *doc = json!({});
    }
    doc[key] = value;
}

/// One structure-aware change to a certificate document.
fn mutate_certificate(doc: &mut Value, rng: &mut ChaCha8Rng) {
    let names = names_of(doc);
    let n = names.len();
    let k = doc.get("kappa").and_then(Value::as_u64).unwrap_or(0);
    let name = |rng: &mut ChaCha8Rng| -> Value {
        if n == 0 || rng.random_ratio(1, 8) {
            json!("no-such-node")
        } else {
            json!(names[rng.random_range(0..n)])
        }
    };
    let lower_len = doc
        .get("lower")
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    let pick = |rng: &mut ChaCha8Rng, len: usize| rng.random_range(0..len.max(1));
    match rng.random_range(0..22) {
        0 => set(doc, "kappa", hostile_number(rng, k, n as u64)),
        // The forgery of the issue: an enormous kappa, no units at all, the
        // pair "all nodes" / "all but one".
        1 => {
            set(doc, "kappa", hostile_number(rng, k, n as u64));
            set(
                doc,
                "upper",
                json!({"f1": names, "f2": names[..n.saturating_sub(1)]}),
            );
            if let Some(lower) = doc.get_mut("lower").and_then(Value::as_array_mut) {
                for a in lower.iter_mut().filter_map(Value::as_object_mut) {
                    a.insert("units".into(), json!([]));
                    a.insert("moves".into(), json!([]));
                }
            }
        }
        2 => {
            let i = pick(rng, lower_len);
            if let Some(u) = at(doc, &[&"lower", &i, &"units"]).and_then(Value::as_array_mut) {
                u.clear();
            }
        }
        3 => {
            let i = pick(rng, lower_len);
            if let Some(u) = at(doc, &[&"lower", &i, &"units"]).and_then(Value::as_array_mut) {
                let copy = u.clone();
                u.extend(copy);
            }
        }
        // A unit moved from one node's assignment to another's.
        4 => {
            let (i, j) = (pick(rng, lower_len), pick(rng, lower_len));
            let taken = at(doc, &[&"lower", &i, &"units"])
                .and_then(Value::as_array_mut)
                .and_then(|u| u.pop());
            if let (Some(x), Some(u)) = (
                taken,
                at(doc, &[&"lower", &j, &"units"]).and_then(Value::as_array_mut),
            ) {
                u.push(x);
            }
        }
        5 => {
            let f1 = at(doc, &[&"upper", &"f1"])
                .map(Value::take)
                .unwrap_or(Value::Null);
            let f2 = at(doc, &[&"upper", &"f2"])
                .map(Value::take)
                .unwrap_or(Value::Null);
            let upper = match rng.random_range(0..3) {
                0 => json!({"f1": f2, "f2": f1}),
                1 => json!({"f1": f1.clone(), "f2": f1}),
                _ => json!({"f1": names, "f2": names[..n / 2]}),
            };
            set(doc, "upper", upper);
        }
        6 => {
            let which = ["f1", "f2"][rng.random_range(0..2)];
            if let Some(f) = at(doc, &[&"upper", &which]).and_then(Value::as_array_mut) {
                if let Some(x) = f.first().cloned() {
                    f.push(x);
                }
            }
        }
        7 => {
            if let Some(lower) = doc.get_mut("lower").and_then(Value::as_array_mut) {
                if !lower.is_empty() {
                    let (i, j) = (pick(rng, lower.len()), pick(rng, lower.len()));
                    lower.swap(i, j);
                }
            }
        }
        // A node's name moved to another node's assignment.
        8 => {
            let (i, j) = (pick(rng, lower_len), pick(rng, lower_len));
            let a = at(doc, &[&"lower", &i, &"node"]).map(Value::take);
            let b = at(doc, &[&"lower", &j, &"node"]).map(Value::take);
            if let (Some(a), Some(b)) = (a, b) {
                if let Some(x) = at(doc, &[&"lower", &i, &"node"]) {
                    *x = b;
                }
                if let Some(x) = at(doc, &[&"lower", &j, &"node"]) {
                    *x = a;
                }
            }
        }
        9 => {
            let i = pick(rng, lower_len);
            if let Some(a) = at(doc, &[&"lower", &i]).and_then(Value::as_object_mut) {
                let units = a.remove("units").unwrap_or(Value::Null);
                let moves = a.remove("moves").unwrap_or(Value::Null);
                a.insert("units".into(), moves);
                a.insert("moves".into(), units);
            }
        }
        10 => {
            if let Some(edges) = at(doc, &[&"graph", &"edges"]).and_then(Value::as_array_mut) {
                if !edges.is_empty() && rng.random_bool(0.5) {
                    let i = pick(rng, edges.len());
                    edges.remove(i);
                } else if n >= 2 {
                    let (u, w) = (rng.random_range(0..n), rng.random_range(0..n));
                    edges.push(json!([names[u], names[w]]));
                }
            }
        }
        11 => {
            if let Some(nodes) = at(doc, &[&"graph", &"nodes"]).and_then(Value::as_array_mut) {
                if !nodes.is_empty() {
                    let i = pick(rng, nodes.len());
                    if rng.random_bool(0.5) {
                        nodes.remove(i);
                    } else {
                        let x = nodes[i].clone();
                        nodes.push(x);
                    }
                }
            }
        }
        12 => {
            if let Some(lower) = doc.get_mut("lower").and_then(Value::as_array_mut) {
                if !lower.is_empty() {
                    let i = pick(rng, lower.len());
                    if rng.random_bool(0.5) {
                        lower.remove(i);
                    } else {
                        let x = lower[i].clone();
                        lower.insert(i, x);
                    }
                }
            }
        }
        13 => {
            let i = pick(rng, lower_len);
            let mv = json!([name(rng), name(rng)]);
            if let Some(m) = at(doc, &[&"lower", &i, &"moves"]).and_then(Value::as_array_mut) {
                if !m.is_empty() && rng.random_bool(0.5) {
                    m.pop();
                } else {
                    m.push(mv);
                }
            }
        }
        14 => {
            let i = pick(rng, lower_len);
            let x = name(rng);
            if let Some(u) = at(doc, &[&"lower", &i, &"units"]).and_then(Value::as_array_mut) {
                if !u.is_empty() {
                    let j = pick(rng, u.len());
                    u[j] = x;
                }
            }
        }
        15 => {
            let len = doc
                .get("local")
                .and_then(Value::as_array)
                .map_or(0, Vec::len);
            let i = pick(rng, len);
            let kv = at(doc, &[&"local", &i, &"kappa"])
                .and_then(|v| v.as_u64())
                .unwrap_or(0);
            let x = name(rng);
            let number = hostile_number(rng, kv, n as u64);
            if let Some(e) = at(doc, &[&"local", &i]).and_then(Value::as_object_mut) {
                match rng.random_range(0..3) {
                    0 => {
                        e.insert("kappa".into(), number);
                    }
                    1 => {
                        if let Some(w) = e.get_mut("witness").and_then(Value::as_array_mut) {
                            w.push(x);
                        }
                    }
                    _ => {
                        e.insert("witness".into(), json!(names));
                    }
                }
            }
        }
        // A list where an object belongs, a string where a list does.
        16 => {
            let key =
                ["graph", "upper", "lower", "kappa", "format", "local"][rng.random_range(0..6)];
            let value = match rng.random_range(0..4) {
                0 => json!([]),
                1 => json!({}),
                2 => json!("x"),
                _ => Value::Null,
            };
            set(doc, key, value);
        }
        17 => {
            if let Some(o) = doc.as_object_mut() {
                let key = ["graph", "upper", "lower", "kappa", "format"][rng.random_range(0..5)];
                o.remove(key);
            }
        }
        18 => {
            let i = pick(rng, lower_len);
            let x = name(rng);
            if let Some(u) = at(doc, &[&"lower", &i, &"units"]).and_then(Value::as_array_mut) {
                u.push(x.clone());
                u.push(x);
            }
        }
        19 => set(doc, "kappa", json!(k.saturating_add(1))),
        20 => set(doc, "note", json!({"kappa": 1, "lower": []})),
        _ => {}
    }
}

/// Changes to the text itself: a key repeated, the text cut, a byte
/// changed, a number written beyond 64 bits.
fn mutate_text(text: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    match rng.random_range(0..5) {
        0 => {
            let forged = format!("{{\"kappa\": {},", rng.random_range(0..5));
            text.splice(0..1, forged.into_bytes());
        }
        1 => {
            let cut = rng.random_range(0..text.len().max(1));
            text.truncate(cut);
        }
        2 if !text.is_empty() => {
            let i = rng.random_range(0..text.len());
            text[i] = rng.random();
        }
        3 => {
            let s = String::from_utf8_lossy(text).into_owned();
            if let Some(p) = s.find("\"kappa\":") {
                let end = s[p + 8..].find([',', '}']).map_or(s.len(), |e| p + 8 + e);
                let big = ["18446744073709551616", "1e400", "-0", "NaN", "00", "2.0"]
                    [rng.random_range(0..6)];
                *text = format!("{}{big}{}", &s[..p + 8], &s[end..]).into_bytes();
            }
        }
        _ => {}
    }
}

/// Records an input worth keeping and fails with it.
fn keep_and_fail(kind: &str, bytes: &[u8], why: &str) -> ! {
    let dir = std::env::temp_dir().join("persys-plan-hostile");
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("{kind}-{:016x}.json", fxhash(bytes)));
    let _ = std::fs::write(&path, bytes);
    panic!(
        "{why}\ninput saved as {} (add it to tests/data/hostile/ once fixed)",
        path.display()
    );
}

fn fxhash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

/// Both checkers on one file; panics (with the file saved) when they
/// disagree, when a reader panics, or when an accepted file claims a kappa
/// its graph does not have.
fn check_both_ways(py: &mut PythonChecker, bytes: &[u8]) -> bool {
    let ours = rust_verdict(bytes).unwrap_or_else(|why| keep_and_fail("reader", bytes, &why));
    let (code, theirs) = py.check(bytes);
    let accepted = ours.is_some();
    if accepted != (code == 0) {
        keep_and_fail(
            "disagree",
            bytes,
            &format!(
                "verify says {}, the independent checker says `{theirs}` (exit {code})",
                if accepted { "VALID" } else { "not valid" }
            ),
        );
    }
    if let Some((claimed, g)) = &ours {
        let truth = kappa(g).map(|k| k.kappa()).unwrap_or(usize::MAX);
        if *claimed != truth {
            keep_and_fail(
                "forged",
                bytes,
                &format!("verify accepts kappa = {claimed}, the flow engine says {truth}"),
            );
        }
        if let Some((brute, _, _)) = kappa_brute(g).filter(|_| g.node_count() <= 8) {
            assert_eq!(*claimed, brute, "brute force disagrees on an accepted file");
        }
    }
    accepted
}

/// The differential fuzz of certificate files.
#[test]
fn fuzz_certificates_against_the_independent_checker() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed());
    let mut py = PythonChecker::start();
    let budget = budget(1500);
    let start = Instant::now();
    let (mut cases, mut accepted) = (0u64, 0u64);
    while budget.more(start, cases) {
        let g = graph_for(&mut rng);
        let Ok((k, lower)) = kappa_with_certificate(&g) else {
            continue;
        };
        let mut file = CertificateFile::new(&g, k.witness(), &lower);
        if rng.random_ratio(1, 4) {
            file = file.with_local(&g, &local_certificates(&g));
        }
        let mut doc = serde_json::to_value(&file).unwrap();
        for _ in 0..rng.random_range(1..=3) {
            mutate_certificate(&mut doc, &mut rng);
        }
        let mut bytes = if rng.random_bool(0.5) {
            serde_json::to_vec(&doc).unwrap()
        } else {
            // The order the tool writes keys in, where the document still
            // reads as a certificate.
            serde_json::from_value::<CertificateFile>(doc.clone())
                .ok()
                .and_then(|f| serde_json::to_vec(&f).ok())
                .unwrap_or_else(|| serde_json::to_vec(&doc).unwrap())
        };
        if rng.random_ratio(1, 6) {
            mutate_text(&mut bytes, &mut rng);
        }
        accepted += u64::from(check_both_ways(&mut py, &bytes));
        cases += 1;
    }
    eprintln!(
        "certificate fuzz: {cases} files in {:.1} s, {accepted} accepted by both checkers, 0 disagreements",
        start.elapsed().as_secs_f64()
    );
    // Some mutations leave a certificate valid (an unknown key, a swap of
    // equal parts), so a run that accepts nothing is not reaching the checks.
    assert!(accepted > 0 || cases < 100, "no mutated file was accepted");
}

/// The files kept from earlier fuzz runs: both checkers agree on each, and
/// each is rejected (every one of them is a forgery or damage).
#[test]
fn committed_hostile_files_agree() {
    let mut py = PythonChecker::start();
    let mut seen = 0;
    for entry in std::fs::read_dir(HOSTILE_DIR).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let accepted = check_both_ways(&mut py, &bytes);
        assert!(!accepted, "{} is accepted", path.display());
        seen += 1;
    }
    assert!(seen >= 3, "tests/data/hostile has {seen} certificate files");
}

/// One syndrome file for `g`: every edge's line with an outcome, `-` for
/// some, in a shuffled order.
fn syndrome_text(g: &DiagGraph, rng: &mut ChaCha8Rng, faulty: &[bool]) -> String {
    let mut lines: Vec<String> = g
        .edges()
        .iter()
        .map(|&(u, w)| {
            let outcome = if rng.random_ratio(1, 6) {
                "-".to_string()
            } else if faulty[u as usize] {
                u8::from(rng.random_bool(0.5)).to_string()
            } else {
                u8::from(faulty[w as usize]).to_string()
            };
            format!(
                "{} {} {outcome}",
                &g.names()[u as usize],
                &g.names()[w as usize]
            )
        })
        .collect();
    use rand::seq::SliceRandom;
    lines.shuffle(rng);
    lines.join("\n") + "\n"
}

fn mutate_syndrome(text: &mut String, g: &DiagGraph, rng: &mut ChaCha8Rng) {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = g.node_count();
    match rng.random_range(0..10) {
        0 if !lines.is_empty() => {
            let i = rng.random_range(0..lines.len());
            lines.remove(i);
        }
        1 if !lines.is_empty() => {
            let i = rng.random_range(0..lines.len());
            let x = lines[i].clone();
            lines.push(x);
        }
        2 if !lines.is_empty() => {
            let i = rng.random_range(0..lines.len());
            let token =
                ["2", "-1", "18446744073709551616", "--", "1 1", "", "#"][rng.random_range(0..7)];
            let mut parts: Vec<&str> = lines[i].split(' ').collect();
            parts.truncate(2);
            lines[i] = format!("{} {token}", parts.join(" "));
        }
        3 if n > 0 => {
            let u = &g.names()[rng.random_range(0..n)];
            lines.push(format!("{u} {u} 0"));
        }
        4 => lines.push("no-such-node p0 1".into()),
        5 => {
            for l in &mut lines {
                *l = l.replace(" 0", " -").replace(" 1", " -");
            }
        }
        6 => lines.push("\u{feff}p0 p1 0\r".into()),
        7 => lines.insert(0, "# a comment\t".into()),
        8 if !lines.is_empty() => {
            let i = rng.random_range(0..lines.len());
            lines[i] = format!("  {}  # trailing", lines[i].replace(' ', "\t"));
        }
        _ => {}
    }
    *text = lines.join("\n");
    if rng.random_bool(0.5) {
        text.push('\n');
    }
}

/// The syndrome fuzz: no panic in the reader or the identifier; every
/// `identified` answer is the one consistent set of at most T faults, and
/// every `exceeds_bound` has none, by enumeration.
#[test]
fn fuzz_syndromes_with_missing_outcomes() {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() ^ 0x5eed);
    let budget = budget(1500);
    let start = Instant::now();
    let (mut cases, mut parsed) = (0u64, 0u64);
    while budget.more(start, cases) {
        let g = graph_for(&mut rng);
        let n = g.node_count();
        let faulty: Vec<bool> = (0..n).map(|_| rng.random_ratio(1, 4)).collect();
        let mut text = syndrome_text(&g, &mut rng, &faulty);
        for _ in 0..rng.random_range(0..=2) {
            mutate_syndrome(&mut text, &g, &mut rng);
        }
        cases += 1;
        let read = std::panic::catch_unwind(|| parse_syndrome(text.as_bytes(), "fuzz", &g));
        let Ok(read) = read else {
            keep_and_fail("syndrome", text.as_bytes(), "parse_syndrome panicked");
        };
        let Ok(s) = read else { continue };
        parsed += 1;
        let k = kappa(&g).map(|k| k.kappa()).unwrap_or(0);
        for t in [k, k + 1, n] {
            let settings = IdentifySettings {
                max_search_nodes: 200_000,
                ..IdentifySettings::default()
            };
            let out = std::panic::catch_unwind(|| identify(&g, &s, t, &settings));
            let Ok(Ok(id)) = out else {
                keep_and_fail(
                    "syndrome",
                    text.as_bytes(),
                    &format!("identify panicked or failed at T = {t}"),
                );
            };
            let sets = persys_plan::identify::brute::consistent_sets_brute(&g, &s, t).unwrap();
            match id.status {
                IdentStatus::Identified => {
                    assert_eq!(
                        sets.len(),
                        1,
                        "identified with {} consistent sets\n{text}",
                        sets.len()
                    );
                    assert_eq!(id.faulty(), sets[0], "\n{text}");
                }
                IdentStatus::ExceedsBound => assert!(sets.is_empty(), "\n{text}"),
                IdentStatus::Ambiguous => assert!(sets.len() > 1, "\n{text}"),
                IdentStatus::SearchLimit => {}
            }
        }
    }
    eprintln!(
        "syndrome fuzz: {cases} files in {:.1} s, {parsed} read as syndromes",
        start.elapsed().as_secs_f64()
    );
    assert!(
        parsed * 4 > cases,
        "too few mutated syndromes were readable: {parsed} of {cases}"
    );
}

/// Numbers at the type limits for a flag that takes a count.
const COUNTS: [&str; 6] = [
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775808",
    "4294967296",
    "-1",
    "1e3",
];

/// Runs the binary; the exit code must be 0, 1 or 2, with no panic, abort
/// or internal error, and no wrapped figure (2^64 - 1 minus a little, or a
/// huge number that is not the input) in what it prints.
fn tame(args: &[&str]) -> (i32, String) {
    let out = bin()
        .args(args)
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let code = out.status.code().unwrap_or(-1);
    assert!(
        (0..=2).contains(&code),
        "{args:?} exited {code} (a signal if -1)\nstdout: {stdout}\nstderr: {stderr}"
    );
    for bad in [
        "panicked",
        "internal error",
        "BUG",
        "overflow",
        "memory allocation",
    ] {
        assert!(!stderr.contains(bad), "{args:?}: `{bad}` in\n{stderr}");
    }
    (code, stdout + &stderr)
}

#[test]
fn counts_at_the_type_limits_are_refused_or_answered() {
    let spec = "specs/apollo-obstacles.yaml";
    // One directory for every report run here, removed when the test ends.
    let out = crate::common::tempdir().unwrap();
    let out = out.path().display().to_string();
    for x in COUNTS {
        let flag = |f: &str| format!("--{f}={x}");
        for args in [
            vec![spec.to_string(), flag("target-kappa"), "--quiet".into()],
            vec![
                spec.into(),
                "--target-kappa=1".into(),
                flag("validate-trials"),
                "--quiet".into(),
            ],
            vec![
                spec.into(),
                "--target-kappa=1".into(),
                flag("seed"),
                "--no-validate".into(),
            ],
            vec![
                spec.into(),
                "--target-kappa=1".into(),
                flag("tie-limit"),
                "--no-validate".into(),
            ],
            vec![
                spec.into(),
                "--target-kappa=1".into(),
                flag("tie-nodes"),
                "--no-validate".into(),
            ],
            vec![
                "report".into(),
                spec.into(),
                flag("target-kappa"),
                "--out".into(),
                out.clone(),
            ],
            vec![
                "gen".into(),
                "random".into(),
                "--nodes=9".into(),
                flag("kappa"),
            ],
            vec![
                "gen".into(),
                "random".into(),
                flag("nodes"),
                "--kappa=1".into(),
            ],
            vec!["gen".into(), "d1t".into(), "--nodes=7".into(), flag("t")],
            vec!["kappa".into(), spec.into(), flag("steps")],
            vec!["kappa".into(), spec.into(), format!("--sweep-steps=1..{x}")],
            vec!["kappa".into(), spec.into(), flag("max-nodes")],
            vec!["kappa".into(), spec.into(), flag("max-edges")],
            vec![
                "risk".into(),
                "examples/data/av-stack-rates.yaml".into(),
                flag("bound"),
            ],
            vec![
                "risk".into(),
                "examples/data/av-stack-rates.yaml".into(),
                flag("trials"),
            ],
            vec![
                "risk".into(),
                "examples/data/av-stack-rates.yaml".into(),
                flag("target-rate"),
            ],
            vec!["delays".into(), spec.into(), flag("bound")],
            vec![
                "simulate".into(),
                spec.into(),
                flag("trials"),
                "--quiet".into(),
            ],
            vec![
                "simulate".into(),
                spec.into(),
                format!("--faults=0..{x}"),
                "--quiet".into(),
            ],
            vec![
                "simulate".into(),
                spec.into(),
                flag("max-faults"),
                "--trials=3".into(),
                "--quiet".into(),
            ],
            vec![
                "simulate".into(),
                spec.into(),
                flag("max-fault-sets"),
                "--all-fault-sets".into(),
                "--faults=0..1".into(),
                "--quiet".into(),
            ],
            vec!["unroll".into(), spec.into(), flag("steps")],
        ] {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, text) = tame(&args);
            // A wrapped figure would print a number that fits in 64 bits,
            // has 19 digits or more, and is not the input (an exact figure
            // derived from a huge input, like 2K + 1, does not fit).
            for w in text.split(|c: char| !c.is_ascii_digit()) {
                let fits = w.parse::<u128>().is_ok_and(|v| v <= u64::MAX as u128);
                if w.len() >= 19 && fits && w != x.trim_start_matches('-') {
                    panic!("{args:?} (exit {code}) prints {w}:\n{text}");
                }
            }
        }
    }
    for t in ["1e308", "inf", "nan", "-1", "0"] {
        tame(&[
            spec,
            "--target-kappa=1",
            &format!("--time-limit={t}"),
            "--no-validate",
        ]);
        tame(&[spec, &format!("--budget={t}"), "--no-validate", "--quiet"]);
        tame(&[
            "simulate",
            spec,
            &format!("--missing={t}"),
            "--trials=2",
            "--quiet",
        ]);
        tame(&["kappa", spec, &format!("--window-s={t}")]);
    }
}

/// A size limit past what the graphs' `u32` indices hold is refused at
/// the flag (exit 2, naming the largest value), not held as a limit the
/// indices would wrap under; the largest value itself is taken.
#[test]
fn size_limits_past_the_index_width_are_refused() {
    let spec = "specs/apollo-obstacles.yaml";
    for flag in ["--max-nodes", "--max-edges"] {
        for x in ["2147483648", "4294967296", "18446744073709551615"] {
            let (code, text) = tame(&["kappa", spec, &format!("{flag}={x}")]);
            assert_eq!(code, 2, "{flag}={x}: {text}");
            assert!(text.contains("2147483647"), "{flag}={x}: {text}");
        }
        let (code, text) = tame(&["kappa", spec, &format!("{flag}=2147483647")]);
        assert_eq!(code, 0, "{flag} at the largest value: {text}");
    }
}

/// The forgery of the report: kappa 2^63 - 1, no units, the pair "all" /
/// "all but one", against a design's own spec. INVALID with the reason.
#[test]
fn a_certificate_claiming_an_enormous_kappa_is_invalid() {
    let dir = crate::common::tempdir().unwrap();
    let cert = dir.path().join("c.json");
    let spec = "specs/apollo-obstacles.yaml";
    let out = bin()
        .args([
            "kappa",
            spec,
            "--alignment",
            "start",
            "--certificate",
            cert.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let mut doc: Value = serde_json::from_slice(&std::fs::read(&cert).unwrap()).unwrap();
    let names = names_of(&doc);
    for k in [u64::MAX, i64::MAX as u64, 1 << 63, names.len() as u64] {
        doc["kappa"] = json!(k);
        doc["upper"] = json!({"f1": names, "f2": names[..names.len() - 1]});
        for a in doc.get_mut("lower").and_then(Value::as_array_mut).unwrap() {
            a["units"] = json!([]);
            a["moves"] = json!([]);
        }
        std::fs::write(&cert, serde_json::to_vec(&doc).unwrap()).unwrap();
        let (code, text) = tame(&["verify", cert.to_str().unwrap(), spec]);
        assert_eq!(code, 1, "{text}");
        assert!(
            text.contains("INVALID") && text.contains("cannot hold"),
            "{text}"
        );
        let out = Command::new("python3")
            .args([CHECKER, cert.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
    }
}

/// A robust plan keeps its time limit: on a spec whose robust plan takes
/// most of a second in a release build (40 modules, kappa 4: 0.9-1.1 s,
/// 0.55-0.75 s before its ties) it stops at a fifth of a second with
/// `time_limit`, any design it reports is robust,
/// checked by recomputation (one kappa per lost test), and the lower bound
/// it reports is at most the optimum.
#[test]
fn robust_planning_keeps_its_time_limit() {
    use persys_plan::limits::Limits;
    use persys_plan::plan::{PlanResult, PlanSettings, PlanStatus, Planner, LOST_TESTS_STEP};
    use persys_plan::spec::Spec;
    let yaml = persys_plan::gen::full_stack_yaml(40, 400, 10, 1);
    let spec = Spec::from_yaml_str(&yaml, "gen.yaml").unwrap();
    let u = persys_plan::unroll::unroll(&spec, &Limits::default(), "gen.yaml").unwrap();
    let settings = PlanSettings::new().with_time_limit(0.2);
    let mut planner = Planner::new(&spec, &u, &settings).unwrap().robust();
    let seen = std::sync::atomic::AtomicUsize::new(0);
    let out = planner
        .plan_observed(4, &|p| {
            if p.step == LOST_TESTS_STEP {
                assert!(p.done > 0);
                seen.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
        })
        .unwrap();
    assert_eq!(out.status(), PlanStatus::TimeLimit, "{:?}", out.result());
    assert!(
        seen.load(std::sync::atomic::Ordering::Relaxed) > 0,
        "no lost-test progress was reported"
    );
    // The bound it proves holds: at most the optimum, which the same plan
    // without a limit finds.
    let optimum = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .robust()
        .plan(4)
        .unwrap();
    assert_eq!(optimum.status(), PlanStatus::Optimal);
    let best = optimum.cost().unwrap();
    assert!((optimum.lower_bound().unwrap() - best).abs() < 1e-3 * best.max(1.0));
    match out.result() {
        PlanResult::Undecided { checked, total, .. } => {
            assert!(checked < total);
            assert_eq!(out.lower_bound(), None, "no design, no bound");
        }
        _ => {
            let lower = out
                .lower_bound()
                .expect("a lower bound from the LP at least");
            assert!(
                lower <= best + 1e-9,
                "lower bound {lower} above the optimum {best}"
            );
            assert!(lower <= out.cost().unwrap());
            let sel = out.design().unwrap().selection(spec.tests().len());
            let diag = |s: &[bool]| persys_plan::kappa::is_diagnosable(&u.design_graph(s), 4);
            assert!(diag(&sel));
            for k in (0..sel.len()).filter(|&k| sel[k]) {
                let mut w = sel.clone();
                w[k] = false;
                assert!(diag(&w), "losing test {k} breaks the reported design");
            }
        }
    }
}

/// `report --out DIR` writes into a new or empty folder, or over its own
/// earlier report (whose files it removes first, so nothing of the first
/// run is left); any other non-empty folder is refused (exit 2) unless
/// `--force`.
#[test]
fn one_run_per_report_folder() {
    let dir = crate::common::tempdir().unwrap();
    let out = dir.path().join("r");
    let report_into = |folder: &std::path::Path, k: &str, extra: &[&str]| {
        bin()
            .args([
                "report",
                "specs/apollo-obstacles.yaml",
                "--target-kappa",
                k,
                "--out",
            ])
            .arg(folder)
            .args(["--quiet", "--validate-trials", "20"])
            .args(extra)
            .output()
            .unwrap()
    };
    let run = |k: &str, extra: &[&str]| report_into(&out, k, extra);
    assert!(run("1", &[]).status.success());
    assert!(out.join("certificate.json").exists());
    // Again, unreachable this time: the first run's design certificate is
    // gone, not left beside the new report.
    assert_eq!(run("3", &[]).status.code(), Some(1));
    assert!(!out.join("certificate.json").exists());
    assert!(out.join("certificate-full.json").exists());
    let listed = std::fs::read_to_string(out.join(".persys-plan-report")).unwrap();
    assert!(listed.lines().any(|l| l == "report.html"), "{listed}");
    // A folder with someone else's files.
    let other = dir.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let refused = report_into(&other, "1", &[]);
    assert_eq!(refused.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&refused.stderr);
    assert!(
        msg.contains("not empty") && msg.contains("--force"),
        "{msg}"
    );
    assert!(!other.join("report.html").exists());
    assert!(report_into(&other, "1", &["--force"]).status.success());
    assert_eq!(
        std::fs::read_to_string(other.join("notes.txt")).unwrap(),
        "mine"
    );
    // A marker edited to name a file outside the folder removes nothing
    // outside it.
    let outside = dir.path().join("keep.txt");
    std::fs::write(&outside, "keep").unwrap();
    std::fs::write(
        out.join(".persys-plan-report"),
        "../keep.txt\nreport.html\n",
    )
    .unwrap();
    assert!(run("1", &[]).status.success());
    assert!(outside.exists());
}

/// A robust target the candidates reach only until one test is lost names
/// that test, with a pair that no remaining candidate separates, and the
/// largest robust kappa beside the plain one.
#[test]
fn an_unreachable_robust_target_names_the_lost_test() {
    let out = bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "2",
            "--robust",
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "{doc}");
    assert_eq!(doc["status"], "unreachable");
    assert_eq!(doc["max_kappa"], 2);
    let lost = doc["lost_test"]["name"]
        .as_str()
        .expect("the lost test is named");
    let robust = doc["max_robust_kappa"].as_u64().unwrap();
    assert!(robust < 2);
    assert_eq!(doc["lost_test"]["kappa"].as_u64(), Some(robust));
    // Recompute: without that test the pair shares a syndrome.
    let plain = bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "2",
            "--exclude",
            lost,
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    let plain: Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert_eq!(plain["status"], "unreachable");
    assert_eq!(plain["max_kappa"].as_u64(), Some(robust));
    let text = bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "2",
            "--robust",
            "--quiet",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains(&format!("losing test `{lost}`")), "{text}");
}

/// The two-rate example with the phases and tests drawn at random.
fn windowed_spec(rng: &mut ChaCha8Rng) -> String {
    let tests = [
        "  - { name: camera-radar, between: [camera, radar] }",
        "  - { name: fusion-admits-camera, tester: fusion, tested: camera, instances: tester }",
        "  - { name: fusion-admits-radar, tester: fusion, tested: radar, instances: tester }",
        "  - { name: camera-temporal, between: [camera, camera], lag: 1 }",
        "  - { name: radar-fusion, between: [radar, fusion] }",
        "  - { name: fusion-temporal, between: [fusion, fusion], lag: 1 }",
        "  - { name: radar-temporal, between: [radar, radar], lag: 1 }",
    ];
    let mut s = format!(
        "name: w\nwindow: {{ steps: {} }}\nmodules:\n  - {{ name: camera, rate_hz: 20, phase_s: {} }}\n  - {{ name: radar, rate_hz: 10, phase_s: {} }}\n  - {{ name: fusion, rate_hz: 10, phase_s: {} }}\ntests:\n",
        rng.random_range(1..=2),
        f64::from(rng.random_range(0..5u8)) / 100.0,
        f64::from(rng.random_range(0..10u8)) / 100.0,
        f64::from(rng.random_range(0..10u8)) / 100.0,
    );
    for t in tests {
        if rng.random_bool(0.8) {
            s += t;
            s.push('\n');
        }
    }
    s
}

/// One change to a certificate over every window.
fn mutate_windows_certificate(doc: &mut Value, rng: &mut ChaCha8Rng) {
    let n = doc
        .get("windows")
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    let i = rng.random_range(0..n.max(1));
    let k = doc.get("kappa").and_then(Value::as_u64).unwrap_or(0);
    match rng.random_range(0..10) {
        0 => {
            if let Some(w) = doc.get_mut("windows").and_then(Value::as_array_mut) {
                if !w.is_empty() {
                    w.remove(i);
                }
            }
        }
        1 => {
            if let Some(w) = doc.get_mut("windows").and_then(Value::as_array_mut) {
                if n >= 2 {
                    w.swap(i, (i + 1) % n);
                }
            }
        }
        2 => {
            let other = at(doc, &[&"windows", &((i + 1) % n.max(1)), &"offset_s"]).cloned();
            if let (Some(o), Some(u)) = (other, at(doc, &[&"upper", &"offset_s"])) {
                *u = o;
            }
        }
        3 => {
            if let Some(o) = at(doc, &[&"windows", &i, &"offset_s"]) {
                *o = json!(o.as_f64().unwrap_or(0.0) + 0.01);
            }
        }
        4 => set(doc, "kappa", hostile_number(rng, k, 8)),
        5 => {
            if let Some(u) =
                at(doc, &[&"windows", &i, &"lower", &0, &"units"]).and_then(Value::as_array_mut)
            {
                u.pop();
            }
        }
        6 => {
            // One window's damage of any kind format 1 knows.
            if let Some(w) = at(doc, &[&"windows", &i]) {
                let mut one = w.clone();
                mutate_certificate(&mut one, rng);
                *w = one;
            }
        }
        7 => set(doc, "format", json!("persys-plan-certificate/1")),
        8 => {
            if let Some(o) = doc.as_object_mut() {
                o.remove(["windows", "upper", "kappa"][rng.random_range(0..3)]);
            }
        }
        _ => set(doc, "kappa", json!(k.saturating_add(1))),
    }
}

/// The differential fuzz of certificates over every window: both
/// checkers agree on every file; a file `verify` accepts claims the least
/// of the flow engine's kappa over the windows it lists; against the spec,
/// a file that leaves a window out or moves one is invalid.
#[test]
fn fuzz_windows_certificates_against_the_independent_checker() {
    use persys_plan::analysis::{
        answer_windows, verify_certificate, windows_certificate, Loaded, Verdict,
    };
    use persys_plan::unroll::windows::WindowSettings;
    let mut rng = ChaCha8Rng::seed_from_u64(seed() ^ 0x2222);
    let mut py = PythonChecker::start();
    let budget = budget(300);
    let start = Instant::now();
    let (mut cases, mut accepted) = (0u64, 0u64);
    while budget.more(start, cases) {
        let yaml = windowed_spec(&mut rng);
        let loaded = Loaded::spec_bytes(
            yaml.clone().into_bytes(),
            "w.yaml",
            None,
            persys_plan::limits::Limits::default(),
        )
        .unwrap();
        let set = answer_windows(&loaded, &WindowSettings::default())
            .unwrap()
            .unwrap();
        let file = windows_certificate(&loaded, &set, None).unwrap();
        let mut doc = serde_json::to_value(&file).unwrap();
        let pristine = rng.random_ratio(1, 5);
        if !pristine {
            for _ in 0..rng.random_range(1..=2) {
                mutate_windows_certificate(&mut doc, &mut rng);
            }
        }
        let bytes = serde_json::to_vec(&doc).unwrap();
        let ours = std::panic::catch_unwind(|| verify_certificate(&bytes, "fuzz", None))
            .unwrap_or_else(|_| keep_and_fail("windows", &bytes, "verify panicked"));
        let valid = matches!(ours, Ok(Verdict::Valid { .. }));
        let (code, theirs) = py.check(&bytes);
        if valid != (code == 0) {
            keep_and_fail(
                "windows",
                &bytes,
                &format!("verify says {ours:?}, the independent checker `{theirs}`"),
            );
        }
        if pristine {
            assert!(valid, "an untouched certificate is rejected: {ours:?}");
            let against = verify_certificate(&bytes, "fuzz", Some(&loaded)).unwrap();
            assert!(matches!(against, Verdict::Valid { .. }), "{against:?}");
        }
        if valid {
            accepted += 1;
            let claimed = doc["kappa"].as_u64().unwrap() as usize;
            let least = doc["windows"]
                .as_array()
                .unwrap()
                .iter()
                .map(|w| {
                    let f = json!({"format": "persys-plan-certificate/1", "graph": w["graph"], "kappa": 0, "upper": {"f1": [], "f2": []}, "lower": []});
                    let g: CertificateFile = serde_json::from_value(f).unwrap();
                    let names: Vec<String> = g.graph.nodes.iter().map(|s| s.to_string()).collect();
                    let idx = |s: &str| names.iter().position(|x| x == s).unwrap() as u32;
                    let edges = g.graph.edges.iter().map(|[a, b]| (idx(a), idx(b)));
                    kappa(&persys_plan::graph::DiagGraph::from_edges(names.clone(), edges).unwrap()).unwrap().kappa()
                })
                .min()
                .unwrap();
            assert_eq!(
                claimed, least,
                "accepted with a kappa its windows do not have"
            );
            // Against the spec: only the untouched windows pass.
            let against = verify_certificate(&bytes, "fuzz", Some(&loaded)).unwrap();
            let same_windows = doc["windows"].as_array().unwrap().len() == set.windows.len();
            if !same_windows {
                assert!(
                    matches!(against, Verdict::Invalid(_)),
                    "a window left out passes against the spec"
                );
            }
        }
        cases += 1;
    }
    eprintln!(
        "windows certificate fuzz: {cases} files in {:.1} s, {accepted} accepted by both checkers, 0 disagreements",
        start.elapsed().as_secs_f64()
    );
}
