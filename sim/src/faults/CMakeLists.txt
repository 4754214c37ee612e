# Fault injection for simulated missions (issue 6): the config's `faults:` section, and the
# decorators of the pose source, the IMU and the QP backends that inject them.
target_sources(cbfnav_sim PRIVATE
  fault_config.cc
  fault_spec.cc
  faulty_imu.cc
  faulty_pose_source.cc
  faulty_qp_solver.cc)
target_link_libraries(cbfnav_sim PRIVATE yaml-cpp)
