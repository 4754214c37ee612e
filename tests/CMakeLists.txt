# The precompiled header every test reuses (cmake/CbfnavHelpers.cmake: cbfnav_use_test_pch).
add_executable(cbfnav_test_pch test_pch_main.cc)
target_link_libraries(cbfnav_test_pch PRIVATE GTest::gtest GTest::gtest_main GTest::gmock
                                               Eigen3::Eigen)
target_precompile_headers(cbfnav_test_pch PRIVATE test_pch.h)
cbfnav_use_test_pch(cbfnav_test_pch)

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
