# A second run of t_hall (issue 16: localized on the map learned from map_drive): from the east
# end west along the main corridor at 0.2 m/s, another seed and another person.
name: second_run
description: east end to the west end of the main corridor, one person
site: t_hall
seed: 97
start: {x: 14.5, y: 1.1, theta_deg: 180}
speed: 0.2
segments:
  - {wait: 1.0}
  - {straight: 12.5}
  - {wait: 1.0}
people:
  - {path: [[3.0, 1.7], [13.0, 1.7]], speed: 0.8, start_time: 3.0, shirt: 0.7}
