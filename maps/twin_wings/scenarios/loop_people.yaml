# A 55 m loop with people: along corridor A (door pattern shared with B), north through the
# atrium between the pillar columns, back west along B, and south down the plain corridor C
# (about 4.4 m with no vertical edge within the 4 m stereo range ahead), back to the start
# and on along A to the D junction.
name: loop_people
description: 55 m, loop A -> atrium -> B -> plain corridor C -> A, 0.3 m/s, three people
site: twin_wings
seed: 41
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.3
segments:
  - {wait: 1.0}
  - {goto: [14.0, 1.0]}
  - {goto: [14.0, 12.0]}
  - {goto: [1.0, 12.0]}
  - {goto: [1.0, 1.0]}
  - {goto: [8.0, 1.0]}
  - {wait: 1.0}
people:
  # walks towards the robot in corridor A, then back
  - {path: [[10.5, 0.5], [2.0, 0.5]], speed: 0.8, start_time: 6.0, shirt: 0.6}
  # crosses the atrium between the pillars
  - {path: [[12.0, 5.0], [16.5, 8.0]], speed: 0.7, start_time: 40.0, shirt: 0.3, height: 1.8}
  # walks along corridor B on the robot's left
  - {path: [[2.0, 12.5], [10.5, 12.5]], speed: 0.9, start_time: 80.0, shirt: 0.45, height: 1.65}
