# cbfnav-estimate: marker detection and layout pose of an image or a video stream, as JSON
# (issues 4, 14, 15).
add_executable(cbfnav_estimate main.cc estimate_json.cc repeat_timing.cc video_mode.cc)
set_target_properties(cbfnav_estimate PROPERTIES OUTPUT_NAME cbfnav-estimate)
target_link_libraries(cbfnav_estimate PRIVATE cbfnav::estimation opencv_imgcodecs opencv_videoio
                      nlohmann_json::nlohmann_json CLI11::CLI11)
cbfnav_install_app(cbfnav_estimate)
