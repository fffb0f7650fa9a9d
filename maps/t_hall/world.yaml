# A T-shaped hall (issue 16: a site of the mapping run's own, built after its constants were set,
# with other materials and dimmer light than the other sites). Format: maps/README.md.
#
# Interior faces: the main corridor along x: y in [0, 2.2], x in [0, 16]; the branch along y:
# x in [7, 9], y in [2.2, 10]. Exterior walls 0.2 m thick. Closed doors on the south wall and in
# the branch, a doorway on the north wall. Unmapped: a chair, a box, a table (low clutter) and a
# tall bookshelf that is not on the plan either.
#
# Paths that fit (robot radius 0.26 m): along the main corridor at y = 1.1 from x = 1 to 15;
# up the branch at x = 8 to y = 9.
name: t_hall
ceiling: {height: 3.0, surface: [0.85, 0.85, 0.82]}
floor: {tile_size: 0.4, origin: [0.0, 0.0], a: tiles, b: [0.35, 0.30, 0.28]}
baseboard: {height: 0.12, depth: 0.015, surface: dark_wood}

walls:
  # 0: south wall of the main corridor (brick, closed doors)
  - from: [-0.1, -0.1]
    to: [16.1, -0.1]
    thickness: 0.2
    visible: left
    surface: brick
    openings:
      - {at: 2.6, width: 0.9}
      - {at: 5.8, width: 0.9}
      - {at: 10.4, width: 0.9}
      - {at: 13.6, width: 0.9, door_surface: dark_wood}
  # 1: east end
  - from: [16.1, -0.1]
    to: [16.1, 2.3]
    thickness: 0.2
    visible: left
    surface: plaster
  # 2: north wall, east part (a doorway)
  - from: [16.1, 2.3]
    to: [9.1, 2.3]
    thickness: 0.2
    visible: left
    surface: plaster
    openings:
      - {at: 2.2, width: 1.0, door: open}
  # 3: east wall of the branch
  - from: [9.1, 2.3]
    to: [9.1, 10.1]
    thickness: 0.2
    visible: left
    surface: [0.55, 0.60, 0.50]
    openings:
      - {at: 2.4, width: 0.85}
      - {at: 5.4, width: 0.85}
  # 4: north end of the branch
  - from: [9.1, 10.1]
    to: [6.9, 10.1]
    thickness: 0.2
    visible: left
    surface: concrete
  # 5: west wall of the branch
  - from: [6.9, 10.1]
    to: [6.9, 2.3]
    thickness: 0.2
    visible: left
    surface: [0.55, 0.60, 0.50]
    openings:
      - {at: 1.8, width: 0.85}
      - {at: 4.6, width: 0.85}
  # 6: north wall, west part
  - from: [6.9, 2.3]
    to: [-0.1, 2.3]
    thickness: 0.2
    visible: left
    surface: plaster
    openings:
      - {at: 1.2, width: 0.9}
  # 7: west end
  - from: [-0.1, 2.3]
    to: [-0.1, -0.1]
    thickness: 0.2
    visible: left
    surface: concrete

objects:
  - {kind: pillar, center: [4.2, 0.0], size: [0.3, 0.3], height: 3.0, surface: concrete}
  - {kind: pillar, center: [11.6, 2.2], size: [0.4, 0.3], height: 3.0, surface: concrete}
  - {kind: pillar, center: [9.0, 7.0], size: [0.3, 0.35], height: 3.0, surface: concrete}
  - {kind: cabinet, center: [1.4, 0.22], size: [0.8, 0.44], height: 1.2}
  - {kind: shelf, center: [15.8, 1.2], size: [0.4, 0.9], height: 1.9}
  - {kind: notice_board, center: [10.2, 2.19], size: [1.0, 0.03], z: 1.0, height: 0.8}

unmapped:
  - {kind: chair, center: [5.6, 1.85], size: [0.45, 0.45], yaw_deg: 30, height: 0.9, surface: fabric}
  - {kind: box, center: [13.0, 0.3], size: [0.5, 0.4], yaw_deg: 10, height: 0.45, surface: paper}
  - {kind: table, center: [8.0, 9.4], size: [0.8, 0.6], height: 0.75, surface: laminate}
  - {kind: bookshelf, center: [3.3, 2.05], size: [0.8, 0.3], height: 1.8, surface: wood}

lights:
  - {from: [1.0, 1.1], to: [5.0, 1.1], width: 0.15, intensity: 0.6}
  - {from: [10.0, 1.1], to: [15.0, 1.1], width: 0.15, intensity: 0.6}
  - {from: [8.0, 4.0], to: [8.0, 8.5], width: 0.15, intensity: 0.5}
