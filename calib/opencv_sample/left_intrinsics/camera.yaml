image_width: 640
image_height: 480
camera_name: left
camera_matrix:
  rows: 3
  cols: 3
  data: [532.824253659, 0, 342.490155661, 0, 532.943151506, 233.859873619, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.280872473207, 0.0250984757455, 0.00121705483425, -0.000136324157723, 0.163661881445]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [532.824253659, 0, 342.490155661, 0, 0, 532.943151506, 233.859873619, 0, 0, 0, 1, 0]
