# Tests mirror the modules: tests/<module>/ holds the tests of <module>/.
foreach(module solvers core estimation sim mavlink apps install slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# Fuzz targets; without CBFNAV_FUZZ their corpora and regressions replay as tests (docs/fuzzing.md).
add_subdirectory(fuzz)
