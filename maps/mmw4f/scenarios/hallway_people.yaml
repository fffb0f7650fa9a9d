# The main demo (thesis Fig. 20, Table 4): 23 m along the main corridor and back at 0.15 m/s with
# people walking, about 12 localizations' worth of travel (one per ~2 m). The default odometry
# error drifts about 1 m over the run.
name: hallway_people
description: 23 m hallway run (11.5 m out, U-turn in the lobby, 11.5 m back) with three people
site: mmw4f
seed: 23
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.15
segments:
  - {wait: 1.0}
  - {straight: 11.5}
  - {turn_deg: 180}
  - {straight: 11.5}
  - {wait: 1.0}
people:
  # walks towards the robot on its right, then back (slanted legs, occludes part of the view)
  - {path: [[9.5, 0.5], [2.0, 0.5]], speed: 0.8, start_time: 5.0, shirt: 0.6}
  # overtakes the robot on its left and walks into the lobby and back
  - {path: [[0.6, 1.55], [13.5, 1.55]], speed: 1.0, start_time: 20.0, shirt: 0.25, height: 1.80}
  # crosses the corridor close in front of the robot on the way back (fills half the view)
  - {path: [[5.0, 0.4], [5.0, 1.7]], speed: 0.5, start_time: 100.0, shirt: 0.45, height: 1.65}
