# Tests mirror the modules: tests/<module>/ holds the tests of <module>/.
set(test_modules config solvers core estimation sim mavlink apps install slurm)
if(CBFNAV_SANITIZE)
  # Under AddressSanitizer, the tests of the solvers, core, estimation and the MAVLink codec;
  # the simulator's are flights and campaigns (the Release suite flies them, ThreadSanitizer
  # checks the campaign's threads, and the fuzzers its config readers), the apps, their install
  # and the Slurm campaign run in the Release suite: CI's budget is 25 minutes on two cores.
  list(REMOVE_ITEM test_modules sim apps install slurm)
endif()
foreach(module ${test_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# Fuzz targets; without CBFNAV_FUZZ their corpora and regressions replay as tests (docs/fuzzing.md).
add_subdirectory(fuzz)
