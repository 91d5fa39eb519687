# Two sensors at 20 Hz and 10 Hz feeding a 10 Hz fusion module, with a
# phase offset: the windows a running monitor evaluates differ from the
# start-up window (persys-plan unroll examples/data/two-rates.yaml --windows).
name: two-rates
window: { steps: 2 }
modules:
  - { name: camera, rate_hz: 20 }
  - { name: radar, rate_hz: 10, phase_s: 0.02 }
  - { name: fusion, rate_hz: 10, phase_s: 0.03 }
tests:
  - { name: camera-radar, between: [camera, radar] }
  - { name: fusion-admits-camera, tester: fusion, tested: camera, instances: tester }
  - { name: fusion-admits-radar, tester: fusion, tested: radar, instances: tester }
  - { name: camera-temporal, between: [camera, camera], lag: 1 }
  - { name: radar-fusion, between: [radar, fusion] }
  - { name: fusion-temporal, between: [fusion, fusion], lag: 1 }
