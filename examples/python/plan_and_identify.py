"""Plan the bundled autonomous-driving stack and identify a syndrome.

Run from the repository root after `pip install .`:

    python examples/python/plan_and_identify.py

It plans the cheapest test set whose monitor identifies any 2 simultaneous
faulty executions (proven optimal), checks the design's certificate, then
plays the runtime monitor: two executions fail, the faulty testers among
them report at random, and the identifier names the faulty ones.
"""

import random
from pathlib import Path

import persys_plan as pp

SPEC = Path(__file__).resolve().parents[2] / "specs" / "av-stack.yaml"

spec = pp.Spec.from_yaml(SPEC)
print(spec)
for w in spec.warnings:
    print("warning:", w)

full = pp.kappa(spec, local=True)
print(f"all {len(spec.tests)} candidate tests: kappa = {full.kappa}; weakest module(s):",
      ", ".join(f"{m.name} ({m.kappa})" for m in full.local.weakest_modules()))

design = pp.plan(spec, target_kappa=2, certificate=True, export_design=True)
print(design)
print(f"  {len(design.selected_tests)} tests, cost {design.cost} (LP bound {design.lp_bound})")
for t in design.selected_tests:
    print(f"    {t.name:32} {t.cost:5}  {t.kind or ''}")
check = pp.verify(design.certificate)
print(f"  certificate: {'valid' if check else 'INVALID'} (kappa = {check.kappa})")

# The monitor runs on the design's graph: the design exported as a spec.
graph = pp.Spec.from_yaml(design.design_yaml).graph
monitor = pp.Identifier(graph)  # bound T = kappa = 2
rng = random.Random(2026)
faulty = set(rng.sample(graph.nodes, 2))
outcomes = {
    (tester, tested): rng.randint(0, 1) if tester in faulty else int(tested in faulty)
    for tester, tested in graph.edges
}
answer = monitor.identify(outcomes)
print(f"injected faults: {sorted(faulty)}")
print(f"identifier: {answer.status.value}: {list(answer.faulty)}")
print(f"  ({answer.conclusion})")
assert answer.identified and set(answer.faulty) == faulty
