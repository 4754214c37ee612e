# The 17 DICT_6X6_250 markers of OpenCV's ChArUco tutorial board (charuco_tutorial_*.jpg):
# CharucoBoard::create(5, 7, 0.04, 0.02, DICT_6X6_250), i.e. 5 x 7 squares of 0.04 m with a
# 0.02 m marker in each white square, ids 0..16 row by row from the top-left white square (as
# OpenCV 4.6 builds the board; the centres below are its objPoints' centres). The board's
# printed scale is the tutorial's command line (-sl=0.04 -ml=0.02); a photo of another print
# scales the distances and nothing else.
# L: the board's printed top-left corner, x right along the 5 squares, y down the 7, z into
# the paper (OpenCV 4.6's board frame is the same).
name: charuco_tutorial_board
frame: B
dictionary: DICT_6X6_250
marker_size_m: 0.02
markers:
  - {id: 0, p_L_A_m: [0.06, 0.02, 0.0]}
  - {id: 1, p_L_A_m: [0.14, 0.02, 0.0]}
  - {id: 2, p_L_A_m: [0.02, 0.06, 0.0]}
  - {id: 3, p_L_A_m: [0.10, 0.06, 0.0]}
  - {id: 4, p_L_A_m: [0.18, 0.06, 0.0]}
  - {id: 5, p_L_A_m: [0.06, 0.10, 0.0]}
  - {id: 6, p_L_A_m: [0.14, 0.10, 0.0]}
  - {id: 7, p_L_A_m: [0.02, 0.14, 0.0]}
  - {id: 8, p_L_A_m: [0.10, 0.14, 0.0]}
  - {id: 9, p_L_A_m: [0.18, 0.14, 0.0]}
  - {id: 10, p_L_A_m: [0.06, 0.18, 0.0]}
  - {id: 11, p_L_A_m: [0.14, 0.18, 0.0]}
  - {id: 12, p_L_A_m: [0.02, 0.22, 0.0]}
  - {id: 13, p_L_A_m: [0.10, 0.22, 0.0]}
  - {id: 14, p_L_A_m: [0.18, 0.22, 0.0]}
  - {id: 15, p_L_A_m: [0.06, 0.26, 0.0]}
  - {id: 16, p_L_A_m: [0.14, 0.26, 0.0]}
