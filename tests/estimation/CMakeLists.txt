# Tests of cbfnav_estimation and of the synthetic camera (sim/src/camera), issue 4.
set(estimation_test_defs CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

cbfnav_add_test(estimation_camera_model_test SOURCES camera_model_test.cc
  LIBS cbfnav::estimation ${OpenCV_LIBS} LABELS estimation)
cbfnav_add_test(estimation_marker_layout_test SOURCES marker_layout_test.cc
  LIBS cbfnav::estimation LABELS estimation)
cbfnav_add_test(estimation_layout_pose_test SOURCES layout_pose_test.cc
  LIBS cbfnav::estimation LABELS estimation)
foreach(t estimation_camera_model_test estimation_marker_layout_test estimation_layout_pose_test)
  target_compile_definitions(${t} PRIVATE ${estimation_test_defs})
endforeach()

cbfnav_add_test(estimation_renderer_test SOURCES renderer_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} LABELS estimation)
target_compile_definitions(estimation_renderer_test PRIVATE ${estimation_test_defs})
cbfnav_add_test(estimation_renderer_reference_test SOURCES renderer_reference_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} LABELS estimation)
target_compile_definitions(estimation_renderer_reference_test PRIVATE ${estimation_test_defs})

cbfnav_add_test(estimation_real_photo_test SOURCES real_photo_test.cc
  LIBS cbfnav::estimation ${OpenCV_LIBS} LABELS estimation)
cbfnav_add_test(estimation_bad_input_test SOURCES bad_input_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} LABELS estimation)
cbfnav_add_test(estimation_localization_accuracy_test SOURCES localization_accuracy_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} LABELS estimation TIMEOUT 600)
foreach(t estimation_real_photo_test estimation_bad_input_test estimation_localization_accuracy_test)
  target_compile_definitions(${t} PRIVATE ${estimation_test_defs})
endforeach()

# The command on the real photo: the six ids, and a valid sheet pose.
add_test(NAME estimation_cli_real_photo
  COMMAND cbfnav_estimate --image tests/data/aruco_tutorial_singlemarkers.jpg
          --camera tests/data/aruco_tutorial_camera_params.yml
          --layout tests/data/aruco_tutorial_sheet_layout.yaml --max-rms-px 3
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(estimation_cli_real_photo PROPERTIES LABELS estimation
  PASS_REGULAR_EXPRESSION "\"id\": 203.*\"valid\": true.*\"markers_used\": \\[[^]]*23,[^]]*40,[^]]*62,[^]]*98,[^]]*124,[^]]*203[^]]*\\]")
add_test(NAME estimation_cli_bad_camera_file
  COMMAND cbfnav_estimate --image tests/data/aruco_tutorial_singlemarkers.jpg
          --camera configs/layouts/target_marker.yaml --layout configs/layouts/target_marker.yaml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(estimation_cli_bad_camera_file PROPERTIES LABELS estimation
  PASS_REGULAR_EXPRESSION "target_marker.yaml: camera_matrix: missing")

# cbfnav-estimate --video on a video file of rendered frames, against the true poses (issue 14).
cbfnav_add_test(estimation_video_cli_test SOURCES video_cli_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} nlohmann_json::nlohmann_json LABELS estimation)
target_compile_definitions(estimation_video_cli_test PRIVATE ${estimation_test_defs}
  CBFNAV_ESTIMATE_PATH="$<TARGET_FILE:cbfnav_estimate>")
add_dependencies(estimation_video_cli_test cbfnav_estimate)
cbfnav_add_test(estimation_tracking_localizer_test SOURCES tracking_localizer_test.cc
  LIBS cbfnav::sim ${OpenCV_LIBS} LABELS estimation)
target_compile_definitions(estimation_tracking_localizer_test PRIVATE ${estimation_test_defs})
