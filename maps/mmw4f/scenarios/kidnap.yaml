# Kidnapping: after 5 m the robot is carried 2 m further along the corridor without the wheels
# turning (odometry does not see it), then drives on.
name: kidnap
description: drive 5 m, carried 2 m forward without odometry at t = 36 s, drive 3 m more
site: mmw4f
seed: 9
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.15
segments:
  - {straight: 5.0}
  - {wait: 2.0}
  - {straight: 3.0}
  - {wait: 1.0}
kidnap: {time: 36.0, dx: 2.0, dy: 0.0, dtheta_deg: 0}
