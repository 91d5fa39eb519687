//! Records, for the evidence report's traceability block, the compiler
//! that built the tool and the git commit it was built from. Neither is
//! needed to build; when unavailable they read "unknown".

use std::process::Command;

fn output(cmd: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(cmd).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
}

fn main() {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = output(&rustc, &["--version"]).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=PERSYS_PLAN_RUSTC={version}");
    // The commit, marked when the work tree differs from it, so a report
    // never names a commit it was not built from.
    let commit = output("git", &["rev-parse", "HEAD"]).map(|c| {
        let dirty = output("git", &["status", "--porcelain", "--untracked-files=no"]).is_some();
        if dirty {
            format!("{c} (with uncommitted changes)")
        } else {
            c
        }
    });
    println!(
        "cargo:rustc-env=PERSYS_PLAN_GIT_COMMIT={}",
        commit.unwrap_or_else(|| "unknown".into())
    );
    // Recompute when HEAD moves, or when a source changes (so the
    // uncommitted-changes mark is never stale for the code that is built).
    for p in [".git/HEAD", "src", "Cargo.toml"] {
        if std::path::Path::new(p).exists() {
            println!("cargo:rerun-if-changed={p}");
        }
    }
    if let Ok(head) = std::fs::read_to_string(".git/HEAD") {
        if let Some(r) = head.strip_prefix("ref: ") {
            let path = format!(".git/{}", r.trim());
            if std::path::Path::new(&path).exists() {
                println!("cargo:rerun-if-changed={path}");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
