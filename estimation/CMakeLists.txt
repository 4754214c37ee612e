# Marker-based relative localization (issue 4): camera model, marker layouts, ArUco detection,
# PnP and Ceres reprojection refinement. Ceres stays private; OpenCV appears in public headers
# only as cv::Mat (the image).
cbfnav_add_library(estimation
  SOURCES
    src/annotate.cc
    src/camera_model.cc
    src/camera_yaml.cc
    src/corner_edge_fit.cc
    src/layout_pose.cc
    src/layout_yaml.cc
    src/marker_detector.cc
    src/marker_layout.cc
    src/marker_localizer.cc
    src/pnp_initializer.cc
    src/reprojection_refiner.cc
    src/tracking_localizer.cc
  PUBLIC_LIBS cbfnav::frames cbfnav::config Eigen3::Eigen opencv_core
  PRIVATE_LIBS Ceres::ceres ${OpenCV_LIBS})
