//! Every file in tests/data/bad/ must give exit code 2 and a located message
//! naming the file, never a panic. Each case's first line is a comment
//! `# expect: FRAGMENT` (for non-YAML cases, a sibling `.expect` file).

use std::path::Path;

use crate::cli::bin;

fn expectation(path: &Path) -> String {
    let side = path.with_extension("expect");
    if side.exists() {
        return std::fs::read_to_string(side).unwrap().trim().to_string();
    }
    let text = std::fs::read(path).unwrap();
    let first = String::from_utf8_lossy(&text);
    let first = first.lines().next().unwrap_or("");
    first
        .strip_prefix("# expect:")
        .unwrap_or_else(|| panic!("{} lacks an expect line", path.display()))
        .trim()
        .to_string()
}

#[test]
fn bad_inputs_exit_2_with_a_located_message() {
    let dir = Path::new("tests/data/bad");
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    let mut checked = 0;
    for path in entries {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let args: Vec<String> = match ext {
            "yaml" => vec!["check".into(), path.display().to_string()],
            "txt" => vec!["check".into(), "--graph".into(), path.display().to_string()],
            _ => continue,
        };
        let want = expectation(&path);
        let out = bin().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", path.display());
        assert!(!stderr.contains("panicked"), "{}: {stderr}", path.display());
        assert!(
            stderr.contains(&path.display().to_string()),
            "{}: message must name the file: {stderr}",
            path.display()
        );
        assert!(
            stderr.contains(&want),
            "{}: expected `{want}` in: {stderr}",
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} bad inputs");
}
