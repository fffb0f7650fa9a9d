# Short run (~30 s) for fast tests: 3 m along the main corridor at the thesis speed, the head
# panning left and back, one person walking towards the robot on its right.
name: short
description: 30 s along the main corridor with one person and a pan sweep
site: mmw4f
seed: 7
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.15
segments:
  - {wait: 1.0}
  - {ptu: {pan_deg: 20}}
  - {straight: 2.0}
  - {ptu: {pan_deg: 0, tilt_deg: 5}}
  - {straight: 1.0}
  - {wait: 2.0}
people:
  - {path: [[8.0, 0.55], [2.5, 0.55]], speed: 0.9, start_time: 2.0, shirt: 0.55}
