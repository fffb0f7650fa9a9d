# Known start, 5 m east, then carried exactly one door period (3 m) further east without the
# wheels turning: the views before and after the carry are the same, so nothing can tell until
# the lobby comes into view 3 m early. The localizer may keep the old pose that long; once the
# lobby is in view it must not keep it with a tight covariance.
name: kidnap_period
description: known start, carried one door period (3 m) east at t = 23 s, on into the lobby
site: hotel_row
seed: 79
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.25
segments:
  - {wait: 1.0}
  - {straight: 5.0}
  - {wait: 4.0}
  # The path after the carry is the path before it moved 3 m east (simulator.md, kidnaps): these
  # targets are where the odometry would put the robot; the true ones are 3 m east of them, in
  # the lobby: (22.4, 1), (22.4, -0.5), (24.8, -0.5).
  - {goto: [19.4, 1.0]}
  - {goto: [19.4, -0.5]}
  - {goto: [21.8, -0.5]}
  - {wait: 1.0}
kidnap: {time: 23.0, dx: 3.0, dy: 0.0, dtheta_deg: 0}
