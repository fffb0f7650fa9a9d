# Unknown start among the atrium's pillars, which are symmetric under the 180 deg rotation about
# (14, 6.5): (14, 5) facing north looks like (14, 8) facing south within the stereo
# range. The robot stands and sweeps its head through the PTU-46's pan range, then drives north
# out of the atrium and west along corridor B, where the two places stop looking alike.
name: unknown_start_pillars
description: unknown start between the atrium pillars, head sweep at a standstill, then to B
site: twin_wings
seed: 47
start: {x: 14.0, y: 5.0, theta_deg: 90}
start_known: false
speed: 0.25
segments:
  - {wait: 0.5}
  - {ptu: {pan_deg: 150, wait: true}}
  - {ptu: {pan_deg: -150, wait: true}}
  - {ptu: {pan_deg: 0, wait: true}}
  - {goto: [14.0, 12.0]}
  - {goto: [6.0, 12.0]}
  - {wait: 1.0}
