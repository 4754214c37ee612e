# Frames, barrier functions, safety filters, controllers and the mission phase machine.
# Each area's folder under src/ lists its own sources with target_sources().
cbfnav_add_library(core PUBLIC_LIBS cbfnav::frames cbfnav::config cbfnav::solvers Eigen3::Eigen)
foreach(area barriers filters control mission navigation autopilot)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
  endif()
endforeach()
