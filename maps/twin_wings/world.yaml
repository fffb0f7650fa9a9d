# twin_wings: a floor built to have look-alike places (issue 12: localization integrity).
# Format: maps/README.md.
#
# Interior faces: the building is x in [0, 17], y in [0, 13] (walls 0.2 m thick, centre lines
# 0.1 m behind the faces). Inside it two solid blocks of rooms: W x in [2, 7], y in [2, 11] and
# E x in [9, 11], y in [2, 11]. What is left is
#   corridor A (south)  y in [0, 2],   x in [0, 11]
#   corridor B (north)  y in [11, 13], x in [0, 11]
#   corridor C (west)   x in [0, 2],   y in [2, 11]   plain: no door, no board (the 9 m plain stretch)
#   corridor D (middle) x in [7, 9],   y in [2, 11]   meets A and B in T junctions
#   atrium              x in [11, 17], y in [0, 13]   a 2 x 3 grid of free-standing pillars
# Look-alikes:
#   * B is A shifted by +11 m in y over x in [0, 7]: the same door pattern on both sides (A's
#     south wall = B's south wall: doors at x = 2.4 and 5.0; A's north wall = B's north wall: a
#     door at 3.6 and a notice board at 6.1); both are plain over x in [9, 11]. They differ at
#     the D junction (A: D opens to the north, a glass double door opposite; B: the other way
#     round) and at the west ends (C leaves A to the north, B to the south).
#   * The atrium is symmetric under the 180 deg rotation about its centre (14, 6.5): pillars at
#     x in {12.5, 15.5}, y in {3.5, 6.5, 9.5}; plain west and east walls, where the corridor
#     mouths on its west side (A, B) face closed glass doors on its east side.
#
# Paths that fit (robot radius 0.26 m): corridor centre lines y = 1 (A), y = 12 (B), x = 1 (C),
# x = 8 (D); in the atrium x = 14 between the pillar columns. Loop of 48 m:
# (1, 1) -> (14, 1) -> (14, 12) -> (1, 12) -> (1, 1).
# The plain stretch: driving south along C, nothing is within the 4 m stereo range ahead
# (edge_stereo max_depth) from about y = 10.5 down to y = 6.1 (the block's corner at (2, 2)).
# The scene stays under the software renderer's 192 textures (floor, ceiling and wall pieces of
# at most 3 m each): a larger floor or more doors print MRPT texture warnings and render wrongly.
name: twin_wings
ceiling: {height: 2.8, surface: plaster}
floor: {tile_size: 0.5, origin: [0.0, 0.0], a: tiles, b: [0.48, 0.47, 0.44]}
baseboard: {height: 0.1, depth: 0.012, surface: dark_wood}

walls:
  # 0: south wall (A's south side and the atrium's)
  - from: [-0.1, -0.1]
    to: [17.1, -0.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 2.5, width: 0.9, height: 2.05}
      - {at: 5.1, width: 0.9, height: 2.05}
      - {at: 7.3, width: 1.6, height: 2.1, frame_width: 0.08, door_surface: glass}
  # 1: east wall of the atrium (glass doors facing the corridor mouths, a door in the middle)
  - from: [17.1, -0.1]
    to: [17.1, 13.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.5, width: 1.2, height: 2.1, frame_width: 0.08, door_surface: glass}
      - {at: 11.5, width: 1.2, height: 2.1, frame_width: 0.08, door_surface: glass}
  # 2: north wall (B's north side and the atrium's); positions from the east end
  - from: [17.1, 13.1]
    to: [-0.1, 13.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 8.3, width: 1.6, height: 2.1, frame_width: 0.08, door_surface: glass}
      - {at: 12.6, width: 0.9, height: 2.05}
  # 3: west wall (C's west side; the west ends of A and B): plain
  - from: [-0.1, 13.1]
    to: [-0.1, -0.1]
    thickness: 0.2
    visible: left
  # 4..7: block W (faces outwards, on the right going round anticlockwise)
  - from: [2.1, 2.1]
    to: [6.9, 2.1]
    thickness: 0.2
    visible: right
    openings:
      - {at: 1.5, width: 0.9, height: 2.05}
  - {from: [6.9, 2.1], to: [6.9, 10.9], thickness: 0.2, visible: right, surface: paint}
  - from: [6.9, 10.9]
    to: [2.1, 10.9]
    thickness: 0.2
    visible: right
    openings:
      - {at: 1.0, width: 0.9, height: 2.05}
      - {at: 3.6, width: 0.9, height: 2.05}
  - {from: [2.1, 10.9], to: [2.1, 2.1], thickness: 0.2, visible: right}
  # 8..11: block E
  - {from: [9.1, 2.1], to: [10.9, 2.1], thickness: 0.2, visible: right}
  - {from: [10.9, 2.1], to: [10.9, 10.9], thickness: 0.2, visible: right}
  - {from: [10.9, 10.9], to: [9.1, 10.9], thickness: 0.2, visible: right}
  - {from: [9.1, 10.9], to: [9.1, 2.1], thickness: 0.2, visible: right, surface: paint}

objects:
  # the same notice board in A (on block W's south face) and in B (on the north wall)
  - {kind: notice_board, center: [6.1, 1.99], size: [0.8, 0.03], z: 0.9, height: 0.8}
  - {kind: notice_board, center: [6.1, 12.99], size: [0.8, 0.03], z: 0.9, height: 0.8}
  # corridor D: one board on each side
  - {kind: notice_board, center: [7.01, 5.0], size: [0.03, 0.8], z: 0.9, height: 0.8}
  - {kind: notice_board, center: [8.99, 8.0], size: [0.03, 0.8], z: 0.9, height: 0.8}
  # the atrium's pillar grid
  - {kind: pillar, center: [12.5, 3.5], size: [0.4, 0.4], height: 2.8}
  - {kind: pillar, center: [15.5, 3.5], size: [0.4, 0.4], height: 2.8}
  - {kind: pillar, center: [12.5, 6.5], size: [0.4, 0.4], height: 2.8}
  - {kind: pillar, center: [15.5, 6.5], size: [0.4, 0.4], height: 2.8}
  - {kind: pillar, center: [12.5, 9.5], size: [0.4, 0.4], height: 2.8}
  - {kind: pillar, center: [15.5, 9.5], size: [0.4, 0.4], height: 2.8}

unmapped:
  - {kind: box, center: [4.3, 0.3], size: [0.5, 0.4], yaw_deg: 6, height: 0.5, surface: paper}
  - {kind: chair, center: [16.4, 3.0], size: [0.5, 0.5], yaw_deg: 25, height: 0.95, surface: fabric}
  - {kind: table, center: [16.3, 9.8], size: [0.8, 0.8], height: 0.75, surface: laminate}

lights:
  - {from: [0.5, 1.0], to: [5.0, 1.0], width: 0.2}
  - {from: [6.0, 1.0], to: [10.5, 1.0], width: 0.2}
  - {from: [0.5, 12.0], to: [5.0, 12.0], width: 0.2}
  - {from: [6.0, 12.0], to: [10.5, 12.0], width: 0.2}
  - {from: [1.0, 3.0], to: [1.0, 10.0], width: 0.2}
  - {from: [8.0, 3.0], to: [8.0, 10.0], width: 0.2}
  - {from: [14.0, 1.5], to: [14.0, 5.0], width: 0.3}
  - {from: [14.0, 8.0], to: [14.0, 11.5], width: 0.3}
