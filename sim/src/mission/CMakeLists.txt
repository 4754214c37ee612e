target_sources(cbfnav_sim PRIVATE
  camera_pose_source.cc
  marker_visibility.cc
  mission_flight.cc
  mission_simulation.cc
  mission_config.cc
  mission_reach.cc)
target_link_libraries(cbfnav_sim PUBLIC cbfnav::estimation PRIVATE yaml-cpp)
