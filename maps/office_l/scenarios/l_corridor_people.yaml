# Second site: along leg A of the L-shaped office corridor, the 90 deg turn, up leg B, with people.
name: l_corridor_people
description: 10 m along leg A, turn left, 8 m up leg B; two people
site: office_l
seed: 31
start: {x: 1.0, y: 0.9, theta_deg: 0}
speed: 0.15
segments:
  - {wait: 1.0}
  - {goto: [11.1, 0.9]}
  - {goto: [11.1, 9.0]}
  - {wait: 1.0}
people:
  - {path: [[10.0, 1.3], [2.0, 1.3]], speed: 0.9, start_time: 4.0, shirt: 0.5}
  - {path: [[11.5, 8.5], [11.5, 1.0]], speed: 0.8, start_time: 40.0, shirt: 0.3}
