#!/usr/bin/env python3
"""Independent checker for persys-plan certificate files.

It shares no code with persys-plan and uses only the Python standard
library, so a reviewer can read all of it. Given a certificate file, it
checks that the graph it lists has diagnosability exactly K under the PMC
model, using nothing but the definitions below (docs/theory.md sections 1,
2 and 7):

* Upper half (kappa <= K): two different fault sets F1, F2 of at most K + 1
  nodes such that no edge goes from a node outside F1 | F2 into F1 ^ F2.
  Then some syndrome is consistent with both, so not every K + 1 faults can
  be identified.

* Lower half (kappa >= K): for every node v, an assignment in which every
  node u != v sends one unit to a node of N[u] = {u} | testers(u) (to u
  itself unless a move (u, w) sends it to a tester w of u), v sends 2K + 2
  units into N[v], and no node receives more than 2 units. Summing over any
  set S containing v gives 2 |N[S]| >= |S| + 2K + 1, which is exactly the
  condition for kappa >= K.

* Every window (format 2, `windows`): the same K for a list of windows,
  each with its own graph and lower half (so the least kappa over them is
  at least K), and the upper pair checked in the window whose `offset_s` it
  names (so it is at most K). Whether the list is every window of a spec
  is for `persys-plan verify CERT SPEC` to check; this script checks the
  windows the file lists.

* Form: `lower` (and `local`) list one entry per node, in the order of
  `graph.nodes`; each set of the pair lists a node once; no object repeats
  a key.

* Local diagnosability (optional `local` section, section 11): for every
  node v, its claimed kappa_v with both halves. Not higher: a set S
  containing v with ceil(|S|/2) + |testers of S outside S| - 1 = kappa_v.
  Not lower: an assignment as above with kappa_v in place of K. The least
  kappa_v must be K.

Usage: check_certificate.py CERT.json
Prints VALID or INVALID with the first violation; exit 0 when valid, 1 when
invalid, 2 when the file cannot be read as JSON.
"""

import json
import sys

FORMAT = "persys-plan-certificate/1"
WINDOWS_FORMAT = "persys-plan-certificate/2"


class Invalid(Exception):
    """The certificate does not prove what it claims."""


def _names(value, what):
    if not isinstance(value, list) or not all(isinstance(x, str) for x in value):
        raise Invalid(f"{what} must be a list of node names")
    return value


def _pairs(value, what):
    if not isinstance(value, list):
        raise Invalid(f"{what} must be a list of [name, name] pairs")
    out = []
    for p in value:
        if not (isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) for x in p)):
            raise Invalid(f"{what} must be a list of [name, name] pairs, found {p!r}")
        out.append((p[0], p[1]))
    return out


def read_graph(cert):
    """Returns (nodes, edges, testers) with testers[v] = set of u testing v."""
    graph = cert.get("graph")
    if not isinstance(graph, dict):
        raise Invalid("missing `graph`")
    nodes = _names(graph.get("nodes"), "graph.nodes")
    if len(set(nodes)) != len(nodes):
        raise Invalid("graph.nodes lists a node twice")
    known = set(nodes)
    edges = set()
    for u, w in _pairs(graph.get("edges"), "graph.edges"):
        if u not in known or w not in known:
            raise Invalid(f"edge {u} -> {w} names a node not in graph.nodes")
        if u == w:
            raise Invalid(f"edge {u} -> {w} is a self-loop")
        edges.add((u, w))
    testers = {v: set() for v in nodes}
    for u, w in edges:
        testers[w].add(u)
    return nodes, edges, testers


def check_upper(k, cert, nodes, edges):
    upper = cert.get("upper")
    if not isinstance(upper, dict):
        raise Invalid("missing `upper`")
    f1 = _names(upper.get("f1"), "upper.f1")
    f2 = _names(upper.get("f2"), "upper.f2")
    known = set(nodes)
    for x in f1 + f2:
        if x not in known:
            raise Invalid(f"upper pair names `{x}`, which is not a node")
    a, b = set(f1), set(f2)
    if len(a) != len(f1) or len(b) != len(f2):
        raise Invalid("upper pair lists a node twice in one set")
    if a == b:
        raise Invalid("upper pair: F1 and F2 are the same set")
    for name, s in (("F1", a), ("F2", b)):
        if len(s) > k + 1:
            raise Invalid(f"upper pair: {name} has {len(s)} nodes, more than kappa + 1 = {k + 1}")
    union, diff = a | b, a ^ b
    for u, w in sorted(edges):
        if u not in union and w in diff:
            raise Invalid(
                f"upper pair is told apart: {u} is in neither set and tests {w}, which is in exactly one"
            )


def check_node(k, entry, known, edges, testers):
    """Checks one node's assignment; returns the node's name."""
    if not isinstance(entry, dict):
        raise Invalid("each entry of `lower` must be an object")
    v = entry.get("node")
    if not isinstance(v, str) or v not in known:
        raise Invalid(f"lower: unknown node {v!r}")
    units = _names(entry.get("units"), f"lower[{v}].units")
    moves = _pairs(entry.get("moves"), f"lower[{v}].moves")
    if len(units) != 2 * k + 2:
        raise Invalid(f"node {v}: {len(units)} units, expected 2K + 2 = {2 * k + 2}")
    load = {}
    for t in units:
        if t != v and t not in testers[v]:
            raise Invalid(f"node {v}: unit to {t}, which is neither {v} nor a tester of {v}")
        load[t] = load.get(t, 0) + 1
    moved = set()
    for u, w in moves:
        if u not in known or w not in known:
            raise Invalid(f"node {v}: move {u} -> {w} names an unknown node")
        if (w, u) not in edges:
            raise Invalid(f"node {v}: move {u} -> {w}, but {w} does not test {u}")
        if u == v or u in moved:
            raise Invalid(f"node {v}: {u} moves more than one unit")
        moved.add(u)
        load[w] = load.get(w, 0) + 1
    # Every other node keeps its own unit unless it moved.
    for x in set(load) | moved:
        total = load.get(x, 0) + (1 if x != v and x not in moved else 0)
        if total > 2:
            raise Invalid(f"node {v}: {x} receives {total} units, more than 2")
    return v


def check_lower(k, cert, nodes, edges, testers):
    lower = cert.get("lower")
    if not isinstance(lower, list):
        raise Invalid("missing `lower`")
    known = set(nodes)
    if len(lower) != len(nodes):
        raise Invalid(f"lower has {len(lower)} entries for {len(nodes)} nodes")
    for i, entry in enumerate(lower):
        v = check_node(k, entry, known, edges, testers)
        if v != nodes[i]:
            raise Invalid(f"lower: entry {i} is for {v}, not {nodes[i]} (one entry per node, in node order)")


def check_local(k, cert, nodes, edges, testers):
    """Checks the optional `local` section; returns how many nodes it covers."""
    local = cert.get("local")
    if local is None:
        return None
    if not isinstance(local, list):
        raise Invalid("`local` must be a list")
    known = set(nodes)
    if len(local) != len(nodes):
        raise Invalid(f"local has {len(local)} entries for {len(nodes)} nodes")
    seen = set()
    for i, entry in enumerate(local):
        kv = entry.get("kappa") if isinstance(entry, dict) else None
        if not isinstance(kv, int) or isinstance(kv, bool) or kv < 0:
            raise Invalid("local: each entry needs a non-negative integer `kappa`")
        v = check_node(kv, entry, known, edges, testers)
        if v != nodes[i]:
            raise Invalid(f"local: entry {i} is for {v}, not {nodes[i]} (one entry per node, in node order)")
        seen.add(v)
        s = _names(entry.get("witness"), f"local[{v}].witness")
        if len(set(s)) != len(s) or not set(s) <= known or v not in s:
            raise Invalid(f"local[{v}]: the witness set must list distinct nodes including {v}")
        boundary = {u for x in s for u in testers[x]} - set(s)
        bound = (len(s) + 1) // 2 + len(boundary) - 1
        if bound != kv:
            raise Invalid(f"local[{v}]: the witness set proves kappa_v <= {bound}, not {kv}")
    if seen != known:
        raise Invalid(f"local: node {sorted(known - seen)[0]} has no entry")
    if local and min(e["kappa"] for e in local) != k:
        raise Invalid(f"local: the least kappa_v is not kappa = {k}")
    return len(seen)


def check_windows(cert, k):
    """Format 2: every window's graph and lower half, the pair in its window."""
    windows, upper = cert.get("windows"), cert.get("upper")
    if not isinstance(windows, list) or not windows:
        raise Invalid("`windows` must be a non-empty list")
    if not isinstance(upper, dict):
        raise Invalid("missing `upper`")
    offsets = [w.get("offset_s") if isinstance(w, dict) else None for w in windows]
    if not all(isinstance(o, (int, float)) and not isinstance(o, bool) for o in offsets):
        raise Invalid("every window needs a numeric `offset_s`")
    if any(b <= a for a, b in zip(offsets, offsets[1:])):
        raise Invalid("windows must be listed once each in increasing offset")
    if offsets.count(upper.get("offset_s")) != 1:
        raise Invalid("the upper pair names no window the certificate lists")
    sizes = None
    for w in windows:
        try:
            nodes, edges, testers = read_graph(w)
            if w["offset_s"] == upper.get("offset_s"):
                check_upper(k, cert, nodes, edges)
                sizes = (len(nodes), len(edges))
            check_lower(k, w, nodes, edges, testers)
        except Invalid as e:
            raise Invalid(f"window at offset {w['offset_s']} s: {e}") from None
    return k, sizes[0], sizes[1], None


def check(cert):
    """Raises Invalid with the first violation; returns (K, nodes, edges)."""
    if not isinstance(cert, dict):
        raise Invalid("a certificate is a JSON object")
    if cert.get("format") == WINDOWS_FORMAT:
        k = cert.get("kappa")
        if not isinstance(k, int) or isinstance(k, bool) or k < 0:
            raise Invalid("kappa must be a non-negative integer")
        return check_windows(cert, k)
    if cert.get("format") != FORMAT:
        raise Invalid(f"format is {cert.get('format')!r}, not {FORMAT!r}")
    k = cert.get("kappa")
    if not isinstance(k, int) or isinstance(k, bool) or k < 0:
        raise Invalid("kappa must be a non-negative integer")
    nodes, edges, testers = read_graph(cert)
    check_upper(k, cert, nodes, edges)
    check_lower(k, cert, nodes, edges, testers)
    local = check_local(k, cert, nodes, edges, testers)
    return k, len(nodes), len(edges), local


class NotJSON(Exception):
    """The bytes are not one JSON document without repeated keys."""


def _no_repeated_keys(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise NotJSON(f"key {key!r} appears twice in one object")
        out[key] = value
    return out


def _no_constant(name):
    raise NotJSON(f"{name} is not JSON")


def _integer(literal):
    # `-0` is read as the float -0.0 by strict JSON readers, not as a count.
    if literal.startswith("-") and int(literal) == 0:
        raise NotJSON("-0 is not a non-negative integer")
    return int(literal)


def load(data):
    """The certificate in `data` (bytes): strict JSON (UTF-8, no NaN or
    Infinity, no key twice in one object, no integer written `-0`)."""
    try:
        text = data.decode("utf-8")
        return json.loads(text, object_pairs_hook=_no_repeated_keys,
                          parse_constant=_no_constant, parse_int=_integer)
    except (UnicodeDecodeError, ValueError) as e:
        raise NotJSON(str(e)) from None


def verdict(data):
    """(exit code, one-line verdict) for the bytes of a certificate file."""
    try:
        cert = load(data)
    except NotJSON as e:
        return 2, f"error: not a JSON certificate: {e}"
    try:
        k, n, m, local = check(cert)
    except Invalid as e:
        return 1, f"INVALID: {e}"
    extra = f"; local kappa of all {local} nodes" if local is not None else ""
    if cert.get("format") == WINDOWS_FORMAT:
        extra += f"; the least over the {len(cert['windows'])} windows listed"
    return 0, f"VALID: kappa = {k} exactly ({n} nodes, {m} edges){extra}"


def main(argv):
    if len(argv) != 2:
        print("usage: check_certificate.py CERT.json", file=sys.stderr)
        return 2
    try:
        with open(argv[1], "rb") as f:
            data = f.read()
    except OSError as e:
        print(f"error: cannot read {argv[1]}: {e}", file=sys.stderr)
        return 2
    code, line = verdict(data)
    print(line, file=sys.stderr if code == 2 else sys.stdout)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv))
