//! The crate's structure, drawn from its source: no import loops between
//! modules, the command line outside the library, no link out of the
//! repository in docs or doc comments.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a source file: `lib::a::b` for the library,
/// `bin::cli::x` for the binary (`src/main.rs` and `src/cli/`).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    let krate = if parts.first().is_some_and(|f| f == "cli" || f == "main") {
        "bin"
    } else {
        "lib"
    };
    if parts == ["lib"] || parts == ["main"] {
        parts.clear();
    }
    let mut m = vec![krate.to_string()];
    m.extend(parts);
    m
}

/// Source without comments and string literals (so paths in docs and
/// messages do not count as imports).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'r' && (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#')) {
            // Raw string: r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                out.push('r');
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == b'"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&b'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && b.get(i + 2) == Some(&b'\'') {
            out.push_str("' '");
            i += 3;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// Expands a use tree (`a::{b, c::d}`) into full paths.
fn expand(prefix: &str, tree: &str, out: &mut Vec<String>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head = tree[..open].trim().trim_end_matches("::");
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let base = join(prefix, head);
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&base, &inner[start..i], out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand(&base, &inner[start..], out);
    } else if !tree.is_empty() {
        let path = tree.split(" as ").next().unwrap_or(tree).trim();
        out.push(join(prefix, path));
    }
}

fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ => format!("{a}::{b}"),
    }
}

/// Every path a file imports: `use` items and inline `crate::`/`super::`
/// paths.
fn imported_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(pos) = find_use(rest) {
        let after = &rest[pos..];
        let end = after.find(';').unwrap_or(after.len());
        let body = after[..end].trim_start_matches("use").trim();
        expand("", body, &mut out);
        rest = &after[end..];
    }
    for (i, _) in code.match_indices("crate::") {
        if i == 0 || !is_ident(code.as_bytes()[i - 1]) && code.as_bytes()[i - 1] != b':' {
            out.push(path_at(&code[i..]));
        }
    }
    for (i, _) in code.match_indices("super::") {
        if i == 0 || !is_ident(code.as_bytes()[i - 1]) && code.as_bytes()[i - 1] != b':' {
            out.push(path_at(&code[i..]));
        }
    }
    out
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn path_at(s: &str) -> String {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
        .unwrap_or(s.len());
    s[..end].trim_end_matches(':').to_string()
}

/// The next `use` keyword at the start of an item.
fn find_use(s: &str) -> Option<usize> {
    let b = s.as_bytes();
    let mut from = 0;
    while let Some(p) = s[from..].find("use ") {
        let i = from + p;
        let before_ok = i == 0 || matches!(b[i - 1], b'\n' | b' ' | b'\t' | b';' | b'{' | b'}');
        if before_ok {
            let line_start = s[..i].rfind('\n').map_or(0, |n| n + 1);
            let lead = s[line_start..i].trim();
            if lead.is_empty() || lead.ends_with("pub") || lead.ends_with(')') {
                return Some(i);
            }
        }
        from = i + 4;
    }
    None
}

/// Resolves an import to the longest known module it names.
fn resolve(
    from: &[String],
    path: &str,
    modules: &BTreeSet<Vec<String>>,
    krate: &str,
) -> Option<Vec<String>> {
    let segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut cur: Vec<String>;
    let mut i = 0;
    match segs.first()? {
        &"crate" => {
            cur = vec![krate.to_string()];
            i = 1;
        }
        &"persys_plan" => {
            cur = vec!["lib".to_string()];
            i = 1;
        }
        &"super" | &"self" => {
            cur = from.to_vec();
            while let Some(&s) = segs.get(i) {
                match s {
                    "super" => {
                        cur.pop();
                    }
                    "self" => {}
                    _ => break,
                }
                i += 1;
            }
        }
        first => {
            // A child module of this one, or an external crate.
            let mut child = from.to_vec();
            child.push(first.to_string());
            if modules.contains(&child) {
                cur = from.to_vec();
            } else {
                return None;
            }
        }
    }
    for s in &segs[i..] {
        let mut next = cur.clone();
        next.push(s.to_string());
        if modules.contains(&next) {
            cur = next;
        } else {
            break;
        }
    }
    Some(cur)
}

fn import_graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let src = root().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(&src, f)).collect();
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for f in &files {
        let m = module_of(&src, f);
        let code = code_only(&std::fs::read_to_string(f).unwrap());
        let entry = graph.entry(m.clone()).or_default();
        for p in imported_paths(&code) {
            if let Some(t) = resolve(&m, &p, &modules, &m[0]) {
                if t != m {
                    entry.insert(t);
                }
            }
        }
    }
    graph
}

/// Strongly connected components with more than one module (Tarjan).
fn loops(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    let names: Vec<&Vec<String>> = graph.keys().collect();
    let index_of: BTreeMap<&Vec<String>, usize> =
        names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let adj: Vec<Vec<usize>> = names
        .iter()
        .map(|n| {
            graph[*n]
                .iter()
                .filter_map(|t| index_of.get(t).copied())
                .collect()
        })
        .collect();
    let n = names.len();
    let (mut index, mut low, mut on) = (vec![usize::MAX; n], vec![0; n], vec![false; n]);
    let (mut stack, mut next, mut out) = (Vec::new(), 0, Vec::new());
    fn visit(
        v: usize,
        adj: &[Vec<usize>],
        st: &mut (
            &mut Vec<usize>,
            &mut Vec<usize>,
            &mut Vec<bool>,
            &mut Vec<usize>,
            &mut usize,
        ),
        out: &mut Vec<Vec<usize>>,
    ) {
        st.0[v] = *st.4;
        st.1[v] = *st.4;
        *st.4 += 1;
        st.3.push(v);
        st.2[v] = true;
        for &w in &adj[v] {
            if st.0[w] == usize::MAX {
                visit(w, adj, st, out);
                st.1[v] = st.1[v].min(st.1[w]);
            } else if st.2[w] {
                st.1[v] = st.1[v].min(st.0[w]);
            }
        }
        if st.1[v] == st.0[v] {
            let mut comp = Vec::new();
            while let Some(w) = st.3.pop() {
                st.2[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                out.push(comp);
            }
        }
    }
    let mut comps = Vec::new();
    for v in 0..n {
        if index[v] == usize::MAX {
            let mut st = (&mut index, &mut low, &mut on, &mut stack, &mut next);
            visit(v, &adj, &mut st, &mut comps);
        }
    }
    for c in comps {
        out.push(c.iter().map(|&i| names[i].join("::")).collect());
    }
    out
}

#[test]
fn no_import_loops_in_src() {
    let g = import_graph();
    // The checker itself must see the edges it is meant to judge.
    assert!(
        g[&vec!["bin".to_string(), "cli".to_string(), "plan".to_string()]].contains(&vec![
            "bin".to_string(),
            "cli".to_string(),
            "common".to_string()
        ]),
        "the import graph misses a known edge: {g:?}"
    );
    let found = loops(&g);
    assert!(found.is_empty(), "import loops between modules: {found:?}");
}

#[test]
fn loop_detector_finds_a_planted_loop() {
    let key = |s: &str| s.split("::").map(str::to_string).collect::<Vec<_>>();
    let mut g: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    g.entry(key("lib::a")).or_default().insert(key("lib::b"));
    g.entry(key("lib::b")).or_default().insert(key("lib::c"));
    g.entry(key("lib::c")).or_default().insert(key("lib::a"));
    g.entry(key("lib::d")).or_default().insert(key("lib::a"));
    assert_eq!(loops(&g).len(), 1);
    let mut paths = Vec::new();
    expand("", "super::{args::{A, B}, common::C as D}", &mut paths);
    assert_eq!(
        paths,
        ["super::args::A", "super::args::B", "super::common::C"]
    );
}

#[test]
fn library_never_names_the_command_line() {
    let src = root().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for f in files {
        let m = module_of(&src, &f);
        if m[0] != "lib" {
            continue;
        }
        let code = code_only(&std::fs::read_to_string(&f).unwrap());
        for dep in ["clap", "indicatif", "clap_complete", "crate::cli"] {
            assert!(
                !code.contains(&format!("{dep}::")),
                "{} (library) uses {dep}",
                f.display()
            );
        }
    }
}

#[test]
fn repository_stands_on_its_own() {
    let mut files = Vec::new();
    for dir in ["src", "tests", "benches", "examples", "docs"] {
        let d = root().join(dir);
        if d.is_dir() {
            collect_text(&d, &mut files);
        }
    }
    files.push(root().join("README.md"));
    for f in files {
        let bytes = std::fs::read(&f).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        // Built at run time so this file does not itself name them.
        let outside = [
            format!("../{}", "shared"),
            format!("{}/design", "shared"),
            format!("{}.md", "THEORY"),
        ];
        for bad in &outside {
            assert!(
                !text.contains(bad),
                "{} refers to {bad}, outside the repository",
                f.display()
            );
        }
    }
}

fn collect_text(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            collect_text(&p, out);
        } else if p
            .extension()
            .is_some_and(|e| e == "rs" || e == "md" || e == "py" || e == "yaml")
        {
            out.push(p);
        }
    }
}
