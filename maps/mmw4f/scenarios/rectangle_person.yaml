# Thesis Fig. 17: a 14.5 m rectangle (3.2 m x 4.05 m) around the lobby pillar with a person walking.
name: rectangle_person
description: 14.5 m rectangle around the lobby pillar, one person crossing the lobby
site: mmw4f
seed: 17
start: {x: 11.1, y: 0.65, theta_deg: 0}
speed: 0.15
segments:
  - {wait: 1.0}
  - {goto: [14.3, 0.65]}
  - {goto: [14.3, 4.7]}
  - {goto: [11.1, 4.7]}
  - {goto: [11.1, 0.65]}
  - {turn_deg: 90}
  - {wait: 1.0}
people:
  - {path: [[11.8, 4.0], [13.8, 1.3]], speed: 0.7, start_time: 3.0, shirt: 0.55}
