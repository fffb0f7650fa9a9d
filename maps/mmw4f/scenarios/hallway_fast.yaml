# Stress run: the hallway run at 0.5 m/s with the head tilting, more odometry error, people.
name: hallway_fast
description: 23 m hallway run at 0.5 m/s, head tilts, doubled odometry error
site: mmw4f
seed: 24
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.5
segments:
  - {straight: 5.0}
  - {ptu: {tilt_deg: 10}}
  - {straight: 6.5}
  - {ptu: {tilt_deg: 0}}
  - {turn_deg: 180}
  - {straight: 11.5}
people:
  - {path: [[9.5, 0.5], [2.0, 0.5]], speed: 1.2, start_time: 2.0, shirt: 0.6}
  - {path: [[12.0, 1.5], [1.0, 1.5]], speed: 1.0, start_time: 10.0, shirt: 0.3}
odometry: {scale_error: 0.02, heading_bias: 0.007, slip_rate: 0.05}
