# cbfnav-qp: solve QPs given as JSON lines on stdin with a chosen backend (docs/cbfnav_qp.md).
add_executable(cbfnav-qp main.cc)
target_link_libraries(cbfnav-qp PRIVATE cbfnav::solvers CLI11::CLI11)
cbfnav_install_app(cbfnav-qp)
