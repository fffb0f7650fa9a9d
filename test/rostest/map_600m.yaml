# A 600 m long corridor (two walls, four corners): wider than the default building-size bound
# (500 m). map_size.test loads it with max_building_size 1000 in the Localization nodelet.
name: corridor_600m
frame_id: map
edges:
  - {p: [0, 0], source: wall_corner}
  - {p: [0, 2], source: wall_corner}
  - {p: [600, 0], source: wall_corner}
  - {p: [600, 2], source: wall_corner}
walls:
  - {a: [0, 0], b: [600, 0]}
  - {a: [0, 2], b: [600, 2]}
  - {a: [0, 0], b: [0, 2]}
  - {a: [600, 0], b: [600, 2]}
