# The simulated world: plant, wind, sensors (src/plant, issue 3) and the synthetic camera
# (src/camera, issue 4). Each area's folder lists its own sources with target_sources().
set(sim_areas "")
foreach(area plant camera)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    list(APPEND sim_areas ${area})
  endif()
endforeach()
if(sim_areas)
  cbfnav_add_library(sim PUBLIC_LIBS cbfnav::core Eigen3::Eigen)
  foreach(area ${sim_areas})
    add_subdirectory(src/${area})
  endforeach()
endif()
