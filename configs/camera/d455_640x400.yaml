# D455-like colour camera, binned to 640x400 (the mission default: a quarter of the pixels of
# the native 1280x800 keeps rendering + detection cheap at 30 Hz). ROS camera_info layout.
# fx = fy = width / 2: 90 x 64 degree field of view (paper: 90 x 65). Mild barrel distortion.
image_width: 640
image_height: 400
camera_name: d455_color_sim
camera_matrix:
  rows: 3
  cols: 3
  data: [320.0, 0.0, 319.5, 0.0, 320.0, 199.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.055, 0.065, 0.0003, 0.0006, -0.020]
# cbfnav addition: where the camera sits on the drone (paper: p_D^C = [-0.1, 0, 0.1] m, axes
# parallel to the body's). R_D_Copt maps the OpenCV optical frame (x right, y down, z optical
# axis) into the body frame D (forward-right-down): the camera looks down (z_Copt = z_D) with
# the image's top edge forward (y_Copt = -x_D) and its right edge to starboard (x_Copt = y_D).
mount:
  p_D_C_m: [-0.1, 0.0, 0.1]
  R_D_Copt: [[0, -1, 0],
             [1,  0, 0],
             [0,  0, 1]]
