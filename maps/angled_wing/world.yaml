# angled_wing: a corridor along x and a wing at 45 degrees to it (session 17), for a building
# that is not a Manhattan world: the wing's walls and the vanishing point of its lines are 45
# degrees off the map's axes. Format: maps/README.md.
#
# Interior faces (walls 0.2 m thick, centre lines 0.1 m behind the faces):
#   corridor A  x in [0, ~10], y in [0, 2], doors on both sides, a notice board;
#   wing B      2 m wide, its centre line from (10, 1) at 45 degrees (north-east) for 9 m, to an
#               end wall with a glass door; doors on both sides, a notice board.
# Paths that fit (robot radius 0.26 m): A's centre line y = 1 to (10, 1), then B's centre line
# (10 + 0.707 t, 1 + 0.707 t), t in [0, 8.4].
name: angled_wing
ceiling: {height: 2.8, surface: plaster}
floor: {tile_size: 0.4, origin: [0.0, 0.0], a: tiles, b: [0.42, 0.44, 0.46]}
baseboard: {height: 0.1, depth: 0.012, surface: dark_wood}

walls:
  # 0: A's south wall, then 1: B's south-east wall
  - from: [-0.1, -0.1]
    to: [10.456, -0.100]
    thickness: 0.2
    visible: left
    openings:
      - {at: 2.3, width: 0.9, height: 2.05}
      - {at: 6.9, width: 0.9, height: 2.05}
  - from: [10.456, -0.100]
    to: [17.142, 6.586]
    thickness: 0.2
    visible: left
    openings:
      - {at: 3.0, width: 0.9, height: 2.05}
      - {at: 7.2, width: 0.9, height: 2.05}
  # 2: B's end wall, a glass door in it
  - from: [17.142, 6.586]
    to: [15.586, 8.142]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.7, width: 0.9, height: 2.1, frame_width: 0.08, door_surface: glass}
  # 3: B's north-west wall (from its end back to the corner with A), 4: A's north wall
  - from: [15.586, 8.142]
    to: [9.544, 2.100]
    thickness: 0.2
    visible: left
    openings:
      - {at: 1.6, width: 0.9, height: 2.05}
      - {at: 5.1, width: 0.9, height: 2.05}
  - from: [9.544, 2.100]
    to: [-0.1, 2.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 1.9, width: 0.9, height: 2.05}
      - {at: 5.6, width: 0.9, height: 2.05}
  # 5: A's west end
  - {from: [-0.1, 2.1], to: [-0.1, -0.1], thickness: 0.2, visible: left, surface: paint}

objects:
  - {kind: notice_board, center: [4.2, 1.99], size: [0.8, 0.03], z: 0.9, height: 0.8}
  - {kind: notice_board, center: [14.094, 3.694], size: [0.8, 0.03], yaw_deg: 45, z: 0.9, height: 0.8}
  - {kind: cabinet, center: [8.2, 0.2], size: [0.9, 0.4], height: 1.2}

lights:
  - {from: [0.8, 1.0], to: [4.5, 1.0], width: 0.2}
  - {from: [5.5, 1.0], to: [9.2, 1.0], width: 0.2}
  - {from: [10.707, 1.707], to: [12.828, 3.828], width: 0.2}
  - {from: [13.536, 4.536], to: [15.657, 6.657], width: 0.2}
