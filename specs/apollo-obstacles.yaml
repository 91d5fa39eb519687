# Obstacle detection of Baidu Apollo, as modelled in "Monitoring and
# Diagnosability of Perception Systems" (Antonante, Spivak, Carlone, IROS 2021),
# section VI: radar, lidar and camera detectors feed a fusion module, all
# treated as running at one common rate (one node per module per time step).
# Same-time comparisons radar-fusion, fusion-lidar, lidar-radar and
# radar-camera are from the paper's diagnostic graph; the temporal tests
# (each module against its own previous output, and fusion's previous tracks
# against each detector's new detections) are the paper's temporal edges.
# Costs are our estimates of relative compute per check (object-list
# association is cheaper than image-space checks), not the paper's.
name: apollo-obstacles
description: >
  Apollo obstacle detection (radar, lidar, camera, fusion) with same-time
  output comparisons and temporal consistency tests.
window: { steps: 2 }
modules:
  - { name: radar, rate_hz: 10 }
  - { name: lidar, rate_hz: 10 }
  - { name: camera, rate_hz: 10 }
  - { name: fusion, rate_hz: 10 }
tests:
  # Same-time comparisons between object lists (symmetric).
  - { name: radar-fusion, between: [radar, fusion], kind: output-consistency, cost: 2 }
  - { name: fusion-lidar, between: [fusion, lidar], kind: output-consistency, cost: 3 }
  - { name: lidar-radar, between: [lidar, radar], kind: output-consistency, cost: 2 }
  - { name: radar-camera, between: [radar, camera], kind: output-consistency, cost: 4 }
  # Each module against its own previous output (tracks must persist).
  - { name: radar-temporal, between: [radar, radar], lag: 1, kind: temporal, cost: 1 }
  - { name: lidar-temporal, between: [lidar, lidar], lag: 1, kind: temporal, cost: 1.5 }
  - { name: camera-temporal, between: [camera, camera], lag: 1, kind: temporal, cost: 2 }
  - { name: fusion-temporal, between: [fusion, fusion], lag: 1, kind: temporal, cost: 1 }
  # Fusion's previous tracks, propagated one step, judge new detections.
  - { name: fusion-predicts-lidar, tester: fusion, tested: lidar, lag: 1, kind: temporal, cost: 1.5 }
  - { name: fusion-predicts-radar, tester: fusion, tested: radar, lag: 1, kind: temporal, cost: 1.5 }
  - { name: fusion-predicts-camera, tester: fusion, tested: camera, lag: 1, kind: temporal, cost: 2.5 }
