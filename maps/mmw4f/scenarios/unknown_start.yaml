# Global localization: the robot starts somewhere in the lobby with no initial pose given
# (start_known: false), pans the head to look around, then drives into the main corridor.
name: unknown_start
description: unknown start pose in the lobby, head pan sweep, then 6 m down the corridor
site: mmw4f
seed: 5
start: {x: 13.6, y: 1.0, theta_deg: 180}
start_known: false
speed: 0.15
segments:
  - {ptu: {pan_deg: 60, wait: true}}
  - {wait: 1.0}
  - {ptu: {pan_deg: -60, wait: true}}
  - {wait: 1.0}
  - {ptu: {pan_deg: 0, wait: true}}
  - {straight: 7.0}
  - {wait: 1.0}
