# The bundled av-stack (specs/av-stack.yaml) with failure probabilities,
# for `persys-plan risk`: illustrative figures, not measurements. Every
# execution fails with probability 1e-7 unless its module says otherwise:
# the cameras and the lidar, whose outputs depend on the scene, at 1e-6;
# GNSS, whose fixes drop out, at 1e-5. Independence is assumed (see the
# `risk` output).
name: av-stack-rates
fault_probability: 1e-7
description: >
  Perception (two cameras, lidar, radar, fusion, tracking) and localization
  (GNSS, IMU, wheel odometry, VIO, pose, map matching) of an autonomous car.
window: { steps: 2 }
modules:
  - { name: camera_front, rate_hz: 30, fault_probability: 1e-6 }
  - { name: camera_rear, rate_hz: 30, phase_s: 0.0166, fault_probability: 1e-6 }
  - { name: lidar, rate_hz: 10, fault_probability: 1e-6 }
  - { name: radar, rate_hz: 20 }
  - { name: fusion, rate_hz: 10 }
  - { name: tracking, rate_hz: 10 }
  - { name: gnss, rate_hz: 10, fault_probability: 1e-5 }
  - { name: imu, rate_hz: 100 }
  - { name: wheel_odom, rate_hz: 50 }
  - { name: vio, rate_hz: 30 }
  - { name: pose, rate_hz: 50 }
  - { name: map_matching, rate_hz: 10 }
tests:
  # --- input admissibility: a consumer checks what it is fed ---------------
  - { name: fusion-admits-camera_front, tester: fusion, tested: camera_front, kind: input-admissibility, cost: 1 }
  - { name: fusion-admits-camera_rear, tester: fusion, tested: camera_rear, kind: input-admissibility, cost: 1 }
  - { name: fusion-admits-lidar, tester: fusion, tested: lidar, kind: input-admissibility, cost: 1 }
  - { name: fusion-admits-radar, tester: fusion, tested: radar, kind: input-admissibility, cost: 1 }
  - { name: tracking-admits-fusion, tester: tracking, tested: fusion, kind: input-admissibility, cost: 1 }
  - { name: pose-admits-imu, tester: pose, tested: imu, kind: input-admissibility, cost: 2 }
  - { name: pose-admits-gnss, tester: pose, tested: gnss, kind: input-admissibility, cost: 1 }
  - { name: pose-admits-wheel_odom, tester: pose, tested: wheel_odom, kind: input-admissibility, cost: 1.5 }
  - { name: pose-admits-vio, tester: pose, tested: vio, kind: input-admissibility, cost: 1.5 }
  - { name: map_matching-admits-lidar, tester: map_matching, tested: lidar, kind: input-admissibility, cost: 1 }
  - { name: vio-admits-imu, tester: vio, tested: imu, kind: input-admissibility, cost: 2 }
  # --- output consistency: two modules that estimate the same thing -------
  - { name: camera_front-lidar, between: [camera_front, lidar], kind: output-consistency, cost: 6 }
  - { name: camera_rear-lidar, between: [camera_rear, lidar], kind: output-consistency, cost: 6 }
  - { name: camera_front-radar, between: [radar, camera_front], kind: output-consistency, cost: 4 }
  - { name: camera_rear-radar, between: [radar, camera_rear], kind: output-consistency, cost: 4 }
  - { name: lidar-radar, between: [lidar, radar], kind: output-consistency, cost: 3 }
  - { name: camera_front-camera_rear, between: [camera_front, camera_rear], kind: output-consistency, cost: 5 }
  - { name: gnss-pose, between: [gnss, pose], kind: output-consistency, cost: 1 }
  - { name: vio-wheel_odom, between: [vio, wheel_odom], kind: output-consistency, cost: 2 }
  - { name: vio-pose, between: [vio, pose], kind: output-consistency, cost: 1.5 }
  - { name: map_matching-gnss, between: [map_matching, gnss], kind: output-consistency, cost: 1.5 }
  - { name: map_matching-pose, between: [map_matching, pose], kind: output-consistency, cost: 1.5 }
  - { name: imu-wheel_odom, between: [wheel_odom, imu], kind: output-consistency, cost: 2.5 }
  - { name: tracking-radar, between: [tracking, radar], kind: output-consistency, cost: 2 }
  # --- input/output consistency: an output against the inputs it came from -
  - { name: fusion-lidar-io, between: [fusion, lidar], kind: io-consistency, cost: 2.5 }
  - { name: fusion-tracking-io, between: [fusion, tracking], kind: io-consistency, cost: 2 }
  - { name: pose-imu-io, between: [pose, imu], kind: io-consistency, cost: 3 }
  - { name: vio-camera_front-io, between: [vio, camera_front], kind: io-consistency, cost: 7 }
  - { name: map_matching-lidar-io, between: [map_matching, lidar], kind: io-consistency, cost: 3.5 }
  # --- temporal consistency: an output against an earlier one ---------------
  - { name: camera_front-temporal, between: [camera_front, camera_front], lag: 1, kind: temporal, cost: 6 }
  - { name: camera_rear-temporal, between: [camera_rear, camera_rear], lag: 1, kind: temporal, cost: 6 }
  - { name: lidar-temporal, between: [lidar, lidar], lag: 1, kind: temporal, cost: 2 }
  - { name: radar-temporal, between: [radar, radar], lag: 1, kind: temporal, cost: 1.5 }
  - { name: fusion-temporal, between: [fusion, fusion], lag: 1, kind: temporal, cost: 1 }
  - { name: tracking-temporal, between: [tracking, tracking], lag: 1, kind: temporal, cost: 1 }
  - { name: gnss-temporal, between: [gnss, gnss], lag: 1, kind: temporal, cost: 0.5 }
  - { name: imu-temporal, between: [imu, imu], lag: 1, kind: temporal, cost: 3 }
  - { name: wheel_odom-temporal, between: [wheel_odom, wheel_odom], lag: 1, kind: temporal, cost: 1.5 }
  - { name: vio-temporal, between: [vio, vio], lag: 1, kind: temporal, cost: 2 }
  - { name: pose-temporal, between: [pose, pose], lag: 1, kind: temporal, cost: 1.5 }
  - { name: map_matching-temporal, between: [map_matching, map_matching], lag: 1, kind: temporal, cost: 1 }
  - { name: tracking-predicts-fusion, tester: tracking, tested: fusion, lag: 1, kind: temporal, cost: 1 }
  - { name: tracking-predicts-radar, tester: tracking, tested: radar, lag: 1, kind: temporal, cost: 1.5 }
  - { name: pose-predicts-gnss, tester: pose, tested: gnss, lag: 1, kind: temporal, cost: 1 }
  - { name: imu-predicts-pose, tester: imu, tested: pose, lag: 1, kind: temporal, cost: 2 }
  - { name: imu-skip-temporal, between: [imu, imu], lag: 2, kind: temporal, cost: 2.5 }
  - { name: camera_front-skip-temporal, between: [camera_front, camera_front], lag: 2, kind: temporal, cost: 5 }
  - { name: camera_rear-skip-temporal, between: [camera_rear, camera_rear], lag: 2, kind: temporal, cost: 5 }
