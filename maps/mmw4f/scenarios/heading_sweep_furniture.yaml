# Thesis Tables 1-3: the robot stands at known headings -10, -5, 0, 5, 10 deg in the main
# corridor, a few frames at each (with furniture that is not on the map (a chair at x = 4.8 and a bookshelf)).
name: heading_sweep_furniture
description: heading sweep -10..10 deg in 5 deg steps, with furniture that is not on the map (a chair at x = 4.8 and a bookshelf)
site: mmw4f
seed: 103
start: {x: 2.5, y: 1.0, theta_deg: -10}
include_unmapped: true
angular_speed_deg: 10
segments:
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}
  - {turn_deg: 5}
  - {wait: 0.6}

