# Unknown start in wing B facing its end wall (45 degrees in the map), a head sweep at a
# standstill, then out of the wing and west along A.
name: unknown_wing
description: unknown start in the 45 degree wing, head sweep, then west along A
site: angled_wing
seed: 89
start: {x: 12.83, y: 3.83, theta_deg: 45}
start_known: false
speed: 0.25
segments:
  - {wait: 0.5}
  - {ptu: {pan_deg: 90, wait: true}}
  - {ptu: {pan_deg: -90, wait: true}}
  - {ptu: {pan_deg: 0, wait: true}}
  - {turn_deg: 180}
  - {goto: [10.0, 1.0]}
  - {goto: [1.5, 1.0]}
  - {wait: 1.0}
