# A fault-tolerance study of the RCS: 1000 scenarios of 300 s.
# K1 (telemotor) and K2 (rudder loop) each keep a fraction f1, f2 of their gain from the fault
# time on (the steering gear's own fault parameters); the K2 fault comes 60 s after the K1
# fault; the ship turns 30 deg; compensator C1 or C2.
#   cargo run --release -- sweep sweeps/fault-grid.yaml
system: ../experiments/a1-1/SystemStructure.ssd
stop: 300
step: 0.1
set:
  rcs.compensator_on: true
axes:
  - {name: f1, parameter: gear.f1, values: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}
  - {name: f2, parameter: gear.f2, values: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}
  - name: fault time (s)
    levels:
      - {label: "10", set: {gear.t1: 10, gear.t2: 70}}
      - {label: "20", set: {gear.t1: 20, gear.t2: 80}}
      - {label: "40", set: {gear.t1: 40, gear.t2: 100}}
      - {label: "60", set: {gear.t1: 60, gear.t2: 120}}
      - {label: "100", set: {gear.t1: 100, gear.t2: 160}}
  - name: compensator
    levels:
      - {label: C1, set: {rcs.compensator: 1}}
      - {label: C2, set: {rcs.compensator: 2}}
heatmap: {x: f1, y: f2, metric: command_total_variation_deg, reduce: mean}
