target_sources(cbfnav_core PRIVATE
  visual_locking_cbf.cc
  descending_cbf.cc
  rect_fov_cbf.cc
  barrier_registry.cc)
