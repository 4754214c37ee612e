# One benchmark program per topic; each is also a CTest smoke test at its smallest size.
cbfnav_add_benchmark(qp_backends_benchmark SOURCES qp_backends_benchmark.cc LIBS cbfnav::solvers
                     SMOKE_ARGS --benchmark_repetitions=1)
# Marker localization per frame (issue 4): render, detect, PnP, Ceres, at 640x400 and 1280x800.
cbfnav_add_benchmark(estimation_benchmark SOURCES estimation_benchmark.cc
                     LIBS cbfnav::sim cbfnav::estimation opencv_core
                     SMOKE_ARGS "--benchmark_filter=BM_(Render/0|Detect/0/0|BaseArrayPose/1|Localize/0/0)")
target_compile_definitions(estimation_benchmark PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cbfnav_add_benchmark(closed_loop_benchmark SOURCES closed_loop_benchmark.cc LIBS cbfnav::sim)
# Whole missions per backend and sensing mode, as a multiple of real time (issue 5).
cbfnav_add_benchmark(mission_benchmark SOURCES mission_benchmark.cc LIBS cbfnav::sim
                     SMOKE_ARGS "--benchmark_filter=BM_Mission/0/0")
target_compile_definitions(mission_benchmark PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The navigator's IMU propagation and marker update, and the simulated IMU (issue 12).
cbfnav_add_benchmark(navigation_benchmark SOURCES navigation_benchmark.cc LIBS cbfnav::sim)
# Detectors side by side on the same rendered frames (issue 15): cbfnav full frame and
# tracking, OpenCV's stock detectMarkers, AprilTag 3 (Debian's libapriltag-dev).
find_path(APRILTAG_INCLUDE_DIR apriltag/apriltag.h)
find_library(APRILTAG_LIBRARY apriltag)
if(APRILTAG_INCLUDE_DIR AND APRILTAG_LIBRARY)
  cbfnav_add_benchmark(detector_comparison_benchmark SOURCES detector_comparison_benchmark.cc
                       LIBS cbfnav::sim cbfnav::estimation opencv_core ${APRILTAG_LIBRARY}
                       SMOKE_ARGS "--benchmark_filter=BM_(ArucoDetectors/0/1|AprilTag3/0/20)")
  target_include_directories(detector_comparison_benchmark PRIVATE ${APRILTAG_INCLUDE_DIR})
  target_compile_definitions(detector_comparison_benchmark PRIVATE
                             CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(WARNING "libapriltag-dev not found: bench/detector_comparison_benchmark is not built "
                  "(bash scripts/setup.sh installs it)")
endif()
