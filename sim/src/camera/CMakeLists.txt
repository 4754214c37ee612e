# The synthetic down-facing camera (issue 4): renders the marked robots and the ground.
target_sources(cbfnav_sim PRIVATE
  marker_scene_renderer.cc
  frame_recorder.cc)
target_link_libraries(cbfnav_sim
  PUBLIC cbfnav::estimation opencv_core
  PRIVATE ${OpenCV_LIBS})
