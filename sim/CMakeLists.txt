# The simulated world: plant, wind and sensors (src/plant), the synthetic camera (src/camera)
# and the closed-loop mission (src/mission). Each area's folder lists its own sources with
# target_sources().
set(sim_areas "")
foreach(area plant camera mission campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    list(APPEND sim_areas ${area})
  endif()
endforeach()
if(sim_areas)
  cbfnav_add_library(sim PUBLIC_LIBS cbfnav::core Eigen3::Eigen Boost::headers)
  foreach(area ${sim_areas})
    add_subdirectory(src/${area})
  endforeach()
endif()
# Fault injection (issue 6), a folder of its own.
if(TARGET cbfnav_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/faults/CMakeLists.txt)
  add_subdirectory(src/faults)
endif()
