# Known start at A's west end, along A, through the 45 degree bend into wing B to its end, a
# U-turn, and back to A's west end: the vanishing point of B's lines is 45 degrees off the map's
# axes.
name: known_loop
description: known start, A, the 45 degree bend, wing B and back (30 m at 0.25 m/s)
site: angled_wing
seed: 83
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.25
segments:
  - {wait: 1.0}
  - {goto: [10.0, 1.0]}
  - {goto: [15.66, 6.66]}
  - {turn_deg: 180}
  - {goto: [10.0, 1.0]}
  - {goto: [1.5, 1.0]}
  - {wait: 1.0}
people:
  - {path: [[14.0, 5.0], [10.5, 1.5]], speed: 0.7, start_time: 30.0, shirt: 0.5}
