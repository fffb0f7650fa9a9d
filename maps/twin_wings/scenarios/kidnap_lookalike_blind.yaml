# Kidnap into a look-alike place that the view cannot tell: the robot stands in corridor A at
# (3.5, 1) with the head panned 60 deg left, at the north wall's door (x in [3.6, 4.5]), and is
# carried 11 m north to (3.5, 12) in corridor B, whose north wall has the same door at the same
# place. The panned view is the same before and after the carry; when the head turns back
# ahead, the D junction 3.5 m ahead is mirrored (open to the south in B), and the robot drives
# on along B into the atrium. Waypoints after the carry are in the path frame (before it).
name: kidnap_lookalike_blind
description: carried from A (3.5, 1) to B (3.5, 12) at t = 16 s while looking at an identical wall
site: twin_wings
seed: 59
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.25
segments:
  - {straight: 2.5}
  - {ptu: {pan_deg: 60, wait: true}}
  - {wait: 6.0}
  - {ptu: {pan_deg: 0, wait: true}}
  - {straight: 6.5}
  - {goto: [14.0, 1.0]}
  - {wait: 1.0}
kidnap: {time: 16.0, dx: 0.0, dy: 11.0, dtheta_deg: 0}
