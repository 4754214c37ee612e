# cbfnav-qp: solve QPs given as JSON lines on stdin with a chosen backend (docs/cbfnav_qp.md).
# Its JSON-lines format is a small library of its own, which the app, tests/apps/cbfnav_qp_test
# and the fuzz target fuzz_qp_json link: nlohmann_json stays out of cbfnav_solvers.
add_library(cbfnav_qp_json STATIC qp_json.cc)
target_include_directories(cbfnav_qp_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cbfnav_qp_json PUBLIC cbfnav::solvers nlohmann_json::nlohmann_json)
cbfnav_use_library_pch(cbfnav_qp_json)

add_executable(cbfnav-qp main.cc)
target_link_libraries(cbfnav-qp PRIVATE cbfnav_qp_json CLI11::CLI11)
cbfnav_install_app(cbfnav-qp)
