# An L-shaped office corridor with side rooms (a second site, so nothing is tuned to one building).
# Format: maps/README.md.
#
# Interior faces: leg A along x: y in [0, 1.8], x in [0, 12]; leg B along y at the east end:
# x in [10.2, 12], y in [0, 10]. Side rooms with open doorways: R1 x in [1.55, 4.45] and
# R2 x in [5.55, 8.45], both y in [2.0, 4.95], north of leg A; R3 x in [7.05, 10.0],
# y in [5.0, 8.0], west of leg B. Exterior walls 0.2 m thick, room walls 0.1 m.
#
# Paths that fit (robot radius 0.26 m): along leg A (1.0, 0.9) -> (11.1, 0.9), turn, up leg B
# to (11.1, 9.0); into R2 through its doorway at x in [6.5, 7.5].
name: office_l
ceiling: {height: 2.6, surface: [0.92, 0.92, 0.90]}
floor: {tile_size: 0.5, origin: [0.0, 0.0], a: carpet, b: [0.30, 0.31, 0.36]}
baseboard: {height: 0.08, depth: 0.01, surface: [0.2, 0.2, 0.2]}

walls:
  # 0: south wall of leg A (closed office doors)
  - from: [-0.1, -0.1]
    to: [12.1, -0.1]
    thickness: 0.2
    visible: left
    surface: paint
    openings:
      - {at: 2.1, width: 0.85}
      - {at: 5.6, width: 0.85}
      - {at: 8.6, width: 0.85}
  # 1: east wall of both legs
  - from: [12.1, -0.1]
    to: [12.1, 10.1]
    thickness: 0.2
    visible: left
    surface: paint
    openings:
      - {at: 3.1, width: 0.85}
      - {at: 6.1, width: 0.85}
  # 2: north end of leg B (double door)
  - from: [12.1, 10.1]
    to: [10.1, 10.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.4, width: 1.2, height: 2.1, door_surface: glass}
  # 3: west wall of leg B, north of R3
  - from: [10.1, 10.1]
    to: [10.1, 8.05]
    thickness: 0.2
    visible: left
    surface: paint
  # 4: west wall of leg B, R3's east wall (open doorway)
  - from: [10.1, 8.05]
    to: [10.1, 4.95]
    thickness: 0.2
    visible: both
    surface: paint
    openings:
      - {at: 1.0, width: 1.0, door: open}
  # 5: west wall of leg B, south of R3
  - from: [10.1, 4.95]
    to: [10.1, 1.9]
    thickness: 0.2
    visible: left
    surface: paint
    openings:
      - {at: 1.2, width: 0.85}
  # 6..10: north wall of leg A, with R2 and R1 behind open doorways
  - from: [10.1, 1.9]
    to: [8.5, 1.9]
    thickness: 0.2
    visible: left
    surface: paint
  - from: [8.5, 1.9]
    to: [5.5, 1.9]
    thickness: 0.2
    visible: both
    surface: paint
    openings:
      - {at: 1.0, width: 1.0, door: open, frame_width: 0.05}
  - from: [5.5, 1.9]
    to: [4.5, 1.9]
    thickness: 0.2
    visible: left
    surface: paint
  - from: [4.5, 1.9]
    to: [1.5, 1.9]
    thickness: 0.2
    visible: both
    surface: paint
    openings:
      - {at: 1.0, width: 1.0, door: open, frame_width: 0.05}
  - from: [1.5, 1.9]
    to: [-0.1, 1.9]
    thickness: 0.2
    visible: left
    surface: paint
  # 11: west end of leg A (closed door)
  - from: [-0.1, 1.9]
    to: [-0.1, -0.1]
    thickness: 0.2
    visible: left
    openings:
      - {at: 0.6, width: 0.8}
  # 12..14: room R1 (interior on the right going round)
  - {from: [1.5, 1.9], to: [1.5, 5.0], thickness: 0.1, visible: right, surface: [0.85, 0.80, 0.65]}
  - {from: [1.5, 5.0], to: [4.5, 5.0], thickness: 0.1, visible: right, surface: [0.85, 0.80, 0.65]}
  - {from: [4.5, 5.0], to: [4.5, 1.9], thickness: 0.1, visible: right, surface: [0.85, 0.80, 0.65]}
  # 15..17: room R2
  - {from: [5.5, 1.9], to: [5.5, 5.0], thickness: 0.1, visible: right, surface: brick}
  - {from: [5.5, 5.0], to: [8.5, 5.0], thickness: 0.1, visible: right, surface: brick}
  - {from: [8.5, 5.0], to: [8.5, 1.9], thickness: 0.1, visible: right, surface: brick}
  # 18..20: room R3 (interior on the left going round)
  - {from: [10.1, 8.05], to: [7.0, 8.05], thickness: 0.1, visible: left, surface: plaster}
  - {from: [7.0, 8.05], to: [7.0, 4.95], thickness: 0.1, visible: left, surface: plaster}
  - {from: [7.0, 4.95], to: [10.1, 4.95], thickness: 0.1, visible: left, surface: plaster}

objects:
  # pillars half embedded in the exterior walls
  - {kind: pillar, center: [4.0, 0.0], size: [0.35, 0.3], height: 2.6, surface: concrete}
  - {kind: pillar, center: [7.5, 0.0], size: [0.35, 0.3], height: 2.6, surface: concrete}
  - {kind: pillar, center: [12.0, 4.6], size: [0.3, 0.35], height: 2.6, surface: concrete}
  - {kind: pillar, center: [12.0, 8.6], size: [0.3, 0.35], height: 2.6, surface: concrete}
  # corridor furniture
  - {kind: cabinet, center: [0.9, 1.58], size: [0.9, 0.44], height: 1.0}
  - {kind: notice_board, center: [9.3, 1.79], size: [1.0, 0.03], z: 1.0, height: 0.8}
  - {kind: notice_board, center: [10.21, 4.4], size: [0.03, 0.8], z: 1.0, height: 0.8}
  - {kind: shelf, center: [11.8, 1.2], size: [0.4, 0.9], height: 1.9}
  # room furniture on the plan
  - {kind: shelf, center: [3.0, 4.75], size: [1.6, 0.4], height: 2.0}
  - {kind: cabinet, center: [8.2, 3.5], size: [0.5, 0.8], height: 1.2}
  - {kind: shelf, center: [7.25, 6.5], size: [0.4, 1.2], height: 1.8}

unmapped:
  - {kind: chair, center: [3.0, 3.0], size: [0.5, 0.5], yaw_deg: 20, height: 0.95, surface: fabric}
  - {kind: table, center: [7.0, 3.4], size: [1.2, 0.7], height: 0.75, surface: laminate}
  - {kind: bookshelf, center: [11.85, 7.0], size: [0.3, 0.8], height: 1.7, surface: wood}
  - {kind: box, center: [5.0, 0.25], size: [0.5, 0.4], yaw_deg: 8, height: 0.5, surface: paper}

lights:
  - {from: [0.5, 0.9], to: [3.5, 0.9], width: 0.15}
  - {from: [4.5, 0.9], to: [7.5, 0.9], width: 0.15}
  - {from: [8.5, 0.9], to: [11.0, 0.9], width: 0.15}
  - {from: [11.1, 2.5], to: [11.1, 5.5], width: 0.15}
  - {from: [11.1, 6.5], to: [11.1, 9.5], width: 0.15}
  - {from: [3.0, 2.6], to: [3.0, 4.4], width: 0.3, intensity: 0.8}
  - {from: [7.0, 2.6], to: [7.0, 4.4], width: 0.3, intensity: 0.8}
  - {from: [8.5, 5.6], to: [8.5, 7.4], width: 0.3, intensity: 0.8}
