# hotel_row: a long corridor whose doors repeat every 3 m (a hotel or dormitory floor), built to
# test localization integrity where a place looks like the places one period along it (session
# 17). Format: maps/README.md.
#
# Interior faces (walls 0.2 m thick, centre lines 0.1 m behind the faces):
#   corridor   x in [0, 21], y in [0, 2]: a door 0.9 m wide every 3 m on both sides, the same on
#              both sides (clear openings from x = 1.5 + 3k, k = 0..6), lights every 3 m. Over
#              x in [1, 20] every place looks like the places 3 m before and after it: within the
#              4 m stereo range the views of the middle five periods are the same.
#   west end   x = 0: a plain wall with a glass fire door in its middle.
#   lobby      x in [21, 26], y in [-1.5, 3.5]: a free-standing pillar at (23.5, 1.8), a cabinet
#              on the south wall, a notice board on the east wall, a glass entrance door on the
#              north wall.
# Paths that fit (robot radius 0.26 m): the corridor's centre line y = 1; the lobby around the
# pillar.
name: hotel_row
ceiling: {height: 2.6, surface: plaster}
floor: {tile_size: 0, a: carpet}
baseboard: {height: 0.1, depth: 0.012, surface: dark_wood}

walls:
  # 0: corridor south wall, west to east (the corridor on its left)
  - from: [-0.1, -0.1]
    to: [21.1, -0.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 1.6, width: 0.9, height: 2.05}
      - {at: 4.6, width: 0.9, height: 2.05}
      - {at: 7.6, width: 0.9, height: 2.05}
      - {at: 10.6, width: 0.9, height: 2.05}
      - {at: 13.6, width: 0.9, height: 2.05}
      - {at: 16.6, width: 0.9, height: 2.05}
      - {at: 19.6, width: 0.9, height: 2.05}
  # 1: corridor north wall, east to west (the corridor on its left); the same doors
  - from: [21.1, 2.1]
    to: [-0.1, 2.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.7, width: 0.9, height: 2.05}
      - {at: 3.7, width: 0.9, height: 2.05}
      - {at: 6.7, width: 0.9, height: 2.05}
      - {at: 9.7, width: 0.9, height: 2.05}
      - {at: 12.7, width: 0.9, height: 2.05}
      - {at: 15.7, width: 0.9, height: 2.05}
      - {at: 18.7, width: 0.9, height: 2.05}
  # 2: west end wall, a glass fire door in its middle
  - from: [-0.1, 2.1]
    to: [-0.1, -0.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.6, width: 1.0, height: 2.1, frame_width: 0.08, door_surface: glass}
  # 3..6: the lobby (x in [21, 26], y in [-1.5, 3.5]), anticlockwise from the corridor's south
  # corner; the corridor's mouth is the gap between walls 6 and 3
  - {from: [21.1, -0.1], to: [21.1, -1.6], thickness: 0.2, visible: left}
  - {from: [21.1, -1.6], to: [26.1, -1.6], thickness: 0.2, visible: left, surface: paint}
  - from: [26.1, -1.6]
    to: [26.1, 3.6]
    thickness: 0.2
    visible: left
  - from: [26.1, 3.6]
    to: [21.1, 3.6]
    thickness: 0.2
    visible: left
    openings:
      - {at: 1.2, width: 1.6, height: 2.1, frame_width: 0.08, door_surface: glass}
  - {from: [21.1, 3.6], to: [21.1, 2.1], thickness: 0.2, visible: left}

objects:
  - {kind: pillar, center: [23.5, 1.8], size: [0.5, 0.5], height: 2.6}
  - {kind: cabinet, center: [24.6, -1.3], size: [1.2, 0.4], height: 1.1}
  - {kind: notice_board, center: [25.99, 0.2], size: [0.03, 1.0], z: 0.9, height: 0.8}

unmapped:
  - {kind: chair, center: [21.9, -1.05], size: [0.5, 0.5], yaw_deg: 20, height: 0.95, surface: fabric}

lights:
  - {from: [1.35, 1.0], to: [2.55, 1.0], width: 0.2}
  - {from: [4.35, 1.0], to: [5.55, 1.0], width: 0.2}
  - {from: [7.35, 1.0], to: [8.55, 1.0], width: 0.2}
  - {from: [10.35, 1.0], to: [11.55, 1.0], width: 0.2}
  - {from: [13.35, 1.0], to: [14.55, 1.0], width: 0.2}
  - {from: [16.35, 1.0], to: [17.55, 1.0], width: 0.2}
  - {from: [19.35, 1.0], to: [20.55, 1.0], width: 0.2}
  - {from: [22.5, 1.0], to: [25.0, 1.0], width: 0.3}
