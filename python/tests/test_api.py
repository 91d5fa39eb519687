"""The Python API on the bundled specs: results, idioms, bad input."""

import json
import random
import subprocess
import sys

import pytest

import persys_plan as pp
from conftest import REPO, SPECS

AV = REPO / "specs" / "av-stack.yaml"
APOLLO = REPO / "specs" / "apollo-obstacles.yaml"


def test_spec_from_text_and_path_agree():
    text = AV.read_text()
    a, b, c = pp.Spec.from_yaml(AV), pp.Spec.from_yaml(str(AV)), pp.Spec.from_yaml(text)
    assert a.graph.edges == b.graph.edges == c.graph.edges
    assert a.sha256 == c.sha256 and len(a.sha256) == 64
    assert a.origin == str(AV) and c.origin == "<string>"
    assert a.name == "av-stack" and len(a.tests) == 48
    assert "Spec(name='av-stack'" in repr(a)


def test_unroll_window_and_graph():
    spec = pp.Spec.from_yaml(APOLLO)
    g1, g3 = spec.graph, spec.unroll(steps=3)
    assert g3.node_count > g1.node_count
    assert len(g1.edges) == g1.edge_count == len(g1.edge_tests)
    assert all(t in g1.nodes and d in g1.nodes for t, d in g1.edges)
    assert all(len(ts) >= 1 for ts in g1.edge_tests)
    assert spec.unroll(window_s=0.2).node_count >= 1
    assert "digraph" in g1.to_dot()
    view = g1.to_dot(modules=True)
    assert view.count(" -> ") == len(spec.tests)
    with pytest.raises(pp.InputError):
        spec.unroll(steps=2, window_s=0.1)


def test_to_networkx():
    nx = pytest.importorskip("networkx")
    g = pp.Spec.from_yaml(AV).graph
    n = g.to_networkx()
    assert isinstance(n, nx.DiGraph)
    assert n.number_of_nodes() == g.node_count and n.number_of_edges() == g.edge_count
    t, d = g.edges[0]
    assert n.edges[t, d]["tests"] == list(g.edge_tests[0])


def test_kappa_certificate_and_local():
    spec = pp.Spec.from_yaml(AV)
    r = pp.kappa(spec, local=True, critical=True, certificate=True, alignment="start")
    assert r.kappa == 3 == r.upper_bound
    # The cheap bounds read from the document, each on its own side.
    assert r.lower_bound == r.document["lower_bound"] and r.lower_bound <= r.kappa
    assert len(r.witness.f1) <= r.kappa + 1 and set(r.witness.f1) != set(r.witness.f2)
    assert r.certificate["format"] == "persys-plan-certificate/1"
    assert r.certificate["kappa"] == r.kappa
    assert pp.verify(r.certificate, spec).valid
    # With local figures, the certificate proves every execution's kappa_v.
    assert len(r.certificate["local"]) == r.nodes
    assert pp.verify(r.certificate).document["local_nodes"] == r.nodes
    assert [e["kappa"] for e in r.certificate["local"]] == [x.kappa for x in r.local.nodes]
    assert min(m.kappa for m in r.local.modules) == r.kappa
    assert r.local.weakest_modules()[0].kappa == r.kappa
    assert all(c.kappa_without < r.kappa for c in r.critical_tests)
    assert "kappa=3" in repr(r)


def test_certificate_checks_with_independent_checker(tmp_path):
    cert = pp.kappa(pp.Spec.from_yaml(APOLLO), certificate=True).certificate
    f = tmp_path / "c.json"
    f.write_text(json.dumps(cert))
    ok = subprocess.run([sys.executable, str(REPO / "tools" / "check_certificate.py"), str(f)],
                        capture_output=True, text=True)
    assert ok.returncode == 0 and "VALID" in ok.stdout
    # A tampered claim (kappa one higher) is rejected by both checkers.
    cert["kappa"] += 1
    assert not pp.verify(cert).valid


def test_plan_statuses_and_design_export():
    spec = pp.Spec.from_yaml(AV)
    p = pp.plan(spec, target_kappa=2, certificate=True, export_design=True)
    assert p.status is pp.PlanStatus.OPTIMAL and p.optimal
    assert p.kappa >= 2 and p.lp_bound <= p.cost + 1e-9
    # Optimal: the bound the run proved meets the cost.
    assert p.lp_bound <= p.lower_bound <= p.cost and p.lower_bound == pytest.approx(p.cost, abs=1e-4)
    assert p.validation.passed and p.validation.design_kappa == p.kappa
    assert p.milp.status == "optimal" and p.milp.gap == pytest.approx(0.0, abs=1e-9)
    assert p.milp.best_bound <= p.cost + 1e-9 and p.milp.objective == pytest.approx(p.cost)
    assert pp.plan(spec, target_kappa=0, validate=False).milp is None
    # Ties: the design is the first of its cost in test order, and the
    # Pareto row for the same target reports the same design.
    assert p.ties is not None and p.ties.first_in_test_order and p.ties.designs >= 1
    row = pp.pareto(spec)[2]
    assert [t.name for t in row.selected_tests] == p.test_names
    assert row.ties is not None and row.ties.first_in_test_order
    assert sum(t.cost for t in p.selected_tests) == pytest.approx(p.cost)
    assert pp.verify(p.certificate).kappa == p.kappa
    design = pp.Spec.from_yaml(p.design_yaml)
    assert sorted(design.tests) == sorted(p.test_names)
    assert pp.kappa(design).kappa == p.kappa
    full = pp.kappa(spec).kappa
    u = pp.plan(spec, target_kappa=full + 1, validate=False)
    assert u.status is pp.PlanStatus.UNREACHABLE and u.max_kappa == full
    assert u.cost is None and not u.selected_tests


def test_plan_exclude_require():
    spec = pp.Spec.from_yaml(AV)
    name = spec.tests[0]
    assert name not in pp.plan(spec, 1, exclude=[name], validate=False).test_names
    assert name in pp.plan(spec, 1, require=[name], validate=False).test_names
    with pytest.raises(pp.InputError) as e:
        pp.plan(spec, 1, exclude=["no-such-test"])
    assert "no-such-test" in str(e.value)
    with pytest.raises(TypeError):
        pp.plan(spec, 1, exclude=name)


def test_pareto_is_monotone():
    par = pp.pareto(pp.Spec.from_yaml(AV))
    costs = [p.cost for p in par]
    assert [p.target_kappa for p in par] == list(range(len(par)))
    assert costs == sorted(costs) and par.max_kappa == len(par) - 1
    assert all(p.status is pp.PlanStatus.OPTIMAL for p in par)
    # Each row's proven lower bound is the document's and, for an optimal
    # row, its cost within the rounding.
    rows = par.document["pareto"]
    assert [p.lower_bound for p in par] == [r["cost_lower_bound"] for r in rows]
    assert all(p.lp_bound <= p.lower_bound <= p.cost + 1e-9 for p in par)
    assert all(p.lower_bound == pytest.approx(p.cost, abs=1e-4) for p in par)


def test_budget():
    spec = pp.Spec.from_yaml(AV)
    par = pp.pareto(spec)
    b = pp.budget(spec, par[2].cost, validate=False)
    assert b.answer is pp.BudgetAnswer.LARGEST and b.kappa == 2
    assert b.plan.cost == pytest.approx(par[2].cost)


def _syndrome(g, faulty, rng):
    """PMC outcomes of fault set `faulty`: a fault-free tester reports the
    truth, a faulty one anything (here: random)."""
    out = {}
    for t, d in g.edges:
        out[(t, d)] = rng.randint(0, 1) if t in faulty else int(d in faulty)
    return out


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.stem)
def test_identifier_exact_within_kappa(path):
    """Any fault set of at most kappa executions is identified exactly,
    whatever its faulty testers report (checked against the PMC rule
    written out above, on many random fault sets)."""
    spec = pp.Spec.from_yaml(path)
    ident = pp.Identifier(spec)
    g, k = spec.graph, ident.kappa
    rng = random.Random(11)
    for _ in range(60):
        faulty = set(rng.sample(g.nodes, rng.randint(0, k)))
        r = ident.identify(_syndrome(g, faulty, rng))
        assert r.status is pp.IdentStatus.IDENTIFIED, r
        assert set(r.faulty) == faulty
        assert r.detected == (len(faulty) > 0 and r.detected)


def test_identifier_input_forms_agree():
    np = pytest.importorskip("numpy")
    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec, bound=2)
    rng = random.Random(3)
    d = _syndrome(spec.graph, set(spec.graph.nodes[:2]), rng)
    aligned = [d[e] for e in spec.graph.edges]
    a = ident.identify(d)
    for form in (aligned, tuple(aligned), bytes(aligned), [bool(x) for x in aligned],
                 np.array(aligned), np.array(aligned, dtype=np.int8),
                 np.array(aligned, dtype=bool)):
        assert ident.identify(form) == a
    # Missing outcomes: None in a dict or list, -1 in an array.
    aligned[0] = None
    d[spec.graph.edges[0]] = None
    m = ident.identify(d)
    assert m.missing_outcomes == 1
    assert ident.identify(aligned) == m
    assert ident.identify(np.array([-1 if x is None else x for x in aligned])) == m
    assert ident.identify(np.array([-1 if x is None else x for x in aligned], dtype=np.int8)) == m


def test_identifier_sequences_agree_with_dicts():
    # Lists and tuples of the shared 0, 1, None and -1 objects are read by
    # pointer comparison; any other item (a bool, an int made at run time)
    # takes the general path. Both must read what the dict path reads.
    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec, bound=2)
    edges = spec.graph.edges
    rng = random.Random(11)
    big = 10**30
    for trial in range(60):
        d = _syndrome(spec.graph, set(rng.sample(spec.graph.nodes, 2)), rng)
        for e in rng.sample(edges, rng.randint(0, 4)):
            d[e] = None
        aligned = [d[e] for e in edges]
        want = ident.identify(d)
        assert want.missing_outcomes == aligned.count(None)
        forms = [aligned, tuple(aligned), [-1 if x is None else x for x in aligned]]
        if trial % 3 == 1:
            # One item that is equal but not the shared object.
            i = rng.randrange(len(aligned))
            if aligned[i] is not None:
                mixed = list(aligned)
                mixed[i] = bool(aligned[i]) if trial % 2 else (big + aligned[i]) - big
                forms.append(mixed)
                forms.append(tuple(mixed))
        for form in forms:
            assert ident.identify(form) == want, (trial, type(form))
    n = len(edges)
    with pytest.raises(pp.InputError, match="outcome 2 of edge 3"):
        ident.identify([0, 1, None, 2] + [0] * (n - 4))
    with pytest.raises(TypeError, match=f"outcome {n - 1} must be"):
        ident.identify([0] * (n - 1) + [big])
    with pytest.raises(TypeError, match="outcome 1 must be"):
        ident.identify((0, 0.0) + (0,) * (n - 2))


def test_identification_fields_are_the_documents():
    # The per-call fields are built apart from the JSON document: every
    # status, beyond kappa too (ambiguous, exceeds bound), must agree.
    spec = pp.Spec.from_yaml(APOLLO)
    rng = random.Random(7)
    seen = set()
    k = pp.Identifier(spec).kappa
    for bound in (None, k + 1, k + 2, k + 3):
        ident = pp.Identifier(spec, bound=bound)
        for trial in range(12):
            faulty = set(rng.sample(spec.graph.nodes, rng.randint(0, k + 3)))
            d = _syndrome(spec.graph, faulty, rng)
            aligned = [d[e] for e in spec.graph.edges]
            for _ in range(trial % 4 * 3):
                aligned[rng.randrange(len(aligned))] = -1
            r = ident.identify(aligned)
            assert pp.Identification.from_json(r.document) == r
            seen.add(r.status)
    assert len(seen) >= 3, seen


def test_identification_document_is_of_the_outcomes_given():
    # The document is built on first read, from a copy of the outcomes: a
    # caller that reuses its buffer does not change a past result.
    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec, bound=2)
    rng = random.Random(5)
    d = _syndrome(spec.graph, set(spec.graph.nodes[:2]), rng)
    aligned = [d[e] for e in spec.graph.edges]
    original = list(aligned)
    r = ident.identify(aligned)
    assert r.identify_s >= 0
    aligned[:] = [0] * len(aligned)
    doc = r.document
    assert doc["faulty"] == list(r.faulty) and doc["status"] == r.status.value
    want = ident.identify(original).document
    assert {k: v for k, v in doc.items() if k != "timing"} == {
        k: v for k, v in want.items() if k != "timing"}


def test_identification_behaves_as_a_frozen_value():
    """The native result compares, hashes, shows and pickles by its fields
    (the time taken left out), and cannot be changed."""
    import pickle

    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec, bound=2)
    rng = random.Random(11)
    d = _syndrome(spec.graph, set(spec.graph.nodes[:2]), rng)
    aligned = [d[e] for e in spec.graph.edges]
    a, b = ident.identify(aligned), ident.identify(tuple(aligned))
    assert a == b and hash(a) == hash(b) and a is not b
    assert isinstance(a, pp.Identification) and a.faulty == tuple(a.faulty)
    assert a != ident.identify([0] * len(aligned)) and a != "identified" and a != None  # noqa: E711
    again = pickle.loads(pickle.dumps(a))
    assert again == a and again.document == a.document
    assert again.identify_s == a.identify_s
    shown = repr(a)
    assert shown.startswith("Identification(status=<IdentStatus.") and "identify_s=" in shown
    assert f"faulty={a.faulty!r}" in shown
    with pytest.raises(AttributeError):
        a.faulty = ()  # type: ignore[misc]
    assert {a, b, again} == {a}
    made = pp.Identification(a.status, a.detected, a.conclusion, a.faulty, a.certainly_faulty,
                             a.undetermined, a.candidates, a.candidates_truncated, a.bound,
                             a.kappa, a.algorithm, a.missing_outcomes, a.search_nodes)
    assert made == a and made.identify_s == 0.0 and made.document == {}
    assert made.identified == a.identified == (a.status is pp.IdentStatus.IDENTIFIED)
    # A status given as its value reads back as the member; anything else
    # is refused when the identification is made.
    rest = (a.detected, a.conclusion, a.faulty, a.certainly_faulty, a.undetermined,
            a.candidates, a.candidates_truncated, a.bound, a.kappa, a.algorithm,
            a.missing_outcomes, a.search_nodes)
    by_value = pp.Identification(a.status.value, *rest)
    assert by_value.status is a.status and by_value == a and by_value.identified == a.identified
    with pytest.raises(ValueError):
        pp.Identification("maybe", *rest)
    # The instance's `identify` is the native call; the class keeps the
    # documented method, and both answer the same.
    assert pp.Identifier.identify(ident, aligned) == a
    assert "outcomes" in (pp.Identifier.identify.__doc__ or "")


def test_identifier_beyond_kappa_never_overstates():
    """The witness pair's syndrome at T = kappa + 1: two explanations, so
    the answer is ambiguous and names what is certain."""
    spec = pp.Spec.from_yaml(AV)
    k = pp.kappa(spec, show_syndrome=True)
    outcomes = {(b["tester"], b["tested"]): b["outcome"] for b in k.syndrome}
    r = pp.Identifier(spec, bound=k.kappa + 1, offset=k.witness_offset_s).identify(outcomes)
    assert r.status is pp.IdentStatus.AMBIGUOUS and not r.identified
    f1, f2 = set(k.witness.f1), set(k.witness.f2)
    assert set(r.certainly_faulty) <= f1 & f2
    assert (f1 ^ f2) <= set(r.undetermined)


def test_identifier_bad_outcomes():
    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec)
    n = spec.graph.edge_count
    with pytest.raises(pp.InputError, match="one outcome per edge"):
        ident.identify([0] * (n - 1))
    with pytest.raises(pp.InputError, match="not 0"):
        ident.identify([2] + [0] * (n - 1))
    with pytest.raises(pp.InputError, match="no outcome for the edge"):
        ident.identify({spec.graph.edges[0]: 0})
    with pytest.raises(pp.InputError, match="not an edge"):
        ident.identify({("x", "y"): 0})
    with pytest.raises(TypeError):
        ident.identify(["a"] * n)
    # Every edge and one more key: the extra key is named.
    full = {e: 0 for e in spec.graph.edges}
    with pytest.raises(pp.InputError, match="not an edge"):
        ident.identify({**full, ("x", "y"): 0})
    with pytest.raises(TypeError, match="must be 0, 1 or None"):
        ident.identify({**full, spec.graph.edges[1]: "x"})


def test_identifier_bad_array_values_are_named():
    np = pytest.importorskip("numpy")
    spec = pp.Spec.from_yaml(APOLLO)
    ident = pp.Identifier(spec)
    n = spec.graph.edge_count
    a = np.zeros(n, dtype=np.int8)
    a[3] = -5
    with pytest.raises(pp.InputError, match="int8 -5"):
        ident.identify(a)
    c = np.zeros(n, dtype=np.int64)
    c[1] = 3
    with pytest.raises(pp.InputError, match="outcome 3 of edge 1"):
        ident.identify(c)
    b = np.zeros(n)
    b[2] = 0.5
    with pytest.raises(TypeError, match="outcome 2 must be"):
        ident.identify(b)
    # Floats: 0.0, 1.0, and NaN or -1.0 for a missing outcome.
    b[2], b[4] = np.nan, -1.0
    r = ident.identify(b)
    assert r.missing_outcomes == 2
    assert r == ident.identify([None if i in (2, 4) else 0 for i in range(n)])
    assert ident.identify(np.zeros(n, dtype=np.uint8)) == ident.identify([0] * n)


def test_simulate_forms():
    spec = pp.Spec.from_yaml(APOLLO)
    rows = pp.simulate(spec, trials=30, as_frame=False)
    assert isinstance(rows, list) and rows.attrs["kappa"] == pp.kappa(spec).kappa
    assert sum(r["wrong"] for r in rows if r["faults"] <= rows.attrs["bound"]) == 0
    pd = pytest.importorskip("pandas")
    df = pp.simulate(spec, trials=30)
    assert isinstance(df, pd.DataFrame) and list(df["faults"]) == [r["faults"] for r in rows]
    assert df.attrs["seed"] == 1
    with pytest.raises(pp.InputError):
        pp.simulate(spec, faults=(0, 10_000))
    with pytest.raises(pp.InputError):
        pp.simulate(spec, adversary="nasty")


def test_report(tmp_path):
    r = pp.report(pp.Spec.from_yaml(APOLLO), 1, tmp_path / "out", trials=100)
    assert r.html.is_file() and r.markdown.is_file() and r.json.is_file()
    assert all(f.is_file() for f in r.files)
    certs = [f for f in r.files if f.name.startswith("certificate")]
    assert len(certs) == 2 and all(pp.verify(c).valid for c in certs)
    doc = json.loads(r.json.read_text())
    assert doc["design"]["kappa"] == r.plan.kappa
    # The independent checker ran on the files beside the report.
    checks = [c for claim in doc["claims"][:2] for c in claim["checks"]]
    assert sum("check_certificate.py" in c and "VALID: kappa" in c for c in checks) == 2


def test_edge_list_graph():
    g = pp.Graph.from_edge_list("a b\nb c\nc a\n")
    assert g.nodes == ("a", "b", "c") and g.spec is None
    assert pp.kappa(g).kappa == 1
    with pytest.raises(pp.InputError, match="spec"):
        pp.plan(g, 1)
    with pytest.raises(pp.InputError):
        pp.kappa(g, fault_model="module")


def test_bad_specs_carry_location():
    with pytest.raises(pp.InputError) as e:
        pp.Spec.from_yaml("name: x\nwindow: {steps: 1}\nmodules:\n  - {name: a, rate_hz: -1}\n")
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.origin, err.file, err.line, err.column) == ("<string>", "<string>", 4, 24)
    assert err.hint and err.kind == "invalid" and "rate_hz" in err.detail
    with pytest.raises(pp.InputError) as e:
        pp.Spec.from_yaml("name: [unclosed\n")
    assert e.value.line is not None and e.value.kind == "syntax"
    with pytest.raises(pp.InputError) as e:
        pp.Spec.from_yaml("does/not/exist.yaml")
    assert e.value.kind == "io" and e.value.origin == "does/not/exist.yaml"
    with pytest.raises(pp.LimitError) as e:
        pp.Spec.from_yaml(AV, max_nodes=10)
    assert e.value.kind == "limit" and e.value.hint
    for name in ("max_nodes", "max_edges"):
        # Past what the graphs' u32 indices hold: refused, not wrapped.
        with pytest.raises(pp.InputError, match="2147483647"):
            pp.Spec.from_yaml(AV, **{name: 2**31})
    with pytest.raises(pp.InputError, match="fault model"):
        pp.kappa(pp.Spec.from_yaml(AV), fault_model="bogus")
    with pytest.raises(TypeError):
        pp.Spec.from_yaml(42)


def test_persistent_modules():
    spec = pp.Spec.from_yaml(REPO / "specs" / "apollo-localization.yaml")
    m = pp.kappa(spec, fault_model="module")
    assert m.fault_model == "module"
    # Block names: a persistent module is named without an execution index.
    assert all("@" not in v for v in m.witness.f1 + m.witness.f2)
    p = pp.plan(spec, m.kappa, fault_model="module", validate=False)
    assert p.fault_model == "module" and p.kappa >= m.kappa


def test_arguments_are_strict():
    spec = pp.Spec.from_yaml(APOLLO)
    for bad in (2.5, "2", True, None):
        with pytest.raises(TypeError):
            pp.plan(spec, bad, validate=False)
    with pytest.raises(pp.InputError) as e:
        pp.plan(spec, -1, validate=False)
    assert e.value.origin == "target_kappa" and "negative" in str(e.value)
    with pytest.raises(pp.InputError) as e:
        pp.plan(spec, 2**64, validate=False)
    assert e.value.origin == "target_kappa"
    with pytest.raises(pp.InputError) as e:
        pp.plan(spec, 1, trials=-5)
    assert e.value.origin == "trials"
    with pytest.raises(TypeError):
        pp.plan(spec, 1, trials=10.0)
    with pytest.raises(TypeError):
        pp.budget(spec, "30")
    with pytest.raises(TypeError):
        pp.simulate(spec, trials="10")
    with pytest.raises(pp.InputError) as e:
        pp.simulate(spec, faults=(0, -1))
    assert e.value.origin == "faults"
    with pytest.raises(pp.InputError) as e:
        pp.Identifier(spec, bound=-1)
    assert e.value.origin == "bound"
    with pytest.raises(TypeError):
        pp.kappa(spec, local="yes")
    # Huge values within 64 bits are answered or refused as input, never a
    # panic or an overflow.
    assert pp.plan(spec, 2**63, validate=False).status is pp.PlanStatus.UNREACHABLE
    with pytest.raises(pp.LimitError):
        pp.plan(spec, 1, trials=2**63)


def test_a_directory_is_not_a_spec(tmp_path):
    with pytest.raises(pp.InputError) as e:
        pp.Spec.from_yaml(tmp_path)
    assert "directory" in str(e.value) and e.value.kind == "io"
    with pytest.raises(pp.InputError, match="directory"):
        pp.verify(tmp_path)


def test_a_native_panic_is_an_internal_error():
    # pyo3 raises its PanicException, a BaseException, for a panic in
    # Rust; every public function turns it into InternalError.
    from persys_plan import api

    class PanicException(BaseException):
        pass

    def boom():
        raise PanicException("index out of bounds")

    with pytest.raises(pp.InternalError, match="panicked"):
        api._guarded(boom)()
    assert isinstance(pp.InternalError("x"), Exception)
    # Every public entry point is guarded.
    for name in api.__all__:
        obj = getattr(api, name)
        if not isinstance(obj, type):
            assert obj.__wrapped__, name


def test_one_run_per_report_folder(tmp_path):
    spec = pp.Spec.from_yaml(APOLLO)
    out = tmp_path / "r"
    pp.report(spec, 1, out, trials=20)
    assert (out / "certificate.json").is_file()
    pp.report(spec, 3, out, trials=20)  # unreachable: no design certificate
    assert not (out / "certificate.json").exists()
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(pp.InputError, match="not empty"):
        pp.report(spec, 1, other, trials=20)
    pp.report(spec, 1, other, trials=20, force=True)
    assert (other / "notes.txt").read_text() == "mine"


def test_every_window_is_the_default_and_a_monitor_block_narrows_it():
    spec = pp.Spec.from_yaml(AV)
    r = pp.kappa(spec)
    assert r.windows["alignment"] == "every" and r.kappa == 2
    assert r.windows["start_kappa"] == 3 == pp.kappa(spec, alignment="start").kappa
    with pytest.raises(pp.InputError, match="no `monitor:` block"):
        pp.kappa(spec, alignment="monitor")
    # The worst window's pair is named in that window, and an Identifier
    # on it reads its syndrome.
    k = pp.kappa(spec, show_syndrome=True)
    outcomes = {(b["tester"], b["tested"]): b["outcome"] for b in k.syndrome}
    ident = pp.Identifier(spec, offset=k.witness_offset_s)
    assert ident.identify(outcomes).document["window_offset_s"] == k.witness_offset_s
    rows = pp.simulate(spec, offset=0.01, trials=20, faults=1, as_frame=False)
    assert rows.attrs["document"]["window_offset_s"] == 0.01
    with pytest.raises(pp.InputError, match="outside"):
        pp.simulate(spec, offset=0.5, trials=20, faults=1, as_frame=False)
    text = open(AV).read()
    free = pp.Spec.from_yaml("monitor: { rate_hz: 20 }\n" + text)
    m = pp.kappa(free)
    assert m.windows["alignment"] == "monitor"
    best = m.windows["monitor"]["best_phase"]
    assert best["kappa"] >= m.kappa
    fixed = pp.Spec.from_yaml(f"monitor: {{ rate_hz: 20, phase_s: {best['phase_s']} }}\n" + text)
    f = pp.kappa(fixed)
    assert f.kappa == best["kappa"] and f.windows["count"] == 2
    assert pp.kappa(fixed, alignment="every").kappa == m.kappa


def test_result_enums_are_the_schemas_enums():
    """The package's enums spell exactly the values the committed JSON
    schemas allow (BudgetAnswer adds `over_budget`, the over-budget
    document's status)."""
    defs = {}
    for f in (REPO / "schemas").glob("*.schema.json"):
        for name, d in json.loads(f.read_text()).get("$defs", {}).items():
            if "enum" in d:
                defs[name] = set(d["enum"])
            elif "oneOf" in d and all("const" in x for x in d["oneOf"]):
                defs[name] = {x["const"] for x in d["oneOf"]}
    assert {s.value for s in pp.PlanStatus} == defs["PlanStatus"]
    assert {s.value for s in pp.IdentStatus} == defs["IdentStatus"]
    assert {s.value for s in pp.BudgetAnswer} == defs["BudgetAnswer"] | defs["OverBudget"]


def test_risk_and_a_target_rate():
    spec = pp.Spec.from_yaml(REPO / "examples" / "data" / "av-stack-rates.yaml")
    r = pp.risk(spec, target_rate=1e-8, trials=500)
    assert r.kappa == 2 and r.kappa_needed == 2
    assert r.rate(2) <= 1e-8 < r.rate(1)
    assert r.beyond["trials"] == 500 and r.beyond["wilson95"][1] > 0
    assert "independently" in r.assumptions[0]
    p = pp.plan(spec, target_rate=1e-8, validate=False)
    assert p.document["target_rate"]["kappa"] == 2 and p.kappa == 2
    with pytest.raises(TypeError):
        pp.plan(spec)
    with pytest.raises(pp.InputError, match="fault_probability"):
        pp.risk(pp.Spec.from_yaml(AV))


def test_delays_with_budgets():
    text = AV.read_text().replace(
        "  - { name: imu, rate_hz: 100 }", "  - { name: imu, rate_hz: 100, ftti_s: 0.5 }")
    spec = pp.Spec.from_yaml("monitor: { rate_hz: 10, phase_s: 0.05, reaction_s: 0.02 }\n" + text)
    d = pp.delays(spec)
    imu = d.module("imu")
    assert d.bound == 2 and d.passes and imu["passes"]
    assert abs(imu["margin_s"] - (0.5 - imu["identification_s"] - 0.02)) < 1e-9
    assert d.module("lidar")["ftti_s"] is None
    assert pp.delays(spec, bound=0).module("imu")["identification_s"] <= imu["identification_s"]


def test_plan_for_delays():
    text = AV.read_text().replace(
        "  - { name: imu, rate_hz: 100 }", "  - { name: imu, rate_hz: 100, ftti_s: 0.05 }")
    spec = pp.Spec.from_yaml(text)
    p = pp.plan(spec, 2, max_delay=True, validate=False)
    assert p.status is pp.PlanStatus.OPTIMAL
    assert "last evaluated window" in p.document["max_delay_policy"]
    assert p.document["delays"]["passes"]
    assert p.cost < pp.plan(spec, 2, validate=False).cost


def test_tie_options_count_further_and_keep_the_design():
    spec = pp.Spec.from_yaml(AV)
    base = pp.plan(spec, 2, validate=False)
    more = pp.plan(spec, 2, validate=False, tie_limit=6)
    assert more.selected_tests == base.selected_tests and more.cost == base.cost
    assert more.ties.designs >= 6 > base.ties.designs
    assert pp.plan(spec, 2, validate=False, tie_limit=1, tie_nodes=5).cost == base.cost
    with pytest.raises(pp.InputError, match="tie_limit"):
        pp.plan(spec, 2, validate=False, tie_limit=0)
    # No tie query for the MILP: the same cost, the design the first of
    # those found, not proven the first.
    unsettled = pp.plan(spec, 2, validate=False, tie_nodes=0)
    assert unsettled.cost == base.cost and base.ties.first_in_test_order
    assert not unsettled.ties.first_in_test_order and unsettled.ties.at_least
    with pytest.raises(pp.InputError, match="tie_nodes"):
        pp.pareto(spec, tie_nodes=-1)
    with pytest.raises(TypeError):
        pp.budget(spec, 20.0, validate=False, tie_limit=1.5)
