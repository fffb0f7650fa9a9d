# Kidnap into a look-alike place: after 3 m along corridor A the robot stands and is carried
# 11 m north into corridor B (same heading), whose doors repeat A's over x in [0, 7]. Only the
# D junction (x in [7, 9]: open to the south in B, to the north in A) tells them apart. It then
# drives on along B, into the atrium and south between the pillars. Waypoints after the carry
# are in the path frame (before the carry): (14, 1) is (14, 12) on the map.
name: kidnap_lookalike
description: carried from corridor A (4, 1) to the look-alike corridor B (4, 12) at t = 14.5 s
site: twin_wings
seed: 43
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.25
segments:
  - {straight: 3.0}
  - {wait: 3.0}
  - {straight: 6.0}
  - {goto: [14.0, 1.0]}
  - {goto: [14.0, -3.0]}
  - {wait: 1.0}
kidnap: {time: 14.5, dx: 0.0, dy: 11.0, dtheta_deg: 0}
