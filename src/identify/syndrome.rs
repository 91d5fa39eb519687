//! Syndromes and the syndrome file format: one `TESTER TESTED OUTCOME`
//! line per edge (`0` = pass, `1` = fail, `-` = the test did not run),
//! `#` comments, blank lines ignored. Every edge of the graph must appear
//! exactly once: a missing outcome is written `-`, never left out, so that
//! a truncated file cannot pass silently.

use std::path::Path;

use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::limits::read_input;
use crate::naming::clip;

/// One outcome per edge of a graph, in `graph.edges()` order: failed,
/// passed, or missing (the test did not run; identification treats the
/// edge as absent, docs/theory.md §8).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Syndrome {
    /// `true` = failed; always `false` where the outcome is missing.
    bits: Vec<bool>,
    /// `true` = missing; empty when no outcome is missing.
    missing: Vec<bool>,
    missing_count: usize,
}

/// Outcomes that do not fit the graph they are meant for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{found} outcomes given for a graph with {expected} edges")]
pub struct SyndromeLengthError {
    /// Edges of the graph.
    pub expected: usize,
    /// Outcomes given.
    pub found: usize,
}

impl Syndrome {
    /// Wraps outcomes aligned with `g`'s edges (`g.edges()` order); one per
    /// edge, or an error.
    pub fn new(g: &DiagGraph, bits: Vec<bool>) -> Result<Self, SyndromeLengthError> {
        if bits.len() != g.edge_count() {
            return Err(SyndromeLengthError {
                expected: g.edge_count(),
                found: bits.len(),
            });
        }
        Ok(Syndrome::from_bits(bits))
    }
    /// Outcomes aligned with `g`'s edges where `None` marks a test that did
    /// not run.
    pub fn from_outcomes(
        g: &DiagGraph,
        outcomes: &[Option<bool>],
    ) -> Result<Self, SyndromeLengthError> {
        if outcomes.len() != g.edge_count() {
            return Err(SyndromeLengthError {
                expected: g.edge_count(),
                found: outcomes.len(),
            });
        }
        let mut s = Syndrome::from_bits(outcomes.iter().map(|o| *o == Some(true)).collect());
        s.drop_where(|e| outcomes[e].is_none());
        Ok(s)
    }
    /// Outcomes already known to be one per edge.
    pub(crate) fn from_bits(bits: Vec<bool>) -> Self {
        Syndrome {
            bits,
            missing: Vec::new(),
            missing_count: 0,
        }
    }
    /// Marks the outcome of every edge `e` with `drop(e)` as missing.
    pub fn drop_where(&mut self, mut drop: impl FnMut(usize) -> bool) {
        for e in 0..self.bits.len() {
            if drop(e) {
                self.mark_missing(e);
            }
        }
    }
    fn mark_missing(&mut self, e: usize) {
        if self.missing.is_empty() {
            self.missing = vec![false; self.bits.len()];
        }
        if !self.missing[e] {
            self.missing[e] = true;
            self.missing_count += 1;
        }
        self.bits[e] = false;
    }
    /// Marks the outcomes of the edges `edges` (indices) as missing: the
    /// same as [`Self::drop_where`] for a known list, without a pass over
    /// every edge.
    pub fn drop_edges(&mut self, edges: impl IntoIterator<Item = usize>) {
        for e in edges {
            if e < self.bits.len() {
                self.mark_missing(e);
            }
        }
    }
    /// How many outcomes are missing.
    pub fn missing_count(&self) -> usize {
        self.missing_count
    }
    /// Whether edge `e`'s outcome is missing.
    pub fn is_missing(&self, e: usize) -> bool {
        self.missing.get(e).copied().unwrap_or(false)
    }
    /// Whether edge `e`'s test ran and passed.
    pub fn passed(&self, e: usize) -> bool {
        !self.bits[e] && !self.is_missing(e)
    }
    /// The outcome of edge `e`: `Some(true)` failed, `Some(false)` passed,
    /// `None` missing.
    pub fn outcome(&self, e: usize) -> Option<bool> {
        (!self.is_missing(e)).then_some(self.bits[e])
    }
    /// Whether some test failed.
    pub fn any_failed(&self) -> bool {
        // Branch-free per block: an all-pass syndrome is read at full speed.
        self.bits
            .chunks(64)
            .any(|block| block.iter().fold(false, |a, &b| a | b))
    }
    /// Whether the syndrome has one outcome per edge of `g`.
    pub fn fits(&self, g: &DiagGraph) -> bool {
        self.bits.len() == g.edge_count()
    }
    /// The failed flags (`false` for a passed or a missing outcome).
    pub fn bits(&self) -> &[bool] {
        &self.bits
    }
    /// The missing flags: empty when no outcome is missing, else one per
    /// edge.
    pub fn missing(&self) -> &[bool] {
        &self.missing
    }
    /// Whether edge `e`'s test ran and failed.
    pub fn failed(&self, e: usize) -> bool {
        self.bits[e]
    }
}

/// Reads a syndrome file for graph `g`.
pub fn read_syndrome(path: &Path, g: &DiagGraph) -> Result<Syndrome, InputError> {
    let (bytes, shown) = read_input(path)?;
    parse_syndrome(&bytes, &shown, g)
}

/// Parses syndrome text for graph `g`; `origin` names it in errors.
pub fn parse_syndrome(bytes: &[u8], origin: &str, g: &DiagGraph) -> Result<Syndrome, InputError> {
    let text = crate::error::decode_utf8(bytes, origin)?;
    let index = g.name_index();
    let m = g.edge_count();
    let mut bits = vec![false; m];
    let mut absent = vec![false; m];
    let mut seen_at: Vec<u32> = vec![0; m];
    for (lineno, raw) in text.lines().enumerate() {
        let line = lineno + 1;
        let content = raw.find('#').map_or(raw, |p| &raw[..p]);
        let mut tokens: Vec<(usize, &str)> = Vec::with_capacity(3);
        let mut offset = 0;
        for tok in content.split_whitespace() {
            let start = content[offset..].find(tok).map_or(offset, |p| offset + p);
            tokens.push((content[..start].chars().count() + 1, tok));
            offset = start + tok.len();
            if tokens.len() > 3 {
                break;
            }
        }
        if tokens.is_empty() {
            continue;
        }
        if tokens.len() != 3 {
            let col = tokens.get(3).map_or(1, |t| t.0);
            return Err(InputError::at(
                origin,
                line,
                col,
                format!(
                    "expected `TESTER TESTED OUTCOME`, found {} token{}",
                    tokens.len().min(4),
                    if tokens.len() == 1 { "" } else { "s" }
                ),
            )
            .with_hint("one test outcome per line, e.g. `lidar@0 radar@0 1`"));
        }
        let node = |(col, name): (usize, &str)| -> Result<NodeId, InputError> {
            if let Some(problem) = crate::naming::name_problem(name, true) {
                return Err(InputError::invalid_at(
                    origin,
                    line,
                    col,
                    format!("node name `{}` is not valid: {problem}", clip(name)),
                )
                .with_hint(crate::naming::NAME_HINT));
            }
            index.get(name).copied().ok_or_else(|| {
                let e = InputError::invalid_at(
                    origin,
                    line,
                    col,
                    format!("unknown node `{}`", clip(name)),
                );
                match crate::error::did_you_mean(name, index.keys().copied()) {
                    Some(s) => e.with_hint(format!("did you mean `{s}`?")),
                    None => e.with_hint("node names are as in `persys-plan unroll`: `module@k`"),
                }
            })
        };
        let u = node(tokens[0])?;
        let v = node(tokens[1])?;
        let outcome = match tokens[2].1 {
            "0" => Some(false),
            "1" => Some(true),
            "-" => None,
            other => {
                return Err(InputError::invalid_at(
                    origin,
                    line,
                    tokens[2].0,
                    format!(
                        "outcome must be 0 (pass), 1 (fail) or - (did not run), not `{}`",
                        clip(other)
                    ),
                ))
            }
        };
        let Some(e) = g.edge_index(u, v) else {
            return Err(InputError::invalid_at(
                origin,
                line,
                tokens[0].0,
                format!("`{} {}` is not a test of this graph", g.name(u), g.name(v)),
            )
            .with_hint("list only the edges of the unrolled graph (`persys-plan unroll SPEC`)"));
        };
        if seen_at[e] != 0 {
            return Err(InputError::invalid_at(
                origin,
                line,
                tokens[0].0,
                format!(
                    "the outcome of `{} {}` is given twice (first on line {})",
                    g.name(u),
                    g.name(v),
                    seen_at[e]
                ),
            ));
        }
        seen_at[e] = line as u32;
        match outcome {
            Some(b) => bits[e] = b,
            None => absent[e] = true,
        }
    }
    let missing: Vec<usize> = (0..m).filter(|&e| seen_at[e] == 0).collect();
    if let Some(&e) = missing.first() {
        let (u, v) = g.edges()[e];
        return Err(InputError::whole(
            origin,
            format!(
                "{} test outcome{} missing, e.g. `{} {}`",
                missing.len(),
                if missing.len() == 1 { " is" } else { "s are" },
                g.name(NodeId(u)),
                g.name(NodeId(v))
            ),
        )
        .with_hint("a syndrome gives the outcome of every edge of the graph; write `-` for a test that did not run"));
    }
    let mut s = Syndrome::from_bits(bits);
    s.drop_where(|e| absent[e]);
    Ok(s)
}
