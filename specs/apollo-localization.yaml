# Localization of Baidu Apollo, as modelled in "Monitoring and
# Diagnosability of Perception Systems" (Antonante, Spivak, Carlone, IROS 2021),
# section VI: GPS, IMU and the pose estimate that fuses them, one node per
# module per time step. The diagnostic tests are the paper's: pose-GPS,
# IMU-pose and GPS-IMU comparisons at the same time, and the temporal tests
# GPS-GPS, pose-pose and IMU-IMU between consecutive steps. Costs are our
# estimates of relative compute, not the paper's.
name: apollo-localization
description: >
  Apollo localization (GPS, IMU, pose estimate) with pairwise comparisons and
  temporal consistency tests.
window: { steps: 3 }
modules:
  - { name: gps, rate_hz: 10 }
  - { name: imu, rate_hz: 10 }
  - { name: pose, rate_hz: 10 }
tests:
  - { name: pose-gps, between: [pose, gps], kind: output-consistency, cost: 1 }
  - { name: imu-pose, between: [imu, pose], kind: io-consistency, cost: 1.5 }
  - { name: gps-imu, between: [gps, imu], kind: output-consistency, cost: 2 }
  - { name: gps-gps, between: [gps, gps], lag: 1, kind: temporal, cost: 0.5 }
  - { name: pose-pose, between: [pose, pose], lag: 1, kind: temporal, cost: 0.5 }
  - { name: imu-imu, between: [imu, imu], lag: 1, kind: temporal, cost: 0.5 }
