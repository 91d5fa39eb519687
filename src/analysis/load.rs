//! Loading an input once: read the bytes, hash them, parse, apply the
//! window override, unroll within the limits.

use std::path::Path;

use sha2::{Digest, Sha256};

use crate::error::InputError;
use crate::graph::edgelist::parse_edge_list;
use crate::graph::DiagGraph;
use crate::limits::{read_input, Limits};
use crate::spec::{FaultKind, Spec, Window};
use crate::unroll::{unroll, UnrolledGraph};

/// Where an input came from: its name in messages, its bytes and their
/// SHA-256 (so a report can say exactly which file it analysed).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    origin: String,
    bytes: Vec<u8>,
    sha256: String,
}

impl Source {
    fn new(bytes: Vec<u8>, origin: &str) -> Self {
        let sha256 = Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        Source {
            origin: origin.to_string(),
            bytes,
            sha256,
        }
    }
    /// The input's name in messages (a path as given, or a label).
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The bytes read.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }
    /// SHA-256 of the bytes, lower-case hex.
    pub fn sha256(&self) -> &str {
        &self.sha256
    }
}

/// What was loaded: a spec with its unrolled graph, or a plain graph.
#[derive(Clone, Debug)]
pub enum Model {
    /// A YAML spec, validated and unrolled over its window.
    Spec {
        /// The spec, window override applied.
        spec: Box<Spec>,
        /// Its temporal diagnostic graph.
        unrolled: Box<UnrolledGraph>,
    },
    /// An edge list.
    Graph(DiagGraph),
}

/// An input loaded once, with its source and the limits it was read under.
#[derive(Clone, Debug)]
pub struct Loaded {
    source: Source,
    model: Model,
    limits: Limits,
    warnings: Vec<super::warnings::SpecWarning>,
}

impl Loaded {
    /// Reads, validates and unrolls a spec file; `window` overrides the
    /// spec's own window.
    pub fn spec_file(
        path: &Path,
        window: Option<Window>,
        limits: Limits,
    ) -> Result<LoadedSpec, InputError> {
        let (bytes, shown) = read_input(path)?;
        Self::spec_bytes(bytes, &shown, window, limits)
    }

    /// Validates and unrolls spec bytes; `origin` names them in errors.
    pub fn spec_bytes(
        bytes: Vec<u8>,
        origin: &str,
        window: Option<Window>,
        limits: Limits,
    ) -> Result<LoadedSpec, InputError> {
        let mut spec = Spec::from_yaml_bytes(&bytes, origin)?;
        if let Some(w) = window {
            spec = spec.with_window(w)?;
        }
        let unrolled = unroll(&spec, &limits, origin)?;
        let warnings = super::warnings::spec_warnings(&spec, &unrolled, origin);
        Ok(LoadedSpec(Loaded {
            source: Source::new(bytes, origin),
            model: Model::Spec {
                spec: Box::new(spec),
                unrolled: Box::new(unrolled),
            },
            limits,
            warnings,
        }))
    }

    /// The spec this input is, for a job that needs one; an edge list is
    /// the user's error, named with `job` (for example "planning").
    pub fn into_spec(self, job: &str) -> Result<LoadedSpec, InputError> {
        match self.model {
            Model::Spec { .. } => Ok(LoadedSpec(self)),
            Model::Graph(_) => Err(InputError::whole(
                self.source.origin(),
                format!("{job} needs a spec, not an edge list"),
            )
            .with_hint("an edge list has no modules or candidate tests")),
        }
    }

    /// The same spec with every module's fault kind set to `fault` (the
    /// `--fault-model` override), unrolled again at that granularity. An
    /// edge list has no modules, so it is an input error.
    pub fn with_fault(self, fault: FaultKind) -> Result<Loaded, InputError> {
        let Model::Spec { spec, .. } = &self.model else {
            return Err(InputError::whole(
                self.source.origin(),
                "`fault_model` applies to specs, not to edge lists",
            )
            .with_hint("an edge list has no modules to group executions by"));
        };
        let spec = spec.with_fault(fault);
        let unrolled = unroll(&spec, &self.limits, self.source.origin())?;
        let warnings = super::warnings::spec_warnings(&spec, &unrolled, self.source.origin());
        Ok(Loaded {
            model: Model::Spec {
                spec: Box::new(spec),
                unrolled: Box::new(unrolled),
            },
            warnings,
            ..self
        })
    }

    /// Reads an edge-list file.
    pub fn edge_list_file(path: &Path, limits: Limits) -> Result<Loaded, InputError> {
        let (bytes, shown) = read_input(path)?;
        Self::edge_list_bytes(bytes, &shown, limits)
    }

    /// Parses edge-list bytes; `origin` names them in errors.
    pub fn edge_list_bytes(
        bytes: Vec<u8>,
        origin: &str,
        limits: Limits,
    ) -> Result<Loaded, InputError> {
        let graph = parse_edge_list(&bytes, origin, &limits)?;
        Ok(Loaded {
            source: Source::new(bytes, origin),
            model: Model::Graph(graph),
            limits,
            warnings: Vec::new(),
        })
    }

    /// The graph the engines work on.
    pub fn graph(&self) -> &DiagGraph {
        match &self.model {
            Model::Spec { unrolled, .. } => unrolled.graph(),
            Model::Graph(g) => g,
        }
    }
    /// What was loaded.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The spec, if the input was one.
    pub fn spec(&self) -> Option<&Spec> {
        self.spec_and_graph().map(|(s, _)| s)
    }
    /// The spec and its unrolled graph, if the input was a spec.
    pub fn spec_and_graph(&self) -> Option<(&Spec, &UnrolledGraph)> {
        match &self.model {
            Model::Spec { spec, unrolled } => Some((spec, unrolled)),
            Model::Graph(_) => None,
        }
    }
    /// Where the input came from.
    pub fn source(&self) -> &Source {
        &self.source
    }
    /// The size limits it was loaded under.
    pub fn limits(&self) -> Limits {
        self.limits
    }
    /// Warnings about a valid but suspicious spec (empty for edge lists).
    pub fn warnings(&self) -> &[super::warnings::SpecWarning] {
        &self.warnings
    }
    /// The fault granularity of the graph: the spec's (`execution`,
    /// `module` or `mixed`), `execution` for an edge list.
    pub fn fault_model(&self) -> crate::spec::FaultModel {
        self.spec()
            .map_or(crate::spec::FaultModel::Execution, Spec::fault_model)
    }
}

/// An input known to be a spec: what the planning, delay, rate and report
/// jobs take, so none of them has an edge-list case to reject. It derefs to
/// [`Loaded`] for the jobs that take either.
#[derive(Clone, Debug)]
pub struct LoadedSpec(Loaded);

impl LoadedSpec {
    /// The spec and its unrolled (start-up) graph.
    pub fn spec_and_graph(&self) -> (&Spec, &UnrolledGraph) {
        match &self.0.model {
            Model::Spec { spec, unrolled } => (spec, unrolled),
            // Every constructor checks the model; a graph cannot get here.
            Model::Graph(_) => unreachable!("a LoadedSpec holds a spec"),
        }
    }
    /// The spec, window override applied.
    pub fn spec(&self) -> &Spec {
        self.spec_and_graph().0
    }
    /// Its start-up window's temporal diagnostic graph.
    pub fn unrolled(&self) -> &UnrolledGraph {
        self.spec_and_graph().1
    }
    /// The same spec with every module's fault kind set to `fault`.
    pub fn with_fault(self, fault: FaultKind) -> Result<LoadedSpec, InputError> {
        self.0
            .with_fault(fault)
            .and_then(|l| l.into_spec("a fault model"))
    }
    /// The input as either kind.
    pub fn into_loaded(self) -> Loaded {
        self.0
    }
}

impl std::ops::Deref for LoadedSpec {
    type Target = Loaded;
    fn deref(&self) -> &Loaded {
        &self.0
    }
}

impl From<LoadedSpec> for Loaded {
    fn from(s: LoadedSpec) -> Loaded {
        s.0
    }
}
