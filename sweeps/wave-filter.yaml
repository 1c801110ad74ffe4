# The wave filter at sea (issue 14, B7-3 over seeds and tunings): course keeping at 15 kn for
# 1800 s, healthy gear, compensator off, in sea states 3, 5 and 6 (the systems' waves and wind
# from 045 deg, each with its most probable modal period), 10 seeds of the wave and gust
# realisation, the filter off, the passive observer at four bandwidths (the default 0.15 rad/s
# second) and the Kalman filter at three measurement variances (the default in the middle). The filter's wave frequency is set to
# each sea state's encounter frequency of the spectral peak, w0 + w0^2 U cos(45 deg)/g at
# U = 7.7 m/s, as an operator would set it (the frequency is not estimated).
#   cargo run --release -- sweep sweeps/wave-filter.yaml --out out/wave-filter
system: ../experiments/sea-ss5/SystemStructure.ssd
stop: 1800
step: 0.1
metrics: sea
axes:
  - name: sea state
    levels:
      - {label: SS3, set: {sea.Hs: 0.9, sea.T0: 7.5, rcs.wave_frequency: 1.226}}
      - {label: SS5, set: {sea.Hs: 3.25, sea.T0: 9.7, rcs.wave_frequency: 0.880}}
      - {label: SS6, set: {sea.Hs: 5.0, sea.T0: 12.4, rcs.wave_frequency: 0.650}}
  - name: wave filter
    levels:
      - {label: "off", set: {rcs.wave_filter: 1}}
      - {label: passive 0.1, set: {rcs.wave_filter: 2, rcs.observer_bandwidth: 0.1}}
      - {label: passive 0.15, set: {rcs.wave_filter: 2, rcs.observer_bandwidth: 0.15}}
      - {label: passive 0.25, set: {rcs.wave_filter: 2, rcs.observer_bandwidth: 0.25}}
      - {label: passive 0.5, set: {rcs.wave_filter: 2, rcs.observer_bandwidth: 0.5}}
      - {label: kalman 1e-7, set: {rcs.wave_filter: 3, rcs.r_heading: 1.0e-7}}
      - {label: kalman 1e-6, set: {rcs.wave_filter: 3, rcs.r_heading: 1.0e-6}}
      - {label: kalman 1e-5, set: {rcs.wave_filter: 3, rcs.r_heading: 1.0e-5}}
  - {name: seed, parameter: sea.seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
heatmap:
  - {x: wave filter, y: sea state, metric: [rms_heading_error_deg, rms_rudder_rate_deg_s, command_total_variation_deg, command_reversals_per_minute], reduce: [mean, max], over: [seed]}
