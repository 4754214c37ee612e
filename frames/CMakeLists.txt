# The types every module shares: frames/relative_pose.h (FramePose, RelativePoseMeasurement) and
# frames/format.h (numbers and vectors as error messages print them). Header-only, Eigen only:
# estimation needs these and nothing else of core, and the solvers print numbers the same way
# (issue 11).
cbfnav_add_library(frames HEADER_ONLY PUBLIC_LIBS Eigen3::Eigen)
