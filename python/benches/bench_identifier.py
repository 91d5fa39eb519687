"""Per-call overhead of the Python Identifier over the Rust call.

Each identification document carries `timing.identify_s`, the time the Rust
identifier itself took; the difference from the wall time of
`Identifier.identify` is the Python layer's overhead (outcome conversion,
the GIL release, JSON and the dataclass), measured in the same run.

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
        rust.append(r.document["timing"]["identify_s"])
    w, r = statistics.median(wall) * 1e6, statistics.median(rust) * 1e6
    print(f"  {label:14} median {w:8.1f} us per call, Rust identifier {r:8.1f} us, "
          f"overhead {w - r:8.1f} us ({w / max(r, 1e-3):.1f}x)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    print(f"seed {a.seed}, {a.calls} calls per form")
    for name, steps in (("av-stack.yaml", None), ("av-stack.yaml", 20)):
        spec = pp.Spec.from_yaml(REPO / "specs" / name)
        graph = spec.unroll(steps=steps) if steps else spec.graph
        ident = pp.Identifier(graph)
        rng = random.Random(a.seed)
        dicts = [syndrome(graph, set(rng.sample(graph.nodes, ident.kappa)), rng)
                 for _ in range(a.calls)]
        lists = [[d[e] for e in graph.edges] for d in dicts]
        print(f"{name} steps={steps or 'spec'}: {graph.node_count} nodes, "
              f"{graph.edge_count} edges, kappa {ident.kappa}, {ident.kappa} faults")
        bench("dict", ident, dicts)
        bench("list", ident, lists)
        try:
            import numpy as np

            bench("numpy int8", ident, [np.array(x, dtype=np.int8) for x in lists])
        except ImportError:
            print("  numpy not installed: array form skipped")


if __name__ == "__main__":
    main()
