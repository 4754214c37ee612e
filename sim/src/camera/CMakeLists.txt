# The synthetic down-facing camera (issue 4): renders the marked robots and the ground.
target_sources(cbfnav_sim PRIVATE
  marker_scene_renderer.cc
  frame_recorder.cc)
# The renderer's per-row loops (ray-plane intersections, mip levels, the 8-bit conversion)
# vectorize only when GCC may drop errno from sqrt and need not keep floating-point traps; the
# values computed are the same IEEE operations in the same order.
# Those options are not the libraries' precompiled header's, which GCC then refuses (a warning):
# this source parses its headers itself.
set_source_files_properties(marker_scene_renderer.cc TARGET_DIRECTORY cbfnav_sim PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math" SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(cbfnav_sim
  PUBLIC cbfnav::estimation opencv_core
  PRIVATE ${OpenCV_LIBS})
