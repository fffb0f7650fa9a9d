# Known start at the west end, the whole corridor east, a U-turn in the lobby and back west, with
# three times the default odometry error (drift of metres over the 40 m): every correction must
# stay in the right period of the 3 m door pattern.
name: known_drift
description: known start, corridor and back (40 m) at 0.3 m/s with triple odometry error
site: hotel_row
seed: 73
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.3
segments:
  - {wait: 1.0}
  - {goto: [22.6, 1.0]}
  - {turn_deg: 180}
  - {goto: [2.0, 1.0]}
  - {wait: 1.0}
odometry: {scale_error: 0.03, turn_scale_error: 0.03, heading_bias: 0.0105, trans_noise: 0.03,
           rot_noise: 0.012, rot_noise_turn: 0.03, slip_rate: 0.06, slip_max: 0.06,
           slip_yaw_max_deg: 2, cov_xy_per_m: 0.006, cov_yaw_per_m: 0.0006}
people:
  - {path: [[15.0, 0.5], [3.0, 0.5]], speed: 0.8, start_time: 8.0, shirt: 0.6}
  - {path: [[18.0, 1.6], [8.0, 1.6]], speed: 0.6, start_time: 90.0, shirt: 0.3}
