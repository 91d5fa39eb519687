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
    /// The largest value either limit can be raised to. Nodes, edges and
    /// test instances are indexed by `u32`, and the unroller's table of
    /// each edge's tests marks a shared list by the top bit of such an
    /// index, so every count stays below 2^31.
    pub const MAX_LIMIT: usize = (1 << 31) - 1;

    /// The node limit in force: [`Limits::max_nodes`], at most
    /// [`Limits::MAX_LIMIT`] (a larger value set directly in the fields
    /// is held to it).
    pub fn nodes(&self) -> usize {
        self.max_nodes.min(Self::MAX_LIMIT)
    }

    /// The edge limit in force: [`Limits::max_edges`], at most
    /// [`Limits::MAX_LIMIT`].
    pub fn edges(&self) -> usize {
        self.max_edges.min(Self::MAX_LIMIT)
    }
}

/// How a hint ends (from its first punctuation) for a count over the
/// node or edge limit set by `field`: raising it to the count, or, for a
/// count past [`Limits::MAX_LIMIT`], that no value of it reaches the count
/// (so the hint never suggests a value the setting refuses).
pub(crate) fn raise_clause(field: &str, requested: u128) -> String {
    if requested > Limits::MAX_LIMIT as u128 {
        format!(
            "; no `{field}` reaches that (graphs hold at most {} nodes and edges)",
            Limits::MAX_LIMIT
        )
    } else {
        format!(", or raise the limit with `{field}` = {requested}")
    }
}

/// A count as the `u32` index the graphs store, for counts the limits
/// hold below [`Limits::MAX_LIMIT`]. It panics past that rather than
/// wrap: reaching the panic would mean a limit check was skipped, and a
/// wrapped index would be a wrong graph.
pub(crate) fn index32(n: u64) -> u32 {
    match u32::try_from(n) {
        Ok(i) if n <= Limits::MAX_LIMIT as u64 => i,
        _ => panic!(
            "count {n} is past the limit of {} that every graph is held to",
            Limits::MAX_LIMIT
        ),
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_in_force_stop_at_what_the_indices_hold() {
        let wide = Limits {
            max_nodes: usize::MAX,
            max_edges: Limits::MAX_LIMIT + 1,
        };
        assert_eq!(
            (wide.nodes(), wide.edges()),
            (Limits::MAX_LIMIT, Limits::MAX_LIMIT)
        );
        let d = Limits::default();
        assert_eq!((d.nodes(), d.edges()), (d.max_nodes, d.max_edges));
        // The largest count leaves the top bit free for the edge-test
        // table's shared-list flag.
        assert_eq!(index32(Limits::MAX_LIMIT as u64), (1 << 31) - 1);
        assert_eq!(index32(Limits::MAX_LIMIT as u64) & (1 << 31), 0);
    }

    #[test]
    #[should_panic(expected = "past the limit")]
    fn a_count_past_the_limit_is_never_a_wrapped_index() {
        index32(1 << 31);
    }
}
