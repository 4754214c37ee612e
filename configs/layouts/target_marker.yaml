# The target robot's single DICT_4X4_250 marker (paper, Experimental Validation). The paper
# gives neither its id nor its size: id 0 and 0.13 m (the base markers' size) are our choice
# (docs/deviations.md). Layout frame L = the marker frame A (z-down, origin at the centre,
# x right along the printed top edge, y toward the printed bottom edge, z into the surface).
name: target
frame: T
dictionary: DICT_4X4_250
marker_size_m: 0.13
# The paper's T_4^T read as "T expressed in the marker frame".
frame_in_layout:
  R_L_F: [[ 0, 1, 0],
          [-1, 0, 0],
          [ 0, 0, 1]]
  p_L_F_m: [0.06, -0.07, 0.0]
markers:
  - {id: 0, p_L_A_m: [0.0, 0.0, 0.0]}
