# The rudder sensor check at sea: does it tell a rudder sensor bias from a real rudder offset
# of the same size? Sea state 5 (experiments/sea-ss5: Hs = 3.25 m, 20 m/s gusty wind, 0.5 m/s
# current), the Kalman wave filter, compensator C1 and the check on with its defaults; the
# gear healthy, a rudder sensor bias step of +3 deg at 300 s (Sensors) or a rudder offset of
# +3 deg at 300 s (SteeringGear); wave and gust seeds 1 to 100 (the defaults were chosen on
# seeds 101 to 120): 300 runs of 900 s. The columns sensor_fault_detected and
# sensor_fault_time_s give the false-alarm rate (healthy and offset runs flagged), the missed
# detections (bias runs not flagged) and the delay (time - 300 s).
#   cargo run --release -- sweep sweeps/detection.yaml --out out/detection
system: ../experiments/sea-ss5/SystemStructure.ssd
stop: 900
step: 0.1
metrics: detection
set: {rcs.wave_filter: 3, rcs.sensor_check: true, rcs.compensator_on: true, rcs.compensator: 1}
axes:
  - name: case
    levels:
      - {label: healthy, set: {}}
      - {label: sensor bias, set: {sensors.delta_bias_step: 0.05235987755982989, sensors.delta_bias_step_t: 300}}
      - {label: rudder offset, set: {gear.rudder_offset: 0.05235987755982989, gear.t_offset: 300}}
  - {name: seed, parameter: sea.seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100]}
