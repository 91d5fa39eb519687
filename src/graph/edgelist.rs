//! The plain edge-list format: one `TESTER TESTED` pair per line.
//!
//! This is the interchange format for classic PMC processor networks and for
//! cross-checking the engines against other tools. Names follow the one
//! naming rule of [`crate::naming`] (as in specs and syndromes, so a bad
//! name is refused with its line and column); `#` starts a comment; blank lines are ignored; a line
//! with a single name declares a node (so isolated nodes can be written).
//! Duplicate edges are merged; self-loops are rejected because a PMC test
//! needs two different units.

use std::collections::HashMap;

use super::DiagGraph;
use crate::error::{InputError, Raise, Setting};
use crate::limits::Limits;
use crate::naming::clip;

/// Parses edge-list text. `origin` names the input in error messages.
///
/// ```
/// use persys_plan::graph::edgelist::parse_edge_list;
/// use persys_plan::limits::Limits;
/// let g = parse_edge_list(b"# ring\na b\nb c\nc a\nd\n", "ring.txt", &Limits::default()).unwrap();
/// assert_eq!((g.node_count(), g.edge_count()), (4, 3));
/// ```
pub fn parse_edge_list(
    bytes: &[u8],
    origin: &str,
    limits: &Limits,
) -> Result<DiagGraph, InputError> {
    let text = crate::error::decode_utf8(bytes, origin)?;
    let mut names: Vec<String> = Vec::new();
    let mut index: HashMap<&str, u32> = HashMap::new();
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for (lineno, raw) in text.lines().enumerate() {
        let line = lineno + 1;
        let content = match raw.find('#') {
            Some(p) => &raw[..p],
            None => raw,
        };
        let mut tokens = Vec::with_capacity(2);
        let mut rest = content;
        let mut offset = 0usize;
        while let Some(start) = rest.find(|c: char| !c.is_whitespace()) {
            let tail = &rest[start..];
            let len = tail.find(char::is_whitespace).unwrap_or(tail.len());
            // Columns are 1-based and count characters, as editors show them.
            let col = content[..offset + start].chars().count() + 1;
            tokens.push((col, &tail[..len]));
            if tokens.len() > 2 {
                break;
            }
            offset += start + len;
            rest = &tail[len..];
        }
        match tokens.len() {
            0 => continue,
            1 | 2 => {}
            _ => {
                let col = tokens[2].0;
                return Err(InputError::at(
                    origin,
                    line,
                    col,
                    format!(
                        "expected `TESTER TESTED` or a single node name, found a third token `{}`",
                        clip(tokens[2].1)
                    ),
                )
                .with_hint("names cannot contain spaces; put one edge per line"));
            }
        }
        let mut ids = [0u32; 2];
        for (k, &(col, tok)) in tokens.iter().enumerate() {
            ids[k] = match index.get(tok) {
                Some(&id) => id,
                None => {
                    if let Some(problem) = crate::naming::name_problem(tok, true) {
                        return Err(InputError::at(
                            origin,
                            line,
                            col,
                            format!("node name `{}` is not valid: {problem}", clip(tok)),
                        )
                        .with_hint(crate::naming::NAME_HINT));
                    }
                    if names.len() >= limits.nodes() {
                        let requested = (names.len() + 1) as u128;
                        return Err(InputError::limit(
                            origin,
                            "nodes",
                            requested,
                            limits.nodes() as u128,
                            Raise::By(Setting::MaxNodes),
                        )
                        .with_hint(format!(
                            "make the input smaller{}",
                            crate::limits::raise_clause("max_nodes", requested)
                        )));
                    }
                    let id = names.len() as u32;
                    names.push(tok.to_string());
                    index.insert(tok, id);
                    id
                }
            };
        }
        if tokens.len() == 2 {
            if ids[0] == ids[1] {
                return Err(InputError::at(
                    origin,
                    line,
                    tokens[1].0,
                    format!("node `{}` tests itself", clip(tokens[0].1)),
                )
                .with_hint("a PMC test compares two different units; remove this line"));
            }
            if edges.len() >= limits.edges() {
                let requested = (edges.len() + 1) as u128;
                return Err(InputError::limit(
                    origin,
                    "edges",
                    requested,
                    limits.edges() as u128,
                    Raise::By(Setting::MaxEdges),
                )
                .with_hint(format!(
                    "make the input smaller{}",
                    crate::limits::raise_clause("max_edges", requested)
                )));
            }
            edges.push((ids[0], ids[1]));
        }
    }
    if names.is_empty() {
        return Err(
            InputError::whole(origin, "the graph file declares no nodes").with_hint(
                "write one `TESTER TESTED` pair per line, or a single name for an isolated node",
            ),
        );
    }
    DiagGraph::from_edges(names, edges).map_err(|e| InputError::whole(origin, e.to_string()))
}
