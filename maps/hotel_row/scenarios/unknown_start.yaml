# Unknown start in the middle of the periodic corridor, facing east: within the stereo range the
# place looks like the places 3, 6 and 9 m along the corridor. The robot sweeps its head at a
# standstill (the doors on both sides repeat too), then drives east into the lobby, the first
# place that tells where it is, and round the pillar.
name: unknown_start
description: unknown start mid-corridor (doors every 3 m), head sweep, east into the lobby
site: hotel_row
seed: 71
start: {x: 9.0, y: 1.0, theta_deg: 0}
start_known: false
speed: 0.25
segments:
  - {wait: 0.5}
  - {ptu: {pan_deg: 90, wait: true}}
  - {ptu: {pan_deg: -90, wait: true}}
  - {ptu: {pan_deg: 0, wait: true}}
  - {goto: [22.4, 1.0]}
  - {goto: [22.4, -0.5]}
  - {goto: [24.8, -0.5]}
  - {goto: [24.8, 2.6]}
  - {wait: 1.0}
people:
  - {path: [[20.0, 0.5], [12.0, 0.5]], speed: 0.7, start_time: 12.0, shirt: 0.4}
