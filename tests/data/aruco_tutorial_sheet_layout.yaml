# The six DICT_6X6_250 markers of OpenCV's ArUco tutorial sheet (singlemarkerssource.png,
# 2200x1700 px) as photographed in aruco_tutorial_singlemarkers.jpg. Positions are the source
# image's marker centres at 200 px per inch, i.e. assuming the sheet was printed at 100 % on US
# letter paper (11 x 8.5 in): 1 inch (0.0254 m) markers. The print scale is our assumption (the
# tutorial does not state it); it scales distances only, not reprojection errors.
# L: the sheet's top-left corner as printed, x right, y down the sheet, z into the paper.
name: tutorial_sheet
frame: S
dictionary: DICT_6X6_250
marker_size_m: 0.0254
markers:
  - {id: 40, p_L_A_m: [0.17316, 0.16974, 0.0], yaw_deg: 0}
  - {id: 98, p_L_A_m: [0.21685, 0.12935, 0.0], yaw_deg: 0}
  - {id: 62, p_L_A_m: [0.07499, 0.12033, 0.0], yaw_deg: 180}
  - {id: 23, p_L_A_m: [0.13659, 0.06915, 0.0], yaw_deg: 0}
  - {id: 124, p_L_A_m: [0.20237, 0.04350, 0.0], yaw_deg: 90}
  - {id: 203, p_L_A_m: [0.06229, 0.03880, 0.0], yaw_deg: 0}
