//! Test helpers: a graph from index pairs. Every generator lives in the
//! library's `persys_plan::gen`, shared with the benches.

#![allow(dead_code)]

use persys_plan::graph::DiagGraph;

#[allow(unused_imports)]
pub use persys_plan::gen::{complete, d1t, hypercube, random_digraph as random, ring, two_cliques};

/// Names p0..p{n-1}.
pub fn names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("p{i}")).collect()
}

/// A graph from index pairs.
pub fn graph(n: usize, edges: impl IntoIterator<Item = (u32, u32)>) -> DiagGraph {
    DiagGraph::from_edges(names(n), edges).unwrap()
}

/// A fresh path under cargo's scratch directory for integration tests
/// (`CARGO_TARGET_TMPDIR`), unique within the run and across runs.
/// Hand-written rather than the `tempfile` crate: that crate switches on a
/// feature of `rustix` that the program's `clap` shares, so `cargo test`
/// after `cargo run` would compile `clap` and the program again.
fn fresh(name: &str) -> std::path::PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("pp-{}-{n}-{nanos}{name}", std::process::id()))
}

/// A directory removed with its content when the value drops.
pub struct TempDir(std::path::PathBuf);

impl TempDir {
    pub fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A new empty directory.
pub fn tempdir() -> std::io::Result<TempDir> {
    let p = fresh("");
    std::fs::create_dir_all(&p)?;
    Ok(TempDir(p))
}

/// A file path (not created) removed when the value drops.
pub struct TempPath(std::path::PathBuf);

impl std::ops::Deref for TempPath {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for TempPath {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for TempPath {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

impl Drop for TempPath {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A fresh file path ending in `name`.
pub fn temp_path(name: &str) -> TempPath {
    TempPath(fresh(name))
}
