"""Per-call overhead of the Python Identifier over the Rust call.

Each identification document carries `timing.identify_s`, the time the Rust
identifier itself took; the difference from the wall time of
`Identifier.identify` is the Python layer's overhead (the call, reading
the outcomes and the result object; the JSON document is built only when
read), measured in the same run.

    python python/benches/bench_identifier.py [--calls N] [--seed S]
"""

import argparse
import random
import statistics
import time
from pathlib import Path

import persys_plan as pp

REPO = Path(__file__).resolve().parents[2]


def syndrome(graph, faulty, rng):
    return {
        (t, d): rng.randint(0, 1) if t in faulty else int(d in faulty) for t, d in graph.edges
    }


def bench(label, ident, inputs):
    wall, rust = [], []
    for x in inputs:
        t0 = time.perf_counter()
        r = ident.identify(x)
        wall.append(time.perf_counter() - t0)
        rust.append(r.identify_s)
    w, r = statistics.median(wall) * 1e6, statistics.median(rust) * 1e6
    print(f"  {label:14} median {w:8.1f} us per call, Rust identifier {r:8.1f} us, "
          f"overhead {w - r:8.1f} us ({w / max(r, 1e-3):.1f}x)")


def random_graph(n, rng):
    """A random digraph of `n` nodes, each tested by 8 random others (the
    paper's setting: kappa about 5 at 11 to 25 nodes)."""
    lines = []
    for v in range(n):
        for u in rng.sample([u for u in range(n) if u != v], min(8, n - 1)):
            lines.append(f"p{u} p{v}")
    return pp.Graph.from_edge_list("\n".join(lines).encode())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    print(f"seed {a.seed}, {a.calls} calls per form")
    cases = [(f"random {n} nodes", lambda n=n: random_graph(n, random.Random(n)))
             for n in (11, 25)]
    cases += [(f"av-stack.yaml steps={steps or 'spec'}", lambda steps=steps: (
        pp.Spec.from_yaml(REPO / "specs" / "av-stack.yaml").unroll(steps=steps) if steps
        else pp.Spec.from_yaml(REPO / "specs" / "av-stack.yaml").graph)) for steps in (None, 20)]
    for name, make in cases:
        graph = make()
        ident = pp.Identifier(graph)
        rng = random.Random(a.seed)
        dicts = [syndrome(graph, set(rng.sample(graph.nodes, ident.kappa)), rng)
                 for _ in range(a.calls)]
        lists = [[d[e] for e in graph.edges] for d in dicts]
        print(f"{name}: {graph.node_count} nodes, "
              f"{graph.edge_count} edges, kappa {ident.kappa}, {ident.kappa} faults")
        bench("dict", ident, dicts)
        bench("list", ident, lists)
        bench("bytes", ident, [bytes(255 if x is None else x for x in o) for o in lists])
        try:
            import numpy as np

            bench("numpy int8", ident, [np.array(x, dtype=np.int8) for x in lists])
        except ImportError:
            print("  numpy not installed: array form skipped")


if __name__ == "__main__":
    main()
