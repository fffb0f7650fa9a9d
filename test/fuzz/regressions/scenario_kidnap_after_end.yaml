# Kidnapping: a is carried 2 m further along the cseed: 9
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.38
segments:
  - {straight: 5.0}
  - {wait: 2.0}
  - {straight: 3.0}
  - {wait: 1.0}
kidnap: {time: 36.0, dx: 2.0, dy: 0.0, dtheta_deg: 0}
