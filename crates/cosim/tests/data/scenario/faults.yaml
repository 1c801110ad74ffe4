# The same scenario as faults.json, in YAML.
description: K1 and K2 faults of the steering gear, then a heading change
defaults:
  model: gear
  variable: f1
  action: override
events:
  - time: 80.0
    variable: f2
    action: bias
    value: -0.7
  - { time: 20.0, value: 0.3 }
  - time: 150.0
    model: rcs
    variable: psi_d
    action: reset
  - time: 20
    model: ship
    variable: internal_rudder
    value: true
end: 300.0
