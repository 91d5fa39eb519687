# Preparata, Metze and Chien's D_{1,t} design (1967) for n = 7, t = 3:
# unit i tests units i+1, i+2 and i+3 (mod 7). A classic PMC processor
# network: every module is static (one node), every test one-directional.
# It is 3-diagnosable with the fewest possible tests (n*t = 21).
name: d13-seven-units
description: Classic 3-diagnosable D_{1,3} network on 7 processing units.
modules:
  - { name: u0 }
  - { name: u1 }
  - { name: u2 }
  - { name: u3 }
  - { name: u4 }
  - { name: u5 }
  - { name: u6 }
tests:
  - { name: u0-tests-u1, tester: u0, tested: u1, kind: output-consistency }
  - { name: u0-tests-u2, tester: u0, tested: u2, kind: output-consistency }
  - { name: u0-tests-u3, tester: u0, tested: u3, kind: output-consistency }
  - { name: u1-tests-u2, tester: u1, tested: u2, kind: output-consistency }
  - { name: u1-tests-u3, tester: u1, tested: u3, kind: output-consistency }
  - { name: u1-tests-u4, tester: u1, tested: u4, kind: output-consistency }
  - { name: u2-tests-u3, tester: u2, tested: u3, kind: output-consistency }
  - { name: u2-tests-u4, tester: u2, tested: u4, kind: output-consistency }
  - { name: u2-tests-u5, tester: u2, tested: u5, kind: output-consistency }
  - { name: u3-tests-u4, tester: u3, tested: u4, kind: output-consistency }
  - { name: u3-tests-u5, tester: u3, tested: u5, kind: output-consistency }
  - { name: u3-tests-u6, tester: u3, tested: u6, kind: output-consistency }
  - { name: u4-tests-u5, tester: u4, tested: u5, kind: output-consistency }
  - { name: u4-tests-u6, tester: u4, tested: u6, kind: output-consistency }
  - { name: u4-tests-u0, tester: u4, tested: u0, kind: output-consistency }
  - { name: u5-tests-u6, tester: u5, tested: u6, kind: output-consistency }
  - { name: u5-tests-u0, tester: u5, tested: u0, kind: output-consistency }
  - { name: u5-tests-u1, tester: u5, tested: u1, kind: output-consistency }
  - { name: u6-tests-u0, tester: u6, tested: u0, kind: output-consistency }
  - { name: u6-tests-u1, tester: u6, tested: u1, kind: output-consistency }
  - { name: u6-tests-u2, tester: u6, tested: u2, kind: output-consistency }
