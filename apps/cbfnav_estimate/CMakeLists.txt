# cbfnav-estimate: marker detection and layout pose of one image, as JSON (issue 4).
add_executable(cbfnav_estimate main.cc)
set_target_properties(cbfnav_estimate PROPERTIES OUTPUT_NAME cbfnav-estimate)
target_link_libraries(cbfnav_estimate PRIVATE cbfnav::estimation opencv_imgcodecs
                      nlohmann_json::nlohmann_json CLI11::CLI11)
cbfnav_install_app(cbfnav_estimate)
