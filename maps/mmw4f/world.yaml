# MMW building, 4th floor (after Lam 1999, CUHK): a 2 m wide corridor along x (15 m), a side
# corridor along y at its west end (the 90-degree turn into it) and a lobby at its east end with a
# central pillar (room for a U-turn and for a rectangular loop). Format: maps/README.md.
#
# Interior faces: main corridor y in [0, 2], x in [0, 15]; side corridor x in [0, 2], y in [2, 5.4];
# lobby x in [10.5, 15], y in [0, 5.4]. Walls are 0.15 m thick, so their centre lines sit 0.075 m
# behind the faces. Opening positions `at` are measured along the centre line from `from`.
#
# Paths that fit (robot radius 0.26 m):
#   hallway run 23 m: (1.0, 1.0) -> (12.0, 1.0), U-turn in the lobby, back to (1.0, 1.0)
#   rectangle loop 14.5 m around the lobby pillar: (11.1, 0.65) -> (14.3, 0.65) -> (14.3, 4.7)
#     -> (11.1, 4.7) -> (11.1, 0.65)   (3.2 m x 4.05 m)
name: mmw4f
ceiling: {height: 2.8, surface: plaster}
floor: {tile_size: 0.3, origin: [0.0, 0.0], a: tiles, b: [0.52, 0.50, 0.46]}
baseboard: {height: 0.1, depth: 0.012, surface: dark_wood}

walls:
  # 0: south wall of the main corridor and lobby (offices behind closed doors)
  - from: [-0.075, -0.075]
    to: [15.075, -0.075]
    thickness: 0.15
    visible: left
    openings:
      - {at: 2.575, width: 0.9, height: 2.05}
      - {at: 5.675, width: 0.9, height: 2.05}
      - {at: 8.675, width: 0.9, height: 2.05}
      - {at: 12.075, width: 1.0, height: 2.1, frame_width: 0.08, door_surface: dark_wood}
  # 1: east wall of the lobby (fire exit double door)
  - from: [15.075, -0.075]
    to: [15.075, 5.475]
    thickness: 0.15
    visible: left
    openings:
      - {at: 0.675, width: 1.2, height: 2.1, frame_width: 0.08, door_surface: metal}
  # 2: north wall of the lobby (meeting room door)
  - from: [15.075, 5.475]
    to: [10.425, 5.475]
    thickness: 0.15
    visible: left
    openings:
      - {at: 1.175, width: 0.9, height: 2.05}
  # 3: north wall behind the block of rooms (not seen from the corridors)
  - from: [10.425, 5.475]
    to: [2.075, 5.475]
    thickness: 0.15
    visible: none
  # 4: north end of the side corridor (stairwell door)
  - from: [2.075, 5.475]
    to: [-0.075, 5.475]
    thickness: 0.15
    visible: left
    openings:
      - {at: 0.575, width: 1.0, height: 2.1, frame_width: 0.08, door_surface: [0.55, 0.20, 0.15]}
  # 5: west wall of the side corridor and the main corridor's west end
  - from: [-0.075, 5.475]
    to: [-0.075, -0.075]
    thickness: 0.15
    visible: left
    openings:
      - {at: 1.575, width: 0.9, height: 2.05}
  # 6: block of rooms, face on the side corridor (x = 2)
  - from: [2.075, 5.475]
    to: [2.075, 2.075]
    thickness: 0.15
    visible: right
    openings:
      - {at: 1.075, width: 0.9, height: 2.05}
  # 7: block of rooms, face on the main corridor (y = 2)
  - from: [2.075, 2.075]
    to: [10.425, 2.075]
    thickness: 0.15
    visible: right
    openings:
      - {at: 1.325, width: 0.9, height: 2.05}
      - {at: 4.425, width: 0.9, height: 2.05}
      - {at: 6.925, width: 0.9, height: 2.05}
  # 8: block of rooms, face on the lobby (x = 10.5)
  - from: [10.425, 2.075]
    to: [10.425, 5.475]
    thickness: 0.15
    visible: right
    openings:
      - {at: 1.225, width: 0.9, height: 2.05}

objects:
  # pillars half embedded in the corridor walls (0.15 m proud of the face)
  - {kind: pillar, center: [4.2, 0.0], size: [0.4, 0.3], height: 2.8}
  - {kind: pillar, center: [7.2, 0.0], size: [0.4, 0.3], height: 2.8}
  - {kind: pillar, center: [10.2, 0.0], size: [0.4, 0.3], height: 2.8}
  - {kind: pillar, center: [6.0, 2.0], size: [0.4, 0.3], height: 2.8}
  # free-standing pillar in the middle of the lobby
  - {kind: pillar, center: [12.75, 2.6], size: [0.6, 0.6], height: 2.8}
  # notice boards on the corridor's north face and the side corridor's west face
  - {kind: notice_board, center: [5.1, 1.99], size: [1.0, 0.04], z: 0.9, height: 0.9}
  - {kind: notice_board, center: [8.2, 1.99], size: [1.0, 0.04], z: 0.9, height: 0.9}
  - {kind: notice_board, center: [0.01, 4.6], size: [0.04, 0.8], z: 0.9, height: 0.9}
  # cabinets and shelves against the walls
  - {kind: cabinet, center: [1.0, 0.22], size: [0.8, 0.45], height: 1.3, surface: {texture: metal, color: [0.45, 0.50, 0.55]}}
  - {kind: cabinet, center: [1.8, 2.9], size: [0.41, 0.8], height: 1.1}
  - {kind: shelf, center: [14.1, 0.145], size: [1.2, 0.3], height: 1.8}
  - {kind: shelf, center: [14.855, 3.0], size: [0.3, 1.0], height: 1.8}

unmapped:
  # furniture that is not on the building plan (rendered by the simulator only)
  - {kind: bookshelf, center: [14.855, 4.1], size: [0.3, 0.6], height: 1.6, surface: dark_wood}
  - {kind: chair, center: [4.8, 0.3], size: [0.45, 0.45], yaw_deg: 15, height: 0.9, surface: fabric}
  - {kind: chair, center: [0.35, 2.6], size: [0.45, 0.45], yaw_deg: -25, height: 0.9, surface: fabric}

lights:
  - {from: [0.4, 1.0], to: [1.6, 1.0], width: 0.2}
  - {from: [2.8, 1.0], to: [4.0, 1.0], width: 0.2}
  - {from: [5.2, 1.0], to: [6.4, 1.0], width: 0.2}
  - {from: [7.6, 1.0], to: [8.8, 1.0], width: 0.2}
  - {from: [10.0, 1.0], to: [11.2, 1.0], width: 0.2}
  - {from: [12.0, 1.2], to: [14.0, 1.2], width: 0.3}
  - {from: [12.0, 4.2], to: [14.0, 4.2], width: 0.3}
  - {from: [1.0, 3.0], to: [1.0, 4.8], width: 0.2}
