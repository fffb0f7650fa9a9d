# Stereo head on the pan-tilt unit (see include/edgeloc/core/head.h). Metres, radians.
base_to_ptu: {xyz: [0, 0, 1.1], rpy: [0, -0, 0]}
pan_to_tilt: {xyz: [0, 0, 0.05], rpy: [0, -0, 0]}
tilt_to_left_optical: {xyz: [0.05, 0.1, 0.1], rpy: [-1.570796327, -0, -1.570796327]}
baseline: 0.2
