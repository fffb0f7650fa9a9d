# Known start, 0.4 m/s: along A to the T junction with D, up D (9 m, few edges), west along B.
name: known_fast
description: known start, 25 m at 0.4 m/s through both T junctions of corridor D
site: twin_wings
seed: 53
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.4
segments:
  - {wait: 1.0}
  - {goto: [8.0, 1.0]}
  - {goto: [8.0, 12.0]}
  - {goto: [1.0, 12.0]}
  - {wait: 1.0}
people:
  - {path: [[8.0, 9.0], [8.0, 3.0]], speed: 0.8, start_time: 20.0, shirt: 0.5}
