target_sources(cbfnav_core PRIVATE
  safety_filter.cc
  cbf_qp_filter.cc
  passthrough_filter.cc
  safety_filter_registry.cc)
