# The types every module shares: frames/relative_pose.h (FramePose, RelativePoseMeasurement).
# Header-only, Eigen only: estimation needs these and nothing else of core (issue 11).
cbfnav_add_library(frames HEADER_ONLY PUBLIC_LIBS Eigen3::Eigen)
