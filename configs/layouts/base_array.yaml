# The base robot's 3x3 array of DICT_6X6_250 markers (paper, Experimental Validation).
# Layout frame L = the paper's "6x6 ArUco frame" (z-down like every robot frame): origin at the
# array's outer top-left corner (marker 0's top-left corner as printed), x along the top row
# (ids 0, 1, 2), y down the columns (0, 3, 6), z into the surface.
# Marker frame A (each entry): origin at the marker's centre, x to the right along its printed
# top edge, y toward its printed bottom edge, z into the surface; yaw_deg turns A about z_L.
# Gaps of 0.035 m make the array 0.46 m square, so the base frame W's origin at
# x_L = 0.23 m (paper's T_6^W) lies on the array's centre line; the paper gives no gap.
name: base
frame: W
dictionary: DICT_6X6_250
marker_size_m: 0.13
# The paper's T_6^W read as "W expressed in L": W's origin at p_L_F_m, W's axes R_L_F.
frame_in_layout:
  R_L_F: [[0, -1, 0],
          [1,  0, 0],
          [0,  0, 1]]
  p_L_F_m: [0.23, 0.33, 0.0]
markers:
  - {id: 0, p_L_A_m: [0.065, 0.065, 0.0]}
  - {id: 1, p_L_A_m: [0.230, 0.065, 0.0]}
  - {id: 2, p_L_A_m: [0.395, 0.065, 0.0]}
  - {id: 3, p_L_A_m: [0.065, 0.230, 0.0]}
  - {id: 4, p_L_A_m: [0.230, 0.230, 0.0]}
  - {id: 5, p_L_A_m: [0.395, 0.230, 0.0]}
  - {id: 6, p_L_A_m: [0.065, 0.395, 0.0]}
  - {id: 7, p_L_A_m: [0.230, 0.395, 0.0]}
  - {id: 8, p_L_A_m: [0.395, 0.395, 0.0]}
