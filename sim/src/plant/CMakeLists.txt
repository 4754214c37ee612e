# The quadrotor plant, wind and sensors (issue 3).
target_sources(cbfnav_sim PRIVATE
  quadrotor_params.cc
  world.cc
  contact_model.cc
  quadrotor_plant.cc
  denormals.cc
  dryden_wind.cc
  landing_gust.cc
  imu_sensor.cc
  ideal_pose_sensor.cc
  sim_config.cc)
target_link_libraries(cbfnav_sim PRIVATE yaml-cpp)
