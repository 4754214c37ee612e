# `cbfnav`: the drone app. `cbfnav fly` flies one mission in simulation and writes its
# trajectory, summary and figures.
add_executable(cbfnav
  main.cc
  campaign_output.cc
  campaign_workers.cc
  data_dir.cc
  fly_command.cc
  mission_output.cc
  montecarlo_command.cc
  reach_command.cc
  shard_manifest.cc)
target_link_libraries(cbfnav PRIVATE cbfnav::sim CLI11::CLI11 nlohmann_json::nlohmann_json
                      OpenSSL::Crypto ${OpenCV_LIBS})
target_compile_definitions(cbfnav PRIVATE
  CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cbfnav_install_app(cbfnav)
