"""Every Python result equals the command line's --json document for the
same inputs (timing fields aside): the package is a front end over the same
analysis layer, not a second implementation."""

import json

import persys_plan as pp
from conftest import strip_timing


def test_check_and_unroll(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    assert spec.check() == cli("check", spec_path, "--json")
    assert spec.graph.to_dict() == cli("unroll", spec_path, "--json")


def test_kappa(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    r = pp.kappa(spec, local=True, critical=True, show_syndrome=True)
    want = cli("kappa", spec_path, "--json", "--local", "--critical", "--show-syndrome")
    assert strip_timing(r.document) == strip_timing(want)
    assert r.kappa == want["kappa"]
    assert list(r.witness.f1) == want["witness"]["f1"]


def test_kappa_module_fault_model(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    r = pp.kappa(spec, fault_model="module")
    want = cli("kappa", spec_path, "--json", "--fault-model", "module")
    assert strip_timing(r.document) == strip_timing(want)
    assert r.fault_model == "module"


def test_kappa_other_window(cli, spec_path):
    g = pp.Spec.from_yaml(spec_path).unroll(steps=3)
    want = cli("kappa", spec_path, "--json", "--steps", "3")
    assert strip_timing(pp.kappa(g).document) == strip_timing(want)


def test_plan(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    for k in (1, 2):
        p = pp.plan(spec, target_kappa=k, trials=200, seed=7)
        want = cli(spec_path, "--target-kappa", k, "--json", "--validate-trials", 200, "--seed", 7)
        assert strip_timing(p.document) == strip_timing(want)
        assert p.status.value == want["status"]


def test_plan_critical(cli):
    spec_path = "specs/av-stack.yaml"
    p = pp.plan(pp.Spec.from_yaml(spec_path), 2, critical=True, validate=False)
    want = cli(spec_path, "--target-kappa", 2, "--critical", "--json", "--no-validate")
    assert strip_timing(p.document) == strip_timing(want)
    assert p.design_critical["kappa_one_test_lost"] < p.kappa


def test_plan_robust(cli):
    spec_path = "specs/apollo-obstacles.yaml"
    p = pp.plan(pp.Spec.from_yaml(spec_path), 1, robust=True, validate=False)
    want = cli(spec_path, "--target-kappa", 1, "--robust", "--json", "--no-validate")
    assert strip_timing(p.document) == strip_timing(want)
    assert p.robust


def test_pareto_and_budget(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    assert strip_timing(pp.pareto(spec).document) == strip_timing(cli(spec_path, "--pareto", "--json"))
    for cost in (0.0, 12.5, 1000.0):
        b = pp.budget(spec, cost, trials=100)
        want = cli(spec_path, "--budget", cost, "--json", "--validate-trials", 100)
        assert strip_timing(b.document) == strip_timing(want)


def test_simulate(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    rows = pp.simulate(spec, trials=100, seed=3, as_frame=False)
    want = cli("simulate", spec_path, "--trials", 100, "--seed", 3, "--json")
    assert strip_timing(rows.attrs["document"]) == strip_timing(want)
    assert list(rows) == want["rows"]


def test_simulate_worst_case_and_missing(cli):
    path = "specs/apollo-obstacles.yaml"
    rows = pp.simulate(pp.Spec.from_yaml(path), faults=(1, 3), trials=50, seed=5,
                       adversary="worst", missing=0.1, as_frame=False)
    want = cli("simulate", path, "--faults", "1..3", "--trials", 50, "--seed", 5,
               "--adversary", "worst", "--missing", 0.1, "--json")
    assert strip_timing(rows.attrs["document"]) == strip_timing(want)


def test_identify_certificate_syndrome(cli, spec_path, tmp_path):
    """The witness pair's common syndrome, through the CLI and the
    Identifier, at T = kappa and T = kappa + 1."""
    spec = pp.Spec.from_yaml(spec_path)
    k = pp.kappa(spec, show_syndrome=True)
    outcomes = {(b["tester"], b["tested"]): b["outcome"] for b in k.syndrome}
    lines = "".join(f"{t} {d} {o}\n" for (t, d), o in outcomes.items())
    f = tmp_path / "syndrome.txt"
    f.write_text(lines)
    offset = k.witness_offset_s
    where = () if offset is None else ("--offset", offset)
    for bound in (k.kappa, k.kappa + 1):
        got = pp.Identifier(spec, bound=bound, offset=offset).identify(outcomes)
        want = cli("identify", spec_path, "--syndrome", f, "--max-faults", bound, *where,
                   "--json")
        assert strip_timing(got.document) == strip_timing(want)


def test_verify_certificate(cli, tmp_path):
    path = "specs/av-stack.yaml"
    cert = pp.kappa(pp.Spec.from_yaml(path), certificate=True).certificate
    f = tmp_path / "cert.json"
    f.write_text(json.dumps(cert))
    assert strip_timing(pp.verify(f).document) == cli("verify", f, "--json")


def test_every_window(cli, spec_path):
    spec = pp.Spec.from_yaml(spec_path)
    r = pp.kappa(spec, alignment="every")
    want = cli("kappa", spec_path, "--json", "--alignment", "every")
    assert strip_timing(r.document) == strip_timing(want)
    assert r.windows["alignment"] == "every"
    assert r.kappa == min(w["kappa"] for w in r.windows["per_window"])
    p = pp.plan(spec, 1, alignment="every", trials=50)
    want = cli(spec_path, "--target-kappa", 1, "--json", "--alignment", "every",
               "--validate-trials", 50)
    assert strip_timing(p.document) == strip_timing(want)
    if p.kappa is not None:
        assert all(w["kappa"] >= 1 for w in p.windows["per_window"])


def test_every_window_certificate(cli, tmp_path):
    spec_path = "specs/av-stack.yaml"
    spec = pp.Spec.from_yaml(spec_path)
    r = pp.kappa(spec, alignment="every", certificate=True)
    assert r.certificate["format"] == "persys-plan-certificate/2"
    v = pp.verify(r.certificate, spec)
    assert v.valid and v.kappa == r.kappa == 2
    assert v.document["windows"] == len(r.certificate["windows"]) == r.windows["count"]
    path = tmp_path / "w.json"
    cli("kappa", spec_path, "--alignment", "every", "--certificate", str(path), "--json")
    assert json.loads(path.read_text())["windows"] == r.certificate["windows"]


def test_every_window_critical(cli):
    spec_path = "specs/av-stack.yaml"
    r = pp.kappa(pp.Spec.from_yaml(spec_path), alignment="every", critical=True)
    want = cli("kappa", spec_path, "--json", "--alignment", "every", "--critical")
    assert strip_timing(r.document) == strip_timing(want)
    assert r.document["kappa_one_test_lost"] < r.kappa


def test_every_window_local(cli):
    spec_path = "specs/av-stack.yaml"
    r = pp.kappa(pp.Spec.from_yaml(spec_path), alignment="every", local=True)
    want = cli("kappa", spec_path, "--json", "--alignment", "every", "--local")
    assert strip_timing(r.document) == strip_timing(want)
    assert min(m["kappa"] for m in r.document["local"]["modules"]) == r.kappa
