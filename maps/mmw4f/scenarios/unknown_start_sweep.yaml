# Unknown start in the middle of the main corridor: the robot stands and sweeps its head through
# the PTU-46's pan range (+-150 deg), then drives on. Global localization should commit during
# the sweep (a wide view), without driving first.
name: unknown_start_sweep
description: unknown start mid-corridor, full head sweep at a standstill, then 3 m on
site: mmw4f
seed: 11
start: {x: 7.3, y: 1.1, theta_deg: 0}
start_known: false
speed: 0.15
segments:
  - {wait: 0.5}
  - {ptu: {pan_deg: 150, wait: true}}
  - {ptu: {pan_deg: -150, wait: true}}
  - {ptu: {pan_deg: 0, wait: true}}
  - {straight: 3.0}
  - {wait: 1.0}
