//! The runtime identifier's Python classes: `Identifier`, bound to one
//! graph, and the `Identification` each call returns.
//!
//! A monitor loop calls the identifier once per syndrome, so the call does
//! the least it can: it reads the outcomes into the identifier's own array,
//! runs the library's identifier and returns one object that holds the
//! Rust answer. That object's fields become Python objects when they are
//! read, and the `identify --json` document only when it is asked for.

use std::sync::OnceLock;

use persys_plan::analysis::{Algorithm, IdentifyRun};
use persys_plan::graph::NodeId;
use persys_plan::identify::{IdentStatus, IdentifySettings};
use persys_plan::report::json;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyList, PyString, PyTuple, PyType};

use crate::{analysis_error, bad_argument, chosen, to_json, window_graph, Input};

/// Edges above which an identification releases the GIL while it runs.
const DETACH_EDGES: usize = 4096;

/// A runtime identifier bound to one graph: kappa, the name index and the
/// edge index are computed once, so each call only reads the outcomes and
/// runs the identifier.
#[pyclass(frozen, module = "persys_plan._native")]
pub(crate) struct Identifier {
    /// The library's identifier: the graph and its certified kappa.
    inner: persys_plan::analysis::Identifier,
    fault_model: persys_plan::spec::FaultModel,
    /// The window's offset, when not the start-up window.
    offset: Option<f64>,
    /// `(tester, tested)` name tuples to edge index, a Python dict so that
    /// a lookup uses the key strings' cached hashes and allocates nothing.
    edge_of: Py<PyDict>,
    /// The `(tester, tested)` key of each edge, in edge order: the keys of
    /// [`Identifier::edge_of`].
    edge_keys: Vec<Py<PyTuple>>,
    /// Every node's name as a Python string, made once: a result shares
    /// them instead of building a string per name per call.
    names: Vec<Py<PyString>>,
    /// The Python status values (`IdentStatus` members), in the order of
    /// [`status_slot`].
    statuses: [Py<PyAny>; 4],
    /// The conclusion for each status under this identifier's bound, in
    /// the order of [`status_slot`].
    conclusions: [Py<PyString>; 4],
    /// The algorithm's name, interned once.
    algorithm: Py<PyString>,
    /// Turns outcomes of any other form (a NumPy array, a mapping, any
    /// iterable) into one of the forms read here.
    convert: Py<PyAny>,
    /// `json.loads`, for the document built on request.
    loads: Py<PyAny>,
}

#[pymethods]
impl Identifier {
    #[new]
    /// `statuses` maps each status's name to its Python value; `convert`
    /// turns outcomes of another form into a list, tuple, bytes or dict.
    #[pyo3(signature = (input, statuses, convert, bound=None, algorithm="search", max_search_nodes=None, offset=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        input: &Input,
        statuses: &Bound<'_, PyDict>,
        convert: Bound<'_, PyAny>,
        bound: Option<usize>,
        algorithm: &str,
        max_search_nodes: Option<u64>,
        offset: Option<f64>,
    ) -> PyResult<Self> {
        let algorithm = chosen::<Algorithm>(py, algorithm)?;
        let graph = window_graph(py, input.loaded(), offset)?;
        let settings = IdentifySettings {
            max_search_nodes: max_search_nodes
                .unwrap_or(IdentifySettings::default().max_search_nodes),
            ..IdentifySettings::default()
        };
        let inner = py
            .detach(|| persys_plan::analysis::Identifier::new(graph, bound, algorithm, settings))
            .map_err(|e| analysis_error(py, e))?;
        let graph = inner.graph();
        let names: Vec<Py<PyString>> = graph
            .names()
            .iter()
            .map(|n| PyString::intern(py, n).unbind())
            .collect();
        let edge_of = PyDict::new(py);
        let mut edge_keys = Vec::with_capacity(graph.edge_count());
        for (e, &(a, b)) in graph.edges().iter().enumerate() {
            let key = PyTuple::new(py, [&names[a as usize], &names[b as usize]])?;
            edge_of.set_item(&key, e)?;
            edge_keys.push(key.unbind());
        }
        let status = |st: IdentStatus| -> PyResult<Py<PyAny>> {
            statuses
                .get_item(st.as_str())?
                .map(Bound::unbind)
                .ok_or_else(|| PyTypeError::new_err(format!("no status value `{}`", st.as_str())))
        };
        let [a, b, c, d] = STATUS_ORDER;
        let statuses = [status(a)?, status(b)?, status(c)?, status(d)?];
        let conclusions =
            STATUS_ORDER.map(|st| PyString::new(py, &json::conclusion(st, inner.bound())).unbind());
        Ok(Identifier {
            fault_model: input.loaded().fault_model(),
            offset,
            edge_of: edge_of.unbind(),
            edge_keys,
            names,
            statuses,
            conclusions,
            algorithm: PyString::intern(py, algorithm.as_str()).unbind(),
            convert: convert.unbind(),
            loads: py.import("json")?.getattr("loads")?.unbind(),
            inner,
        })
    }

    /// kappa of the graph.
    #[getter]
    fn kappa(&self) -> usize {
        self.inner.kappa()
    }

    /// The bound T (kappa unless given).
    #[getter]
    fn bound(&self) -> usize {
        self.inner.bound()
    }

    /// Number of edges (the length of an outcome array).
    #[getter]
    fn edge_count(&self) -> usize {
        self.inner.graph().edge_count()
    }

    /// Identifies from test outcomes and returns the `Identification`: a
    /// list, tuple or `bytes` aligned with the graph's edges (`0`, `1`,
    /// `None` or `-1` missing; bytes `0`, `1`, `255`), a dict
    /// `{(tester, tested): 0 | 1 | None}` covering every edge, or any form
    /// the converter given at construction turns into one of these. The
    /// outcomes are read into the identifier's own array, so a caller may
    /// reuse its buffer.
    fn identify<'py>(
        slf: &Bound<'py, Self>,
        outcomes: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, Identification>> {
        let py = slf.py();
        let this = slf.get();
        let read = match this.read_outcomes(py, outcomes)? {
            Some(read) => read,
            None => {
                let converted = this.convert.bind(py).call1((outcomes,))?;
                this.read_outcomes(py, &converted)?.ok_or_else(|| {
                    PyTypeError::new_err(
                        "outcomes must be a sequence of 0, 1, None or -1, bytes, or a dict {(tester, tested): 0 | 1 | None}",
                    )
                })?
            }
        };
        let syndrome = this
            .inner
            .syndrome(read.failed, &read.missing)
            .map_err(|e| analysis_error(py, e))?;
        // A small syndrome takes microseconds: releasing the GIL would
        // cost more than it frees.
        let run = if this.inner.graph().edge_count() > DETACH_EDGES {
            py.detach(|| this.inner.identify_syndrome(&syndrome))
        } else {
            this.inner.identify_syndrome(&syndrome)
        }
        .map_err(|e| analysis_error(py, e))?;
        Bound::new(
            py,
            Identification {
                held: Held::Run {
                    identifier: slf.clone().unbind(),
                    run,
                },
                document: OnceLock::new(),
            },
        )
    }
}

impl Identifier {
    /// The outcomes of a list, tuple, `bytes` or dict (see
    /// [`Identifier::identify`]), checked; `None` for any other type.
    fn read_outcomes(&self, py: Python<'_>, outcomes: &Bound<'_, PyAny>) -> PyResult<Option<Read>> {
        // Typed fast paths first (no Python exception on the way, which
        // would cost more than the identification on a small graph).
        if let Ok(b) = outcomes.cast::<PyBytes>() {
            let bytes = b.as_bytes();
            let mut read = Read::with_capacity(bytes.len());
            for (i, &x) in bytes.iter().enumerate() {
                read.push(i, outcome_byte(py, i, x)?);
            }
            Ok(Some(read))
        } else if let Ok(list) = outcomes.cast::<PyList>() {
            if let Some(read) = shared_outcomes(py, list.as_any(), Items::List)? {
                return Ok(Some(read));
            }
            // Any other item: a tuple copy (one C call) iterates several
            // times faster than the list itself under the stable ABI.
            sequence_outcomes(py, &list.to_tuple()).map(Some)
        } else if let Ok(tuple) = outcomes.cast::<PyTuple>() {
            if let Some(read) = shared_outcomes(py, tuple.as_any(), Items::Tuple)? {
                return Ok(Some(read));
            }
            sequence_outcomes(py, tuple).map(Some)
        } else if let Ok(dict) = outcomes.cast::<PyDict>() {
            self.pair_outcomes(py, dict).map(Some)
        } else {
            Ok(None)
        }
    }

    /// The outcomes of a dict keyed by `(tester, tested)` names: looked up
    /// edge by edge with the key tuples made at construction (the graph's
    /// edges are distinct, so a dict as long as the edge list that holds
    /// every edge has no other key).
    fn pair_outcomes(&self, py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Read> {
        let (zero, one) = small_ints(py)?;
        let mut values = Read::with_capacity(self.edge_keys.len());
        for (e, key) in self.edge_keys.iter().enumerate() {
            let Some(x) = d.get_item(key.bind(py))? else {
                return Err(self.pair_error(py, d));
            };
            values.push(
                e,
                outcome_object(py, e, x.as_borrowed(), &zero, &one, |_| {
                    let (a, b) = self.inner.graph().edges()[e];
                    let names = self.inner.graph().names();
                    format!(
                        "the outcome of {} -> {} must be 0, 1 or None",
                        &names[a as usize], &names[b as usize]
                    )
                })?,
            );
        }
        if d.len() != values.failed.len() {
            return Err(self.pair_error(py, d));
        }
        Ok(values)
    }

    /// Why a dict of outcomes does not cover the edges exactly: a key that
    /// is not an edge, else the edges it leaves out.
    fn pair_error(&self, py: Python<'_>, d: &Bound<'_, PyDict>) -> PyErr {
        let index = self.edge_of.bind(py);
        for k in d.keys() {
            if !index.contains(&k).unwrap_or(false) {
                let shown = match k.extract::<(String, String)>() {
                    Ok((a, b)) => format!("`{a} -> {b}` is not an edge of the graph"),
                    Err(_) => format!("the key {k} is not a (tester, tested) pair of names"),
                };
                return bad_argument(
                    py,
                    "outcomes",
                    shown,
                    "keys are (tester, tested) names as in Graph.edges",
                );
            }
        }
        let mut left_out = self
            .edge_keys
            .iter()
            .enumerate()
            .filter(|(_, k)| !d.contains(k.bind(py)).unwrap_or(false));
        let Some((e, _)) = left_out.next() else {
            return PyTypeError::new_err("the outcomes changed while they were read");
        };
        let (a, b) = self.inner.graph().edges()[e];
        let names = self.inner.graph().names();
        bad_argument(
            py,
            "outcomes",
            format!(
                "no outcome for the edge {} -> {} ({} edge(s) left out)",
                &names[a as usize],
                &names[b as usize],
                1 + left_out.count()
            ),
            "give every edge an outcome; None marks a test that did not run",
        )
    }

    /// The names of `set` as a tuple of the strings made at construction.
    fn names_of<'py>(&self, py: Python<'py>, set: &[NodeId]) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, set.iter().map(|v| self.names[v.index()].bind(py)))
    }
}

/// The statuses in the order of [`status_slot`].
const STATUS_ORDER: [IdentStatus; 4] = [
    IdentStatus::Identified,
    IdentStatus::Ambiguous,
    IdentStatus::ExceedsBound,
    IdentStatus::SearchLimit,
];

/// Where a status sits in [`Identifier::statuses`] and
/// [`Identifier::conclusions`].
const fn status_slot(status: IdentStatus) -> usize {
    match status {
        IdentStatus::Identified => 0,
        IdentStatus::Ambiguous => 1,
        IdentStatus::ExceedsBound => 2,
        IdentStatus::SearchLimit => 3,
    }
}

// The two orders agree, checked when the crate compiles.
const _: () = {
    let mut i = 0;
    while i < STATUS_ORDER.len() {
        assert!(status_slot(STATUS_ORDER[i]) == i);
        i += 1;
    }
};

/// The fields of an [`Identification`], in the order `repr` shows them.
const FIELDS: [&str; 14] = [
    "status",
    "detected",
    "conclusion",
    "faulty",
    "certainly_faulty",
    "undetermined",
    "candidates",
    "candidates_truncated",
    "bound",
    "kappa",
    "algorithm",
    "missing_outcomes",
    "search_nodes",
    "identify_s",
];

/// The fields equality and the hash compare: all but the time taken.
const COMPARED: usize = 13;

/// Where an [`Identification`]'s fields come from.
enum Held {
    /// One call's answer; its fields are built from it when read.
    Run {
        identifier: Py<Identifier>,
        run: IdentifyRun,
    },
    /// Fields read from an `identify --json` document, in [`FIELDS`] order.
    Fields(Box<[Py<PyAny>; 14]>),
}

/// Which executions are faulty, under the bound T (at most T faulty).
///
/// `faulty` holds the executions to treat as faulty: the unique
/// explanation (`identified`) or the certainly faulty ones (`ambiguous`).
/// `candidates` lists the minimum consistent fault sets, the most
/// parsimonious explanations, not necessarily the truth. `identify_s` is
/// the time the Rust identifier took for the call; equality and the hash
/// leave it out. `document` is the `identify --json` document, built on
/// first use.
#[pyclass(frozen, module = "persys_plan._native")]
pub(crate) struct Identification {
    held: Held,
    /// The document, once built or read.
    document: OnceLock<Py<PyAny>>,
}

#[pymethods]
impl Identification {
    /// An identification of the given fields (a monitor's own tests may
    /// build one); its `document` is empty.
    #[new]
    #[pyo3(signature = (status, detected, conclusion, faulty, certainly_faulty, undetermined, candidates, candidates_truncated, bound, kappa, algorithm, missing_outcomes, search_nodes, identify_s=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        status: Py<PyAny>,
        detected: Py<PyAny>,
        conclusion: Py<PyAny>,
        faulty: Py<PyAny>,
        certainly_faulty: Py<PyAny>,
        undetermined: Py<PyAny>,
        candidates: Py<PyAny>,
        candidates_truncated: Py<PyAny>,
        bound: Py<PyAny>,
        kappa: Py<PyAny>,
        algorithm: Py<PyAny>,
        missing_outcomes: Py<PyAny>,
        search_nodes: Py<PyAny>,
        identify_s: Option<Py<PyAny>>,
    ) -> PyResult<Identification> {
        // A status given as its string value becomes the member, so that
        // the fields read as they do in an identification made by
        // `Identifier.identify` (a value that is no status is refused).
        let status = py
            .import("persys_plan.results")?
            .getattr("IdentStatus")?
            .call1((status,))?
            .unbind();
        let identify_s = match identify_s {
            Some(t) => t,
            None => 0.0f64.into_pyobject(py)?.into_any().unbind(),
        };
        Ok(Identification {
            held: Held::Fields(Box::new([
                status,
                detected,
                conclusion,
                faulty,
                certainly_faulty,
                undetermined,
                candidates,
                candidates_truncated,
                bound,
                kappa,
                algorithm,
                missing_outcomes,
                search_nodes,
                identify_s,
            ])),
            document: OnceLock::new(),
        })
    }

    /// The identification an `identify --json` document describes.
    #[classmethod]
    fn from_json(cls: &Bound<'_, PyType>, document: &Bound<'_, PyAny>) -> PyResult<Identification> {
        let py = cls.py();
        let fields = py
            .import("persys_plan.results")?
            .getattr("_identification_fields")?
            .call1((document,))?;
        let fields = fields.cast::<PyTuple>()?;
        if fields.len() != FIELDS.len() {
            return Err(PyTypeError::new_err(format!(
                "{} fields read from the document, not {}",
                fields.len(),
                FIELDS.len()
            )));
        }
        let mut values: [Py<PyAny>; 14] = std::array::from_fn(|_| py.None());
        for (slot, value) in values.iter_mut().zip(fields.iter()) {
            *slot = value.unbind();
        }
        let held = OnceLock::new();
        let _ = held.set(document.clone().unbind());
        Ok(Identification {
            held: Held::Fields(Box::new(values)),
            document: held,
        })
    }

    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 0)
    }
    /// Some test failed.
    #[getter]
    fn detected<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 1)
    }
    /// What the user may conclude, in words.
    #[getter]
    fn conclusion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 2)
    }
    /// The executions to treat as faulty.
    #[getter]
    fn faulty<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 3)
    }
    #[getter]
    fn certainly_faulty<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 4)
    }
    #[getter]
    fn undetermined<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 5)
    }
    /// The minimum consistent fault sets.
    #[getter]
    fn candidates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 6)
    }
    #[getter]
    fn candidates_truncated<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 7)
    }
    #[getter]
    fn bound<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 8)
    }
    #[getter]
    fn kappa<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 9)
    }
    #[getter]
    fn algorithm<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 10)
    }
    #[getter]
    fn missing_outcomes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 11)
    }
    #[getter]
    fn search_nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 12)
    }
    /// Seconds the Rust identifier took for this call.
    #[getter]
    fn identify_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.field(py, 13)
    }

    /// The faulty executions are known exactly (under the bound).
    #[getter]
    fn identified(&self, py: Python<'_>) -> PyResult<bool> {
        match &self.held {
            Held::Run { run, .. } => Ok(run.identification.status == IdentStatus::Identified),
            Held::Fields(v) => Ok(v[0].bind(py).getattr("value")?.eq("identified")?),
        }
    }

    /// The `identify --json` document (built on first use).
    #[getter]
    fn document<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if let Some(d) = self.document.get() {
            return Ok(d.bind(py).clone());
        }
        let Held::Run { identifier, run } = &self.held else {
            return Ok(PyDict::new(py).into_any());
        };
        let ident = identifier.get();
        let mut doc = json::identify_json(ident.inner.graph(), run, ident.fault_model);
        doc.window_offset_s = ident.offset;
        let built = ident.loads.bind(py).call1((to_json(py, &doc)?,))?;
        // Another thread may have built it meanwhile: both are the same
        // document, and the first one kept is the one every reader sees.
        let _ = self.document.set(built.unbind());
        Ok(self
            .document
            .get()
            .map_or_else(|| PyDict::new(py).into_any(), |d| d.bind(py).clone()))
    }

    /// The `identify --json` document.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.document(py)
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let Ok(other) = other.cast::<Identification>() else {
            return Ok(py.NotImplemented());
        };
        let other = other.get();
        for i in 0..COMPARED {
            if !self.field(py, i)?.eq(other.field(py, i)?)? {
                return Ok(false.into_pyobject(py)?.to_owned().into_any().unbind());
            }
        }
        Ok(true.into_pyobject(py)?.to_owned().into_any().unbind())
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        let compared = (0..COMPARED)
            .map(|i| self.field(py, i))
            .collect::<PyResult<Vec<_>>>()?;
        PyTuple::new(py, compared)?.hash()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut shown = Vec::with_capacity(FIELDS.len());
        for (i, name) in FIELDS.iter().enumerate() {
            shown.push(format!("{name}={}", self.field(py, i)?.repr()?));
        }
        Ok(format!("Identification({})", shown.join(", ")))
    }

    /// Pickles as the document it is read back from.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let rebuild = py.get_type::<Identification>().getattr("from_json")?;
        let document = slf.get().document(py)?;
        PyTuple::new(py, [rebuild, PyTuple::new(py, [document])?.into_any()])
    }
}

impl Identification {
    /// Field `i` of [`FIELDS`] as a Python object.
    fn field<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyAny>> {
        let (ident, run) = match &self.held {
            Held::Fields(values) => {
                return values
                    .get(i)
                    .map(|v| v.bind(py).clone())
                    .ok_or_else(|| PyTypeError::new_err(format!("no field {i}")))
            }
            Held::Run { identifier, run } => (identifier.get(), run),
        };
        let id = &run.identification;
        let slot = status_slot(id.status);
        Ok(match i {
            0 => ident.statuses[slot].bind(py).clone(),
            1 => PyBool::new(py, id.detected).to_owned().into_any(),
            2 => ident.conclusions[slot].bind(py).clone().into_any(),
            3 | 4 => ident.names_of(py, id.faulty())?.into_any(),
            5 => ident.names_of(py, &id.undetermined)?.into_any(),
            6 => PyTuple::new(
                py,
                id.candidates
                    .iter()
                    .map(|c| ident.names_of(py, c))
                    .collect::<PyResult<Vec<_>>>()?,
            )?
            .into_any(),
            7 => PyBool::new(py, id.candidates_truncated)
                .to_owned()
                .into_any(),
            8 => run.bound.into_pyobject(py)?.into_any(),
            9 => run.kappa.into_pyobject(py)?.into_any(),
            10 => ident.algorithm.bind(py).clone().into_any(),
            11 => id.missing.into_pyobject(py)?.into_any(),
            12 => id.search_nodes.into_pyobject(py)?.into_any(),
            13 => run.identify_s.into_pyobject(py)?.into_any(),
            _ => return Err(PyTypeError::new_err(format!("no field {i}"))),
        })
    }
}

/// Outcomes as read, in the two arrays a syndrome is built from.
struct Read {
    /// Whether each edge's test failed (`false` where missing).
    failed: Vec<bool>,
    /// The edges whose outcome is missing.
    missing: Vec<usize>,
}

impl Read {
    /// Room for `edges` outcomes, sized ahead so that no call grows it.
    fn with_capacity(edges: usize) -> Read {
        Read {
            failed: Vec::with_capacity(edges),
            missing: Vec::new(),
        }
    }
    /// Edge `e`'s outcome (`None`: missing), read in edge order.
    fn push(&mut self, e: usize, outcome: Option<bool>) {
        self.failed.push(outcome == Some(true));
        if outcome.is_none() {
            self.missing.push(e);
        }
    }
}

/// The interpreter's `0` and `1`: shared objects in CPython, so a pointer
/// comparison settles almost every outcome.
fn small_ints(py: Python<'_>) -> PyResult<(Bound<'_, PyAny>, Bound<'_, PyAny>)> {
    Ok((
        0i64.into_pyobject(py)?.into_any(),
        1i64.into_pyobject(py)?.into_any(),
    ))
}

/// One outcome object: `0`, `1`, `None` or `-1`; anything else (other int
/// objects, bools, bad values) takes the general path, and a value that is
/// no integer is a `TypeError` with `what`'s message.
fn outcome_object(
    py: Python<'_>,
    i: usize,
    x: pyo3::Borrowed<'_, '_, PyAny>,
    zero: &Bound<'_, PyAny>,
    one: &Bound<'_, PyAny>,
    what: impl FnOnce(&pyo3::Borrowed<'_, '_, PyAny>) -> String,
) -> PyResult<Option<bool>> {
    if x.as_ptr() == zero.as_ptr() {
        return Ok(Some(false));
    }
    if x.as_ptr() == one.as_ptr() {
        return Ok(Some(true));
    }
    if x.is_none() {
        return Ok(None);
    }
    let v: i64 = x.extract().map_err(|_| PyTypeError::new_err(what(&x)))?;
    outcome_int(py, i, Some(v))
}

/// Which sequence [`shared_outcomes`] reads.
#[derive(Clone, Copy)]
enum Items {
    List,
    Tuple,
}

/// The outcomes of a list or tuple whose items are all the interpreter's
/// shared `0`, `1`, `None` or `-1` objects (what a monitor passes), read by
/// pointer comparison alone; `None` at the first other item, for
/// [`sequence_outcomes`] to read and explain.
///
/// This is the one place the package calls the C API itself. Under the
/// stable ABI, pyo3's safe iteration copies a list into a tuple (about a
/// third of a call on a 25-node graph) and reads each item through a
/// checked wrapper; this reads each item with one `PyList_GetItem` or
/// `PyTuple_GetItem` call and no reference count, and its loop has no
/// branch on whether a test passed or failed (random outcomes would
/// mispredict half the time). Measured: `python/benches/bench_identifier.py`.
#[allow(unsafe_code)]
fn shared_outcomes(
    py: Python<'_>,
    items: &Bound<'_, PyAny>,
    kind: Items,
) -> PyResult<Option<Read>> {
    let (zero, one) = small_ints(py)?;
    let minus_one = (-1i64).into_pyobject(py)?.into_any();
    let (zero, one, minus_one) = (zero.as_ptr(), one.as_ptr(), minus_one.as_ptr());
    let none = py.None();
    let none = none.as_ptr();
    let seq = items.as_ptr();
    let n = match kind {
        Items::List => items.cast::<PyList>()?.len(),
        Items::Tuple => items.cast::<PyTuple>()?.len(),
    };
    if isize::try_from(n).is_err() {
        return Ok(None);
    }
    let item = |i: usize| {
        // `n` fits an `isize`, checked above, and `i < n`.
        let at = i as pyo3::ffi::Py_ssize_t;
        // SAFETY: `items` is a bound list or tuple (the GIL is held) and
        // `at` is an index below its length. Nothing here runs Python code
        // (the caller only compares pointers), so no other thread can
        // change the sequence while it is read. The item is a borrowed
        // reference, never dereferenced, kept or released; a null (an
        // index error, which cannot happen here) compares equal to no
        // outcome, and ends the fast path with the error cleared.
        unsafe {
            match kind {
                Items::List => pyo3::ffi::PyList_GetItem(seq, at),
                Items::Tuple => pyo3::ffi::PyTuple_GetItem(seq, at),
            }
        }
    };
    // First pass: whether each test failed, and whether any item is other
    // than `0` or `1`, both without a branch on the item.
    let mut failed = vec![false; n];
    let mut other = false;
    for (i, f) in failed.iter_mut().enumerate() {
        let x = item(i);
        *f = x == one;
        other |= (x != one) & (x != zero);
    }
    let mut read = Read {
        failed,
        missing: Vec::new(),
    };
    if other {
        // Missing outcomes, or an item for the general path.
        for i in 0..n {
            let x = item(i);
            if x == none || x == minus_one {
                read.missing.push(i);
            } else if x != one && x != zero {
                if x.is_null() {
                    drop(PyErr::take(py));
                }
                return Ok(None);
            }
        }
    }
    Ok(Some(read))
}

/// The outcomes of a tuple of `0`, `1`, `None` or `-1`, read without a
/// reference count per item.
fn sequence_outcomes(py: Python<'_>, items: &Bound<'_, PyTuple>) -> PyResult<Read> {
    let (zero, one) = small_ints(py)?;
    let mut values = Read::with_capacity(items.len());
    for (i, x) in items.iter_borrowed().enumerate() {
        values.push(
            i,
            outcome_object(py, i, x, &zero, &one, |x| {
                format!(
                    "outcome {i} must be 0, 1, None or -1, not {}",
                    pyo3::Borrowed::to_owned(*x)
                )
            })?,
        );
    }
    Ok(values)
}

fn outcome_int(py: Python<'_>, e: usize, x: Option<i64>) -> PyResult<Option<bool>> {
    match x {
        None | Some(-1) => Ok(None),
        Some(0) => Ok(Some(false)),
        Some(1) => Ok(Some(true)),
        Some(other) => Err(bad_argument(
            py,
            "outcomes",
            format!(
                "outcome {other} of edge {e} is not 0 (passed), 1 (failed), None or -1 (missing)"
            ),
            "a test outcome is 0 when the test passed and 1 when it failed",
        )),
    }
}

/// One byte of a `bytes` outcome array (a NumPy array of one-byte
/// integers gives its bytes as they are, so a bad byte is named both as a
/// byte and as an `int8`).
fn outcome_byte(py: Python<'_>, e: usize, x: u8) -> PyResult<Option<bool>> {
    match x {
        0 => Ok(Some(false)),
        1 => Ok(Some(true)),
        255 => Ok(None),
        other => Err(bad_argument(
            py,
            "outcomes",
            format!(
                "outcome byte {other} (int8 {}) of edge {e} is not 0 (passed), 1 (failed) or 255, -1 as int8 (missing)",
                other as i8
            ),
            "a test outcome is 0 when the test passed and 1 when it failed",
        )),
    }
}
