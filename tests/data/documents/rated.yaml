# A small rated spec with fault probabilities, FTTIs and a monitor, for the
# document goldens (risk, delays and the main job with both).
name: rated
window: { steps: 2 }
fault_probability: 0.001
monitor: { rate_hz: 10, phase_s: 0.05, reaction_s: 0.01 }
modules:
  - { name: camera, rate_hz: 20, ftti_s: 0.5 }
  - { name: lidar, rate_hz: 10, ftti_s: 0.5 }
  - { name: radar, rate_hz: 20, fault_probability: 0.002 }
  - { name: fusion, rate_hz: 10, ftti_s: 1.0 }
tests:
  - { name: camera-lidar, between: [camera, lidar] }
  - { name: radar-camera, between: [radar, camera] }
  - { name: lidar-radar, between: [lidar, radar], cost: 2 }
  - { name: fusion-camera, tester: fusion, tested: camera }
  - { name: fusion-lidar, tester: fusion, tested: lidar }
  - { name: fusion-radar, tester: fusion, tested: radar }
  - { name: camera-fusion, tester: camera, tested: fusion, cost: 0.5 }
  - { name: lidar-fusion, tester: lidar, tested: fusion, cost: 0.5 }
  - { name: camera-temporal, between: [camera, camera], lag: 1, cost: 0.3 }
  - { name: fusion-temporal, between: [fusion, fusion], lag: 1, cost: 0.3 }
