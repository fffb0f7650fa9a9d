# The mapping drive of t_hall (issue 16): along the main corridor, up the branch and back, then to
# the east end, about 21 m at 0.15 m/s with two people.
name: map_drive
description: main corridor, up the branch and back, on to the east end, with people
site: t_hall
seed: 41
start: {x: 1.0, y: 1.1, theta_deg: 0}
speed: 0.15
segments:
  - {wait: 1.0}
  - {straight: 7.0}
  - {turn_deg: 90}
  - {straight: 6.5}
  - {turn_deg: 180}
  - {straight: 6.5}
  - {turn_deg: 90}
  - {straight: 6.5}
  - {wait: 1.0}
people:
  - {path: [[14.0, 0.6], [2.0, 0.6]], speed: 0.9, start_time: 6.0, shirt: 0.5}
  - {path: [[7.6, 9.0], [7.6, 3.0]], speed: 0.7, start_time: 60.0, shirt: 0.3, height: 1.75}
