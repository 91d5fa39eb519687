"""Tests of the independent certificate checker: the committed certificates
are valid, and every kind of tampering is rejected.

Run: python3 -m unittest discover -s tools -p 'test_*.py'
"""

import copy
import json
import os
import unittest

import check_certificate as cc

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(name):
    with open(os.path.join(ROOT, "examples", "data", name), encoding="utf-8") as f:
        return json.load(f)


def testers(cert):
    t = {v: set() for v in cert["graph"]["nodes"]}
    for u, w in cert["graph"]["edges"]:
        t[w].add(u)
    return t


class Valid(unittest.TestCase):
    def test_committed_certificates_are_valid(self):
        for name in ("k5.cert.json", "d7.cert.json", "d7.local.cert.json"):
            cert = load(name)
            k, n, _, _ = cc.check(cert)
            self.assertEqual(k, cert["kappa"], name)
            self.assertEqual(n, len(cert["graph"]["nodes"]))


class Tampered(unittest.TestCase):
    def setUp(self):
        self.cert = load("d7.cert.json")
        cc.check(self.cert)
        self.k = self.cert["kappa"]
        self.assertGreaterEqual(self.k, 1)

    def rejected(self, cert, fragment):
        with self.assertRaises(cc.Invalid) as ctx:
            cc.check(cert)
        self.assertIn(fragment, str(ctx.exception))

    def entry_with_tester_unit(self, cert):
        for e in cert["lower"]:
            for t in e["units"]:
                if t != e["node"]:
                    return e, t
        self.fail("no unit on a tester")

    def test_unit_moved_to_a_non_tester(self):
        c = copy.deepcopy(self.cert)
        e, t = self.entry_with_tester_unit(c)
        v = e["node"]
        outsider = next(x for x in c["graph"]["nodes"] if x != v and x not in testers(c)[v])
        e["units"][e["units"].index(t)] = outsider
        self.rejected(c, "neither")

    def test_move_to_a_non_tester(self):
        c = copy.deepcopy(self.cert)
        e = next(e for e in c["lower"] if e["moves"])
        u, _ = e["moves"][0]
        outsider = next(x for x in c["graph"]["nodes"] if x != u and x not in testers(c)[u])
        e["moves"][0] = [u, outsider]
        self.rejected(c, "does not test")

    def test_a_load_of_three(self):
        c = copy.deepcopy(self.cert)
        e = c["lower"][0]
        e["units"][:3] = [e["node"]] * 3
        self.rejected(c, "receives")

    def test_one_unit_short(self):
        c = copy.deepcopy(self.cert)
        c["lower"][2]["units"].pop()
        self.rejected(c, "units, expected")

    def test_a_node_without_assignment(self):
        c = copy.deepcopy(self.cert)
        c["lower"].pop()
        self.rejected(c, "6 entries for 7 nodes")

    def test_assignments_out_of_node_order(self):
        c = copy.deepcopy(self.cert)
        c["lower"][0], c["lower"][1] = c["lower"][1], c["lower"][0]
        self.rejected(c, "in node order")

    def test_a_set_of_the_pair_listing_a_node_twice(self):
        c = copy.deepcopy(self.cert)
        c["upper"]["f1"] = c["upper"]["f1"] + c["upper"]["f1"][:1]
        self.rejected(c, "twice")

    def test_an_enormous_kappa_with_empty_assignments(self):
        # The forgery that wrapped `2 * k + 2` in a checker with machine
        # integers: kappa 2^63 - 1, no units, the pair "all" / "all but one".
        c = copy.deepcopy(self.cert)
        nodes = c["graph"]["nodes"]
        c["kappa"] = 2**63 - 1
        c["upper"] = {"f1": list(nodes), "f2": list(nodes[:-1])}
        for e in c["lower"]:
            e["units"], e["moves"] = [], []
        self.rejected(c, "units, expected")

    def test_repeated_keys_and_constants_are_not_json(self):
        text = json.dumps(self.cert)
        code, line = cc.verdict(('{"kappa": 0, ' + text[1:]).encode("utf-8"))
        self.assertEqual(code, 2, line)
        code, line = cc.verdict(text.replace('"kappa": %d' % self.k, '"kappa": NaN').encode())
        self.assertEqual(code, 2, line)
        self.assertEqual(cc.verdict(text.encode("utf-8"))[0], 0)

    def test_a_pair_that_a_fault_free_tester_separates(self):
        c = copy.deepcopy(self.cert)
        v = c["graph"]["nodes"][0]
        c["upper"] = {"f1": [v], "f2": []}
        self.rejected(c, "told apart")

    def test_a_pair_too_large(self):
        c = copy.deepcopy(self.cert)
        c["upper"]["f1"] = c["graph"]["nodes"][: self.k + 2]
        self.rejected(c, "more than kappa + 1")

    def test_a_graph_edge_removed(self):
        c = copy.deepcopy(self.cert)
        e, t = self.entry_with_tester_unit(c)
        c["graph"]["edges"].remove([t, e["node"]])
        with self.assertRaises(cc.Invalid):
            cc.check(c)

    def test_a_claim_one_higher(self):
        c = copy.deepcopy(self.cert)
        c["kappa"] = self.k + 1
        with self.assertRaises(cc.Invalid):
            cc.check(c)

    def test_a_claim_one_lower(self):
        c = copy.deepcopy(self.cert)
        c["kappa"] = self.k - 1
        with self.assertRaises(cc.Invalid):
            cc.check(c)

    def test_wrong_format(self):
        c = copy.deepcopy(self.cert)
        c["format"] = "persys-plan-certificate/0"
        self.rejected(c, "format")


if __name__ == "__main__":
    unittest.main()


class TamperedLocal(unittest.TestCase):
    """The optional local section: each change that breaks a claim fails."""

    def setUp(self):
        self.cert = load("d7.local.cert.json")
        self.assertEqual(cc.check(self.cert)[3], len(self.cert["graph"]["nodes"]))

    def rejected(self, cert, fragment):
        with self.assertRaises(cc.Invalid) as ctx:
            cc.check(cert)
        self.assertIn(fragment, str(ctx.exception))

    def test_a_local_claim_one_higher(self):
        c = copy.deepcopy(self.cert)
        c["local"][0]["kappa"] += 1
        self.rejected(c, "units")

    def test_a_witness_without_its_node(self):
        c = copy.deepcopy(self.cert)
        e = c["local"][0]
        e["witness"] = [x for x in e["witness"] if x != e["node"]] or ["missing"]
        self.rejected(c, "witness")

    def test_a_witness_that_proves_another_bound(self):
        c = copy.deepcopy(self.cert)
        e = c["local"][0]
        e["witness"] = list(c["graph"]["nodes"])  # S = every node: no boundary
        n = len(e["witness"])
        if (n + 1) // 2 - 1 != e["kappa"]:
            self.rejected(c, "witness set proves")

    def test_a_node_without_local_entry(self):
        c = copy.deepcopy(self.cert)
        c["local"].pop()
        self.rejected(c, "6 entries for 7 nodes")

    def test_least_local_kappa_must_be_kappa(self):
        c = copy.deepcopy(self.cert)
        c["local"] = [e for e in c["local"]]
        for e in c["local"]:
            if e["kappa"] == c["kappa"]:
                e["kappa"] += 1
        self.rejected(c, "")


class Windows(unittest.TestCase):
    """Format 2: every window's lower half for one K, the pair in its window."""

    def setUp(self):
        self.cert = load("two-rates.windows.cert.json")
        k, _, _, _ = cc.check(self.cert)
        self.assertEqual(k, self.cert["kappa"])
        self.assertGreaterEqual(len(self.cert["windows"]), 2)

    def rejected(self, cert, fragment):
        with self.assertRaises(cc.Invalid) as ctx:
            cc.check(cert)
        self.assertIn(fragment, str(ctx.exception))

    def test_a_window_with_a_unit_short(self):
        c = copy.deepcopy(self.cert)
        c["windows"][1]["lower"][0]["units"].pop()
        self.rejected(c, "window at offset")

    def test_a_claim_one_higher(self):
        c = copy.deepcopy(self.cert)
        c["kappa"] += 1
        self.rejected(c, "")

    def test_windows_out_of_order(self):
        c = copy.deepcopy(self.cert)
        c["windows"][0], c["windows"][1] = c["windows"][1], c["windows"][0]
        self.rejected(c, "increasing offset")

    def test_a_pair_naming_an_unlisted_window(self):
        c = copy.deepcopy(self.cert)
        c["upper"]["offset_s"] = 0.5
        self.rejected(c, "names no window")

    def test_a_pair_moved_to_a_window_that_separates_it(self):
        moved = 0
        for w in self.cert["windows"]:
            c = copy.deepcopy(self.cert)
            c["upper"]["offset_s"] = w["offset_s"]
            try:
                cc.check(c)
            except cc.Invalid as e:
                self.assertIn("window at offset", str(e))
                moved += 1
        self.assertGreaterEqual(moved, 1)
