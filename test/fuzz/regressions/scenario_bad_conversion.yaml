# Short run (~30 s) on the second site for fast tests.
name: short
description: 3 m along leg A with one person and a head tilt
site: office_l
seed: 8
start: {x: 1.0, y: 0.9, theta_deg: 0}
segments:
  - {wait: 1.0}
  - {ptu: {tilt_deg 8}}:
  - {straight: 3.0}
  - {ptu: {tilt_deg: 0}}
  - {wait: 3.0}
people:
  - {path: [[8.0, 1.35], [3.0, 1.35]], speed: 0.9, start_time: 1.0}
