//! Known families from the literature, each against its published kappa and
//! cross-checked with the Hakimi-Amin reference where it is small enough.

use persys_plan::kappa::{kappa, kappa_hakimi};

use crate::common::*;

fn exact(g: &persys_plan::graph::DiagGraph) -> usize {
    let r = kappa(g).unwrap();
    let w = r.witness();
    assert!(w.verify(g), "witness must be indistinguishable");
    assert_eq!(w.f1().len(), r.kappa() + 1);
    r.kappa()
}

#[test]
fn complete_digraph_is_floor_half() {
    for n in 1..=12 {
        let g = complete(n);
        assert_eq!(exact(&g), (n - 1) / 2, "K_{n}");
        assert_eq!(kappa_hakimi(&g).unwrap(), (n - 1) / 2, "K_{n} hakimi");
    }
    assert_eq!(exact(&complete(41)), 20);
}

#[test]
fn preparata_d1t_is_t() {
    for t in 1..=4 {
        for n in (2 * t + 1)..=(2 * t + 6) {
            let g = d1t(n, t);
            assert_eq!(exact(&g), t, "D_1,{t} on {n}");
            if n <= 14 {
                assert_eq!(kappa_hakimi(&g).unwrap(), t);
            }
        }
    }
    assert_eq!(exact(&d1t(1001, 7)), 7);
}

#[test]
fn hypercube_is_d() {
    for d in 3..=8 {
        assert_eq!(exact(&hypercube(d)), d as usize, "Q_{d}");
    }
    assert_eq!(kappa_hakimi(&hypercube(3)).unwrap(), 3);
    assert_eq!(kappa_hakimi(&hypercube(4)).unwrap(), 4);
    // Q_2 is the 4-cycle both ways: n = 4 caps kappa at 1.
    assert_eq!(exact(&hypercube(2)), 1);
}

#[test]
fn directed_ring_is_one() {
    for n in 3..=40 {
        assert_eq!(exact(&ring(n)), 1, "ring {n}");
    }
    assert_eq!(kappa_hakimi(&ring(9)).unwrap(), 1);
}

#[test]
fn two_cliques_sharing_a_node_fall_below_the_upper_bound() {
    // Each side minus the shared node is tested from outside only by it.
    for m in 4..=6 {
        let g = two_cliques(m);
        let r = kappa(&g).unwrap();
        let k = r.kappa();
        assert!(
            k < r.bounds().upper,
            "m={m}: kappa {k} upper {}",
            r.bounds().upper
        );
        assert_eq!(k, (m - 1).div_ceil(2), "m={m}");
        assert_eq!(kappa_hakimi(&g).unwrap(), k);
        assert!(r.witness().verify(&g));
    }
}

#[test]
fn isolated_node_gives_zero_with_witness() {
    let g = graph(4, [(0, 1), (1, 0), (1, 2), (2, 1)]);
    let r = kappa(&g).unwrap();
    assert_eq!(r.kappa(), 0);
    let w = r.witness();
    assert!(w.verify(&g));
    assert_eq!(w.set(), [g.node(3).unwrap()]);
}

#[test]
fn single_node_and_empty_graph() {
    let g = graph(1, []);
    assert_eq!(kappa(&g).unwrap().kappa(), 0);
    let e = graph(0, []);
    assert!(kappa(&e).is_err());
}
