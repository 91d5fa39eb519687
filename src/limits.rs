//! Explicit size limits, checked before any large allocation.
//!
//! Every entry point that reads user input checks these limits first so that
//! a typo (a million-step window, a 100 kHz rate) fails fast with the numbers
//! involved instead of exhausting memory. Each limit has a CLI flag that
//! raises it.

use serde::Serialize;

/// Size limits for unrolled and read graphs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Limits {
    /// Largest number of nodes (module executions) in a graph.
    pub max_nodes: usize,
    /// Largest number of edges (test instances) in a graph.
    pub max_edges: usize,
}

impl Limits {
    /// Default node limit: enough for a 20-module stack over minutes of
    /// operation, small enough to stay well inside memory.
    pub const DEFAULT_MAX_NODES: usize = 2_000_000;
    /// Default edge limit (about 1 GiB of adjacency at most).
    pub const DEFAULT_MAX_EDGES: usize = 20_000_000;
    /// Largest input file the readers accept, in bytes.
    pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_nodes: Self::DEFAULT_MAX_NODES,
            max_edges: Self::DEFAULT_MAX_EDGES,
        }
    }
}

/// Reads an input file, refusing files over [`Limits::MAX_FILE_BYTES`];
/// returns the bytes and the path as shown in messages.
pub(crate) fn read_input(
    path: &std::path::Path,
) -> Result<(Vec<u8>, String), crate::error::InputError> {
    let shown = path.display().to_string();
    match read_limited(path) {
        Ok(b) => Ok((b, shown)),
        Err(ReadError::Io(msg)) => Err(crate::error::InputError::io(&shown, msg)),
        Err(ReadError::TooBig { limit }) => {
            Err(crate::error::InputError::file_too_big(&shown, limit))
        }
    }
}

/// Reads a file into bytes, refusing files over [`Limits::MAX_FILE_BYTES`].
fn read_limited(path: &std::path::Path) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| ReadError::Io(e.to_string()))?;
    let mut buf = Vec::new();
    file.take(Limits::MAX_FILE_BYTES + 1)
        .read_to_end(&mut buf)
        .map_err(|e| ReadError::Io(e.to_string()))?;
    if buf.len() as u64 > Limits::MAX_FILE_BYTES {
        return Err(ReadError::TooBig {
            limit: Limits::MAX_FILE_BYTES,
        });
    }
    Ok(buf)
}

/// Why a file could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
enum ReadError {
    Io(String),
    TooBig { limit: u64 },
}
