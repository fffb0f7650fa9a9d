# Thesis Tables 1-3: the robot stands at known headings -10, -5, 0, 5, 10 deg in the main
# corridor, a few frames at each (a person walking towards the robot).
name: heading_sweep_person
description: heading sweep -10..10 deg in 5 deg steps, a person walking towards the robot
site: mmw4f
seed: 102
start: {x: 2.5, y: 1.0, theta_deg: -10}
include_unmapped: false
angular_speed_deg: 10
segments:
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
people:
  - {path: [[7.0, 0.9], [3.3, 0.9]], speed: 0.9, start_time: 0.0, shirt: 0.5}
  - {path: [[3.6, 1.6], [6.5, 1.4]], speed: 0.7, start_time: 0.0, shirt: 0.3}
